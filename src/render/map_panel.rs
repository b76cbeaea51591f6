//! The map panel: the raster and polygon obstacles, the path coloured by motion with its
//! footprints, start and goal, the first violation, and the scale bar.

use std::fmt::Write as _;

use base64::Engine as _;

use super::layout::{Layout, footprint_radius_m};
use super::svg::{View, arrow_svg, esc, fmt_tick, footprint_svg, nice_below};
use super::{
    Raster, RenderError, RenderOptions, Scene, Shape, colour, cusp_indices, motion_colour,
};
use crate::path::{Motion, PathSample};

/// Writes the map panel `<g id="map">` of `scene`.
pub(super) fn map_panel(
    o: &mut String,
    scene: &Scene,
    options: &RenderOptions,
    layout: &Layout,
) -> Result<(), RenderError> {
    let view = &layout.view;
    let (map_w, map_h) = (layout.map_w, layout.map_h);
    let _ = writeln!(
        o,
        "<g id=\"map\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{map_w:.1}\" height=\"{map_h:.1}\" fill=\"white\" stroke=\"#888\"/>",
        view.left, view.top
    );
    let _ = writeln!(
        o,
        "<clipPath id=\"map-clip\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{map_w:.1}\" height=\"{map_h:.1}\"/></clipPath><g clip-path=\"url(#map-clip)\">",
        view.left, view.top
    );
    if let Some(r) = &scene.raster {
        raster_image(o, view, r)?;
    }
    obstacles(o, view, &scene.obstacles_m);
    let path = &scene.path;
    if let (Some(shape), false) = (&scene.footprint, path.is_empty()) {
        path_footprints(o, view, shape, path, options.footprints);
    }
    end_footprints(o, view, scene);
    if !path.is_empty() {
        path_halo(o, view, path);
        motion_runs(o, view, path);
    }
    start_and_goal(o, view, scene);
    violation_marker(o, view, scene);
    let _ = writeln!(o, "</g>");
    scale_bar(o, layout);
    let _ = writeln!(o, "</g>");
    Ok(())
}

/// The map raster as an embedded PNG.
fn raster_image(o: &mut String, view: &View, r: &Raster) -> Result<(), RenderError> {
    let png = r.to_png()?;
    let data = base64::engine::general_purpose::STANDARD.encode(png);
    let (x0, y1) = view.px(r.origin_m[0], r.origin_m[1] + r.height as f64 * r.cell_m);
    let _ = writeln!(
        o,
        "<image id=\"raster\" x=\"{x0:.2}\" y=\"{y1:.2}\" width=\"{:.2}\" height=\"{:.2}\" preserveAspectRatio=\"none\" \
style=\"image-rendering:pixelated\" data-cells=\"{}x{}\" data-downsample=\"{}\" href=\"data:image/png;base64,{data}\"/>",
        r.width as f64 * r.cell_m * view.scale,
        r.height as f64 * r.cell_m * view.scale,
        r.width,
        r.height,
        r.factor
    );
    Ok(())
}

/// The polygon obstacles.
fn obstacles(o: &mut String, view: &View, obstacles_m: &[Vec<[f64; 2]>]) {
    for (i, poly) in obstacles_m.iter().enumerate() {
        let _ = write!(
            o,
            "<polygon class=\"obstacle\" data-index=\"{i}\" points=\""
        );
        for v in poly {
            let (x, y) = view.px(v[0], v[1]);
            let _ = write!(o, "{x:.1},{y:.1} ");
        }
        let _ = writeln!(
            o,
            "\" fill=\"{}\" fill-opacity=\"0.85\" stroke=\"black\" stroke-width=\"1\"/>",
            colour::OCCUPIED
        );
    }
}

/// Indices of `count` path samples evenly spaced in distance, ends excluded.
fn evenly_spaced(path: &[PathSample], count: usize) -> Vec<usize> {
    let total = path.last().map_or(0.0, |s| s.s_m) - path[0].s_m;
    let mut idx: Vec<usize> = Vec::new();
    if count > 0 && total > 0.0 {
        let step = total / (count + 1) as f64;
        let mut next = path[0].s_m + step;
        for (i, s) in path.iter().enumerate() {
            if s.s_m >= next - 1e-9 && next < path[0].s_m + total - 0.5 * step {
                idx.push(i);
                next += step;
            }
        }
    }
    idx
}

/// `<g id="footprints">`: the footprint evenly in distance along the (non-empty) path, and
/// dashed at every cusp.
fn path_footprints(o: &mut String, view: &View, shape: &Shape, path: &[PathSample], count: usize) {
    let idx = evenly_spaced(path, count);
    let cusps = cusp_indices(path);
    let _ = writeln!(o, "<g id=\"footprints\">");
    for &i in &idx {
        if cusps.contains(&i) {
            continue;
        }
        let m = path[i].motion;
        footprint_svg(
            o,
            view,
            shape,
            &path[i].pose,
            &format!(
                "fill=\"{0}\" fill-opacity=\"0.06\" stroke=\"{0}\" stroke-opacity=\"0.7\" stroke-width=\"1\"",
                motion_colour(m)
            ),
        );
    }
    for &i in &cusps {
        footprint_svg(
            o,
            view,
            shape,
            &path[i].pose,
            "fill=\"none\" stroke=\"black\" stroke-width=\"1.5\" stroke-dasharray=\"5,3\" data-cusp=\"true\"",
        );
    }
    let _ = writeln!(o, "</g>");
}

/// The footprint at the goal, then at the start.
fn end_footprints(o: &mut String, view: &View, scene: &Scene) {
    let Some(shape) = &scene.footprint else {
        return;
    };
    for (pose, c) in [(scene.goal, colour::GOAL), (scene.start, colour::START)] {
        if let Some(p) = pose {
            footprint_svg(
                o,
                view,
                shape,
                &p,
                &format!("fill=\"{c}\" fill-opacity=\"0.12\" stroke=\"{c}\" stroke-width=\"2\""),
            );
        }
    }
}

/// The whole (non-empty) path, one point per sample, as a white halo under the coloured
/// runs: `<polyline id="path">`.
fn path_halo(o: &mut String, view: &View, path: &[PathSample]) {
    let _ = write!(
        o,
        "<polyline id=\"path\" data-samples=\"{}\" fill=\"none\" stroke=\"white\" stroke-width=\"6\" stroke-linejoin=\"round\" stroke-opacity=\"0.9\" points=\"",
        path.len()
    );
    for s in path {
        let (x, y) = view.px(s.pose.x, s.pose.y);
        let _ = write!(o, "{x:.2},{y:.2} ");
    }
    let _ = writeln!(o, "\"/>");
}

/// The runs of one motion: samples `i..=j+1` where `motion[i..=j]` is constant; a rotation
/// in place is a ring at its pose.
fn motion_runs(o: &mut String, view: &View, path: &[PathSample]) {
    let mut i = 0;
    while i + 1 < path.len() {
        let m = path[i].motion;
        let mut j = i;
        while j + 1 < path.len() - 1 && path[j + 1].motion == m {
            j += 1;
        }
        let end = j + 1;
        if m == Motion::Rotate {
            rotation_ring(o, view, path, i, end);
        } else {
            let _ = write!(
                o,
                "<polyline class=\"run {}\" data-from=\"{i}\" data-to=\"{end}\" fill=\"none\" stroke=\"{}\" stroke-width=\"3\" stroke-linejoin=\"round\" stroke-linecap=\"round\"{} points=\"",
                m.name(),
                motion_colour(m),
                if m == Motion::Reverse {
                    " stroke-dasharray=\"8,4\""
                } else {
                    ""
                }
            );
            for s in &path[i..=end] {
                let (x, y) = view.px(s.pose.x, s.pose.y);
                let _ = write!(o, "{x:.2},{y:.2} ");
            }
            let _ = writeln!(o, "\"/>");
        }
        i = end;
    }
}

/// `<circle class="run rotate">`: the rotation in place from sample `from` to `to`, with the
/// angle it turns.
fn rotation_ring(o: &mut String, view: &View, path: &[PathSample], from: usize, to: usize) {
    let (x, y) = view.px(path[from].pose.x, path[from].pose.y);
    let turn: f64 = (from..to)
        .map(|k| crate::geom::angle_diff(path[k + 1].pose.theta, path[k].pose.theta))
        .sum();
    let _ = writeln!(
        o,
        "<circle class=\"run rotate\" data-from=\"{from}\" data-to=\"{to}\" data-turn-rad=\"{turn:.4}\" cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"7\" fill=\"none\" stroke=\"{}\" stroke-width=\"3\"/>",
        colour::ROTATE
    );
}

/// The goal tolerance ring, and the start and goal poses with their headings.
fn start_and_goal(o: &mut String, view: &View, scene: &Scene) {
    if let (Some(g), Some(t)) = (scene.goal, scene.goal_tolerance_m) {
        let (x, y) = view.px(g.x, g.y);
        let _ = writeln!(
            o,
            "<circle class=\"goal-tolerance\" cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1\"/>",
            (t * view.scale).max(2.0),
            colour::GOAL
        );
    }
    let arrow_m = (footprint_radius_m(scene.footprint.as_ref()) * 0.6).max(24.0 / view.scale);
    if let Some(s) = scene.start {
        arrow_svg(o, view, &s, arrow_m, colour::START, "start");
    }
    if let Some(g) = scene.goal {
        arrow_svg(o, view, &g, arrow_m, colour::GOAL, "goal");
    }
}

/// `<g id="violation">`: the footprint and a cross in a ring where the first violation is.
fn violation_marker(o: &mut String, view: &View, scene: &Scene) {
    let Some((v, Some(pose))) = scene.first_violation() else {
        return;
    };
    let _ = writeln!(o, "<g id=\"violation\" data-kind=\"{}\">", esc(&v.kind));
    if let Some(shape) = &scene.footprint {
        footprint_svg(
            o,
            view,
            shape,
            &pose,
            &format!(
                "fill=\"{0}\" fill-opacity=\"0.3\" stroke=\"{0}\" stroke-width=\"2.5\"",
                colour::VIOLATION
            ),
        );
    }
    let (x, y) = view.px(pose.x, pose.y);
    let _ = writeln!(
        o,
        "<path d=\"M{:.1},{:.1} L{:.1},{:.1} M{:.1},{:.1} L{:.1},{:.1}\" stroke=\"{c}\" stroke-width=\"4\"/>\
<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"12\" fill=\"none\" stroke=\"{c}\" stroke-width=\"2\"/></g>",
        x - 8.0,
        y - 8.0,
        x + 8.0,
        y + 8.0,
        x - 8.0,
        y + 8.0,
        x + 8.0,
        y - 8.0,
        c = colour::VIOLATION
    );
}

/// `<g id="scale-bar">`: a round length, bottom left inside the map.
fn scale_bar(o: &mut String, layout: &Layout) {
    let view = &layout.view;
    let bar_m = nice_below(layout.w_m / 5.0);
    let bar_px = bar_m * view.scale;
    let (bx, by) = (view.left + 12.0, view.top + layout.map_h - 14.0);
    let _ = writeln!(
        o,
        "<g id=\"scale-bar\" data-length-m=\"{bar_m}\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"24\" fill=\"white\" fill-opacity=\"0.85\"/>\
<path d=\"M{bx:.1},{:.1} V{by:.1} H{:.1} V{:.1}\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"12\">{} m</text></g>",
        bx - 6.0,
        by - 20.0,
        bar_px + 12.0,
        by - 6.0,
        bx + bar_px,
        by - 6.0,
        bx + bar_px / 2.0,
        by - 4.0,
        fmt_tick(bar_m)
    );
}

//! The map panel: the map cells and polygon obstacles, the path coloured by motion with its
//! footprints, start and goal, the first violation, the metre ticks on the frame, and the
//! scale bar under them.

use std::fmt::Write as _;

use base64::Engine as _;

use super::layout::{Layout, footprint_radius_m};
use super::svg::{View, arrow_svg, esc, fmt_tick, footprint_svg, nice_below, ticks_every};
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
        "<g id=\"map\" data-frame-m=\"{:.3} {:.3} {:.3} {:.3}\"><rect id=\"map-frame\" x=\"{:.1}\" y=\"{:.1}\" width=\"{map_w:.1}\" height=\"{map_h:.1}\" fill=\"white\" stroke=\"#888\"/>",
        layout.frame_m[0],
        layout.frame_m[1],
        layout.frame_m[2],
        layout.frame_m[3],
        view.left,
        view.top
    );
    let _ = writeln!(
        o,
        "<clipPath id=\"map-clip\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{map_w:.1}\" height=\"{map_h:.1}\"/></clipPath><g clip-path=\"url(#map-clip)\">",
        view.left, view.top
    );
    if let Some(r) = &layout.cells {
        map_cells(o, view, r)?;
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
    ticks(o, layout);
    scale_bar(o, layout);
    let _ = writeln!(o, "</g>");
    Ok(())
}

/// Rectangles `[col, row, width, height]` (cells, row 0 at the bottom) covering the cells of
/// value `v`: runs along a row, merged with the same run in the rows above.
fn cell_rects(r: &Raster, v: u8) -> Vec<[usize; 4]> {
    let mut done: Vec<[usize; 4]> = Vec::new();
    // rectangles still growing upwards, keyed by their column span
    let mut open: Vec<[usize; 4]> = Vec::new();
    for row in 0..r.height {
        let line = &r.cells[row * r.width..(row + 1) * r.width];
        let mut runs = Vec::new();
        let mut c = 0;
        while c < r.width {
            if line[c] == v {
                let start = c;
                while c < r.width && line[c] == v {
                    c += 1;
                }
                runs.push((start, c - start));
            } else {
                c += 1;
            }
        }
        let mut next = Vec::with_capacity(runs.len());
        for (start, len) in runs {
            match open.iter().position(|q| q[0] == start && q[2] == len) {
                Some(k) => {
                    let mut q = open.swap_remove(k);
                    q[3] += 1;
                    next.push(q);
                }
                None => next.push([start, row, len, 1]),
            }
        }
        done.append(&mut open);
        open = next;
    }
    done.append(&mut open);
    done.sort_unstable_by_key(|q| (q[1], q[0]));
    done
}

/// `<g id="raster">`: the occupied and unknown cells of the shown part of the map as
/// rectangles, or as one pixelated PNG when they need more than [`super::MAX_CELL_RECTS`].
fn map_cells(o: &mut String, view: &View, r: &Raster) -> Result<(), RenderError> {
    let occupied = cell_rects(r, 1);
    let unknown = cell_rects(r, 2);
    let attrs = format!(
        "id=\"raster\" data-cells=\"{}x{}\" data-downsample=\"{}\"",
        r.width, r.height, r.factor
    );
    let (x0, y1) = view.px(r.origin_m[0], r.origin_m[1] + r.height as f64 * r.cell_m);
    if occupied.len() + unknown.len() > super::MAX_CELL_RECTS {
        let png = r.to_png()?;
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        let _ = writeln!(
            o,
            "<g {attrs} data-drawn=\"png\"><image x=\"{x0:.2}\" y=\"{y1:.2}\" width=\"{:.2}\" height=\"{:.2}\" preserveAspectRatio=\"none\" \
style=\"image-rendering:pixelated\" href=\"data:image/png;base64,{data}\"/></g>",
            r.width as f64 * r.cell_m * view.scale,
            r.height as f64 * r.cell_m * view.scale,
        );
        return Ok(());
    }
    let _ = writeln!(
        o,
        "<g {attrs} data-drawn=\"rects\" shape-rendering=\"crispEdges\">"
    );
    let px = r.cell_m * view.scale;
    for (rects, class, fill) in [
        (&unknown, "unknown", colour::UNKNOWN),
        (&occupied, "occupied", colour::OCCUPIED),
    ] {
        let _ = writeln!(o, "<g class=\"{class}\" fill=\"{fill}\">");
        // each edge rounded from its own cell index, so that neighbours share it exactly
        // (no seams between abutting rectangles)
        let round = |v: f64| (v * 10.0).round() / 10.0;
        let ex = |c: usize| round(x0 + c as f64 * px);
        let ey = |row_from_top: usize| round(y1 + row_from_top as f64 * px);
        for q in rects {
            // row q[1] + q[3] is the top edge, counted from the top: height - q[1] - q[3]
            let (xa, xb) = (ex(q[0]), ex(q[0] + q[2]));
            let (ya, yb) = (ey(r.height - q[1] - q[3]), ey(r.height - q[1]));
            let _ = writeln!(
                o,
                "<rect x=\"{xa:.1}\" y=\"{ya:.1}\" width=\"{:.1}\" height=\"{:.1}\"/>",
                xb - xa,
                yb - ya
            );
        }
        let _ = writeln!(o, "</g>");
    }
    let _ = writeln!(o, "</g>");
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

/// `<g id="ticks">`: metre ticks outside the frame, labelled every [`Layout::tick_m`] along the
/// bottom (x_m) and the left (y_m), short unlabelled ones between.
fn ticks(o: &mut String, layout: &Layout) {
    let view = &layout.view;
    let f = layout.frame_m;
    let (left, top) = (view.left, view.top);
    let (right, bottom) = (left + layout.map_w, top + layout.map_h);
    let _ = writeln!(
        o,
        "<g id=\"ticks\" data-step-m=\"{}\" stroke=\"#555\" font-size=\"11\" fill=\"#333\">",
        layout.tick_m
    );
    if let Some(minor) = layout.minor_tick_m {
        let mut d = String::new();
        for x in ticks_every(f[0], f[2], minor) {
            let (px, _) = view.px(x, 0.0);
            let _ = write!(d, "M{px:.1},{bottom:.1} v3 ");
        }
        for y in ticks_every(f[1], f[3], minor) {
            let (_, py) = view.px(0.0, y);
            let _ = write!(d, "M{left:.1},{py:.1} h-3 ");
        }
        let _ = writeln!(o, "<path class=\"minor\" d=\"{}\"/>", d.trim_end());
    }
    for x in ticks_every(f[0], f[2], layout.tick_m) {
        let (px, _) = view.px(x, 0.0);
        let _ = writeln!(
            o,
            "<line class=\"tick x\" data-value-m=\"{x}\" x1=\"{px:.1}\" y1=\"{bottom:.1}\" x2=\"{px:.1}\" y2=\"{:.1}\"/>\
<text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\" stroke=\"none\">{}</text>",
            bottom + 6.0,
            bottom + 17.0,
            fmt_tick(x)
        );
    }
    for y in ticks_every(f[1], f[3], layout.tick_m) {
        let (_, py) = view.px(0.0, y);
        let _ = writeln!(
            o,
            "<line class=\"tick y\" data-value-m=\"{y}\" x1=\"{:.1}\" y1=\"{py:.1}\" x2=\"{left:.1}\" y2=\"{py:.1}\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" stroke=\"none\">{}</text>",
            left - 6.0,
            left - 8.0,
            py + 4.0,
            fmt_tick(y)
        );
    }
    let _ = writeln!(
        o,
        "<text x=\"{right:.1}\" y=\"{:.1}\" text-anchor=\"end\" stroke=\"none\">x_m</text>\
<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" stroke=\"none\">y_m</text></g>",
        bottom + 31.0,
        left - 8.0,
        top - 11.0
    );
}

/// `<g id="scale-bar">`: a round length under the tick labels, outside the map.
fn scale_bar(o: &mut String, layout: &Layout) {
    let view = &layout.view;
    let bar_m = nice_below(layout.w_m / 5.0);
    let bar_px = bar_m * view.scale;
    let (bx, by) = (view.left, layout.scale_y);
    let _ = writeln!(
        o,
        "<g id=\"scale-bar\" data-length-m=\"{bar_m}\">\
<path d=\"M{bx:.1},{:.1} V{by:.1} H{:.1} V{:.1}\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"12\">{} m</text></g>",
        by - 6.0,
        bx + bar_px,
        by - 6.0,
        bx + bar_px / 2.0,
        by - 4.0,
        fmt_tick(bar_m)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raster(width: usize, rows: &[&str]) -> Raster {
        // rows top first, as drawn; '#' occupied, '?' unknown, '.' free
        let mut cells = Vec::new();
        for r in rows.iter().rev() {
            cells.extend(r.chars().map(|c| match c {
                '#' => 1u8,
                '?' => 2,
                _ => 0,
            }));
        }
        Raster {
            width,
            height: rows.len(),
            cell_m: 1.0,
            origin_m: [0.0, 0.0],
            cells,
            factor: 1,
        }
    }

    #[test]
    fn cell_rects_merge_runs_along_rows_and_up_columns() {
        let r = raster(5, &["##..?", "##..?", "#.#.."]);
        // bottom row: (0,0) and (2,0) singles; rows 1-2: one 2x2 block; unknown column 4
        assert_eq!(
            cell_rects(&r, 1),
            vec![[0, 0, 1, 1], [2, 0, 1, 1], [0, 1, 2, 2]]
        );
        assert_eq!(cell_rects(&r, 2), vec![[4, 1, 1, 2]]);
        // every occupied cell is in exactly one rectangle
        let covered: usize = cell_rects(&r, 1).iter().map(|q| q[2] * q[3]).sum();
        assert_eq!(covered, r.counts().1);
    }
}

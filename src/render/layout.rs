//! The layout of the picture: the scale and place of the map panel (the whole world, or the
//! box around the path with [`RenderOptions::crop_margin_m`]), the header lines, the legend
//! row and the plots below.

use super::svg::{View, wrap};
use super::{RenderError, RenderOptions, Scene, Shape};

/// Where everything goes, pixels (y down).
pub(super) struct Layout {
    /// World -> pixel mapping of the map panel.
    pub(super) view: View,
    /// Width of the world shown, metres.
    pub(super) w_m: f64,
    /// Width of the map panel.
    pub(super) map_w: f64,
    /// Height of the map panel.
    pub(super) map_h: f64,
    /// Left margin of the header, legend and plots.
    pub(super) margin: f64,
    /// Width of the picture.
    pub(super) width: f64,
    /// Height of the picture.
    pub(super) height: f64,
    /// The notes under the title, wrapped to the picture's width.
    pub(super) notes: Vec<String>,
    /// Baseline of the legend row.
    pub(super) legend_y: f64,
    /// Whether the time plots are drawn.
    pub(super) has_plots: bool,
    /// Height of each plot.
    pub(super) plot_h: f64,
    /// Top of the first plot.
    pub(super) plots_top: f64,
}

impl Layout {
    /// The layout of `scene`; errors when its bounds are not finite with min < max.
    pub(super) fn new(scene: &Scene, options: &RenderOptions) -> Result<Layout, RenderError> {
        let b = scene.bounds_m;
        if !(b.iter().all(|v| v.is_finite()) && b[2] > b[0] && b[3] > b[1]) {
            return Err(RenderError::Bounds(b));
        }
        let b = match options.crop_margin_m {
            Some(m) if m.is_finite() && m >= 0.0 => crop(scene, b, m),
            _ => b,
        };
        let (w_m, h_m) = (b[2] - b[0], b[3] - b[1]);
        let side = options.map_side_px.max(100.0);
        let scale = (side / w_m).min(side / h_m);
        let (map_w, map_h) = (w_m * scale, h_m * scale);
        let margin = 20.0;
        let width = (map_w + 2.0 * margin).max(840.0);
        let notes: Vec<String> = scene
            .notes
            .iter()
            .flat_map(|n| wrap(n, ((width - 2.0 * margin) / 7.0) as usize))
            .collect();
        let header_h = 28.0 + 18.0 * notes.len() as f64;
        let view = View {
            min_x: b[0],
            max_y: b[3],
            scale,
            left: (width - map_w) / 2.0,
            top: header_h + margin,
        };
        let legend_y = view.top + map_h + 22.0;
        let has_plots = !scene.trajectory.is_empty() && options.plot_height_px > 0.0;
        let plot_h = options.plot_height_px.max(60.0);
        let plots_top = legend_y + 22.0;
        let height = if has_plots {
            plots_top + 2.0 * (plot_h + 62.0)
        } else {
            legend_y + 20.0
        };
        Ok(Layout {
            view,
            w_m,
            map_w,
            map_h,
            margin,
            width,
            height,
            notes,
            legend_y,
            has_plots,
            plot_h,
            plots_top,
        })
    }
}

/// The largest distance of the footprint from the reference point, metres (0 without one).
pub(super) fn footprint_radius_m(footprint: Option<&Shape>) -> f64 {
    match footprint {
        Some(Shape::Polygon(v)) => v.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max),
        Some(Shape::Circle(r)) => *r,
        None => 0.0,
    }
}

/// The box around the path, start and goal (grown by the footprint radius and `margin_m`),
/// inside `bounds`; `bounds` itself when there is nothing to frame.
fn crop(scene: &Scene, bounds: [f64; 4], margin_m: f64) -> [f64; 4] {
    let r = footprint_radius_m(scene.footprint.as_ref());
    let pts = scene
        .path
        .iter()
        .map(|s| s.pose)
        .chain(scene.start)
        .chain(scene.goal)
        .filter(|p| p.is_finite());
    let mut c = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in pts {
        c = [c[0].min(p.x), c[1].min(p.y), c[2].max(p.x), c[3].max(p.y)];
    }
    let g = r + margin_m;
    let c = [
        (c[0] - g).max(bounds[0]),
        (c[1] - g).max(bounds[1]),
        (c[2] + g).min(bounds[2]),
        (c[3] + g).min(bounds[3]),
    ];
    if c.iter().all(|v| v.is_finite()) && c[2] > c[0] && c[3] > c[1] {
        c
    } else {
        bounds
    }
}

//! The layout of the picture, top to bottom: the header (title, notes, the check line, each
//! wrapped to the picture's width), the map panel (the box around the manoeuvre, or the whole
//! world: [`RenderOptions::crop_margin_m`]) with its metre ticks outside the frame, the scale
//! bar under the ticks (outside the map, so it covers nothing), the legend rows, and the plots.

use super::captions::{self, Entry};
use super::svg::{CHAR_EM, CHAR_EM_BOLD, View, chars_in, nice_above, wrap};
use super::{Raster, RenderError, RenderOptions, Scene, Shape};

/// How a header line is written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum LineStyle {
    /// The title: bold, 16 px.
    Title,
    /// A note: regular, 13 px.
    Note,
    /// The first violation: bold, 13 px, in the violation colour.
    Violation,
    /// The verdict of a check without violations: regular, 13 px, green.
    Verdict,
}

impl LineStyle {
    /// Font size and width of a character, pixels.
    pub(super) fn font_px(self) -> f64 {
        match self {
            LineStyle::Title => 16.0,
            _ => 13.0,
        }
    }

    fn em(self) -> f64 {
        match self {
            LineStyle::Title | LineStyle::Violation => CHAR_EM_BOLD,
            _ => CHAR_EM,
        }
    }
}

/// One header line: its text, baseline and style.
pub(super) struct HeaderLine {
    pub(super) text: String,
    pub(super) y: f64,
    pub(super) style: LineStyle,
}

/// One legend entry at its place.
pub(super) struct PlacedEntry {
    pub(super) entry: Entry,
    pub(super) x: f64,
    pub(super) y: f64,
}

/// Where everything goes, pixels (y down).
pub(super) struct Layout {
    /// World -> pixel mapping of the map panel.
    pub(super) view: View,
    /// The world box shown `[min_x, min_y, max_x, max_y]`, metres.
    pub(super) frame_m: [f64; 4],
    /// Width of the world shown, metres.
    pub(super) w_m: f64,
    /// Width of the map panel.
    pub(super) map_w: f64,
    /// Height of the map panel.
    pub(super) map_h: f64,
    /// The cells of the map raster the frame shows (downsampled to
    /// [`RenderOptions::max_raster_side_px`]), when there is a raster.
    pub(super) cells: Option<Raster>,
    /// Spacing of the labelled metre ticks, metres.
    pub(super) tick_m: f64,
    /// Spacing of the unlabelled ticks between them, metres (`None`: too dense to draw).
    pub(super) minor_tick_m: Option<f64>,
    /// Baseline of the scale bar (under the tick labels).
    pub(super) scale_y: f64,
    /// Left margin of the header, legend and plots.
    pub(super) margin: f64,
    /// Width of the picture.
    pub(super) width: f64,
    /// Height of the picture.
    pub(super) height: f64,
    /// The title, notes and check line, wrapped to the picture's width.
    pub(super) header: Vec<HeaderLine>,
    /// The legend entries (what is drawn), in rows that fit the width.
    pub(super) legend: Vec<PlacedEntry>,
    /// Whether the time plots are drawn.
    pub(super) has_plots: bool,
    /// Height of each plot.
    pub(super) plot_h: f64,
    /// Top of the first plot.
    pub(super) plots_top: f64,
}

/// Room left of the map for the tick labels, pixels.
const GUTTER_PX: f64 = 56.0;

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
        let width = (GUTTER_PX + map_w + margin + 10.0).max(840.0);
        let header = header_lines(scene, width - 2.0 * margin);
        let header_bottom = header.last().map_or(22.0, |l| l.y) + 8.0;
        let view = View {
            min_x: b[0],
            max_y: b[3],
            scale,
            left: GUTTER_PX + ((width - GUTTER_PX - margin - map_w) / 2.0).max(0.0),
            top: header_bottom + 22.0,
        };
        let cells = scene
            .raster
            .as_ref()
            .map(|r| r.window(b, options.max_raster_side_px));
        let tick_m = nice_above(70.0 / scale);
        let mantissa = tick_m / 10f64.powf(tick_m.log10().floor());
        let minor = tick_m
            / if (mantissa - 2.0).abs() < 1e-9 {
                2.0
            } else {
                5.0
            };
        let bottom = view.top + map_h;
        let entries = captions::legend_entries(scene, cells.as_ref());
        let (legend, legend_end) = place_legend(entries, margin, width - margin, bottom + 68.0);
        let has_plots = !scene.trajectory.is_empty() && options.plot_height_px > 0.0;
        let plot_h = options.plot_height_px.max(60.0);
        let plots_top = legend_end + 22.0;
        let height = if has_plots {
            plots_top + 2.0 * (plot_h + 62.0)
        } else {
            legend_end + 20.0
        };
        Ok(Layout {
            view,
            frame_m: b,
            w_m,
            map_w,
            map_h,
            cells,
            tick_m,
            minor_tick_m: (minor * scale >= 6.0).then_some(minor),
            scale_y: bottom + 46.0,
            margin,
            width,
            height,
            header,
            legend,
            has_plots,
            plot_h,
            plots_top,
        })
    }
}

/// The title, the notes and the check line, each wrapped to `text_w` pixels, with their
/// baselines.
fn header_lines(scene: &Scene, text_w: f64) -> Vec<HeaderLine> {
    let mut out: Vec<HeaderLine> = Vec::new();
    let mut push = |text: &str, style: LineStyle| {
        let n = chars_in(text_w, style.font_px(), style.em());
        for line in wrap(text, n) {
            let y = match out.last() {
                None => 22.0,
                Some(l) if l.style == LineStyle::Title => l.y + 20.0,
                Some(l) => l.y + 18.0,
            };
            out.push(HeaderLine {
                text: line,
                y,
                style,
            });
        }
    };
    push(&scene.title, LineStyle::Title);
    for n in &scene.notes {
        push(n, LineStyle::Note);
    }
    if let Some((text, violation)) = captions::check_text(scene) {
        let style = if violation {
            LineStyle::Violation
        } else {
            LineStyle::Verdict
        };
        push(&text, style);
    }
    out
}

/// The legend entries in rows from `x0` to at most `x1`, the first row's baseline at `y0`;
/// with the baseline of the last row (`y0 - 22` without entries).
fn place_legend(entries: Vec<Entry>, x0: f64, x1: f64, y0: f64) -> (Vec<PlacedEntry>, f64) {
    let (mut x, mut y) = (x0, y0);
    let mut out = Vec::new();
    for entry in entries {
        let w = entry.width_px();
        if x > x0 && x + w > x1 {
            x = x0;
            y += 22.0;
        }
        out.push(PlacedEntry { entry, x, y });
        x += w;
    }
    let end = if out.is_empty() { y0 - 22.0 } else { y };
    (out, end)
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

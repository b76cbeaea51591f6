//! Pictures of plans, maps and check reports as self-contained SVG.
//!
//! Entry points: [`Scene`] (what to draw), [`Scene::from_record`] (a plan record, DESIGN §6,
//! read back from its JSON), [`Raster::from_grid`] (an occupancy grid as an embedded PNG),
//! [`render_svg`] (the picture), [`RenderOptions`].
//!
//! The picture has a header (status, metrics, failure), the map panel (free, occupied and
//! unknown cells, polygon obstacles, the path coloured by motion, the footprint outline every
//! so often and at every cusp, start and goal with their headings, the first violation of a
//! failed check, a scale bar, a legend) and, when a trajectory is present, two plots against
//! time: the speed with its forward and reverse limits, and the steering angle (car) or the
//! two wheel speeds (differential drive) with their limits.
//!
//! The map raster is embedded as one indexed PNG (a `data:` URI); grids larger than
//! [`RenderOptions::max_raster_side_px`] are downsampled by an integer factor, a block being
//! occupied when any of its cells is, else unknown when any is, else free, so thin walls
//! survive. The library writes a string; reading and writing files is the caller's business.
//!
//! Element names the tests and tools rely on: the full path is the `<polyline id="path">`
//! with one point per path sample; motion runs are `<polyline class="run forward|reverse">`;
//! in-place rotations are `<circle class="run rotate">`; footprints are `class="footprint"`;
//! the first violation is `<g id="violation">`; the plots are `<g id="speed-plot">` and
//! `<g id="command-plot">`, their limit lines `class="limit"`.

use std::fmt::Write as _;

use base64::Engine as _;
use serde::Deserialize;

use crate::geom::Pose2;
use crate::map::{Cell, OccupancyGrid};
use crate::path::{Motion, PathSample};

/// Why a picture could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The plan record (or report) has the wrong shape.
    #[error("not a plan record: {0}")]
    Record(String),
    /// The scene bounds are not finite or empty.
    #[error("bounds_m {0:?} are not finite with min < max")]
    Bounds([f64; 4]),
    /// The raster could not be encoded.
    #[error("cannot encode the map raster: {0}")]
    Png(String),
}

/// Colours of the picture (CSS colour strings).
pub mod colour {
    /// Forward motion.
    pub const FORWARD: &str = "#1f62b4";
    /// Reverse motion.
    pub const REVERSE: &str = "#e8740c";
    /// Rotation in place.
    pub const ROTATE: &str = "#8e44ad";
    /// Start pose.
    pub const START: &str = "#1a9641";
    /// Goal pose.
    pub const GOAL: &str = "#c51b7d";
    /// A violation.
    pub const VIOLATION: &str = "#d7191c";
    /// Limit lines in the plots.
    pub const LIMIT: &str = "#d7191c";
    /// Occupied cells and polygon obstacles.
    pub const OCCUPIED: &str = "#3a3a3a";
    /// Unknown cells.
    pub const UNKNOWN: &str = "#c8c8c8";
}

/// The colour of a motion kind.
pub fn motion_colour(motion: Motion) -> &'static str {
    match motion {
        Motion::Forward => colour::FORWARD,
        Motion::Reverse => colour::REVERSE,
        Motion::Rotate => colour::ROTATE,
    }
}

/// Settings of the picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Largest side of the map panel, pixels (default 900).
    pub map_side_px: f64,
    /// Largest side of the embedded raster, cells (default 1600); larger grids are
    /// downsampled.
    pub max_raster_side_px: usize,
    /// Footprint outlines along the path: this many, evenly spaced in distance, besides the
    /// ones at start, goal and every cusp (default 10; 0 = only start, goal and cusps).
    pub footprints: usize,
    /// Height of each time plot, pixels (default 170; 0 = no plots).
    pub plot_height_px: f64,
    /// When set, the map panel shows only the box around the path, start, goal and their
    /// footprints, grown by this margin (metres), instead of the whole world.
    pub crop_margin_m: Option<f64>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            map_side_px: 900.0,
            max_raster_side_px: 1600,
            footprints: 10,
            plot_height_px: 170.0,
            crop_margin_m: None,
        }
    }
}

/// An occupancy grid ready to embed: cells `0` free, `1` occupied, `2` unknown, row 0 at the
/// bottom (smallest y), possibly downsampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Edge of one raster cell, metres (the grid's resolution times the downsampling factor).
    pub cell_m: f64,
    /// World position of the lower-left corner, metres.
    pub origin_m: [f64; 2],
    /// Row-major cells, row 0 at the bottom.
    pub cells: Vec<u8>,
    /// The downsampling factor used (1 = none).
    pub factor: usize,
}

impl Raster {
    /// The grid as a raster of at most `max_side` cells a side (`max_side` >= 1). A block of
    /// `factor x factor` cells is occupied when any cell is, else unknown when any is, else
    /// free.
    pub fn from_grid(grid: &OccupancyGrid, max_side: usize) -> Raster {
        let side = grid.width().max(grid.height());
        let factor = side.div_ceil(max_side.max(1)).max(1);
        let width = grid.width().div_ceil(factor);
        let height = grid.height().div_ceil(factor);
        let mut cells = vec![0u8; width * height];
        for (i, c) in grid.cells().iter().enumerate() {
            let (col, row) = (i % grid.width(), i / grid.width());
            let k = (row / factor) * width + col / factor;
            let v = match c {
                Cell::Free => 0,
                Cell::Occupied => 1,
                Cell::Unknown => 2,
            };
            // occupied (1) beats unknown (2) beats free (0)
            let cur = cells[k];
            cells[k] = match (cur, v) {
                (1, _) | (_, 1) => 1,
                (2, _) | (_, 2) => 2,
                _ => 0,
            };
        }
        Raster {
            width,
            height,
            cell_m: grid.resolution_m() * factor as f64,
            origin_m: grid.origin_m(),
            cells,
            factor,
        }
    }

    /// The raster as an indexed PNG (row 0 of the image = the top row of the map).
    pub fn to_png(&self) -> Result<Vec<u8>, RenderError> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width as u32, self.height as u32);
            enc.set_color(png::ColorType::Indexed);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_palette(vec![255u8, 255, 255, 0x3a, 0x3a, 0x3a, 0xc8, 0xc8, 0xc8]);
            let mut w = enc
                .write_header()
                .map_err(|e| RenderError::Png(e.to_string()))?;
            let mut data = Vec::with_capacity(self.cells.len());
            for row in (0..self.height).rev() {
                data.extend_from_slice(&self.cells[row * self.width..(row + 1) * self.width]);
            }
            w.write_image_data(&data)
                .map_err(|e| RenderError::Png(e.to_string()))?;
        }
        Ok(out)
    }

    /// Counts of `(free, occupied, unknown)` raster cells.
    pub fn counts(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        for v in &self.cells {
            match v {
                1 => c.1 += 1,
                2 => c.2 += 1,
                _ => c.0 += 1,
            }
        }
        c
    }
}

/// A footprint to draw: a polygon in the base frame, or a disk about the reference point.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Vertices `[x_m, y_m]` in the base frame.
    Polygon(Vec<[f64; 2]>),
    /// Radius, metres.
    Circle(f64),
}

/// One trajectory sample as drawn in the plots.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct TimePoint {
    /// Time, seconds.
    pub t_s: f64,
    /// Signed speed, m/s.
    pub v_mps: f64,
    /// Left wheel speed, rad/s (differential drive).
    #[serde(default)]
    pub wheel_left_radps: Option<f64>,
    /// Right wheel speed, rad/s (differential drive).
    #[serde(default)]
    pub wheel_right_radps: Option<f64>,
    /// Steering angle, radians (car).
    #[serde(default)]
    pub steer_rad: Option<f64>,
}

/// The platform limits drawn in the plots (each `None` when unknown).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Limits {
    /// Forward speed limit, m/s.
    pub max_speed_mps: Option<f64>,
    /// Reverse speed limit (positive), m/s.
    pub max_reverse_speed_mps: Option<f64>,
    /// Steering limit, radians (car).
    pub max_steer_rad: Option<f64>,
    /// Wheel speed limit, rad/s (differential drive).
    pub max_wheel_speed_radps: Option<f64>,
}

/// One violation of a check report, as in DESIGN §7.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Violation {
    /// The violation kind (`collision`, `curvature_exceeded`, ...).
    pub kind: String,
    /// The failure label.
    #[serde(default)]
    pub label: Option<String>,
    /// Index into the path, when the violation is at a sample.
    #[serde(default)]
    pub index: Option<usize>,
    /// Distance along the path, metres.
    #[serde(default)]
    pub s_m: Option<f64>,
    /// The offending value.
    #[serde(default)]
    pub value: Option<f64>,
    /// The limit it breaks.
    #[serde(default)]
    pub limit: Option<f64>,
    /// One sentence.
    #[serde(default)]
    pub message: Option<String>,
}

/// A check report (the `check` of a plan record, or a `kinoplan check` answer): only the
/// fields drawn are read.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct CheckReport {
    /// Whether the path passed.
    #[serde(default)]
    pub feasible: Option<bool>,
    /// The violations found, first first.
    #[serde(default)]
    pub violations: Vec<Violation>,
}

/// Everything a picture shows. Build one with [`Scene::from_record`] or by hand.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    /// Title line.
    pub title: String,
    /// Lines under the title (metrics, failure).
    pub notes: Vec<String>,
    /// World bounds `[min_x, min_y, max_x, max_y]`, metres.
    pub bounds_m: [f64; 4],
    /// The map raster, if any.
    pub raster: Option<Raster>,
    /// Polygon obstacles, vertices in metres.
    pub obstacles_m: Vec<Vec<[f64; 2]>>,
    /// The robot footprint.
    pub footprint: Option<Shape>,
    /// The path samples.
    pub path: Vec<PathSample>,
    /// Start pose.
    pub start: Option<Pose2>,
    /// Goal pose.
    pub goal: Option<Pose2>,
    /// Goal position tolerance, metres.
    pub goal_tolerance_m: Option<f64>,
    /// Trajectory samples, time order.
    pub trajectory: Vec<TimePoint>,
    /// Platform limits.
    pub limits: Limits,
    /// The check report, when there is one.
    pub check: Option<CheckReport>,
}

#[derive(Deserialize)]
struct RecordView {
    #[serde(default)]
    status: Option<String>,
    #[serde(default)]
    failure: Option<FailureView>,
    inputs: InputsView,
    #[serde(default)]
    path: Vec<PathSample>,
    #[serde(default)]
    trajectory: Option<TrajectoryView>,
    #[serde(default)]
    metrics: Option<serde_json::Value>,
    #[serde(default)]
    check: Option<CheckReport>,
}

#[derive(Deserialize)]
struct FailureView {
    label: String,
    kind: String,
    message: String,
}

#[derive(Deserialize)]
struct InputsView {
    #[serde(default)]
    scenario: Option<String>,
    map: MapView,
    #[serde(default)]
    robot: Option<serde_json::Value>,
    #[serde(default)]
    start: Option<Pose2>,
    #[serde(default)]
    goal: Option<Pose2>,
    #[serde(default)]
    goal_tolerance: Option<ToleranceView>,
}

#[derive(Deserialize)]
struct ToleranceView {
    position_m: f64,
}

#[derive(Deserialize)]
struct MapView {
    bounds_m: [f64; 4],
    #[serde(default)]
    obstacles_m: Vec<Vec<[f64; 2]>>,
}

#[derive(Deserialize)]
struct TrajectoryView {
    samples: Vec<TimePoint>,
}

/// The map file a plan record names: `(path, resolution_m)` from `inputs.map`, when it names
/// one.
pub fn record_map_source(record: &serde_json::Value) -> (Option<String>, Option<f64>) {
    let map = &record["inputs"]["map"];
    (
        map["path"].as_str().map(str::to_string),
        map["resolution_m"].as_f64(),
    )
}

fn num(v: &serde_json::Value, key: &str) -> Option<f64> {
    v.get(key).and_then(|x| x.as_f64())
}

/// The footprint and limits of a robot as serialised in a plan record (`inputs.robot`, or a
/// [`crate::Robot`] turned into JSON).
pub fn robot_view(robot: &serde_json::Value) -> (Option<Shape>, Limits) {
    let fp = &robot["footprint"];
    let shape = if let Some(vs) = fp["polygon"]["vertices_m"].as_array() {
        let v: Vec<[f64; 2]> = vs
            .iter()
            .filter_map(|p| Some([p.get(0)?.as_f64()?, p.get(1)?.as_f64()?]))
            .collect();
        (v.len() >= 3).then_some(Shape::Polygon(v))
    } else {
        num(&fp["circle"], "radius_m").map(Shape::Circle)
    };
    let p = &robot["platform"];
    let mut limits = Limits::default();
    match p["model"].as_str() {
        Some("car") => {
            limits.max_speed_mps = num(p, "max_speed_mps");
            limits.max_reverse_speed_mps = if p["reverse"].as_bool() == Some(false) {
                Some(0.0)
            } else {
                num(p, "max_reverse_speed_mps").or(limits.max_speed_mps)
            };
            limits.max_steer_rad = num(p, "max_steer_rad");
        }
        Some("diff-drive") => {
            let w = num(p, "max_wheel_speed_radps");
            let rim = w.zip(num(p, "wheel_radius_m")).map(|(w, r)| w * r);
            let body = &p["limits"];
            let fwd = match (rim, num(body, "max_speed_mps")) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            };
            limits.max_speed_mps = fwd;
            limits.max_reverse_speed_mps = if p["reverse"].as_bool() == Some(false) {
                Some(0.0)
            } else {
                match (rim, num(body, "max_reverse_speed_mps")) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => b.or(a).or(fwd),
                }
            };
            limits.max_wheel_speed_radps = w;
        }
        _ => {}
    }
    (shape, limits)
}

impl Scene {
    /// The scene of a plan record (its JSON). The map raster is not in the record: set
    /// [`Scene::raster`] from the map file the record names ([`record_map_source`]).
    pub fn from_record(record: &serde_json::Value) -> Result<Scene, RenderError> {
        let view =
            RecordView::deserialize(record).map_err(|e| RenderError::Record(e.to_string()))?;
        let (footprint, limits) = view
            .inputs
            .robot
            .as_ref()
            .map(robot_view)
            .unwrap_or_default();
        let robot_name = view
            .inputs
            .robot
            .as_ref()
            .and_then(|r| r["name"].as_str())
            .unwrap_or("robot")
            .to_string();
        let what = view
            .inputs
            .scenario
            .as_deref()
            .map(|s| {
                std::path::Path::new(s)
                    .file_name()
                    .map_or(s.to_string(), |f| f.to_string_lossy().into_owned())
            })
            .unwrap_or_else(|| "plan".to_string());
        let status = view.status.unwrap_or_else(|| "unknown".to_string());
        let title = format!("{what} · {robot_name} · {status}");
        let mut notes = Vec::new();
        if let Some(m) = &view.metrics {
            let f = |k: &str| num(m, k);
            let mut line = String::new();
            if let Some(v) = f("length_m") {
                let _ = write!(line, "length {v:.2} m");
            }
            if let Some(v) = m.get("cusps").and_then(|c| c.as_u64()) {
                let _ = write!(line, " · {v} cusps");
            }
            if let Some(v) = f("duration_s") {
                let _ = write!(line, " · duration {v:.2} s");
            }
            if let Some(v) = f("rotation_rad").filter(|v| v.abs() > 1e-9) {
                let _ = write!(line, " · rotation {:.1} rad", v.abs());
            }
            if let Some(v) = f("min_clearance_m") {
                let _ = write!(line, " · min clearance {v:.3} m");
            }
            if !line.is_empty() {
                notes.push(line);
            }
        }
        if let Some(f) = &view.failure {
            notes.push(format!("{} ({}): {}", f.label, f.kind, f.message));
        }
        Ok(Scene {
            title,
            notes,
            bounds_m: view.inputs.map.bounds_m,
            raster: None,
            obstacles_m: view.inputs.map.obstacles_m,
            footprint,
            path: view.path,
            start: view.inputs.start,
            goal: view.inputs.goal,
            goal_tolerance_m: view.inputs.goal_tolerance.map(|t| t.position_m),
            trajectory: view.trajectory.map(|t| t.samples).unwrap_or_default(),
            limits,
            check: view.check,
        })
    }

    /// The first violation and the pose where it happens (by index, else by `s_m`).
    pub fn first_violation(&self) -> Option<(&Violation, Option<Pose2>)> {
        let v = self.check.as_ref()?.violations.first()?;
        let pose = v
            .index
            .and_then(|i| self.path.get(i).map(|s| s.pose))
            .or_else(|| {
                let s = v.s_m?;
                self.path
                    .iter()
                    .min_by(|a, b| (a.s_m - s).abs().total_cmp(&(b.s_m - s).abs()))
                    .map(|p| p.pose)
            });
        Some((v, pose))
    }
}

/// Indices of the path samples where the gear changes (forward <-> reverse, through any
/// rotation), i.e. the cusps.
pub fn cusp_indices(path: &[PathSample]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut last: Option<Motion> = None;
    for (i, s) in path.iter().enumerate() {
        if s.motion == Motion::Rotate {
            continue;
        }
        if let Some(m) = last
            && m != s.motion
        {
            out.push(i);
        }
        last = Some(s.motion);
    }
    out
}

fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            c if (c as u32) < 0x20 && c != '\t' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// Splits `text` into lines of at most `width` characters at spaces (a longer word stays
/// whole).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width.max(10) {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// World -> pixel mapping of the map panel.
#[derive(Clone, Copy)]
struct View {
    min_x: f64,
    max_y: f64,
    scale: f64,
    left: f64,
    top: f64,
}

impl View {
    fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.left + (x - self.min_x) * self.scale,
            self.top + (self.max_y - y) * self.scale,
        )
    }
}

/// A round number near `x` (1, 2 or 5 times a power of ten), not above `x`.
fn nice_below(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    for m in [5.0, 2.0, 1.0] {
        if m * p <= x {
            return m * p;
        }
    }
    p
}

fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let step = nice_below((hi - lo) / n.max(1) as f64).max(1e-12);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * step && out.len() < 50 {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

fn fmt_tick(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn footprint_svg(out: &mut String, view: &View, shape: &Shape, pose: &Pose2, attrs: &str) {
    match shape {
        Shape::Polygon(vs) => {
            let _ = write!(out, "<polygon class=\"footprint\" points=\"");
            for v in vs {
                let (c, s) = (pose.theta.cos(), pose.theta.sin());
                let (x, y) = (pose.x + c * v[0] - s * v[1], pose.y + s * v[0] + c * v[1]);
                let (px, py) = view.px(x, y);
                let _ = write!(out, "{px:.1},{py:.1} ");
            }
            let _ = writeln!(out, "\" {attrs}/>");
        }
        Shape::Circle(r) => {
            let (px, py) = view.px(pose.x, pose.y);
            let _ = writeln!(
                out,
                "<circle class=\"footprint\" cx=\"{px:.1}\" cy=\"{py:.1}\" r=\"{:.1}\" {attrs}/>",
                r * view.scale
            );
        }
    }
}

fn arrow_svg(out: &mut String, view: &View, pose: &Pose2, len_m: f64, colour: &str, id: &str) {
    let (x0, y0) = view.px(pose.x, pose.y);
    let (x1, y1) = view.px(
        pose.x + len_m * pose.theta.cos(),
        pose.y + len_m * pose.theta.sin(),
    );
    let (dx, dy) = (x1 - x0, y1 - y0);
    let l = (dx * dx + dy * dy).sqrt().max(1e-9);
    let (ux, uy) = (dx / l, dy / l);
    let head = (0.35 * l).clamp(5.0, 14.0);
    let (bx, by) = (x1 - ux * head, y1 - uy * head);
    let (nx, ny) = (-uy * head * 0.5, ux * head * 0.5);
    let _ = writeln!(
        out,
        "<g id=\"{id}\"><circle cx=\"{x0:.1}\" cy=\"{y0:.1}\" r=\"4\" fill=\"{colour}\" stroke=\"white\" stroke-width=\"1\"/>\
<line x1=\"{x0:.1}\" y1=\"{y0:.1}\" x2=\"{bx:.1}\" y2=\"{by:.1}\" stroke=\"{colour}\" stroke-width=\"3\"/>\
<polygon points=\"{x1:.1},{y1:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{colour}\"/></g>",
        bx + nx,
        by + ny,
        bx - nx,
        by - ny
    );
}

/// The box around the path, start and goal (grown by the footprint radius and `margin_m`),
/// inside `bounds`; `bounds` itself when there is nothing to frame.
fn crop(scene: &Scene, bounds: [f64; 4], margin_m: f64) -> [f64; 4] {
    let r = match &scene.footprint {
        Some(Shape::Polygon(v)) => v.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max),
        Some(Shape::Circle(r)) => *r,
        None => 0.0,
    };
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

/// Writes the picture of `scene` as one SVG document.
pub fn render_svg(scene: &Scene, options: &RenderOptions) -> Result<String, RenderError> {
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
    let left = (width - map_w) / 2.0;
    let view = View {
        min_x: b[0],
        max_y: b[3],
        scale,
        left,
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
    let mut o = String::with_capacity(64 * 1024);
    let _ = writeln!(
        o,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" \
font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"13\">"
    );
    let _ = writeln!(
        o,
        "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{margin}\" y=\"22\" font-size=\"16\" font-weight=\"bold\">{}</text>",
        esc(&scene.title)
    );
    for (i, n) in notes.iter().enumerate() {
        let _ = writeln!(
            o,
            "<text x=\"{margin}\" y=\"{:.0}\" fill=\"#333\">{}</text>",
            42.0 + 18.0 * i as f64,
            esc(n)
        );
    }
    // map panel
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
        let png = r.to_png()?;
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        let (x0, y1) = view.px(r.origin_m[0], r.origin_m[1] + r.height as f64 * r.cell_m);
        let _ = writeln!(
            o,
            "<image id=\"raster\" x=\"{x0:.2}\" y=\"{y1:.2}\" width=\"{:.2}\" height=\"{:.2}\" preserveAspectRatio=\"none\" \
style=\"image-rendering:pixelated\" data-cells=\"{}x{}\" data-downsample=\"{}\" href=\"data:image/png;base64,{data}\"/>",
            r.width as f64 * r.cell_m * scale,
            r.height as f64 * r.cell_m * scale,
            r.width,
            r.height,
            r.factor
        );
    }
    for (i, poly) in scene.obstacles_m.iter().enumerate() {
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
    let path = &scene.path;
    let robot_len_m = match &scene.footprint {
        Some(Shape::Polygon(v)) => v.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max),
        Some(Shape::Circle(r)) => *r,
        None => 0.0,
    };
    let arrow_m = (robot_len_m * 0.6).max(24.0 / scale);
    // footprints: evenly in distance, and at cusps, start and goal
    if let (Some(shape), false) = (&scene.footprint, path.is_empty()) {
        let total = path.last().map_or(0.0, |s| s.s_m) - path[0].s_m;
        let mut idx: Vec<usize> = Vec::new();
        if options.footprints > 0 && total > 0.0 {
            let step = total / (options.footprints + 1) as f64;
            let mut next = path[0].s_m + step;
            for (i, s) in path.iter().enumerate() {
                if s.s_m >= next - 1e-9 && next < path[0].s_m + total - 0.5 * step {
                    idx.push(i);
                    next += step;
                }
            }
        }
        let cusps = cusp_indices(path);
        let _ = writeln!(o, "<g id=\"footprints\">");
        for &i in &idx {
            if cusps.contains(&i) {
                continue;
            }
            let m = path[i].motion;
            footprint_svg(
                &mut o,
                &view,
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
                &mut o,
                &view,
                shape,
                &path[i].pose,
                "fill=\"none\" stroke=\"black\" stroke-width=\"1.5\" stroke-dasharray=\"5,3\" data-cusp=\"true\"",
            );
        }
        let _ = writeln!(o, "</g>");
    }
    if let (Some(shape), Some(g)) = (&scene.footprint, scene.goal) {
        footprint_svg(
            &mut o,
            &view,
            shape,
            &g,
            &format!(
                "fill=\"{0}\" fill-opacity=\"0.12\" stroke=\"{0}\" stroke-width=\"2\"",
                colour::GOAL
            ),
        );
    }
    if let (Some(shape), Some(s)) = (&scene.footprint, scene.start) {
        footprint_svg(
            &mut o,
            &view,
            shape,
            &s,
            &format!(
                "fill=\"{0}\" fill-opacity=\"0.12\" stroke=\"{0}\" stroke-width=\"2\"",
                colour::START
            ),
        );
    }
    if !path.is_empty() {
        // the whole path, one point per sample, as a white halo under the coloured runs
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
        // runs of one motion: samples i..=j+1 where motion[i..=j] is constant
        let mut i = 0;
        while i + 1 < path.len() {
            let m = path[i].motion;
            let mut j = i;
            while j + 1 < path.len() - 1 && path[j + 1].motion == m {
                j += 1;
            }
            let end = j + 1;
            if m == Motion::Rotate {
                let (x, y) = view.px(path[i].pose.x, path[i].pose.y);
                let turn: f64 = (i..end)
                    .map(|k| crate::geom::angle_diff(path[k + 1].pose.theta, path[k].pose.theta))
                    .sum();
                let _ = writeln!(
                    o,
                    "<circle class=\"run rotate\" data-from=\"{i}\" data-to=\"{end}\" data-turn-rad=\"{turn:.4}\" cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"7\" fill=\"none\" stroke=\"{}\" stroke-width=\"3\"/>",
                    colour::ROTATE
                );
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
    if let (Some(g), Some(t)) = (scene.goal, scene.goal_tolerance_m) {
        let (x, y) = view.px(g.x, g.y);
        let _ = writeln!(
            o,
            "<circle class=\"goal-tolerance\" cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1\"/>",
            (t * scale).max(2.0),
            colour::GOAL
        );
    }
    if let Some(s) = scene.start {
        arrow_svg(&mut o, &view, &s, arrow_m, colour::START, "start");
    }
    if let Some(g) = scene.goal {
        arrow_svg(&mut o, &view, &g, arrow_m, colour::GOAL, "goal");
    }
    let violation = scene.first_violation();
    if let Some((v, Some(pose))) = &violation {
        let _ = writeln!(o, "<g id=\"violation\" data-kind=\"{}\">", esc(&v.kind));
        if let Some(shape) = &scene.footprint {
            footprint_svg(
                &mut o,
                &view,
                shape,
                pose,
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
    let _ = writeln!(o, "</g>");
    // scale bar, bottom left inside the map
    let bar_m = nice_below(w_m / 5.0);
    let bar_px = bar_m * scale;
    let (bx, by) = (view.left + 12.0, view.top + map_h - 14.0);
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
    let _ = writeln!(o, "</g>");
    // legend
    enum Swatch {
        Line(&'static str, &'static str),
        Ring(&'static str),
        Box(&'static str),
    }
    let mut lx = margin;
    for (label, swatch) in [
        ("forward", Swatch::Line(colour::FORWARD, "")),
        (
            "reverse",
            Swatch::Line(colour::REVERSE, " stroke-dasharray=\"8,4\""),
        ),
        ("rotate in place", Swatch::Ring(colour::ROTATE)),
        ("start", Swatch::Line(colour::START, "")),
        ("goal", Swatch::Line(colour::GOAL, "")),
        (
            "cusp footprint",
            Swatch::Line("black", " stroke-dasharray=\"5,3\""),
        ),
        ("occupied", Swatch::Box(colour::OCCUPIED)),
        ("unknown", Swatch::Box(colour::UNKNOWN)),
    ] {
        let path_item = !matches!(label, "occupied" | "unknown");
        if path_item && scene.path.is_empty() && scene.start.is_none() {
            continue;
        }
        let y = legend_y;
        let svg = match swatch {
            Swatch::Line(c, dash) => format!(
                "<line x1=\"{lx:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"{c}\" stroke-width=\"3\"{dash}/>",
                lx + 20.0
            ),
            Swatch::Ring(c) => format!(
                "<circle cx=\"{:.1}\" cy=\"{y:.1}\" r=\"6\" fill=\"none\" stroke=\"{c}\" stroke-width=\"3\"/>",
                lx + 10.0
            ),
            Swatch::Box(c) => format!(
                "<rect x=\"{lx:.1}\" y=\"{:.1}\" width=\"20\" height=\"12\" fill=\"{c}\" stroke=\"#888\"/>",
                y - 6.0
            ),
        };
        let _ = writeln!(
            o,
            "<g class=\"legend\">{svg}<text x=\"{:.1}\" y=\"{:.1}\">{}</text></g>",
            lx + 26.0,
            y + 4.0,
            esc(label)
        );
        lx += 34.0 + 7.5 * label.chars().count() as f64;
    }
    if let Some((v, _)) = &violation {
        let text = format!(
            "first violation: {}{}{}",
            v.kind,
            v.s_m
                .map(|s| format!(" at s = {s:.2} m"))
                .unwrap_or_default(),
            v.message
                .as_deref()
                .map(|m| format!(": {m}"))
                .unwrap_or_default()
        );
        let _ = writeln!(
            o,
            "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{}\" font-weight=\"bold\">{}</text>",
            margin,
            view.top - 6.0,
            colour::VIOLATION,
            esc(&text)
        );
    } else if let Some(c) = &scene.check {
        let _ = writeln!(
            o,
            "<text x=\"{margin:.1}\" y=\"{:.1}\" fill=\"{}\">check: {}</text>",
            view.top - 6.0,
            colour::START,
            if c.feasible == Some(false) {
                "infeasible"
            } else {
                "feasible"
            }
        );
    }
    if has_plots {
        plots(
            &mut o,
            scene,
            margin,
            plots_top,
            width - 2.0 * margin,
            plot_h,
        );
    }
    let _ = writeln!(o, "</svg>");
    Ok(o)
}

struct Series<'a> {
    label: &'a str,
    colour: &'a str,
    points: Vec<(f64, f64)>,
}

#[allow(clippy::too_many_arguments)]
fn plot(
    o: &mut String,
    id: &str,
    title: &str,
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    t_max: f64,
    series: &[Series<'_>],
    limits: &[(f64, String)],
) {
    let (pl, pr) = (62.0, 10.0);
    let (ax0, ax1) = (x0 + pl, x0 + w - pr);
    let (ay0, ay1) = (y0 + 22.0, y0 + 22.0 + h);
    let mut lo = 0.0f64;
    let mut hi = 0.0f64;
    for s in series {
        for &(_, v) in &s.points {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    for (l, _) in limits {
        lo = lo.min(*l);
        hi = hi.max(*l);
    }
    let pad = 0.08 * (hi - lo).max(1e-6);
    let (lo, hi) = (lo - pad, hi + pad);
    let t_max = t_max.max(1e-6);
    let fx = |t: f64| ax0 + t / t_max * (ax1 - ax0);
    let fy = |v: f64| ay1 - (v - lo) / (hi - lo) * (ay1 - ay0);
    let _ = writeln!(
        o,
        "<g id=\"{id}\"><text x=\"{x0:.1}\" y=\"{:.1}\" font-weight=\"bold\">{}</text>\
<rect x=\"{ax0:.1}\" y=\"{ay0:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#888\"/>",
        y0 + 14.0,
        esc(title),
        ax1 - ax0,
        ay1 - ay0
    );
    for t in ticks(lo, hi, 5) {
        let y = fy(t);
        let _ = writeln!(
            o,
            "<line x1=\"{ax0:.1}\" y1=\"{y:.1}\" x2=\"{ax1:.1}\" y2=\"{y:.1}\" stroke=\"#e4e4e4\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"11\">{}</text>",
            ax0 - 4.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    for t in ticks(0.0, t_max, 8) {
        let x = fx(t);
        let _ = writeln!(
            o,
            "<line x1=\"{x:.1}\" y1=\"{ay1:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#888\"/>\
<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"11\">{}</text>",
            ay1 + 4.0,
            ay1 + 16.0,
            fmt_tick(t)
        );
    }
    let _ = writeln!(
        o,
        "<text x=\"{ax1:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"11\">time t_s</text>",
        ay1 + 31.0
    );
    let mut legend_x = x0 + w - pr - 10.0;
    for (l, label) in limits {
        let y = fy(*l);
        let _ = writeln!(
            o,
            "<line class=\"limit\" data-value=\"{l}\" x1=\"{ax0:.1}\" y1=\"{y:.1}\" x2=\"{ax1:.1}\" y2=\"{y:.1}\" stroke=\"{}\" stroke-width=\"1.2\" stroke-dasharray=\"6,4\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" fill=\"{}\">{}</text>",
            colour::LIMIT,
            ax0 + 4.0,
            if *l >= 0.0 { y - 3.0 } else { y + 12.0 },
            colour::LIMIT,
            esc(label)
        );
    }
    if lo < 0.0 && hi > 0.0 {
        let y = fy(0.0);
        let _ = writeln!(
            o,
            "<line x1=\"{ax0:.1}\" y1=\"{y:.1}\" x2=\"{ax1:.1}\" y2=\"{y:.1}\" stroke=\"#999\"/>"
        );
    }
    for s in series.iter().rev() {
        let _ = write!(
            o,
            "<polyline class=\"series\" data-label=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.8\" points=\"",
            esc(s.label),
            s.colour
        );
        for &(t, v) in &s.points {
            if v.is_finite() && t.is_finite() {
                let _ = write!(o, "{:.1},{:.1} ", fx(t), fy(v));
            }
        }
        let _ = writeln!(o, "\"/>");
        let lw = 12.0 + 7.0 * s.label.chars().count() as f64;
        legend_x -= lw + 16.0;
        let _ = writeln!(
            o,
            "<line x1=\"{legend_x:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{}\" stroke-width=\"2\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\">{}</text>",
            y0 + 10.0,
            legend_x + 14.0,
            y0 + 10.0,
            s.colour,
            legend_x + 18.0,
            y0 + 14.0,
            esc(s.label)
        );
    }
    let _ = writeln!(o, "</g>");
}

fn plots(o: &mut String, scene: &Scene, x0: f64, y0: f64, w: f64, h: f64) {
    let tr = &scene.trajectory;
    let t_max = tr.iter().map(|p| p.t_s).fold(0.0, f64::max);
    let lim = &scene.limits;
    let mut speed_limits = Vec::new();
    if let Some(v) = lim.max_speed_mps {
        speed_limits.push((v, format!("max_speed_mps {}", fmt_tick(v))));
    }
    if let Some(v) = lim.max_reverse_speed_mps.filter(|v| *v > 0.0) {
        speed_limits.push((-v, format!("-max_reverse_speed_mps {}", fmt_tick(v))));
    }
    plot(
        o,
        "speed-plot",
        "speed v_mps",
        x0,
        y0,
        w,
        h,
        t_max,
        &[Series {
            label: "v_mps",
            colour: colour::FORWARD,
            points: tr.iter().map(|p| (p.t_s, p.v_mps)).collect(),
        }],
        &speed_limits,
    );
    let y1 = y0 + h + 62.0;
    if tr.iter().any(|p| p.steer_rad.is_some()) {
        let mut l = Vec::new();
        if let Some(d) = lim.max_steer_rad {
            l.push((d, format!("max_steer_rad {}", fmt_tick(d))));
            l.push((-d, format!("-max_steer_rad {}", fmt_tick(d))));
        }
        plot(
            o,
            "command-plot",
            "steering angle steer_rad",
            x0,
            y1,
            w,
            h,
            t_max,
            &[Series {
                label: "steer_rad",
                colour: colour::ROTATE,
                points: tr
                    .iter()
                    .filter_map(|p| Some((p.t_s, p.steer_rad?)))
                    .collect(),
            }],
            &l,
        );
    } else if tr.iter().any(|p| p.wheel_left_radps.is_some()) {
        let mut l = Vec::new();
        if let Some(d) = lim.max_wheel_speed_radps {
            l.push((d, format!("max_wheel_speed_radps {}", fmt_tick(d))));
            l.push((-d, format!("-max_wheel_speed_radps {}", fmt_tick(d))));
        }
        plot(
            o,
            "command-plot",
            "wheel speeds (rad/s)",
            x0,
            y1,
            w,
            h,
            t_max,
            &[
                Series {
                    label: "wheel_left_radps",
                    colour: colour::START,
                    points: tr
                        .iter()
                        .filter_map(|p| Some((p.t_s, p.wheel_left_radps?)))
                        .collect(),
                },
                Series {
                    label: "wheel_right_radps",
                    colour: colour::REVERSE,
                    points: tr
                        .iter()
                        .filter_map(|p| Some((p.t_s, p.wheel_right_radps?)))
                        .collect(),
                },
            ],
            &l,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers() {
        assert_eq!(nice_below(7.3), 5.0);
        assert_eq!(nice_below(0.23), 0.2);
        assert_eq!(nice_below(100.0), 100.0);
        assert_eq!(ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(fmt_tick(-0.0), "0");
        assert_eq!(fmt_tick(2.5), "2.5");
        assert_eq!(
            wrap("aaaa bbbb cccc dddd", 10),
            vec!["aaaa bbbb", "cccc dddd"]
        );
        assert_eq!(wrap("x", 10), vec!["x"]);
    }

    #[test]
    fn downsampling_keeps_thin_walls() {
        let mut g = OccupancyGrid::new(10, 10, 0.1, [0.0, 0.0], Cell::Free).unwrap();
        g.set_cell(3, 0, Cell::Occupied);
        g.set_cell(9, 9, Cell::Unknown);
        let r = Raster::from_grid(&g, 4);
        assert_eq!((r.width, r.height, r.factor), (4, 4, 3));
        assert!((r.cell_m - 0.3).abs() < 1e-12);
        assert_eq!(r.cells[1], 1); // block (1, 0) holds cell (3, 0)
        assert_eq!(r.cells[3 * 4 + 3], 2);
        assert_eq!(r.counts(), (14, 1, 1));
        let png = r.to_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}

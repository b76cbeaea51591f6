//! Pictures of plans, maps and check reports as self-contained SVG.
//!
//! Entry points: [`Scene`] (what to draw), [`Scene::from_record`] (a plan record, DESIGN §6,
//! read back from its JSON), [`Raster::from_grid`] (an occupancy grid as an embedded PNG),
//! [`render_svg`] (the picture), [`RenderOptions`].
//!
//! The picture has a header (title with the scenario, map, robot and status; metrics;
//! failure; the first violation of a failed check, all wrapped to the picture's width), the
//! map panel (by default the box around the manoeuvre, [`RenderOptions::crop_margin_m`]:
//! occupied and unknown cells, polygon obstacles, the path coloured by motion, the footprint
//! outline every so often and at every cusp, start and goal with their headings, the first
//! violation; metre ticks on the frame), a scale bar under the frame, a legend of what is
//! drawn and, when a trajectory is present, two plots against time: the speed with its forward
//! and reverse limits, and the steering angle (car) or the two wheel speeds (differential
//! drive) with their limits.
//!
//! The cells of the shown part of the map are drawn as rectangles (runs of equal cells merged),
//! crisp at any zoom; past [`MAX_CELL_RECTS`] they are one indexed PNG (a `data:` URI) drawn
//! pixelated. Either way a part larger than [`RenderOptions::max_raster_side_px`] cells a side
//! is downsampled by an integer factor, a block being occupied when any of its cells is, else
//! unknown when any is, else free, so thin walls survive. The library writes a string; reading
//! and writing files is the caller's business.
//!
//! Element names the tests and tools rely on: the full path is the `<polyline id="path">`
//! with one point per path sample; motion runs are `<polyline class="run forward|reverse">`;
//! in-place rotations are `<circle class="run rotate">`; footprints are `class="footprint"`;
//! the map cells are `<g id="raster">` (`data-drawn="rects"` with `<g class="occupied">` and
//! `<g class="unknown">` of rects, or `"png"` with one `<image>`); the frame is `<rect id="map-frame">`,
//! its ticks `<g id="ticks">`; the scale bar `<g id="scale-bar">`; legend entries
//! `<g class="legend" data-label>`; the first violation is `<g id="violation">`; the plots are
//! `<g id="speed-plot">` and `<g id="command-plot">`, their limit lines `class="limit"`.
//!
//! The code, one concern a file: `scene` (what is drawn), `record` (a plan record read into
//! the record's own types), `raster` (the map as a PNG), `layout` (scale and placement),
//! `svg` (writing primitives), `map_panel`, `captions` (title, notes, legend, check line) and
//! `plots`.

mod captions;
mod layout;
mod map_panel;
mod plots;
mod raster;
mod record;
mod scene;
mod svg;

use std::fmt::Write as _;

use crate::path::Motion;

pub use raster::Raster;
pub use record::{record_map_source, robot_view};
pub use scene::{CheckReport, Limits, Scene, Shape, TimePoint, Violation, cusp_indices};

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

/// The default margin around the manoeuvre in the map panel, metres.
pub const DEFAULT_FRAME_MARGIN_M: f64 = 2.0;

/// At most this many rectangles draw the occupied and unknown cells of the shown part of the
/// map as vector shapes (crisp at any zoom, in every viewer); a map needing more is embedded as
/// one PNG drawn with `image-rendering: pixelated` instead, which keeps the file small.
pub const MAX_CELL_RECTS: usize = 5_000;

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
    /// When set (the default, [`DEFAULT_FRAME_MARGIN_M`]), the map panel shows only the box
    /// around the path, start, goal and their footprints, grown by this margin (metres), so a
    /// manoeuvre fills the picture; `None` shows the whole world. A scene with nothing to frame
    /// (a map alone) shows the whole world either way.
    pub crop_margin_m: Option<f64>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            map_side_px: 900.0,
            max_raster_side_px: 1600,
            footprints: 10,
            plot_height_px: 170.0,
            crop_margin_m: Some(DEFAULT_FRAME_MARGIN_M),
        }
    }
}

/// Writes the picture of `scene` as one SVG document: the header, the map panel, the legend
/// and, when the scene has a trajectory, the two time plots.
pub fn render_svg(scene: &Scene, options: &RenderOptions) -> Result<String, RenderError> {
    let layout = layout::Layout::new(scene, options)?;
    let mut o = String::with_capacity(64 * 1024);
    captions::header(&mut o, &layout);
    map_panel::map_panel(&mut o, scene, options, &layout)?;
    captions::legend(&mut o, &layout);
    if layout.has_plots {
        plots::plots(&mut o, scene, &layout);
    }
    let _ = writeln!(o, "</svg>");
    Ok(o)
}

//! Maps: occupancy grids, polygon obstacles and the world the collision checker sees.
//!
//! Entry points:
//! - [`load_ros_map`]: a ROS map_server YAML file with its PGM (P5/P2, 8 or 16 bit) or PNG image.
//! - [`load_movingai`]: a MovingAI `.map` grid, with a resolution chosen by the caller.
//! - [`load_map_file`]: either of them, told by the file's extension ([`MapFormat`]).
//! - [`parse_tpcap_case`]: one TPCAP parking case (`CaseN.csv`): start, goal, obstacle polygons.
//! - [`OccupancyGrid`]: cells [`Cell::Free`] / [`Cell::Occupied`] / [`Cell::Unknown`], row 0 at the
//!   bottom (smallest y), with world <-> cell conversions.
//! - [`CellRegion`], [`OccupancyGrid::set_region`], [`World::set_cells`]: overwrite a rectangle
//!   of cells (a local map update; the collision checker and the planner follow it without a
//!   rebuild).
//! - [`World`]: an optional grid plus [`PolygonObstacle`]s inside rectangular bounds, and the
//!   policy for unknown space ([`World::allow_unknown`]).
//! - [`write_ros_map`]: writes a grid as ROS YAML + binary PGM (used by the map generator).
//! - [`synthetic`]: seeded synthetic grids (the design study's benchmark map).
//!
//! Frames (DESIGN §3): the world frame is the map frame of the files (x east, y north). Map
//! origins may be large (UTM-style, ~1e6..1e9 m); every grid keeps its lower-left corner as a
//! *local origin* ([`OccupancyGrid::origin_m`]) and all cell arithmetic is done on coordinates
//! relative to it, so that cell lookups do not lose precision far from zero.
//!
//! Size limit: a grid may have at most [`MapLimits::max_cells`] cells (default
//! [`MAX_MAP_CELLS`]) and at most [`MAX_MAP_SIDE_CELLS`] cells per side; larger maps are
//! rejected with [`MapError::TooLarge`] from the image or grid header, before any cell is
//! allocated. The error gives the memory the map would need, estimated at
//! [`MAP_BYTES_PER_CELL`] bytes per cell (see there for what it counts). The `_with` loaders
//! ([`load_ros_map_with`], [`load_movingai_with`]) take another limit; the CLI flag is
//! `--max-map-cells`. Cell sizes must lie in [`MIN_RESOLUTION_M`]..=[`MAX_RESOLUTION_M`].

use std::path::{Path, PathBuf};

use crate::text::one_line;

mod grid;
mod load;
mod map_server;
mod movingai;
pub(crate) mod polygon;
pub mod runs;
pub mod synthetic;
mod tpcap;
mod world;

pub use grid::{Cell, CellRegion, OccupancyGrid};
pub use load::{MapFormat, load_map_file};
pub use map_server::{
    RosMapMeta, RosMapMode, load_ros_map, load_ros_map_with, parse_pgm, write_ros_map,
};
pub use movingai::{load_movingai, load_movingai_with, parse_movingai, parse_movingai_with};
pub use polygon::PolygonObstacle;
pub use tpcap::{TPCAP_BOUNDS_MARGIN_M, TpcapCase, load_tpcap_case, parse_tpcap_case};
pub use world::World;

/// The default largest number of cells a grid may have (50 million; a 7,000 x 7,000 map,
/// about 1.2 GB at [`MAP_BYTES_PER_CELL`]). [`MapLimits`] sets another.
pub const MAX_MAP_CELLS: usize = 50_000_000;
/// The largest number of cells along one side of a grid.
pub const MAX_MAP_SIDE_CELLS: usize = 65_536;
/// The smallest map cell accepted, metres (0.1 mm): below it a map of a robot's world is a
/// mistake (a resolution in the wrong unit, a typo), not a map.
pub const MIN_RESOLUTION_M: f64 = 1e-4;
/// The largest map cell accepted, metres (10 km).
pub const MAX_RESOLUTION_M: f64 = 1e4;

/// Estimated peak memory per map cell while a map is loaded and a planner is built on it,
/// bytes: the decoded image (16-bit samples and their `f32` grey values, 6), the grid (1),
/// the collision checker's blocked masks (2) and its distance field (the `f64` squared
/// distances while it is computed and the `f32` distances kept, 12), and the planner's copy
/// of the grid (1); 22, rounded up to 24. Distance-field subdivision is capped at 16
/// million field cells and the search grid is at most one entry per map cell, so neither
/// grows this per-cell figure on large maps.
pub const MAP_BYTES_PER_CELL: u64 = 24;

/// Limits on the maps a loader accepts (memory refused up front).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapLimits {
    /// The largest number of cells (width x height) a grid may have. Default
    /// [`MAX_MAP_CELLS`].
    pub max_cells: usize,
}

impl Default for MapLimits {
    fn default() -> Self {
        MapLimits {
            max_cells: MAX_MAP_CELLS,
        }
    }
}

impl MapLimits {
    /// Limits with `max_cells` cells at most.
    pub fn with_max_cells(max_cells: usize) -> Self {
        MapLimits { max_cells }
    }

    /// Checks a `width x height` grid against the limits, before it is allocated; `file`
    /// names it in the error.
    pub fn check(&self, file: &str, width: usize, height: usize) -> Result<(), MapError> {
        if width == 0 || height == 0 {
            return Err(MapError::invalid(
                file,
                "size",
                format!("{width} x {height}"),
                "a map needs at least one cell",
            ));
        }
        if width > MAX_MAP_SIDE_CELLS
            || height > MAX_MAP_SIDE_CELLS
            || width.saturating_mul(height) > self.max_cells
        {
            return Err(MapError::TooLarge {
                file: file.to_string(),
                width,
                height,
                max_cells: self.max_cells,
            });
        }
        Ok(())
    }
}

fn too_large_message(width: &usize, height: &usize, max_cells: &usize) -> String {
    let (width, height, max_cells) = (*width, *height, *max_cells);
    let cells = width as f64 * height as f64;
    let side = if width > MAX_MAP_SIDE_CELLS || height > MAX_MAP_SIDE_CELLS {
        format!(" and at most {MAX_MAP_SIDE_CELLS} cells per side")
    } else {
        String::new()
    };
    format!(
        "map of {width} x {height} = {} cells exceeds the limit: it needs about {} for the \
         grid and its distance field; the limit is {max_cells} cells{side} (--max-map-cells)",
        crate::text::human_count(cells),
        crate::text::human_bytes(cells * MAP_BYTES_PER_CELL as f64)
    )
}

/// Errors of map loading and map construction. Each names the file (or `<input>`), the field
/// and the offending value.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// A file could not be read.
    #[error("cannot read map file {}: {message}", one_line(&.path.display().to_string()))]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A field has a missing, malformed or out-of-range value.
    #[error("{file}: field `{field}` = {value}: {reason}")]
    Invalid {
        /// The file (or `<input>`).
        file: String,
        /// The field or location inside the file.
        field: String,
        /// The offending value as written.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// An image is truncated, malformed, or disagrees with its header.
    #[error("{file}: malformed image: {reason}")]
    Image {
        /// The image file.
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// The file's extension names no map format ([`load_map_file`]).
    #[error("{file}: expected a ROS map YAML (.yaml/.yml) or a MovingAI grid (.map)")]
    UnknownFormat {
        /// The file.
        file: String,
    },
    /// A resolution was given for a ROS map, which carries its own ([`load_map_file`]).
    #[error(
        "{file}: a ROS map carries its own resolution; {resolution_m} m per cell was given too"
    )]
    ResolutionGiven {
        /// The file.
        file: String,
        /// The resolution given, metres per cell.
        resolution_m: f64,
    },
    /// A MovingAI grid without a resolution ([`load_map_file`]).
    #[error("{file}: a MovingAI map needs its resolution in metres per cell")]
    ResolutionMissing {
        /// The file.
        file: String,
    },
    /// A MovingAI grid with a resolution that is not a finite positive number
    /// ([`load_map_file`]).
    #[error(
        "{file}: resolution {resolution_m}: must be a finite positive number of metres per cell"
    )]
    BadResolution {
        /// The file.
        file: String,
        /// The resolution given, metres per cell.
        resolution_m: f64,
    },
    /// The map exceeds the size limit ([`MapLimits`]); refused before allocation.
    #[error("{file}: {}", too_large_message(.width, .height, .max_cells))]
    TooLarge {
        /// The file.
        file: String,
        /// Width in cells.
        width: usize,
        /// Height in cells.
        height: usize,
        /// The limit in force, cells.
        max_cells: usize,
    },
}

impl MapError {
    pub(crate) fn invalid(
        file: &str,
        field: &str,
        value: impl std::fmt::Display,
        reason: &str,
    ) -> Self {
        MapError::Invalid {
            file: one_line(file),
            field: one_line(field),
            value: one_line(&value.to_string()),
            reason: one_line(reason),
        }
    }

    pub(crate) fn image(file: &str, reason: impl Into<String>) -> Self {
        MapError::Image {
            file: one_line(file),
            reason: one_line(&reason.into()),
        }
    }

    pub(crate) fn io(path: &Path, err: &std::io::Error) -> Self {
        MapError::Io {
            path: path.to_path_buf(),
            message: err.to_string(),
        }
    }
}

/// Reads a map file of at most `max_bytes` bytes (refused from its size before reading; only a
/// regular file is read, and never more than `max_bytes`: [`crate::text::read_input_file`]).
pub(crate) fn read_map_bytes(path: &Path, max_bytes: u64) -> Result<Vec<u8>, MapError> {
    let io = |message: String| MapError::Io {
        path: path.to_path_buf(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| MapError::io(path, &e))?;
    if meta.is_dir() {
        return Err(io("it is a directory, not a file".into()));
    }
    if meta.len() > max_bytes {
        return Err(io(format!(
            "the file has {} bytes, more than any map within the size limit needs ({max_bytes} \
             bytes; --max-map-cells)",
            meta.len()
        )));
    }
    crate::text::read_input_file(path, max_bytes).map_err(|e| MapError::io(path, &e))
}

/// [`read_map_bytes`] for a text file; non-UTF-8 text is an error naming the byte.
pub(crate) fn read_map_text(path: &Path, max_bytes: u64) -> Result<String, MapError> {
    String::from_utf8(read_map_bytes(path, max_bytes)?).map_err(|e| MapError::Io {
        path: path.to_path_buf(),
        message: format!(
            "not valid UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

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

mod load;
mod map_server;
mod movingai;
pub(crate) mod polygon;
pub mod runs;
pub mod synthetic;
mod tpcap;

pub use load::{MapFormat, load_map_file};
pub use map_server::{
    RosMapMeta, RosMapMode, load_ros_map, load_ros_map_with, parse_pgm, write_ros_map,
};
pub use movingai::{load_movingai, load_movingai_with, parse_movingai, parse_movingai_with};
pub use polygon::PolygonObstacle;
pub use tpcap::{TPCAP_BOUNDS_MARGIN_M, TpcapCase, load_tpcap_case, parse_tpcap_case};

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

/// Reads a map file of at most `max_bytes` bytes (refused from its size before reading).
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
    std::fs::read(path).map_err(|e| MapError::io(path, &e))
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

/// The state of one grid cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cell {
    /// Known free space.
    Free,
    /// Known obstacle.
    Occupied,
    /// Not observed; an obstacle unless the world allows unknown space.
    Unknown,
}

/// A rectangle of grid cells: columns `col0 .. col0 + width`, rows `row0 .. row0 + height`
/// (row 0 at the bottom). The unit of local map updates ([`OccupancyGrid::set_region`],
/// [`World::set_cells`], `CollisionChecker::update_cells`, `Planner::update_cells`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CellRegion {
    /// First column.
    pub col0: usize,
    /// First row.
    pub row0: usize,
    /// Number of columns.
    pub width: usize,
    /// Number of rows.
    pub height: usize,
}

impl CellRegion {
    /// The region of `width x height` cells whose lower-left cell is `(col0, row0)`.
    pub fn new(col0: usize, row0: usize, width: usize, height: usize) -> Self {
        CellRegion {
            col0,
            row0,
            width,
            height,
        }
    }

    /// One past the last column (saturating).
    pub fn col_end(&self) -> usize {
        self.col0.saturating_add(self.width)
    }

    /// One past the last row (saturating).
    pub fn row_end(&self) -> usize {
        self.row0.saturating_add(self.height)
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.width.saturating_mul(self.height)
    }

    /// The cells of `grid` whose squares meet the world rectangle `[x0, y0, x1, y1]`
    /// (clipped to the grid); `None` when the rectangle misses the grid or is not finite.
    pub fn covering_m(grid: &OccupancyGrid, rect_m: [f64; 4]) -> Option<Self> {
        if !rect_m.iter().all(|v| v.is_finite()) {
            return None;
        }
        let (a, b) = (
            grid.world_to_cell([rect_m[0].min(rect_m[2]), rect_m[1].min(rect_m[3])]),
            grid.world_to_cell([rect_m[0].max(rect_m[2]), rect_m[1].max(rect_m[3])]),
        );
        let (w, h) = (grid.width() as i64, grid.height() as i64);
        let (c0, r0) = (a.0.max(0), a.1.max(0));
        let (c1, r1) = (b.0.min(w - 1), b.1.min(h - 1));
        (c0 <= c1 && r0 <= r1).then(|| {
            CellRegion::new(
                c0 as usize,
                r0 as usize,
                (c1 - c0 + 1) as usize,
                (r1 - r0 + 1) as usize,
            )
        })
    }
}

impl std::fmt::Display for CellRegion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} x {} cells from (col {}, row {})",
            self.width, self.height, self.col0, self.row0
        )
    }
}

/// A rectangular occupancy grid. Cell `(col, row)` covers
/// `[origin_x + col h, origin_x + (col+1) h] x [origin_y + row h, origin_y + (row+1) h]`
/// in the world frame (`h` = resolution); row 0 is the bottom row (smallest y).
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin_m: [f64; 2],
    cells: Vec<Cell>,
}

impl OccupancyGrid {
    /// A grid of `width x height` cells, all set to `fill`.
    ///
    /// Errors when a dimension is zero, the size limit is exceeded, the resolution is not a
    /// finite positive number, or the origin is not finite.
    pub fn new(
        width: usize,
        height: usize,
        resolution_m: f64,
        origin_m: [f64; 2],
        fill: Cell,
    ) -> Result<Self, MapError> {
        Self::check_dims("<input>", width, height)?;
        Self::check_resolution("<input>", "resolution_m", resolution_m)?;
        if !(origin_m[0].is_finite() && origin_m[1].is_finite()) {
            return Err(MapError::invalid(
                "<input>",
                "origin_m",
                format!("[{}, {}]", origin_m[0], origin_m[1]),
                "the origin must be finite",
            ));
        }
        Ok(OccupancyGrid {
            width,
            height,
            resolution_m,
            origin_m,
            cells: vec![fill; width * height],
        })
    }

    /// A grid from row-major cells with row 0 at the bottom. Errors as [`OccupancyGrid::new`],
    /// and when `cells.len() != width * height`.
    pub fn from_cells(
        width: usize,
        height: usize,
        resolution_m: f64,
        origin_m: [f64; 2],
        cells: Vec<Cell>,
    ) -> Result<Self, MapError> {
        let mut grid = Self::new(width, height, resolution_m, origin_m, Cell::Free)?;
        if cells.len() != width * height {
            return Err(MapError::invalid(
                "<input>",
                "cells",
                cells.len(),
                &format!("expected width x height = {} cells", width * height),
            ));
        }
        grid.cells = cells;
        Ok(grid)
    }

    pub(crate) fn check_dims(file: &str, width: usize, height: usize) -> Result<(), MapError> {
        MapLimits::default().check(file, width, height)
    }

    /// [`OccupancyGrid::from_cells`] for a loader that already checked the size against its
    /// own [`MapLimits`].
    pub(crate) fn from_checked_cells(
        width: usize,
        height: usize,
        resolution_m: f64,
        origin_m: [f64; 2],
        cells: Vec<Cell>,
    ) -> Result<Self, MapError> {
        Self::check_resolution("<input>", "resolution_m", resolution_m)?;
        if !(origin_m[0].is_finite() && origin_m[1].is_finite()) {
            return Err(MapError::invalid(
                "<input>",
                "origin_m",
                format!("[{}, {}]", origin_m[0], origin_m[1]),
                "the origin must be finite",
            ));
        }
        if width == 0 || height == 0 || cells.len() != width.saturating_mul(height) {
            return Err(MapError::invalid(
                "<input>",
                "cells",
                cells.len(),
                &format!("expected width x height = {width} x {height} cells"),
            ));
        }
        Ok(OccupancyGrid {
            width,
            height,
            resolution_m,
            origin_m,
            cells,
        })
    }

    pub(crate) fn check_resolution(file: &str, field: &str, value: f64) -> Result<(), MapError> {
        if !(value.is_finite() && value > 0.0) {
            return Err(MapError::invalid(
                file,
                field,
                value,
                "the resolution must be a finite positive number of metres per cell",
            ));
        }
        if !(MIN_RESOLUTION_M..=MAX_RESOLUTION_M).contains(&value) {
            return Err(MapError::invalid(
                file,
                field,
                crate::text::number(value),
                &format!(
                    "a map cell must measure between {MIN_RESOLUTION_M} m and {MAX_RESOLUTION_M} m"
                ),
            ));
        }
        Ok(())
    }

    /// Width in cells (number of columns).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells (number of rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// Cell edge length in metres.
    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// World coordinates of the lower-left corner of cell (0, 0): the grid's local origin.
    pub fn origin_m(&self) -> [f64; 2] {
        self.origin_m
    }

    /// Width and height of the grid in metres.
    pub fn extent_m(&self) -> [f64; 2] {
        [
            self.width as f64 * self.resolution_m,
            self.height as f64 * self.resolution_m,
        ]
    }

    /// The world-frame bounds `[min_x, min_y, max_x, max_y]` of the grid.
    pub fn bounds_m(&self) -> [f64; 4] {
        let e = self.extent_m();
        [
            self.origin_m[0],
            self.origin_m[1],
            self.origin_m[0] + e[0],
            self.origin_m[1] + e[1],
        ]
    }

    /// All cells, row-major, row 0 at the bottom.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The cell at `(col, row)`, or `None` outside the grid.
    pub fn cell(&self, col: usize, row: usize) -> Option<Cell> {
        if col < self.width && row < self.height {
            Some(self.cells[row * self.width + col])
        } else {
            None
        }
    }

    /// Sets the cell at `(col, row)`; returns false (and changes nothing) outside the grid.
    pub fn set_cell(&mut self, col: usize, row: usize, cell: Cell) -> bool {
        if col < self.width && row < self.height {
            self.cells[row * self.width + col] = cell;
            true
        } else {
            false
        }
    }

    /// Overwrites the cells of `region` with `cells` (row-major, `region.width` per row, the
    /// region's bottom row first) and returns how many cells changed state. Errors, changing
    /// nothing, when the region is empty or leaves the grid, or `cells` has the wrong length.
    pub fn set_region(&mut self, region: CellRegion, cells: &[Cell]) -> Result<usize, MapError> {
        self.check_region(region)?;
        if cells.len() != region.cell_count() {
            return Err(MapError::invalid(
                "<update>",
                "cells",
                cells.len(),
                &format!("the region {region} needs {} cells", region.cell_count()),
            ));
        }
        let mut changed = 0;
        for (dr, src) in cells.chunks_exact(region.width).enumerate() {
            let start = (region.row0 + dr) * self.width + region.col0;
            for (dst, &c) in self.cells[start..start + region.width].iter_mut().zip(src) {
                changed += usize::from(*dst != c);
                *dst = c;
            }
        }
        Ok(changed)
    }

    /// Errors unless `region` is non-empty and inside the grid.
    pub fn check_region(&self, region: CellRegion) -> Result<(), MapError> {
        if region.width == 0
            || region.height == 0
            || region.col_end() > self.width
            || region.row_end() > self.height
        {
            return Err(MapError::invalid(
                "<update>",
                "region",
                region,
                &format!(
                    "must be non-empty and inside the {} x {} grid",
                    self.width, self.height
                ),
            ));
        }
        Ok(())
    }

    /// The cell containing the world point `p_m`, as signed `(col, row)` (may lie outside
    /// the grid). Computed relative to the local origin.
    pub fn world_to_cell(&self, p_m: [f64; 2]) -> (i64, i64) {
        let lx = p_m[0] - self.origin_m[0];
        let ly = p_m[1] - self.origin_m[1];
        (
            (lx / self.resolution_m).floor() as i64,
            (ly / self.resolution_m).floor() as i64,
        )
    }

    /// The world coordinates of the centre of cell `(col, row)`.
    pub fn cell_center_m(&self, col: i64, row: i64) -> [f64; 2] {
        [
            self.origin_m[0] + (col as f64 + 0.5) * self.resolution_m,
            self.origin_m[1] + (row as f64 + 0.5) * self.resolution_m,
        ]
    }

    /// The cell containing the world point, `None` outside the grid.
    pub fn cell_at(&self, p_m: [f64; 2]) -> Option<Cell> {
        let (c, r) = self.world_to_cell(p_m);
        if c < 0 || r < 0 {
            return None;
        }
        self.cell(c as usize, r as usize)
    }

    /// Numbers of (occupied, free, unknown) cells.
    pub fn counts(&self) -> (usize, usize, usize) {
        let mut n = (0, 0, 0);
        for c in &self.cells {
            match c {
                Cell::Occupied => n.0 += 1,
                Cell::Free => n.1 += 1,
                Cell::Unknown => n.2 += 1,
            }
        }
        n
    }

    /// Sets every cell of the axis-aligned world rectangle `[x0, x1] x [y0, y1]` whose centre
    /// lies inside it to `cell` (a drawing helper for generated maps and tests).
    pub fn fill_rect_m(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, cell: Cell) {
        let h = self.resolution_m;
        for row in 0..self.height {
            let cy = self.origin_m[1] + (row as f64 + 0.5) * h;
            if cy < y0.min(y1) || cy > y0.max(y1) {
                continue;
            }
            for col in 0..self.width {
                let cx = self.origin_m[0] + (col as f64 + 0.5) * h;
                if cx >= x0.min(x1) && cx <= x0.max(x1) {
                    self.cells[row * self.width + col] = cell;
                }
            }
        }
    }
}

/// What the collision checker checks against: an optional grid, polygon obstacles, and the
/// rectangular bounds of the world. Everything outside the bounds is out of the map.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    grid: Option<OccupancyGrid>,
    polygons: Vec<PolygonObstacle>,
    bounds_m: [f64; 4],
    /// When true, [`Cell::Unknown`] cells are treated as free space; when false (the default)
    /// they are obstacles.
    pub allow_unknown: bool,
}

impl World {
    /// A world made of a grid; its bounds are the grid's extent.
    pub fn from_grid(grid: OccupancyGrid) -> Self {
        let bounds_m = grid.bounds_m();
        World {
            grid: Some(grid),
            polygons: Vec::new(),
            bounds_m,
            allow_unknown: false,
        }
    }

    /// A polygon-only world inside `bounds_m = [min_x, min_y, max_x, max_y]`.
    ///
    /// Errors when the bounds are not finite or empty.
    pub fn from_polygons(
        bounds_m: [f64; 4],
        polygons: Vec<PolygonObstacle>,
    ) -> Result<Self, MapError> {
        if !bounds_m.iter().all(|v| v.is_finite())
            || bounds_m[2] <= bounds_m[0]
            || bounds_m[3] <= bounds_m[1]
        {
            return Err(MapError::invalid(
                "<input>",
                "bounds_m",
                format!("{bounds_m:?}"),
                "bounds must be finite with min < max",
            ));
        }
        Ok(World {
            grid: None,
            polygons,
            bounds_m,
            allow_unknown: false,
        })
    }

    /// Adds a polygon obstacle on top of the world (builder style).
    pub fn with_polygon(mut self, polygon: PolygonObstacle) -> Self {
        self.polygons.push(polygon);
        self
    }

    /// Sets the unknown-space policy (builder style).
    pub fn with_allow_unknown(mut self, allow_unknown: bool) -> Self {
        self.allow_unknown = allow_unknown;
        self
    }

    /// Overwrites the grid cells of `region` (see [`OccupancyGrid::set_region`]); returns how
    /// many changed. Errors when the world has no grid, or as `set_region`.
    pub fn set_cells(&mut self, region: CellRegion, cells: &[Cell]) -> Result<usize, MapError> {
        match self.grid.as_mut() {
            Some(g) => g.set_region(region, cells),
            None => Err(MapError::invalid(
                "<update>",
                "region",
                region,
                "the world has no occupancy grid to update",
            )),
        }
    }

    /// The grid, if any.
    pub fn grid(&self) -> Option<&OccupancyGrid> {
        self.grid.as_ref()
    }

    /// The polygon obstacles, in the order given (their index is reported in collisions).
    pub fn polygons(&self) -> &[PolygonObstacle] {
        &self.polygons
    }

    /// World bounds `[min_x, min_y, max_x, max_y]`, metres.
    pub fn bounds_m(&self) -> [f64; 4] {
        self.bounds_m
    }

    /// The local origin: world coordinates that internal computations subtract first (the
    /// lower-left corner of the bounds).
    pub fn local_origin_m(&self) -> [f64; 2] {
        [self.bounds_m[0], self.bounds_m[1]]
    }

    /// True when the point lies inside the bounds (closed).
    pub fn contains_point(&self, p_m: [f64; 2]) -> bool {
        p_m[0] >= self.bounds_m[0]
            && p_m[0] <= self.bounds_m[2]
            && p_m[1] >= self.bounds_m[1]
            && p_m[1] <= self.bounds_m[3]
    }
}

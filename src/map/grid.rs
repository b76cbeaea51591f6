//! Occupancy grids: cells, rectangular regions of cells, and the grid itself.

use super::*;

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

    /// A digest of the grid as loaded (size, resolution, origin and every cell):
    /// `"fnv1a64:"` and 16 hex digits of the FNV-1a 64-bit hash. Equal grids have equal digests
    /// on every platform; a plan record keeps it so that a changed map is noticed.
    pub fn digest(&self) -> String {
        use std::hash::Hasher as _;
        let mut h = fnv::FnvHasher::default();
        h.write(b"kinoplan/grid/v1");
        for v in [self.width as u64, self.height as u64] {
            h.write(&v.to_le_bytes());
        }
        for v in [self.resolution_m, self.origin_m[0], self.origin_m[1]] {
            h.write(&v.to_bits().to_le_bytes());
        }
        let bytes: Vec<u8> = self
            .cells
            .iter()
            .map(|c| match c {
                Cell::Free => 0,
                Cell::Occupied => 1,
                Cell::Unknown => 2,
            })
            .collect();
        h.write(&bytes);
        format!("fnv1a64:{:016x}", h.finish())
    }

    /// The occupied cell `[col, row]` inside the world rectangle `rect_m` (`[min_x, min_y,
    /// max_x, max_y]`) whose centre has the largest `depth` (for example how deep it lies
    /// inside a footprint, [`crate::robot::Footprint::depth_m`]), among those deeper than
    /// minus half a cell diagonal (cells that can overlap); ties go to the lowest row, then
    /// column. `None` when there is none.
    pub fn deepest_occupied_cell(
        &self,
        rect_m: [f64; 4],
        depth: impl Fn([f64; 2]) -> f64,
    ) -> Option<[usize; 2]> {
        let region = CellRegion::covering_m(self, rect_m)?;
        let reach = -std::f64::consts::FRAC_1_SQRT_2 * self.resolution_m;
        let mut best: Option<([usize; 2], f64)> = None;
        for row in region.row0..region.row_end() {
            for col in region.col0..region.col_end() {
                if self.cells[row * self.width + col] != Cell::Occupied {
                    continue;
                }
                let d = depth(self.cell_center_m(col as i64, row as i64));
                if d >= reach && best.is_none_or(|(_, b)| d > b) {
                    best = Some(([col, row], d));
                }
            }
        }
        best.map(|(c, _)| c)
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

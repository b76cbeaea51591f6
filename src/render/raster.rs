//! The map raster: an occupancy grid downsampled to at most a given side, as an indexed PNG.

use super::RenderError;
use crate::map::{Cell, OccupancyGrid};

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
            cells[k] = merge(cells[k], v);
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

    /// The part of the raster that `bounds_m` `[min_x, min_y, max_x, max_y]` shows (the cells
    /// it touches), downsampled by the same rule as [`Raster::from_grid`] to at most
    /// `max_side` cells a side; an empty raster when they do not meet.
    pub fn window(&self, bounds_m: [f64; 4], max_side: usize) -> Raster {
        let cell = |v: f64, o: f64, n: usize| -> usize {
            let c = ((v - o) / self.cell_m).floor();
            if c.is_nan() {
                0
            } else {
                c.clamp(0.0, n as f64) as usize
            }
        };
        let (ox, oy) = (self.origin_m[0], self.origin_m[1]);
        let c0 = cell(bounds_m[0], ox, self.width);
        let r0 = cell(bounds_m[1], oy, self.height);
        // the cell holding max (exclusive end one past it)
        let c1 = (cell(bounds_m[2], ox, self.width) + 1).min(self.width);
        let r1 = (cell(bounds_m[3], oy, self.height) + 1).min(self.height);
        let (w, h) = (c1.saturating_sub(c0), r1.saturating_sub(r0));
        let factor = w.max(h).div_ceil(max_side.max(1)).max(1);
        let (width, height) = (w.div_ceil(factor), h.div_ceil(factor));
        let mut cells = vec![0u8; width * height];
        for row in r0..r0 + h {
            for col in c0..c0 + w {
                let v = self.cells[row * self.width + col];
                let k = ((row - r0) / factor) * width + (col - c0) / factor;
                cells[k] = merge(cells[k], v);
            }
        }
        Raster {
            width,
            height,
            cell_m: self.cell_m * factor as f64,
            origin_m: [ox + c0 as f64 * self.cell_m, oy + r0 as f64 * self.cell_m],
            cells,
            factor: self.factor * factor,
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

/// Two cells as one block: occupied (1) beats unknown (2) beats free (0).
fn merge(a: u8, b: u8) -> u8 {
    match (a, b) {
        (1, _) | (_, 1) => 1,
        (2, _) | (_, 2) => 2,
        _ => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn a_window_holds_the_cells_it_shows() {
        let mut g = OccupancyGrid::new(10, 10, 0.1, [1.0, 2.0], Cell::Free).unwrap();
        g.set_cell(3, 4, Cell::Occupied);
        g.set_cell(9, 9, Cell::Unknown);
        let r = Raster::from_grid(&g, 100);
        // x 1.25..1.55 -> columns 2..=5, y 2.35..2.45 -> rows 3..=4
        let w = r.window([1.25, 2.35, 1.55, 2.45], 100);
        assert_eq!((w.width, w.height, w.factor), (4, 2, 1));
        assert!((w.origin_m[0] - 1.2).abs() < 1e-12 && (w.origin_m[1] - 2.3).abs() < 1e-12);
        assert_eq!(w.counts(), (7, 1, 0));
        assert_eq!(w.cells[4 + 1], 1); // row 4, column 3
        // the whole raster, downsampled by 5
        let w = r.window([0.0, 0.0, 100.0, 100.0], 2);
        assert_eq!((w.width, w.height, w.factor), (2, 2, 5));
        assert_eq!(w.counts(), (2, 1, 1));
        // outside: empty
        let w = r.window([50.0, 50.0, 60.0, 60.0], 100);
        assert_eq!(w.cells.len(), 0);
    }
}

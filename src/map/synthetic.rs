//! Seeded synthetic grids for tests and benchmarks.

use super::{Cell, OccupancyGrid};

/// A tiny deterministic generator (SplitMix64), so that maps do not depend on a crate's
/// random stream.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// An office floor of `rooms x rooms` rooms, each 10 m square, at 5 cm: 0.2 m walls on every
/// room edge (the outer ones included) and a 1.6 m doorway in the middle of every inner wall.
/// `office_floor(10)` is the 2000 x 2000-cell floor of the route and map-update benchmarks.
/// `None` when the grid would not fit (`rooms` is 0 or too large).
pub fn office_floor(rooms: usize) -> Option<OccupancyGrid> {
    let cells = rooms.checked_mul(200)?;
    let mut g = OccupancyGrid::new(cells, cells, 0.05, [0.0, 0.0], Cell::Free).ok()?;
    let side_m = rooms as f64 * 10.0;
    for k in 0..=rooms {
        let c = k as f64 * 10.0;
        g.fill_rect_m(c - 0.1, 0.0, c + 0.1, side_m, Cell::Occupied);
        g.fill_rect_m(0.0, c - 0.1, side_m, c + 0.1, Cell::Occupied);
    }
    for i in 0..rooms {
        for k in 1..rooms {
            let mid = i as f64 * 10.0 + 5.0;
            let c = k as f64 * 10.0;
            g.fill_rect_m(c - 0.2, mid - 0.8, c + 0.2, mid + 0.8, Cell::Free);
            g.fill_rect_m(mid - 0.8, c - 0.2, mid + 0.8, c + 0.2, Cell::Free);
        }
    }
    Some(g)
}

/// The "structured" map of the project's collision design study: 20 m x 20 m at 5 cm
/// (400 x 400 cells), four one-cell-thick walls with door gaps, 28 boxes of 0.15..0.45 m and 30
/// single noise cells (about 2,000 occupied cells), all from `seed`.
pub fn structured_map(seed: u64) -> OccupancyGrid {
    let h = 0.05;
    let mut g = match OccupancyGrid::new(400, 400, h, [0.0, 0.0], Cell::Free) {
        Ok(g) => g,
        Err(_) => unreachable!("a 400 x 400 grid is within the limits"),
    };
    let mut rng = SplitMix64::new(seed);
    // Two horizontal and two vertical walls, each with two 1.2 m door gaps.
    for k in 0..4 {
        let at = 80 + 80 * (k % 2) + (rng.next_u64() % 40) as usize + 80 * (k / 2);
        let at = at.min(380);
        let gaps = [
            (rng.next_u64() % 150) as usize + 20,
            (rng.next_u64() % 150) as usize + 200,
        ];
        for t in 40..360 {
            if gaps.iter().any(|&g0| t >= g0 && t < g0 + 24) {
                continue;
            }
            if k < 2 {
                g.set_cell(t, at, Cell::Occupied);
            } else {
                g.set_cell(at, t, Cell::Occupied);
            }
        }
    }
    for _ in 0..28 {
        let w = rng.range(0.15, 0.45);
        let d = rng.range(0.15, 0.45);
        let x = rng.range(0.5, 19.0);
        let y = rng.range(0.5, 19.0);
        g.fill_rect_m(x, y, x + w, y + d, Cell::Occupied);
    }
    for _ in 0..30 {
        let c = (rng.next_u64() % 400) as usize;
        let r = (rng.next_u64() % 400) as usize;
        g.set_cell(c, r, Cell::Occupied);
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn office_floor_has_walls_and_doorways_where_documented() {
        let g = office_floor(3).expect("grid");
        assert_eq!((g.width(), g.height()), (600, 600));
        // Outer and inner walls are occupied; the middle of an inner wall is a doorway.
        assert_eq!(g.cell_at([0.05, 15.0]), Some(Cell::Occupied));
        assert_eq!(g.cell_at([10.0, 2.0]), Some(Cell::Occupied));
        assert_eq!(g.cell_at([10.0, 5.0]), Some(Cell::Free));
        assert_eq!(g.cell_at([15.0, 20.0]), Some(Cell::Free));
        // The outer walls have no doorway; room interiors are free.
        assert_eq!(g.cell_at([0.05, 5.0]), Some(Cell::Occupied));
        assert_eq!(g.cell_at([5.0, 5.0]), Some(Cell::Free));
        assert!(office_floor(0).is_none());
        assert!(office_floor(usize::MAX).is_none());
    }
}

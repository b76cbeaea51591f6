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

//! The obstacle-aware 2D heuristic: Dijkstra from the goal over a coarse grid of cells that a
//! reference point can occupy, computed once per goal.
//!
//! A cell is blocked only when no pose with its reference point in the cell can be free: the
//! clearance at the cell centre plus half the cell diagonal is below the footprint's inscribed
//! radius (clearance is 1-Lipschitz). Blocking is therefore sound: every free pose lies in an
//! open cell, and two poses joined by a free motion lie in 8-connected open cells, so an
//! unreachable cell proves that no path exists from it.
//!
//! The grid is 16-connected (the 8 neighbours and the 8 knight moves, with their exact
//! lengths), whose distance `D` overestimates Euclidean lengths by at most
//! `1 / cos(atan(1/2) / 2) = 1.0275`; the bound used is `D / 1.0275 - 2 cell`, a lower bound on
//! the length of any path of the reference point up to how a path crosses cell corners. A
//! knight move needs its two crossed cells open too.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use rayon::prelude::*;

/// Worst-case ratio of the 16-connected grid distance to the Euclidean distance:
/// `1 / cos(atan(1/2) / 2)`.
const GRID_RATIO: f64 = 1.027_676_857_684_744;

/// How many cells of work [`ObstacleHeuristic::build_until`] does between polls of its stop
/// condition.
pub const STOP_POLL_CELLS: usize = 4096;

/// A distance-to-goal table over a coarse grid.
#[derive(Debug, Clone)]
pub struct ObstacleHeuristic {
    origin_m: [f64; 2],
    cell_m: f64,
    width: usize,
    height: usize,
    dist_m: Vec<f32>,
    centre_dist_m: Vec<f32>,
    inscribed_m: f64,
    /// The open masks the tables were computed from (kept to decide whether a map update
    /// leaves the table unchanged).
    sound: Vec<bool>,
    centre: Vec<bool>,
}

/// The sound mask: open unless no point of the cell can hold the inscribed disk.
#[inline]
fn sound_open(ub: f64, half_diag: f64, inscribed_m: f64) -> bool {
    ub > 0.0 && ub + half_diag >= inscribed_m
}

/// The centre mask: open when the cell's centre itself may hold the inscribed disk (a tighter,
/// inadmissible picture of narrow passages; used only as an estimate, never to prune).
#[inline]
fn centre_open(lb: f64, ub: f64, inscribed_m: f64) -> bool {
    ub > 0.0 && 0.5 * (lb + ub) >= inscribed_m
}

#[derive(Clone, Copy, PartialEq)]
struct Entry(f32, u32);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .0
            .total_cmp(&self.0)
            .then_with(|| other.1.cmp(&self.1))
    }
}

impl ObstacleHeuristic {
    /// Builds the table over `bounds_m = [min_x, min_y, max_x, max_y]` with cells of `cell_m`,
    /// from `goal_m`. `clearance_m(p)` gives a lower and an upper bound on the distance from
    /// point `p` to the nearest obstacle (the upper bound keeps the blocking sound; the midpoint
    /// decides the centre table; evaluated in parallel, so it must be `Sync`); `inscribed_m` the footprint's inscribed
    /// radius about the reference point (0 when unknown: then only occupied centres block).
    pub fn build(
        bounds_m: [f64; 4],
        cell_m: f64,
        goal_m: [f64; 2],
        inscribed_m: f64,
        clearance_m: impl Fn([f64; 2]) -> (f64, f64) + Sync,
    ) -> Self {
        Self::build_until(bounds_m, cell_m, goal_m, inscribed_m, clearance_m, &|| {
            false
        })
        .unwrap_or_else(|| unreachable!("a build that never stops completes"))
    }

    /// [`ObstacleHeuristic::build`] that gives up, returning `None`, once `stop()` returns
    /// true; `stop` is polled every [`STOP_POLL_CELLS`] cells of work (a time budget's
    /// deadline or a cancellation flag).
    pub fn build_until(
        bounds_m: [f64; 4],
        cell_m: f64,
        goal_m: [f64; 2],
        inscribed_m: f64,
        clearance_m: impl Fn([f64; 2]) -> (f64, f64) + Sync,
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<Self> {
        let width = (((bounds_m[2] - bounds_m[0]) / cell_m).ceil() as usize).max(1);
        let height = (((bounds_m[3] - bounds_m[1]) / cell_m).ceil() as usize).max(1);
        let origin_m = [bounds_m[0], bounds_m[1]];
        let half_diag = 0.5 * cell_m * std::f64::consts::SQRT_2;
        let cells = width * height;
        let mut bounds: Vec<(f64, f64)> = Vec::with_capacity(cells);
        for chunk0 in (0..cells).step_by(STOP_POLL_CELLS * 16) {
            if stop() {
                return None;
            }
            let chunk1 = (chunk0 + STOP_POLL_CELLS * 16).min(cells);
            bounds.par_extend((chunk0..chunk1).into_par_iter().map(|k| {
                clearance_m([
                    origin_m[0] + ((k % width) as f64 + 0.5) * cell_m,
                    origin_m[1] + ((k / width) as f64 + 0.5) * cell_m,
                ])
            }));
        }
        // Sound: open unless no point of the cell can hold the inscribed disk.
        let sound: Vec<bool> = bounds
            .iter()
            .map(|&(_, ub)| sound_open(ub, half_diag, inscribed_m))
            .collect();
        let centre: Vec<bool> = bounds
            .iter()
            .map(|&(lb, ub)| centre_open(lb, ub, inscribed_m))
            .collect();
        let mut table = Self {
            origin_m,
            cell_m,
            width,
            height,
            dist_m: Vec::new(),
            centre_dist_m: Vec::new(),
            inscribed_m,
            sound: Vec::new(),
            centre: Vec::new(),
        };
        let goal = table.index_of(goal_m);
        let (a, b) = rayon::join(
            || dijkstra(width, height, cell_m, &sound, goal, stop),
            || dijkstra(width, height, cell_m, &centre, goal, stop),
        );
        table.dist_m = a?;
        table.centre_dist_m = b?;
        table.sound = sound;
        table.centre = centre;
        Some(table)
    }

    /// After a map update: true when [`ObstacleHeuristic::build`] with the new `clearance_m`
    /// (same bounds, cell, goal and radius) would give exactly this table. `changed(p)` must
    /// be true for every cell centre `p` (clamped into `bounds_m`) at which `clearance_m` may
    /// have changed. The table is a deterministic function of the two open masks, and a mask
    /// entry depends only on `clearance_m` at its cell centre, so it suffices to re-evaluate
    /// the masks where `changed` holds and compare.
    pub fn is_unchanged_by(
        &self,
        bounds_m: [f64; 4],
        changed: impl Fn([f64; 2]) -> bool,
        clearance_m: impl Fn([f64; 2]) -> (f64, f64),
    ) -> bool {
        let half_diag = 0.5 * self.cell_m * std::f64::consts::SQRT_2;
        for k in 0..self.width * self.height {
            let p = [
                self.origin_m[0] + ((k % self.width) as f64 + 0.5) * self.cell_m,
                self.origin_m[1] + ((k / self.width) as f64 + 0.5) * self.cell_m,
            ];
            let q = [
                p[0].clamp(bounds_m[0], bounds_m[2]),
                p[1].clamp(bounds_m[1], bounds_m[3]),
            ];
            if !changed(q) {
                continue;
            }
            let (lb, ub) = clearance_m(p);
            if sound_open(ub, half_diag, self.inscribed_m) != self.sound[k]
                || centre_open(lb, ub, self.inscribed_m) != self.centre[k]
            {
                return false;
            }
        }
        true
    }

    fn index_of(&self, p: [f64; 2]) -> Option<usize> {
        let cx = ((p[0] - self.origin_m[0]) / self.cell_m).floor();
        let cy = ((p[1] - self.origin_m[1]) / self.cell_m).floor();
        (cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.width && (cy as usize) < self.height)
            .then(|| cy as usize * self.width + cx as usize)
    }

    /// A lower bound on the remaining path length from `p`, metres; infinite when `p`'s cell
    /// cannot reach the goal (or lies outside the table).
    pub fn lower_bound_m(&self, p: [f64; 2]) -> f64 {
        match self.index_of(p) {
            Some(k) => {
                let d = self.dist_m[k] as f64;
                if d.is_finite() {
                    (d / GRID_RATIO - 2.0 * self.cell_m).max(0.0)
                } else {
                    f64::INFINITY
                }
            }
            None => f64::INFINITY,
        }
    }

    /// A heuristic estimate of the remaining length from `p`, metres: the max of
    /// [`ObstacleHeuristic::lower_bound_m`] and the same bound over the cells whose centres can
    /// hold the inscribed disk. The second sees narrow passages the footprint cannot use, so it
    /// is much closer to the truth around them, but it is not a proven lower bound. Infinite
    /// exactly where the lower bound is.
    pub fn estimate_m(&self, p: [f64; 2]) -> f64 {
        let lb = self.lower_bound_m(p);
        if !lb.is_finite() {
            return lb;
        }
        let centre = self
            .index_of(p)
            .map(|k| self.centre_dist_m[k] as f64)
            .filter(|d| d.is_finite())
            .map_or(0.0, |d| (d / GRID_RATIO - 2.0 * self.cell_m).max(0.0));
        lb.max(centre)
    }

    /// True when `p`'s cell is connected to the goal.
    pub fn is_reachable(&self, p: [f64; 2]) -> bool {
        self.lower_bound_m(p).is_finite()
    }

    /// The cell size, metres.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// The number of cells.
    pub fn cell_count(&self) -> usize {
        self.width * self.height
    }
}

/// 16-connected Dijkstra from `goal` over the `open` cells (a knight move needs its two
/// crossed cells open too); `None` when `stop()` said so.
fn dijkstra(
    width: usize,
    height: usize,
    cell_m: f64,
    open: &[bool],
    goal: Option<usize>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<Vec<f32>> {
    let mut dist_m = vec![f32::INFINITY; width * height];
    let Some(g) = goal else {
        return Some(dist_m);
    };
    let mut pops = 0usize;
    let mut heap = BinaryHeap::new();
    dist_m[g] = 0.0;
    heap.push(Entry(0.0, g as u32));
    let moves: Vec<(i64, i64, f32)> = [
        (1i64, 0i64),
        (-1, 0),
        (0, 1),
        (0, -1),
        (1, 1),
        (1, -1),
        (-1, 1),
        (-1, -1),
        (2, 1),
        (1, 2),
        (-1, 2),
        (-2, 1),
        (-2, -1),
        (-1, -2),
        (1, -2),
        (2, -1),
    ]
    .into_iter()
    .map(|(dx, dy)| {
        (
            dx,
            dy,
            (cell_m * ((dx * dx + dy * dy) as f64).sqrt()) as f32,
        )
    })
    .collect();
    let is_open = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < width as i64
            && y < height as i64
            && open[y as usize * width + x as usize]
    };
    while let Some(Entry(d, k)) = heap.pop() {
        pops += 1;
        if pops.is_multiple_of(STOP_POLL_CELLS) && stop() {
            return None;
        }
        let k = k as usize;
        if d > dist_m[k] {
            continue;
        }
        let (cx, cy) = ((k % width) as i64, (k / width) as i64);
        for &(dx, dy, len) in &moves {
            let (nx, ny) = (cx + dx, cy + dy);
            if !is_open(nx, ny) {
                continue;
            }
            if dx.abs() == 2 && !(is_open(cx + dx / 2, cy) && is_open(cx + dx / 2, cy + dy)) {
                continue;
            }
            if dy.abs() == 2 && !(is_open(cx, cy + dy / 2) && is_open(cx + dx, cy + dy / 2)) {
                continue;
            }
            let n = ny as usize * width + nx as usize;
            let nd = d + len;
            if nd < dist_m[n] {
                dist_m[n] = nd;
                heap.push(Entry(nd, n as u32));
            }
        }
    }
    Some(dist_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 m x 10 m room with a wall at x in [4.9, 5.1] from y = 0 to y = 8.
    fn wall_clearance(p: [f64; 2]) -> f64 {
        let dx = (p[0] - 5.0).abs() - 0.1;
        let dy = p[1] - 8.0;
        let to_wall = if dy <= 0.0 {
            dx.max(0.0)
        } else {
            dx.max(0.0).hypot(dy)
        };
        if dx < 0.0 && dy < 0.0 { 0.0 } else { to_wall }
    }

    #[test]
    fn detours_around_a_wall_and_stays_below_the_true_length() {
        let h = ObstacleHeuristic::build([0.0, 0.0, 10.0, 10.0], 0.25, [8.0, 1.0], 0.3, |p| {
            (wall_clearance(p), wall_clearance(p))
        });
        let from = [2.0, 1.0];
        let lb = h.lower_bound_m(from);
        // True shortest path for a point with clearance 0.3: over the wall end at (5, 8.4).
        let true_len = (3.0f64).hypot(7.4) * 2.0;
        assert!(lb <= true_len, "{lb} > {true_len}");
        assert!(h.estimate_m(from) >= lb && h.estimate_m(from) <= true_len * 1.05);
        assert!(lb > 6.0 * 1.5, "the wall must lengthen the bound: {lb}");
        assert!(h.lower_bound_m([8.0, 1.0]) == 0.0);
        assert!(h.lower_bound_m([20.0, 1.0]).is_infinite());
    }

    #[test]
    fn a_closed_wall_makes_the_far_side_unreachable() {
        let clearance = |p: [f64; 2]| {
            let d = ((p[0] - 5.0).abs() - 0.1).max(0.0);
            (d, d)
        };
        let h = ObstacleHeuristic::build([0.0, 0.0, 10.0, 10.0], 0.25, [8.0, 1.0], 0.3, clearance);
        assert!(!h.is_reachable([2.0, 1.0]));
        assert!(h.is_reachable([7.0, 9.0]));
    }
}

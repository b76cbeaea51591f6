//! Plug in a custom validity checker: the caller's own costmap (a `u8` buffer as a navigation
//! stack has it: 0 free, 254 lethal) decides which motions are free, through a closure wrapped
//! in [`kinoplan::lattice::FnValidator`]. The lattice search runs on it directly.
//! Run: `cargo run --example custom_validator`. Exits non-zero when an assertion fails.
//!
//! Note: [`kinoplan::planner::Planner`] always validates with its own swept collision checker;
//! it does not take a custom validator yet, so this example drives the lattice search
//! ([`kinoplan::lattice::LatticeProblem`] + [`kinoplan::search::astar`]) itself.

use std::sync::atomic::{AtomicUsize, Ordering};

use kinoplan::Pose2;
use kinoplan::collision::{CollisionChecker, CollisionOptions, Primitive};
use kinoplan::lattice::{
    CostModel, FnValidator, GoalTolerance, LatticeProblem, LatticeSpec, MotionValidator,
    ObstacleHeuristic,
};
use kinoplan::map::{Cell, OccupancyGrid, World};
use kinoplan::search::{SearchOptions, SearchStatus, astar};

/// The caller's costmap: row-major, row 0 at the bottom, origin at (0, 0).
struct Costmap {
    width: usize,
    height: usize,
    resolution_m: f64,
    cost: Vec<u8>,
}

const LETHAL: u8 = 254;

impl Costmap {
    /// 8 m x 4 m with a wall at x in [3.9, 4.1] that has a 1 m gap at y in [0.6, 1.6].
    fn with_wall() -> Self {
        let (width, height, resolution_m) = (160, 80, 0.05);
        let mut cost = vec![0u8; width * height];
        for row in 0..height {
            for col in 0..width {
                let (x, y) = (
                    (col as f64 + 0.5) * resolution_m,
                    (row as f64 + 0.5) * resolution_m,
                );
                if (3.9..4.1).contains(&x) && !(0.6..1.6).contains(&y) {
                    cost[row * width + col] = LETHAL;
                }
            }
        }
        Costmap {
            width,
            height,
            resolution_m,
            cost,
        }
    }

    /// True when a disk of `radius_m` at (x, y) touches no lethal cell and stays on the map
    /// (conservative: every cell whose square meets the disk counts).
    fn is_disk_free(&self, x: f64, y: f64, radius_m: f64) -> bool {
        let h = self.resolution_m;
        let (w_m, h_m) = (self.width as f64 * h, self.height as f64 * h);
        if x - radius_m < 0.0 || y - radius_m < 0.0 || x + radius_m > w_m || y + radius_m > h_m {
            return false;
        }
        let c0 = ((x - radius_m) / h).floor().max(0.0) as usize;
        let c1 = (((x + radius_m) / h).floor() as usize).min(self.width - 1);
        let r0 = ((y - radius_m) / h).floor().max(0.0) as usize;
        let r1 = (((y + radius_m) / h).floor() as usize).min(self.height - 1);
        for row in r0..=r1 {
            for col in c0..=c1 {
                // Distance from the disk centre to the cell square.
                let dx = (col as f64 * h - x)
                    .max(x - (col as f64 + 1.0) * h)
                    .max(0.0);
                let dy = (row as f64 * h - y)
                    .max(y - (row as f64 + 1.0) * h)
                    .max(0.0);
                if dx.hypot(dy) <= radius_m && self.cost[row * self.width + col] >= LETHAL {
                    return false;
                }
            }
        }
        true
    }

    /// Distance to the nearest lethal cell centre (an upper bound on the obstacle distance).
    fn clearance_upper_bound_m(&self, p: [f64; 2]) -> f64 {
        let h = self.resolution_m;
        let mut best = f64::INFINITY;
        for (i, &c) in self.cost.iter().enumerate() {
            if c >= LETHAL {
                let (col, row) = (i % self.width, i / self.width);
                let d = ((col as f64 + 0.5) * h - p[0]).hypot((row as f64 + 0.5) * h - p[1]);
                best = best.min(d);
            }
        }
        best
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let costmap = Costmap::with_wall();
    let radius_m = 0.105; // a TurtleBot3 Burger
    let calls = AtomicUsize::new(0);
    // The custom validator: sample the motion every 2 cm (and 0.05 rad) and test the disk.
    let validator = FnValidator(|start: &Pose2, motion: &Primitive| {
        calls.fetch_add(1, Ordering::Relaxed);
        let extent = motion.signed_extent();
        let step = if matches!(motion, Primitive::Rotate { .. }) {
            0.05
        } else {
            0.02
        };
        let n = ((extent.abs() / step).ceil() as usize).max(1);
        (0..=n).all(|k| {
            let p = motion.pose_at(start, extent * k as f64 / n as f64);
            costmap.is_disk_free(p.x, p.y, radius_m)
        })
    });

    let start = Pose2::new(1.0, 3.0, 0.0);
    let goal = Pose2::new(7.0, 3.0, 0.0);
    let tolerance = GoalTolerance {
        position_m: 0.05,
        heading_rad: 0.02,
    };
    let cell_m = 0.1;
    let spec = LatticeSpec::diff_drive(start, cell_m, true);
    let bounds = [0.0, 0.0, 8.0, 4.0];
    let heuristic = ObstacleHeuristic::build(bounds, cell_m, [goal.x, goal.y], radius_m, |p| {
        costmap.clearance_upper_bound_m(p)
    });
    // Costs: reverse 1.5x, rotations charged as the distance driven in the same time at
    // 0.22 m/s while turning at 2.84 rad/s.
    let costs = CostModel {
        reverse_factor: 1.5,
        turn_factor: 1.05,
        gear_change_m: 2.0,
        rotation_m_per_rad: 0.22 / 2.84,
    };
    let never_stop = || false;
    let mut problem = LatticeProblem::new(
        &spec,
        costs,
        &validator,
        &heuristic,
        goal,
        tolerance,
        None,
        true,
        &never_stop,
    );
    let start_state = problem.start_state();
    let outcome = astar(&mut problem, start_state, &SearchOptions::default());
    assert_eq!(
        outcome.status,
        SearchStatus::Found,
        "the gap is wide enough"
    );

    let mut motions: Vec<(Pose2, Primitive)> = outcome
        .path
        .iter()
        .filter_map(|(_, edge)| edge.as_ref())
        .flatten()
        .copied()
        .collect();
    motions.extend(outcome.finish.iter().flatten().copied());
    let last = motions.last().expect("motions");
    let end = last.1.pose_at(&last.0, last.1.signed_extent());
    println!(
        "{} motions, cost {:.2}, {} expansions, {} validator calls; ends {:.3} m from the goal",
        motions.len(),
        outcome.cost,
        outcome.stats.expansions,
        calls.load(Ordering::Relaxed),
        end.distance_m(&goal)
    );
    assert!(end.distance_m(&goal) <= tolerance.position_m + 1e-9);
    assert!(
        calls.load(Ordering::Relaxed) > 0,
        "the search asked the custom validator"
    );
    // Every chosen motion is free under the custom costmap ...
    assert!(motions.iter().all(|(s, m)| validator.is_motion_free(s, m)));
    // ... and crosses the wall through the gap.
    let crossing = motions
        .iter()
        .flat_map(|(s, m)| {
            let e = m.signed_extent();
            (0..=20).map(move |k| m.pose_at(s, e * k as f64 / 20.0))
        })
        .find(|p| (3.9..4.1).contains(&p.x))
        .expect("the path crosses x = 4");
    println!("crosses the wall at y = {:.3} m", crossing.y);
    assert!((0.6 + radius_m..1.6 - radius_m).contains(&crossing.y));

    // Cross-check with kinoplan's own swept collision checker on the same cells.
    let cells: Vec<Cell> = costmap
        .cost
        .iter()
        .map(|&c| {
            if c >= LETHAL {
                Cell::Occupied
            } else {
                Cell::Free
            }
        })
        .collect();
    let grid = OccupancyGrid::from_cells(costmap.width, costmap.height, 0.05, [0.0, 0.0], cells)?;
    let robot_footprint = kinoplan::Footprint::circle(radius_m)?;
    let checker = CollisionChecker::new(
        &World::from_grid(grid),
        &robot_footprint,
        CollisionOptions::default(),
    )?;
    assert!(
        motions
            .iter()
            .all(|(s, m)| checker.check_motion(s, m).is_free())
    );
    Ok(())
}

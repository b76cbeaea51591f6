//! Plug in a custom validity checker: the caller's own costmap (a `u8` buffer as a navigation
//! stack has it: 0 free, 254 lethal) decides which motions are free, through a closure wrapped
//! in [`kinoplan::collision::FnValidator`].
//! Run: `cargo run --example custom_validator`. Exits non-zero when an assertion fails.
//!
//! The planner is built on a world that holds only the costmap's bounds, and
//! [`kinoplan::planner::Planner::with_validator`] makes the closure decide every motion.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use kinoplan::Pose2;
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::collision::{FnValidator, MotionValidator};
use kinoplan::map::{Cell, OccupancyGrid, World};
use kinoplan::motion::Primitive;
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::load_robot;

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
}

/// The custom validator: sample the motion every 2 cm (and 0.05 rad) and test the disk.
fn validator_of(
    costmap: Arc<Costmap>,
    radius_m: f64,
    calls: Arc<AtomicUsize>,
) -> impl Fn(&Pose2, &Primitive) -> bool + Send + Sync + 'static {
    move |start: &Pose2, motion: &Primitive| {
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
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let costmap = Arc::new(Costmap::with_wall());
    let radius_m = 0.105; // a TurtleBot3 Burger
    let calls = Arc::new(AtomicUsize::new(0));
    let start = Pose2::new(1.0, 3.0, 0.0);
    let goal = Pose2::new(7.0, 3.0, 0.0);
    let tolerance = GoalTolerance {
        position_m: 0.05,
        heading_rad: 0.02,
    };
    // kinoplan's own world holds only the bounds of the costmap: the caller's validator is the
    // obstacle check. `Planner::with_validator` applies it to every lattice motion and shot.
    let robot = load_robot(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/turtlebot3-burger.toml"),
    )?;
    let world = World::from_polygons([0.0, 0.0, 8.0, 4.0], vec![])?;
    let planner = Planner::new(robot, world, PlannerConfig::default())?.with_validator(Arc::new(
        FnValidator(validator_of(costmap.clone(), radius_m, calls.clone())),
    ));
    let plan = planner.plan(start, goal, tolerance, &Budget::default())?;
    let validator = FnValidator(validator_of(
        costmap.clone(),
        radius_m,
        Arc::new(AtomicUsize::new(0)),
    ));
    let motions: Vec<(Pose2, Primitive)> = plan.motions.clone();
    let last = motions.last().expect("motions");
    let end = last.1.pose_at(&last.0, last.1.signed_extent());
    println!(
        "{} motions, cost {:.2}, {} expansions, {} validator calls; ends {:.3} m from the goal",
        motions.len(),
        plan.cost,
        plan.stats.expansions,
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

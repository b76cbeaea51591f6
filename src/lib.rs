//! kinoplan: a feasibility-checking path planner for planar mobile robots.
//!
//! Modules, bottom layer first (a module uses only the layers above it in this list):
//!
//! - [`text`]: message helpers (one-line echoes of user text, numbers, counts, byte sizes).
//! - [`geom`]: poses in SE(2), normalised angles, heading bins.
//! - [`failure`]: the failure labels of DESIGN §7 as a type, and the one failure value.
//! - [`motion`]: one motion vocabulary: primitives (straight, arc, rotation), their closed
//!   form, the reading of a motion from two poses, sampling.
//! - [`problem`]: the planning problem as a value (start, goal, tolerance) and a query's
//!   budget.
//! - [`robot`]: platform models (differential drive, car-like bicycle), footprints, limits,
//!   robot files, and exact kinematics ([`robot::kinematics`]).
//! - [`curves`]: Dubins and Reeds-Shepp steering functions: shortest, all words, sampling.
//! - [`path`]: a path as samples (pose, travelled distance, curvature, motion) and path files.
//! - [`map`]: occupancy grids (ROS YAML+PGM/PNG, MovingAI), polygon obstacles, TPCAP cases.
//! - [`collision`]: footprint vs world, exact poses and sound swept motions (parry2d inside).
//! - [`scenario`]: scenario files (DESIGN §4) and TPCAP cases as planning problems.
//! - [`search`]: generic deterministic A* with budgets, analytic finishing edges and stats.
//! - [`lattice`]: motion primitives per platform, costs, heuristics, analytic expansion.
//! - [`profile`]: the velocity profile, a convex program solved with clarabel.
//! - [`check`]: the independent feasibility checker of paths and trajectories.
//! - [`planner`]: the facade: robot + world + config -> plan or the reason there is none.
//! - [`evidence`]: the plan record (DESIGN §6).
//! - [`render`]: SVG pictures of plans, maps and check reports.
//! - [`panel`]: benchmark panels (JSON Lines) and a seeded generator of random panels.
//! - [`ros`]: ROS conventions without ROS: Nav2 footprint strings, quaternions, nav_msgs/Path JSON.
//! - `capi` (feature `capi`): the C ABI, header `include/kinoplan.h`.
//!
//! # Quick start
//!
//! Plan for a car with reverse in a polygon world, smooth the velocity profile and re-check the
//! result with the independent feasibility checker, in one call: [`planner::Planner::solve`],
//! the pipeline the CLI and the C ABI use (no files needed; loaders such as
//! [`robot::load_robot`], [`map::load_ros_map`] and [`scenario::load_scenario`] read the same
//! things from disk):
//!
//! ```
//! use kinoplan::map::{PolygonObstacle, World};
//! use kinoplan::planner::{PlanError, PlanStatus, Planner, PlannerConfig};
//! use kinoplan::problem::{Budget, PlanningProblem};
//! use kinoplan::problem::GoalTolerance;
//! use kinoplan::{Pose2, Robot};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let robot = Robot::from_toml_str(
//!     r#"
//! name = "compact-car"
//! model = "car"
//! footprint_m = [[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]]
//! [car]
//! wheelbase_m = 2.6
//! max_steer_rad = 0.55
//! reverse = true
//! max_speed_mps = 3.0
//! max_reverse_speed_mps = 1.5
//! max_accel_mps2 = 1.0
//! max_decel_mps2 = 2.0
//! max_lateral_accel_mps2 = 1.5
//! "#,
//!     "compact-car.toml",
//! )?;
//! // A 40 m x 30 m lot with one block in the middle.
//! let block = PolygonObstacle::new(
//!     vec![[18.0, 10.0], [22.0, 10.0], [22.0, 20.0], [18.0, 20.0]],
//!     "<doc>",
//!     "block",
//! )?;
//! let world = World::from_polygons([0.0, 0.0, 40.0, 30.0], vec![block])?;
//! let planner = Planner::new(robot, world, PlannerConfig::default())?;
//!
//! let start = Pose2::new(6.0, 15.0, 0.0);
//! let goal = Pose2::new(34.0, 15.0, std::f64::consts::PI);
//! // Search, velocity profile within every actuator limit, then the independent re-check.
//! let problem = PlanningProblem::new(start, goal, GoalTolerance::default());
//! let outcome = planner.solve(&problem, &Budget::default());
//! assert_eq!(outcome.status, PlanStatus::Planned);
//! assert!(outcome.check().is_some_and(|c| c.feasible));
//! let plan = outcome.plan.as_ref().unwrap();
//! assert!(plan.path.length_m() > start.distance_m(&goal));
//! assert!(outcome.trajectory().is_some_and(|t| t.duration_s > 0.0));
//!
//! // A goal inside the block is rejected with the exact reason and its DESIGN §7 label
//! // (`Planner::plan` is the search alone).
//! let inside = PlanningProblem::new(start, Pose2::new(20.0, 15.0, 0.0), GoalTolerance::default());
//! assert_eq!(planner.solve(&inside, &Budget::default()).status, PlanStatus::Rejected);
//! let err = planner
//!     .plan(start, Pose2::new(20.0, 15.0, 0.0), GoalTolerance::default(), &Budget::default())
//!     .unwrap_err();
//! assert!(matches!(err, PlanError::GoalInvalid { .. }));
//! assert_eq!(err.label(), "state_error");
//! # Ok(())
//! # }
//! ```
//!
//! Conventions (DESIGN §3): SI units everywhere (metres, radians, seconds), and every field
//! with a unit carries it as a suffix (`_m`, `_rad`, `_s`, `_mps`, ...). World frame: x east,
//! y north, heading counter-clockwise from +x in (-pi, pi]. Robot base frame: x forward,
//! y left.

#[cfg(feature = "capi")]
pub mod capi;
pub mod check;
pub mod collision;
pub mod curves;
pub mod evidence;
pub mod failure;
pub mod geom;
pub mod lattice;
pub mod map;
pub mod motion;
pub mod panel;
pub mod path;
pub mod planner;
pub mod problem;
pub mod profile;
pub mod render;
pub mod robot;
pub mod ros;
pub mod scenario;
pub mod search;
pub mod text;

pub use geom::Pose2;
pub use robot::{Car, DiffDrive, Footprint, Platform, Robot};

//! kinoplan: a feasibility-checking path planner for planar mobile robots.
//!
//! Modules, bottom layer first (a module uses only the layers above it in this list):
//!
//! - [`geom`]: poses in SE(2), normalised angles, heading bins.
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
pub mod geom;
pub mod lattice;
pub mod map;
pub mod panel;
pub mod path;
pub mod planner;
pub mod profile;
pub mod render;
pub mod robot;
pub mod ros;
pub mod scenario;
pub mod search;
mod text;

pub use geom::Pose2;
pub use robot::{Car, DiffDrive, Footprint, Platform, Robot};

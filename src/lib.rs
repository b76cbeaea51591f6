//! kinoplan: a feasibility-checking path planner for planar mobile robots.
//!
//! Modules, bottom layer first (a module uses only the layers above it in this list):
//!
//! - [`geom`]: poses in SE(2), normalised angles, heading bins.
//! - [`robot`]: platform models (differential drive, car-like bicycle), footprints, limits,
//!   robot files, and exact kinematics ([`robot::kinematics`]).
//! - [`path`]: a path as samples (pose, travelled distance, curvature, motion) and the path
//!   files of DESIGN §4.
//! - [`profile`]: near time-optimal velocity profiles within every platform limit (clarabel).
//!
//! Conventions (DESIGN §3): SI units everywhere (metres, radians, seconds), and every field
//! with a unit carries it as a suffix (`_m`, `_rad`, `_s`, `_mps`, ...). World frame: x east,
//! y north, heading counter-clockwise from +x in (-pi, pi]. Robot base frame: x forward,
//! y left.

pub mod geom;
pub mod path;
pub mod profile;
pub mod robot;

pub use geom::Pose2;
pub use robot::{Car, DiffDrive, Footprint, Platform, Robot};

//! The independent feasibility checker: can this robot drive this path (or trajectory) in this
//! world, and if not, exactly what breaks, where, and by how much.
//!
//! Entry points:
//! - [`check_path`]: poses (optionally time-stamped) + robot + a [`CollisionChecker`] built for
//!   the robot's footprint -> [`FeasibilityReport`].
//! - [`check_path_in_world`]: the same, building the collision checker from a [`World`].
//! - [`check_trajectory`]: a time-parameterised [`Trajectory`] (the velocity profile's
//!   samples: poses, times, speeds and platform commands).
//! - [`check_plan`]: kinoplan's own plan (path + optional trajectory) -> [`PlanCheck`], for the
//!   plan record's `check` field.
//! - [`CheckOptions`] (tolerances with documented defaults), [`PathRequest`] (the requested
//!   start and goal), [`Violation`], [`ViolationKind`], [`Label`], [`Margins`].
//! - [`parse_path_any_json`], [`load_path_any`]: path files of DESIGN §4 plus nav_msgs/Path-like
//!   JSON (see [`input`]).
//!
//! ```
//! use kinoplan::Pose2;
//! use kinoplan::check::{CheckOptions, ViolationKind, check_path_in_world};
//! use kinoplan::map::World;
//! use kinoplan::path::TimedPose;
//! use kinoplan::robot::Robot;
//!
//! let car = Robot::from_toml_str(
//!     r#"name = "car"
//!     model = "car"
//!     footprint_m = [[-0.1, -0.1], [0.4, -0.1], [0.4, 0.1], [-0.1, 0.1]]
//!     [car]
//!     wheelbase_m = 0.3
//!     max_steer_rad = 0.5
//!     reverse = false
//!     max_speed_mps = 1.0
//!     max_accel_mps2 = 1.0
//!     max_decel_mps2 = 1.0
//!     max_lateral_accel_mps2 = 1.0"#,
//!     "<doc>",
//! )
//! .unwrap();
//! let world = World::from_polygons([0.0, 0.0, 10.0, 10.0], Vec::new()).unwrap();
//! let at = |x: f64, theta: f64| TimedPose { pose: Pose2::new(x, 5.0, theta), t_s: None };
//! // Forward 1 m, then the heading turns on the spot: the car would rotate in place.
//! let path = [at(2.0, 0.0), at(2.5, 0.0), at(3.0, 0.0), at(3.0, 0.3)];
//! let report = check_path_in_world(&car, &world, &path, None, &CheckOptions::default()).unwrap();
//! assert!(!report.feasible);
//! let v = report.first().unwrap();
//! assert_eq!((v.kind, v.index), (ViolationKind::RotationInPlaceForbidden, 2));
//! assert_eq!(v.label.name(), "planning_error");
//! ```
//!
//! # What is reconstructed
//! The checker knows nothing of the planner: it rebuilds the motion from the poses alone, with
//! the one reading of a pose pair in the crate, [`crate::motion::read_step`] (which
//! [`crate::path::Path::from_poses`], and so the velocity profile, uses too; [`reading_for`]
//! gives the options for a robot).
//! Between consecutive poses `a` and `b` (`dtheta` = the shortest signed heading change):
//! - positions closer than [`CheckOptions::position_tolerance_m`]: a rotation in place by
//!   `dtheta` (or no motion when `|dtheta| <=` [`CheckOptions::heading_noise_rad`]);
//! - otherwise the constant-curvature arc whose chord points along the *mean* heading
//!   `theta_a + dtheta / 2`: the gear is the sign of the displacement along the mean heading,
//!   the travelled length is `chord * (dtheta/2) / sin(dtheta/2)`, the curvature
//!   `kappa = dtheta / (signed length)` (the sign convention of [`crate::path`]). The
//!   displacement across the mean heading is the *lateral offset*: an exact arc or straight
//!   has none, whatever the step. It is a violation (`lateral_motion`, the nonholonomic
//!   constraint) when larger than `lateral_tolerance_m + |along| tan(angle_tolerance_rad / 2)`,
//!   and a `pose_jump` instead when the step is also longer than [`CheckOptions::max_step_m`].
//!   A coarse step along a consistent straight or arc is therefore never a jump.
//!
//! Ambiguity: from two poses alone, an arc turning by `dtheta` in one gear and the rest of the
//! same circle (turning by `dtheta -+ 2 pi`) in the other gear are both possible, with the
//! same curvature. The short reading (`|dtheta| <= pi`) is used, except on a forward-only
//! robot when it drives in reverse and either turns by more than 90 degrees or lies on a
//! circle of radius at most [`LOOP_RADIUS_FACTOR`] `R_min`: then the forward long reading is
//! used. So a Dubins arc of any turn sampled in one step is read forward, while a reverse
//! stretch of a forward-only car (nearly straight: a huge circle) stays `reverse_forbidden`.
//! (Reeds-Shepp arcs turn by at most pi, so the short reading is right for them.)
//!
//! Each motion is checked against the platform (curvature `<= tan(delta_max)/L` within
//! [`CheckOptions::curvature_tolerance`], no rotation in place for a car, no reverse where the
//! robot file forbids it) and swept through the world by the checker's own collision method
//! (below): collisions, leaving the map and unknown space are found between samples too, and
//! reported with the deepest penetration found on that motion. The optional [`PathRequest`]
//! adds `start_mismatch` / `goal_mismatch`.
//!
//! # Collision verdict
//! The checker does not ask the planner's swept check ([`CollisionChecker::check_motion`]).
//! It decides every pose and motion by a second method that shares nothing with it but the
//! loaded map: the map's blocked cells as sorted runs per grid row, the polygon obstacles and
//! the bounds, tested with the checker's own planar geometry (the footprint's slice of each
//! grid row against the row's runs; the convex hull of a convex footprint part at both ends of
//! a straight, which is exactly what it sweeps; for arcs and rotations the hull grown by the
//! largest sagitta of a footprint point's circle, refined by bisection). Guarantees, with the
//! collision tolerance `tol` ([`crate::collision::CollisionOptions::tolerance_m`], 1 mm by
//! default):
//! - a reported collision is a pose at which the footprint truly overlaps an obstacle (by more
//!   than 1e-9 m), leaves the bounds or enters forbidden unknown space;
//! - a motion reported free has no pose with a footprint point deeper than `tol / 2` inside an
//!   obstacle or outside the bounds.
//!
//! The planner's own swept check never lets the footprint touch an obstacle (it keeps `tol`
//! at every pose it evaluates), so a correct plan always passes this check, and a plan it
//! rejects points at a real overlap. [`Margins::min_clearance_m`] is the path's smallest
//! clearance within 1 mm, from exact distances (the collision module's) refined by branch and
//! bound. [`check_motion_independent`] and [`check_pose_independent`] expose the verdict for
//! one motion or pose.
//!
//! # Timing (when every pose has a time stamp)
//! From poses and times only, with bounds that never reject a feasible motion: the mean speed
//! over an interval (`length / dt`) must be within the speed limit (forward or reverse); for a
//! differential drive the mean wheel speeds `|v (1 -+ kappa L/2)| / r` (and `|omega| L/(2r)`
//! through rotations) within the wheel limit, and the optional body limits (yaw rate, lateral
//! acceleration `|kappa| v^2`); for a car the lateral acceleration `|kappa| v^2`. Accelerations:
//! if a speed (or wheel speed) has slopes in `[-D, A]`, the means `m1`, `m2` over two adjacent
//! intervals satisfy `-D <= (m2 - m1) / ((dt1 + dt2) / 2) <= A` (a Lipschitz bound), and an
//! interval that starts or ends at rest needs at least `2 |m| / dt`. Rest points are the ends
//! of the path ([`CheckOptions::rest_at_ends`]), gear changes, the pivots of rotations in
//! place, and motionless intervals. Wheel accelerations are compared across two intervals of
//! equal curvature only (a curvature jump at speed is a jump of the wheel-speed ratio, which
//! this reconstruction cannot time). Car steering rate: the steering `atan(L kappa)` of a
//! translation is reached at its first sample and changes linearly to the steering of the next
//! translation by the first sample of that one (the convention of [`crate::profile`]).
//!
//! # Labels (DESIGN §7)
//! Geometric and kinematic faults of the path (`collision`, `out_of_map`, `unknown_space`,
//! `curvature_exceeded`, `rotation_in_place_forbidden`, `reverse_forbidden`,
//! `lateral_motion`, `pose_jump`, `start_mismatch`, `goal_mismatch`) are `planning_error`:
//! the path does not solve the problem for this robot. Faults of the timing and the commands
//! (`time_not_increasing`, `speed_exceeded`, `accel_exceeded`, `wheel_speed_exceeded`,
//! `wheel_accel_exceeded`, `yaw_rate_exceeded`, `steer_rate_exceeded`,
//! `lateral_accel_exceeded`, `command_mismatch`) are `control_error`. When kinoplan re-checks
//! its own plan ([`CheckOptions::own_plan`]), every violation is `evaluation_error`: the final
//! check disagrees with the planner, which is a bug, reported and never hidden.

mod clearance;
mod collide;
mod commands;
mod context;
mod geometry;
pub mod input;
mod report;
mod timing;

use serde::Serialize;

use crate::collision::{CollisionChecker, CollisionError, CollisionOptions};
use crate::geom::Pose2;
use crate::map::World;
use crate::motion::Primitive;
use crate::motion::ReadingOptions;
use crate::path::{Motion, TimedPose};
use crate::problem::GoalTolerance;
use crate::profile::Trajectory;
use crate::robot::Robot;
use collide::{Body, Scene, SweepVerdict};
use context::{Context, kind_of, sweep_motion};

pub use crate::failure::Label;
pub use input::{load_path_any, parse_path_any_json, parse_path_nav_msgs};
pub use report::{CheckStats, FeasibilityReport, Margins, REPORT_SCHEMA, Violation, ViolationKind};

/// Tolerances and switches of the checker, with documented defaults (sized so that any path
/// sampled from an exact curve passes at any step, while a 1 cm sideways jump on steps up to
/// about 3 m, or a 5 % curvature excess, fails).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct CheckOptions {
    /// Lateral offset allowed on every step, metres. Default 0.002 (2 mm).
    pub lateral_tolerance_m: f64,
    /// Heading disagreement allowed between the chord and the mean heading, radians (adds
    /// `|along| tan(angle/2)` to the lateral allowance of long steps). Default 0.005.
    pub angle_tolerance_rad: f64,
    /// Relative curvature excess allowed over `tan(delta_max)/L`. Default 0.01 (1 %).
    pub curvature_tolerance: f64,
    /// Headings closer than this are equal: smaller rotations are no rotation, and the
    /// curvature check allows this much heading noise per step, radians. Default 1e-5 (poses
    /// written with 5 or more decimals, float32 quaternions); raise it for coarser files.
    pub heading_noise_rad: f64,
    /// Positions closer than this are the same point (a rotation in place), metres.
    /// Default 1e-6.
    pub position_tolerance_m: f64,
    /// An inconsistent step longer than this is a `pose_jump` (shorter: `lateral_motion`),
    /// metres. Default 0.5.
    pub max_step_m: f64,
    /// Relative tolerance on every actuator limit checked from time stamps and commands.
    /// Default 1e-6.
    pub limit_tolerance: f64,
    /// Relative tolerance of the agreement between commands and the path's motion
    /// (`command_mismatch`). Default 0.01.
    pub command_tolerance: f64,
    /// Whether a timed path starts and ends at rest (the ends are then rest points of the
    /// acceleration checks). Default true.
    pub rest_at_ends: bool,
    /// The path is kinoplan's own plan being re-verified: every violation is labelled
    /// `evaluation_error`. Default false.
    pub own_plan: bool,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            lateral_tolerance_m: 0.002,
            angle_tolerance_rad: 0.005,
            curvature_tolerance: 0.01,
            heading_noise_rad: crate::motion::DEFAULT_HEADING_NOISE_RAD,
            position_tolerance_m: crate::motion::DEFAULT_POSITION_TOLERANCE_M,
            max_step_m: 0.5,
            limit_tolerance: 1e-6,
            command_tolerance: 0.01,
            rest_at_ends: true,
            own_plan: false,
        }
    }
}

impl CheckOptions {
    /// Checks every option; the error names the option and value.
    pub fn validate(&self) -> Result<(), CheckError> {
        for (field, v) in [
            ("lateral_tolerance_m", self.lateral_tolerance_m),
            ("angle_tolerance_rad", self.angle_tolerance_rad),
            ("curvature_tolerance", self.curvature_tolerance),
            ("heading_noise_rad", self.heading_noise_rad),
            ("position_tolerance_m", self.position_tolerance_m),
            ("limit_tolerance", self.limit_tolerance),
            ("command_tolerance", self.command_tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(CheckError::InvalidOption {
                    field,
                    value: v,
                    reason: "must be a finite number >= 0",
                });
            }
        }
        if !(self.max_step_m.is_finite() && self.max_step_m > 0.0) {
            return Err(CheckError::InvalidOption {
                field: "max_step_m",
                value: self.max_step_m,
                reason: "must be a finite positive number of metres",
            });
        }
        if self.angle_tolerance_rad >= 1.0 {
            return Err(CheckError::InvalidOption {
                field: "angle_tolerance_rad",
                value: self.angle_tolerance_rad,
                reason: "must be below 1 rad",
            });
        }
        Ok(())
    }
}

/// The requested start and goal, with the tolerance both are held to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathRequest {
    /// The requested start pose.
    pub start: Pose2,
    /// The requested goal pose.
    pub goal: Pose2,
    /// How far the first / last pose may be from them.
    pub tolerance: GoalTolerance,
}

/// Why a check could not run (bad input, not an infeasible path).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckError {
    /// The path has no poses.
    #[error("the path has no poses")]
    Empty,
    /// A pose or time stamp is not finite.
    #[error("pose {index}: `{field}` = {value} is not a finite number")]
    NotFinite {
        /// 0-based pose index.
        index: usize,
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// Some poses have time stamps and others do not.
    #[error(
        "pose {index} has no time stamp but pose {timed_index} has one: give t_s on every pose or on none"
    )]
    PartialTimestamps {
        /// A pose without a stamp.
        index: usize,
        /// A pose with one.
        timed_index: usize,
    },
    /// An option is out of range.
    #[error("check option `{field}` = {value}: {reason}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The request's tolerance is out of range.
    #[error("request tolerance `{field}` = {value}: must be a finite number >= 0")]
    InvalidTolerance {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The collision checker could not be built.
    #[error("cannot build the collision checker: {0}")]
    Collision(#[from] CollisionError),
}

/// forward-only robot the forward gear with loops up to [`LOOP_RADIUS_FACTOR`] `R_min`. Pass
/// them to [`crate::path::Path::from_poses_with`] to profile a path as the checker reads it.
pub fn reading_for(robot: &Robot, options: &CheckOptions) -> ReadingOptions {
    let forward_only = !robot.platform.allows_reverse();
    ReadingOptions {
        position_tolerance_m: options.position_tolerance_m,
        heading_noise_rad: options.heading_noise_rad,
        gear: forward_only.then_some(Motion::Forward),
        loop_radius_m: if forward_only {
            LOOP_RADIUS_FACTOR * robot.min_turn_radius_m()
        } else {
            0.0
        },
    }
}

/// A forward-only robot's backward-looking step is read as a forward arc around the rest of
/// the circle when that circle's radius is at most this many `R_min` (see the module docs).
pub const LOOP_RADIUS_FACTOR: f64 = 10.0;

/// The accuracy of [`Margins::min_clearance_m`], metres.
pub const CLEARANCE_ACCURACY_M: f64 = 1e-3;

pub(super) fn validate_input(poses: &[TimedPose]) -> Result<bool, CheckError> {
    if poses.is_empty() {
        return Err(CheckError::Empty);
    }
    let mut timed_index = None;
    let mut untimed_index = None;
    for (i, p) in poses.iter().enumerate() {
        for (field, v) in [
            ("x_m", p.pose.x),
            ("y_m", p.pose.y),
            ("theta_rad", p.pose.theta),
        ] {
            if !v.is_finite() {
                return Err(CheckError::NotFinite {
                    index: i,
                    field,
                    value: v,
                });
            }
        }
        match p.t_s {
            Some(t) if !t.is_finite() => {
                return Err(CheckError::NotFinite {
                    index: i,
                    field: "t_s",
                    value: t,
                });
            }
            Some(_) => {
                timed_index.get_or_insert(i);
            }
            None => {
                untimed_index.get_or_insert(i);
            }
        }
    }
    match (timed_index, untimed_index) {
        (Some(t), Some(u)) => Err(CheckError::PartialTimestamps {
            index: u,
            timed_index: t,
        }),
        (Some(_), None) => Ok(true),
        _ => Ok(false),
    }
}

/// Checks `poses` (optionally time-stamped) for `robot` in the world of `checker` (which must
/// have been built for `robot.footprint`); `request` adds the start and goal checks. See the
/// module docs for what is checked and how. Errors only on malformed input.
pub fn check_path(
    robot: &Robot,
    checker: &CollisionChecker,
    poses: &[TimedPose],
    request: Option<&PathRequest>,
    options: &CheckOptions,
) -> Result<FeasibilityReport, CheckError> {
    let mut ctx = Context::new(robot, checker, poses, request, options)?;
    ctx.geometry();
    if ctx.timed {
        ctx.timing();
    }
    Ok(ctx.finish())
}

/// The checker's own collision verdict on one motion (see the [module docs](self#collision-verdict)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IndependentVerdict {
    /// No pose of the motion has a footprint point deeper than half the tolerance inside an
    /// obstacle or outside the bounds.
    Free,
    /// The footprint truly overlaps an obstacle (or leaves the bounds, or enters unknown space)
    /// at `pose`, reached at the signed parameter `at` (length in m, angle in rad).
    Collides {
        /// Signed parameter of the overlapping pose found first.
        at: f64,
        /// That pose.
        pose: Pose2,
        /// `collision`, `out_of_map` or `unknown_space`.
        kind: ViolationKind,
    },
}

/// Decides one motion `primitive` from `start` for `footprint` in the world of `checker` by the
/// checker's own method (not [`CollisionChecker::check_motion`]: that is the planner's), with
/// the bisection tolerance `tolerance_m`. For cross-checks of the two methods; [`check_path`]
/// uses the same verdict on every reconstructed motion.
pub fn check_motion_independent(
    checker: &CollisionChecker,
    footprint: &crate::Footprint,
    start: &Pose2,
    primitive: &Primitive,
    tolerance_m: f64,
) -> IndependentVerdict {
    let scene = Scene::new(checker.world(), checker.row_runs());
    match scene.sweep(
        &Body::new(footprint),
        [start.x, start.y, start.theta],
        sweep_motion(primitive),
        tolerance_m,
    ) {
        SweepVerdict::Free => IndependentVerdict::Free,
        SweepVerdict::Hit { at, pose, contact } => IndependentVerdict::Collides {
            at,
            pose: Pose2::new(pose[0], pose[1], pose[2]).normalized(),
            kind: kind_of(contact),
        },
    }
}

/// The checker's own verdict on one pose: `None` when free, else `collision`, `out_of_map` or
/// `unknown_space`. Overlaps thinner than 1e-9 m count as touching, which is free.
pub fn check_pose_independent(
    checker: &CollisionChecker,
    footprint: &crate::Footprint,
    pose: &Pose2,
) -> Option<ViolationKind> {
    Scene::new(checker.world(), checker.row_runs())
        .pose_contact(&Body::new(footprint), pose.x, pose.y, pose.theta)
        .map(kind_of)
}

/// [`check_path`] with a collision checker built from `world` (default collision options).
/// Building one costs a distance field of the map: reuse a checker when checking many paths.
pub fn check_path_in_world(
    robot: &Robot,
    world: &World,
    poses: &[TimedPose],
    request: Option<&PathRequest>,
    options: &CheckOptions,
) -> Result<FeasibilityReport, CheckError> {
    let checker = CollisionChecker::new(world, &robot.footprint, CollisionOptions::default())?;
    check_path(robot, &checker, poses, request, options)
}

/// Checks a time-parameterised trajectory: its poses and times as in [`check_path`], and its
/// samples' speeds and platform commands: `|v|` within the speed limit, wheel speeds within
/// `max_wheel_speed_radps`, steering within `max_steer_rad`, the reported steering rate within
/// `max_steer_rate_radps`, and the commands producing the path's motion (`command_mismatch`:
/// for a differential drive the twist of the wheel commands must be `(v, kappa v)` with the
/// curvature of an adjacent motion, or the rotation's sign; for a car `tan(steer)/L` must be
/// the curvature of an adjacent motion; and the mean of two consecutive speeds must carry the
/// robot the reconstructed length in the time step).
pub fn check_trajectory(
    robot: &Robot,
    checker: &CollisionChecker,
    trajectory: &Trajectory,
    request: Option<&PathRequest>,
    options: &CheckOptions,
) -> Result<FeasibilityReport, CheckError> {
    for (index, smp) in trajectory.samples.iter().enumerate() {
        for (field, v) in [
            ("v_mps", Some(smp.v_mps)),
            ("omega_radps", Some(smp.omega_radps)),
            ("wheel_left_radps", smp.wheel_left_radps),
            ("wheel_right_radps", smp.wheel_right_radps),
            ("steer_rad", smp.steer_rad),
            ("steer_rate_radps", smp.steer_rate_radps),
        ] {
            if let Some(value) = v
                && !value.is_finite()
            {
                return Err(CheckError::NotFinite {
                    index,
                    field,
                    value,
                });
            }
        }
    }
    let poses: Vec<TimedPose> = trajectory
        .samples
        .iter()
        .map(|s| TimedPose {
            pose: s.pose,
            t_s: Some(s.t_s),
        })
        .collect();
    let mut ctx = Context::new(robot, checker, &poses, request, options)?;
    ctx.geometry();
    ctx.timing();
    ctx.commands(trajectory);
    Ok(ctx.finish())
}

/// The final check of one of kinoplan's own plans, as the plan record carries it: the report
/// on the plan's path and, when the profile produced one, the report on its trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PlanCheck {
    /// True when both reports are feasible.
    pub feasible: bool,
    /// The report on the path samples (untimed).
    pub path: FeasibilityReport,
    /// The report on the trajectory (poses, times, speeds, commands), when there is one.
    pub trajectory: Option<FeasibilityReport>,
}

/// Re-verifies one of kinoplan's own plans: [`check_path`] on the samples of `path` and, when
/// given, [`check_trajectory`] on `trajectory`, both with [`CheckOptions::own_plan`] set (every
/// violation is an `evaluation_error`). `options.own_plan` is overridden.
pub fn check_plan(
    robot: &Robot,
    checker: &CollisionChecker,
    path: &crate::path::Path,
    trajectory: Option<&Trajectory>,
    request: Option<&PathRequest>,
    options: &CheckOptions,
) -> Result<PlanCheck, CheckError> {
    let o = CheckOptions {
        own_plan: true,
        ..*options
    };
    let poses: Vec<TimedPose> = path
        .samples
        .iter()
        .map(|s| TimedPose {
            pose: s.pose,
            t_s: None,
        })
        .collect();
    let path_report = check_path(robot, checker, &poses, request, &o)?;
    let trajectory_report = match trajectory {
        Some(t) => Some(check_trajectory(robot, checker, t, request, &o)?),
        None => None,
    };
    Ok(PlanCheck {
        feasible: path_report.feasible && trajectory_report.as_ref().is_none_or(|r| r.feasible),
        path: path_report,
        trajectory: trajectory_report,
    })
}

#[cfg(test)]
mod tests;

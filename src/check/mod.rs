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
//! the one reading of a pose pair in the crate, [`crate::path::read_step`] (which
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

mod collide;
pub mod input;

use serde::Serialize;

use crate::collision::{CollisionChecker, CollisionError, CollisionOptions, Primitive};
use crate::geom::{Pose2, angle_diff};
use crate::map::World;
use crate::path::{Motion, ReadingOptions, StepReading as Step, TimedPose, read_step};
use crate::profile::Trajectory;
use crate::robot::{Platform, Robot};
use crate::scenario::GoalTolerance;
use collide::{Body, Contact, Motion as SweepMotion, MotionShape, Scene, SweepVerdict};

pub use input::{load_path_any, parse_path_any_json, parse_path_nav_msgs};

/// The schema name of a serialised [`FeasibilityReport`].
pub const REPORT_SCHEMA: &str = "kinoplan/check/v1";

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
            heading_noise_rad: crate::path::DEFAULT_HEADING_NOISE_RAD,
            position_tolerance_m: crate::path::DEFAULT_POSITION_TOLERANCE_M,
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

/// The failure label of DESIGN §7 that a violation carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    /// The path does not solve the problem for this robot.
    PlanningError,
    /// The timing or the commands break an actuator limit.
    ControlError,
    /// kinoplan's own plan fails its final check (a bug).
    EvaluationError,
}

impl Label {
    /// The label as written in reports.
    pub fn name(self) -> &'static str {
        match self {
            Label::PlanningError => "planning_error",
            Label::ControlError => "control_error",
            Label::EvaluationError => "evaluation_error",
        }
    }
}

/// What breaks (DESIGN §7 kinds, plus `wheel_accel_exceeded`, `yaw_rate_exceeded` and
/// `command_mismatch`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// The first pose is not the requested start.
    StartMismatch,
    /// Motion not along the heading (the nonholonomic constraint).
    LateralMotion,
    /// An inconsistent step longer than the maximum step.
    PoseJump,
    /// A car rotates in place.
    RotationInPlaceForbidden,
    /// Reverse driving on a robot that may not reverse.
    ReverseForbidden,
    /// Curvature above `tan(delta_max) / L`, or a steering command beyond `delta_max`.
    CurvatureExceeded,
    /// The footprint overlaps an obstacle.
    Collision,
    /// The footprint leaves the map.
    OutOfMap,
    /// The footprint enters unknown space (not allowed).
    UnknownSpace,
    /// Time stamps not increasing while the robot moves.
    TimeNotIncreasing,
    /// Speed above the forward or reverse limit.
    SpeedExceeded,
    /// Acceleration or deceleration of the speed above its limit.
    AccelExceeded,
    /// A wheel speed above `max_wheel_speed_radps`.
    WheelSpeedExceeded,
    /// A wheel acceleration above `max_wheel_accel_radps2`.
    WheelAccelExceeded,
    /// Yaw rate above the body limit `max_yaw_rate_radps`.
    YawRateExceeded,
    /// Steering rate above `max_steer_rate_radps`.
    SteerRateExceeded,
    /// Lateral acceleration above `max_lateral_accel_mps2`.
    LateralAccelExceeded,
    /// The commands (wheel speeds, steering, speed) do not produce the path's motion.
    CommandMismatch,
    /// The last pose is not the requested goal.
    GoalMismatch,
}

impl ViolationKind {
    /// The kind as written in reports.
    pub fn name(self) -> &'static str {
        match self {
            ViolationKind::StartMismatch => "start_mismatch",
            ViolationKind::LateralMotion => "lateral_motion",
            ViolationKind::PoseJump => "pose_jump",
            ViolationKind::RotationInPlaceForbidden => "rotation_in_place_forbidden",
            ViolationKind::ReverseForbidden => "reverse_forbidden",
            ViolationKind::CurvatureExceeded => "curvature_exceeded",
            ViolationKind::Collision => "collision",
            ViolationKind::OutOfMap => "out_of_map",
            ViolationKind::UnknownSpace => "unknown_space",
            ViolationKind::TimeNotIncreasing => "time_not_increasing",
            ViolationKind::SpeedExceeded => "speed_exceeded",
            ViolationKind::AccelExceeded => "accel_exceeded",
            ViolationKind::WheelSpeedExceeded => "wheel_speed_exceeded",
            ViolationKind::WheelAccelExceeded => "wheel_accel_exceeded",
            ViolationKind::YawRateExceeded => "yaw_rate_exceeded",
            ViolationKind::SteerRateExceeded => "steer_rate_exceeded",
            ViolationKind::LateralAccelExceeded => "lateral_accel_exceeded",
            ViolationKind::CommandMismatch => "command_mismatch",
            ViolationKind::GoalMismatch => "goal_mismatch",
        }
    }

    /// The label of an external path's violation (see the module docs).
    pub fn label(self) -> Label {
        use ViolationKind::*;
        match self {
            StartMismatch
            | LateralMotion
            | PoseJump
            | RotationInPlaceForbidden
            | ReverseForbidden
            | CurvatureExceeded
            | Collision
            | OutOfMap
            | UnknownSpace
            | GoalMismatch => Label::PlanningError,
            TimeNotIncreasing | SpeedExceeded | AccelExceeded | WheelSpeedExceeded
            | WheelAccelExceeded | YawRateExceeded | SteerRateExceeded | LateralAccelExceeded
            | CommandMismatch => Label::ControlError,
        }
    }
}

impl std::fmt::Display for ViolationKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One violation, or a run of similar consecutive ones (`count > 1`).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Violation {
    /// What breaks.
    pub kind: ViolationKind,
    /// The DESIGN §7 label.
    pub label: Label,
    /// The first pose index where it breaks (for a motion: the index of the pose it leaves).
    pub index: usize,
    /// Distance travelled at the place it breaks, metres (inside the motion for swept hits).
    pub s_m: f64,
    /// The worst value in the run, in `unit` (for collisions the signed clearance: negative =
    /// penetration depth; for `time_not_increasing` the time step).
    pub value: f64,
    /// The limit it is compared with, in `unit`.
    pub limit: f64,
    /// The unit of `value` and `limit`.
    pub unit: &'static str,
    /// How many consecutive motions or samples break this way.
    pub count: usize,
    /// The last pose index of the run.
    pub end_index: usize,
    /// The index where `value` was reached.
    pub worst_index: usize,
    /// The pose where it breaks (for swept hits: the first contact found).
    pub pose: Option<Pose2>,
    /// One sentence with the values.
    pub message: String,
}

/// How far the path stays from its limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default, schemars::JsonSchema)]
pub struct Margins {
    /// The smallest clearance of the footprint over the whole path, metres (negative when
    /// colliding: minus the deepest penetration found), within 1 mm of the true minimum over
    /// the continuous motions: exact clearances at the poses and at points between them,
    /// refined where the clearance's Lipschitz bound could hide a smaller value. (Computed
    /// with the collision module's exact distance; the collision verdict itself is the
    /// checker's own, see the module docs.)
    pub min_clearance_m: Option<f64>,
    /// The smallest `kappa_max - |kappa|` over translations, 1/m (cars only).
    pub curvature_margin_per_m: Option<f64>,
    /// The smallest `limit - |v|` over all speeds checked, m/s (timed paths only).
    pub speed_margin_mps: Option<f64>,
    /// The largest `|v| / limit` over all speeds checked (timed paths only).
    pub max_speed_fraction: Option<f64>,
    /// The smallest `w_max - |w|` over the wheel speeds checked, rad/s (timed diff-drive).
    pub wheel_speed_margin_radps: Option<f64>,
}

/// Counters of the work done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default, schemars::JsonSchema)]
pub struct CheckStats {
    /// Motions reconstructed.
    pub motions: usize,
    /// Swept collision checks.
    pub swept_checks: usize,
    /// Exact pose checks.
    pub pose_checks: usize,
    /// Exact clearance evaluations for [`Margins::min_clearance_m`].
    pub clearance_evaluations: usize,
}

/// The verdict on a path or trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FeasibilityReport {
    /// Schema name, [`REPORT_SCHEMA`].
    pub schema: &'static str,
    /// True when there is no violation.
    pub feasible: bool,
    /// The robot's name.
    pub robot: String,
    /// `"diff-drive"` or `"car"`.
    pub model: &'static str,
    /// Number of poses checked.
    pub poses: usize,
    /// Whether time stamps were checked.
    pub timed: bool,
    /// Distance travelled by the reference point, metres.
    pub length_m: f64,
    /// Duration (last stamp minus first), seconds, when timed.
    pub duration_s: Option<f64>,
    /// Number of gear changes.
    pub cusps: usize,
    /// Every violation (runs grouped), in path order.
    pub violations: Vec<Violation>,
    /// Margins to the limits.
    pub margins: Margins,
    /// Counters.
    pub stats: CheckStats,
    /// The options used.
    pub options: CheckOptions,
}

impl FeasibilityReport {
    /// The first violation, if any.
    pub fn first(&self) -> Option<&Violation> {
        self.violations.first()
    }

    /// True when some violation has this kind.
    pub fn has(&self, kind: ViolationKind) -> bool {
        self.violations.iter().any(|v| v.kind == kind)
    }

    /// A human-readable summary, one line per violation.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "{} ({}): {} poses, {:.3} m{}: {}\n",
            self.robot,
            self.model,
            self.poses,
            self.length_m,
            self.duration_s
                .map(|d| format!(", {d:.3} s"))
                .unwrap_or_default(),
            if self.feasible {
                "feasible"
            } else {
                "INFEASIBLE"
            }
        );
        for v in &self.violations {
            s.push_str(&format!(
                "  {} {} at pose {} (s = {:.3} m){}: {}\n",
                v.label.name(),
                v.kind,
                v.index,
                v.s_m,
                if v.count > 1 {
                    format!(", {} in a row to pose {}", v.count, v.end_index)
                } else {
                    String::new()
                },
                v.message
            ));
        }
        let m = &self.margins;
        let opt = |x: Option<f64>, unit: &str| {
            x.map(|v| format!("{v:.4} {unit}"))
                .unwrap_or_else(|| "-".to_string())
        };
        s.push_str(&format!(
            "  margins: clearance {}, curvature {}, speed {}\n",
            opt(m.min_clearance_m, "m"),
            opt(m.curvature_margin_per_m, "1/m"),
            opt(m.speed_margin_mps, "m/s"),
        ));
        s
    }
}

/// The checker's primitive for a reconstructed motion.
fn primitive_of(step: &Step) -> Option<Primitive> {
    match *step {
        Step::Still => None,
        Step::Rotate { angle_rad } => Some(Primitive::Rotate { angle_rad }),
        Step::Drive {
            sigma,
            length_m,
            kappa_per_m,
            ..
        } => Some(if kappa_per_m == 0.0 {
            Primitive::Straight {
                length_m: sigma * length_m,
            }
        } else {
            Primitive::Arc {
                curvature_per_m: kappa_per_m,
                length_m: sigma * length_m,
            }
        }),
    }
}

/// The reading options the checker uses for `robot`: the tolerances of `options`, and for a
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

#[cfg(test)]
/// Reconstructs the motion from `a` to `b` with the one reading of [`crate::path::read_step`];
/// `hint` is the gear the robot must keep, if any (see [`LOOP_RADIUS_FACTOR`]).
fn reconstruct(
    a: &Pose2,
    b: &Pose2,
    hint: Option<Motion>,
    loop_radius_m: f64,
    o: &CheckOptions,
) -> Step {
    read_step(
        a,
        b,
        &ReadingOptions {
            position_tolerance_m: o.position_tolerance_m,
            heading_noise_rad: o.heading_noise_rad,
            gear: hint,
            loop_radius_m,
        },
    )
}

/// A forward-only robot's backward-looking step is read as a forward arc around the rest of
/// the circle when that circle's radius is at most this many `R_min` (see the module docs).
pub const LOOP_RADIUS_FACTOR: f64 = 10.0;

/// A raw violation before grouping.
#[derive(Debug, Clone)]
struct Raw {
    kind: ViolationKind,
    index: usize,
    s_m: f64,
    value: f64,
    limit: f64,
    unit: &'static str,
    /// How bad, for choosing the worst of a run (larger = worse).
    excess: f64,
    pose: Option<Pose2>,
    message: String,
}

#[derive(Default)]
struct Collector {
    raw: Vec<Raw>,
}

impl Collector {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        kind: ViolationKind,
        index: usize,
        s_m: f64,
        value: f64,
        limit: f64,
        unit: &'static str,
        pose: Option<Pose2>,
        message: String,
    ) {
        let excess = match kind {
            ViolationKind::Collision | ViolationKind::OutOfMap | ViolationKind::UnknownSpace => {
                -value
            }
            ViolationKind::TimeNotIncreasing => -value,
            _ => (value - limit).abs(),
        };
        self.raw.push(Raw {
            kind,
            index,
            s_m,
            value,
            limit,
            unit,
            excess,
            pose,
            message,
        });
    }

    /// Groups runs of the same kind on consecutive (or equal) indices; path order.
    fn finish(mut self, own_plan: bool) -> Vec<Violation> {
        self.raw
            .sort_by(|a, b| a.index.cmp(&b.index).then(a.kind.cmp(&b.kind)));
        let mut out: Vec<Violation> = Vec::new();
        for r in self.raw {
            let open = out
                .iter_mut()
                .rev()
                .find(|v| v.kind == r.kind && v.end_index + 1 >= r.index);
            if let Some(v) = open {
                if r.index > v.end_index {
                    v.count += 1;
                    v.end_index = r.index;
                }
                let worst = match v.kind {
                    ViolationKind::Collision
                    | ViolationKind::OutOfMap
                    | ViolationKind::UnknownSpace
                    | ViolationKind::TimeNotIncreasing => -v.value,
                    _ => (v.value - v.limit).abs(),
                };
                if r.excess > worst {
                    v.value = r.value;
                    v.limit = r.limit;
                    v.worst_index = r.index;
                }
                continue;
            }
            out.push(Violation {
                kind: r.kind,
                label: if own_plan {
                    Label::EvaluationError
                } else {
                    r.kind.label()
                },
                index: r.index,
                s_m: r.s_m,
                value: r.value,
                limit: r.limit,
                unit: r.unit,
                count: 1,
                end_index: r.index,
                worst_index: r.index,
                pose: r.pose,
                message: r.message,
            });
        }
        out.sort_by(|a, b| a.index.cmp(&b.index).then(a.kind.cmp(&b.kind)));
        out
    }
}

fn min_opt(a: Option<f64>, b: f64) -> Option<f64> {
    Some(a.map_or(b, |a| a.min(b)))
}

fn max_opt(a: Option<f64>, b: f64) -> Option<f64> {
    Some(a.map_or(b, |a| a.max(b)))
}

fn kind_of(contact: Contact) -> ViolationKind {
    match contact {
        Contact::Obstacle(_) => ViolationKind::Collision,
        Contact::OutOfMap => ViolationKind::OutOfMap,
        Contact::Unknown => ViolationKind::UnknownSpace,
    }
}

fn cause_text(contact: Contact) -> String {
    match contact {
        Contact::Obstacle(None) => "overlaps an occupied map cell".to_string(),
        Contact::Obstacle(Some(i)) => format!("overlaps polygon obstacle {i}"),
        Contact::OutOfMap => "leaves the map".to_string(),
        Contact::Unknown => "enters unknown space".to_string(),
    }
}

/// The accuracy of [`Margins::min_clearance_m`], metres.
pub const CLEARANCE_ACCURACY_M: f64 = 1e-3;

/// One interval of a motion in the clearance branch and bound, ordered by its lower bound.
#[derive(Debug, Clone, Copy)]
struct Interval {
    lb: f64,
    m: usize,
    u0: f64,
    u1: f64,
    c0: f64,
    c1: f64,
}

impl PartialEq for Interval {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}

impl Eq for Interval {}

impl PartialOrd for Interval {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Interval {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.lb
            .total_cmp(&other.lb)
            .then(self.m.cmp(&other.m))
            .then(self.u0.total_cmp(&other.u0))
    }
}

/// The checker's reading of a collision-module primitive as a motion to sweep.
fn sweep_motion(p: &Primitive) -> SweepMotion {
    match *p {
        Primitive::Straight { length_m } => SweepMotion {
            shape: MotionShape::Straight,
            extent: length_m,
        },
        Primitive::Arc {
            curvature_per_m,
            length_m,
        } => SweepMotion {
            shape: MotionShape::Arc {
                kappa: curvature_per_m,
            },
            extent: length_m,
        },
        Primitive::Rotate { angle_rad } => SweepMotion {
            shape: MotionShape::Rotate,
            extent: angle_rad,
        },
    }
}

fn validate_input(poses: &[TimedPose]) -> Result<bool, CheckError> {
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

struct Context<'a> {
    robot: &'a Robot,
    checker: &'a CollisionChecker,
    /// The world as the checker's own collision verdict sees it.
    scene: Scene<'a>,
    body: Body,
    poses: &'a [TimedPose],
    request: Option<&'a PathRequest>,
    o: &'a CheckOptions,
    timed: bool,
    steps: Vec<Step>,
    /// Distance travelled at each pose.
    s: Vec<f64>,
    out: Collector,
    margins: Margins,
    stats: CheckStats,
}

impl<'a> Context<'a> {
    fn new(
        robot: &'a Robot,
        checker: &'a CollisionChecker,
        poses: &'a [TimedPose],
        request: Option<&'a PathRequest>,
        o: &'a CheckOptions,
    ) -> Result<Self, CheckError> {
        o.validate()?;
        let timed = validate_input(poses)?;
        if let Some(r) = request {
            for (field, v) in [
                ("position_m", r.tolerance.position_m),
                ("heading_rad", r.tolerance.heading_rad),
            ] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(CheckError::InvalidTolerance { field, value: v });
                }
            }
        }
        // Reconstruct every motion.
        let mut steps = Vec::with_capacity(poses.len().saturating_sub(1));
        let mut s = Vec::with_capacity(poses.len());
        s.push(0.0);
        let reading = reading_for(robot, o);
        for w in poses.windows(2) {
            let step = read_step(&w[0].pose, &w[1].pose, &reading);
            let last = s[s.len() - 1];
            s.push(last + step.length_m());
            steps.push(step);
        }
        Ok(Context {
            robot,
            checker,
            scene: Scene::new(checker.world(), checker.row_runs()),
            body: Body::new(&robot.footprint),
            poses,
            request,
            o,
            timed,
            steps,
            s,
            out: Collector::default(),
            margins: Margins::default(),
            stats: CheckStats::default(),
        })
    }

    fn pose(&self, i: usize) -> Pose2 {
        self.poses[i].pose
    }

    fn finish(self) -> FeasibilityReport {
        let violations = self.out.finish(self.o.own_plan);
        let mut gear = None;
        let mut cusps = 0;
        for st in &self.steps {
            if let Step::Drive { sigma, .. } = st {
                if gear.is_some_and(|g| g != *sigma) {
                    cusps += 1;
                }
                gear = Some(*sigma);
            }
        }
        let duration_s = if self.timed {
            match (self.poses.first(), self.poses.last()) {
                (Some(a), Some(b)) => Some(b.t_s.unwrap_or(0.0) - a.t_s.unwrap_or(0.0)),
                _ => None,
            }
        } else {
            None
        };
        FeasibilityReport {
            schema: REPORT_SCHEMA,
            feasible: violations.is_empty(),
            robot: self.robot.name.clone(),
            model: self.robot.platform.model_name(),
            poses: self.poses.len(),
            timed: self.timed,
            length_m: self.s.last().copied().unwrap_or(0.0),
            duration_s,
            cusps,
            violations,
            margins: self.margins,
            stats: CheckStats {
                motions: self.steps.len(),
                ..self.stats
            },
            options: *self.o,
        }
    }

    /// The checker's own verdict on one pose; a violation at `index` when it collides.
    fn check_pose_at(&mut self, index: usize) {
        self.stats.pose_checks += 1;
        let pose = self.pose(index);
        if let Some(contact) = self
            .scene
            .pose_contact(&self.body, pose.x, pose.y, pose.theta)
        {
            let clearance = self.checker.clearance_m(&pose).min(0.0);
            self.margins.min_clearance_m = min_opt(self.margins.min_clearance_m, clearance);
            self.out.push(
                kind_of(contact),
                index,
                self.s[index],
                clearance,
                0.0,
                "m",
                Some(pose),
                format!(
                    "the footprint at pose {index} ({:.3}, {:.3}, {:.4}) {} (clearance {clearance:.4} m)",
                    pose.x,
                    pose.y,
                    pose.theta,
                    cause_text(contact)
                ),
            );
        }
    }

    /// The checker's own swept verdict on motion `i`; a violation when it collides.
    fn sweep(&mut self, i: usize, primitive: &Primitive) {
        self.stats.swept_checks += 1;
        let a = self.pose(i);
        let verdict = self.scene.sweep(
            &self.body,
            [a.x, a.y, a.theta],
            sweep_motion(primitive),
            self.checker.options().tolerance_m,
        );
        if let SweepVerdict::Hit { at, pose, contact } = verdict {
            let pose = Pose2::new(pose[0], pose[1], pose[2]).normalized();
            // The deepest penetration found on the rest of the motion.
            let extent = primitive.signed_extent();
            let mut depth = self.checker.clearance_m(&pose);
            for k in 1..=8 {
                let u = at + (extent - at) * k as f64 / 8.0;
                let p = primitive.pose_at(&a, u).normalized();
                depth = depth.min(self.checker.clearance_m(&p));
            }
            let depth = depth.min(0.0);
            self.margins.min_clearance_m = min_opt(self.margins.min_clearance_m, depth);
            let s_at = match primitive {
                Primitive::Rotate { .. } => self.s[i],
                _ => self.s[i] + at.abs(),
            };
            self.out.push(
                kind_of(contact),
                i,
                s_at,
                depth,
                0.0,
                "m",
                Some(pose),
                format!(
                    "the motion from pose {i} to pose {} {} at ({:.3}, {:.3}, {:.4}), s = {s_at:.3} m (deepest penetration found {:.4} m)",
                    i + 1,
                    cause_text(contact),
                    pose.x,
                    pose.y,
                    pose.theta,
                    -depth
                ),
            );
        }
    }

    /// The path's smallest clearance within [`CLEARANCE_ACCURACY_M`] of the true minimum over
    /// the continuous motions: exact clearances at every pose, then branch and bound over
    /// the motions (the clearance changes at most `V` per unit of a motion's parameter, `V`
    /// the fastest footprint point, so an interval with end clearances `ca`, `cb` and extent
    /// `d` holds nothing below `(ca + cb - V d) / 2`).
    fn clearance_margin(&mut self) {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let n = self.poses.len();
        if n == 0 {
            return;
        }
        let c: Vec<f64> = (0..n)
            .map(|i| self.checker.clearance_m(&self.pose(i)))
            .collect();
        let mut best = c.iter().copied().fold(f64::INFINITY, f64::min);
        let mut heap = BinaryHeap::new();
        let mut motions = Vec::new();
        for (i, step) in self.steps.iter().enumerate() {
            let Some(p) = primitive_of(step) else {
                continue;
            };
            let inconsistent = matches!(step, Step::Drive { lateral_m, along_m, .. }
                if lateral_m.abs() > self.o.lateral_tolerance_m
                    + along_m * (0.5 * self.o.angle_tolerance_rad).tan());
            if inconsistent {
                continue; // not a motion this robot drives: its poses count, nothing between
            }
            let v = self.body.max_speed(sweep_motion(&p).shape);
            let extent = p.signed_extent().abs();
            if !(v.is_finite() && extent.is_finite()) {
                continue;
            }
            let m = motions.len();
            motions.push((i, p, v));
            let lb = 0.5 * (c[i] + c[i + 1] - v * extent);
            heap.push(Reverse(Interval {
                lb,
                m,
                u0: 0.0,
                u1: extent,
                c0: c[i],
                c1: c[i + 1],
            }));
        }
        let mut budget = 20_000usize;
        while let Some(&Reverse(iv)) = heap.peek() {
            // (A NaN bound ends the refinement too.)
            if iv.lb.is_nan() || iv.lb >= best - CLEARANCE_ACCURACY_M || budget == 0 {
                break;
            }
            heap.pop();
            budget -= 1;
            let (i, p, v) = motions[iv.m];
            let sign = p.signed_extent().signum();
            let mid = 0.5 * (iv.u0 + iv.u1);
            let cm = self
                .checker
                .clearance_m(&p.pose_at(&self.pose(i), sign * mid).normalized());
            best = best.min(cm);
            for (u0, u1, c0, c1) in [(iv.u0, mid, iv.c0, cm), (mid, iv.u1, cm, iv.c1)] {
                let lb = 0.5 * (c0 + c1 - v * (u1 - u0));
                if lb < best - CLEARANCE_ACCURACY_M {
                    heap.push(Reverse(Interval {
                        lb,
                        m: iv.m,
                        u0,
                        u1,
                        c0,
                        c1,
                    }));
                }
            }
        }
        // Past the work cap, the unrefined intervals still bound the minimum from below.
        let floor = match heap.peek() {
            Some(Reverse(iv)) if budget == 0 => best.min(iv.lb),
            _ => best,
        };
        self.stats.clearance_evaluations = n + (20_000 - budget);
        self.margins.min_clearance_m = min_opt(self.margins.min_clearance_m, floor);
    }

    fn geometry(&mut self) {
        let n = self.poses.len();
        if let Some(r) = self.request {
            self.endpoint(0, &r.start, ViolationKind::StartMismatch, r.tolerance);
            self.endpoint(n - 1, &r.goal, ViolationKind::GoalMismatch, r.tolerance);
        }
        if n == 1 || self.steps.iter().all(|s| *s == Step::Still) {
            self.check_pose_at(0);
        }
        let o = *self.o;
        let platform = self.robot.platform;
        let kappa_max = platform.max_curvature_per_m();
        for i in 0..self.steps.len() {
            let step = self.steps[i];
            let s_i = self.s[i];
            match step {
                Step::Still => {}
                Step::Rotate { angle_rad } => {
                    if !platform.can_rotate_in_place() {
                        self.out.push(
                            ViolationKind::RotationInPlaceForbidden,
                            i,
                            s_i,
                            angle_rad.abs(),
                            0.0,
                            "rad",
                            Some(self.pose(i)),
                            format!(
                                "poses {i} and {} share a position but the heading turns by {angle_rad:.4} rad: a rotation in place, which a car cannot drive",
                                i + 1
                            ),
                        );
                    }
                    self.sweep(i, &Primitive::Rotate { angle_rad });
                }
                Step::Drive {
                    sigma,
                    length_m,
                    kappa_per_m,
                    dtheta_rad,
                    lateral_m,
                    along_m,
                    chord_m,
                } => {
                    let allowance =
                        o.lateral_tolerance_m + along_m * (0.5 * o.angle_tolerance_rad).tan();
                    let consistent = lateral_m.abs() <= allowance;
                    if !consistent {
                        if chord_m > o.max_step_m {
                            self.out.push(
                                ViolationKind::PoseJump,
                                i,
                                s_i,
                                chord_m,
                                o.max_step_m,
                                "m",
                                Some(self.pose(i + 1)),
                                format!(
                                    "pose {} is {chord_m:.4} m from pose {i} (more than max_step_m {} m) and no straight or arc joins them: lateral offset {:.4} m, allowed {allowance:.4} m",
                                    i + 1,
                                    o.max_step_m,
                                    lateral_m.abs()
                                ),
                            );
                        } else {
                            self.out.push(
                                ViolationKind::LateralMotion,
                                i,
                                s_i,
                                lateral_m.abs(),
                                allowance,
                                "m",
                                Some(self.pose(i + 1)),
                                format!(
                                    "the step from pose {i} to pose {} moves {:.4} m sideways of the mean heading (allowed {allowance:.4} m): motion not along the heading",
                                    i + 1,
                                    lateral_m.abs()
                                ),
                            );
                        }
                    }
                    if sigma < 0.0 && !platform.allows_reverse() {
                        self.out.push(
                            ViolationKind::ReverseForbidden,
                            i,
                            s_i,
                            length_m,
                            0.0,
                            "m",
                            Some(self.pose(i)),
                            format!(
                                "the step from pose {i} to pose {} drives {length_m:.4} m in reverse but the robot file has reverse = false",
                                i + 1
                            ),
                        );
                    }
                    if kappa_max.is_finite() {
                        let k = kappa_per_m.abs();
                        self.margins.curvature_margin_per_m =
                            min_opt(self.margins.curvature_margin_per_m, kappa_max - k);
                        let allowed_turn = kappa_max * (1.0 + o.curvature_tolerance) * length_m
                            + o.heading_noise_rad;
                        if dtheta_rad.abs() > allowed_turn {
                            self.out.push(
                                ViolationKind::CurvatureExceeded,
                                i,
                                s_i,
                                k,
                                kappa_max,
                                "1/m",
                                Some(self.pose(i)),
                                format!(
                                    "the step from pose {i} to pose {} turns with curvature {k:.5} 1/m (radius {:.4} m), above the limit {kappa_max:.5} 1/m (R_min {:.4} m)",
                                    i + 1,
                                    1.0 / k,
                                    1.0 / kappa_max
                                ),
                            );
                        }
                    }
                    if consistent || chord_m <= o.max_step_m {
                        if let Some(p) = primitive_of(&step) {
                            self.sweep(i, &p);
                        }
                        if !consistent {
                            self.check_pose_at(i + 1);
                        }
                    } else {
                        self.check_pose_at(i);
                        self.check_pose_at(i + 1);
                    }
                }
            }
        }
        self.clearance_margin();
    }

    fn endpoint(&mut self, index: usize, want: &Pose2, kind: ViolationKind, tol: GoalTolerance) {
        let p = self.pose(index);
        let dp = p.distance_m(want);
        let dh = angle_diff(p.theta, want.theta).abs();
        let what = if kind == ViolationKind::StartMismatch {
            "start"
        } else {
            "goal"
        };
        let (value, limit, unit) = if dp > tol.position_m {
            (dp, tol.position_m, "m")
        } else if dh > tol.heading_rad {
            (dh, tol.heading_rad, "rad")
        } else {
            return;
        };
        self.out.push(
            kind,
            index,
            self.s[index],
            value,
            limit,
            unit,
            Some(p),
            format!(
                "pose {index} ({:.4}, {:.4}, {:.4}) is {dp:.4} m and {dh:.4} rad from the requested {what} ({:.4}, {:.4}, {:.4}); tolerance {} m, {} rad",
                p.x, p.y, p.theta, want.x, want.y, want.theta, tol.position_m, tol.heading_rad
            ),
        );
    }

    fn t(&self, i: usize) -> f64 {
        self.poses[i].t_s.unwrap_or(0.0)
    }

    /// Checks the speed `value` (>= 0) against `limit` at motion `i`.
    #[allow(clippy::too_many_arguments)]
    fn limit_check(
        &mut self,
        kind: ViolationKind,
        i: usize,
        value: f64,
        limit: f64,
        unit: &'static str,
        key: &str,
        what: &str,
    ) {
        if value > limit * (1.0 + self.o.limit_tolerance) + 1e-12 {
            self.out.push(
                kind,
                i,
                self.s[i],
                value,
                limit,
                unit,
                Some(self.pose(i)),
                format!(
                    "{what} between poses {i} and {} is {value:.5} {unit}, above {key} {limit} {unit}",
                    i + 1
                ),
            );
        }
    }

    fn timing(&mut self) {
        let n = self.steps.len();
        let platform = self.robot.platform;
        let o = *self.o;
        // Mean speeds (signed) and the time steps; None where the step cannot be timed.
        let mut dt = vec![0.0; n];
        let mut ok = vec![false; n];
        for i in 0..n {
            dt[i] = self.t(i + 1) - self.t(i);
            let moving = self.steps[i] != Step::Still;
            if dt[i] < 0.0 || (dt[i] == 0.0 && moving) {
                self.out.push(
                    ViolationKind::TimeNotIncreasing,
                    i,
                    self.s[i],
                    dt[i],
                    0.0,
                    "s",
                    Some(self.pose(i + 1)),
                    format!(
                        "time goes from {} s at pose {i} to {} s at pose {}{}",
                        self.t(i),
                        self.t(i + 1),
                        i + 1,
                        if moving { " while the robot moves" } else { "" }
                    ),
                );
            } else {
                ok[i] = dt[i] > 0.0;
            }
        }
        // Per-step rates: signed mean speed, mean yaw rate.
        let mut speed = vec![0.0; n];
        let mut wheels: Vec<Option<(f64, f64)>> = vec![None; n];
        for i in 0..n {
            if !ok[i] {
                continue;
            }
            match self.steps[i] {
                Step::Still => {}
                Step::Rotate { angle_rad } => {
                    let omega = angle_rad / dt[i];
                    if let Platform::DiffDrive(d) = platform {
                        let (wl, wr) = d.wheels_of_twist(0.0, omega);
                        wheels[i] = Some((wl, wr));
                        let w = wl.abs().max(wr.abs());
                        self.wheel_margin(d.max_wheel_speed_radps - w);
                        self.limit_check(
                            ViolationKind::WheelSpeedExceeded,
                            i,
                            w,
                            d.max_wheel_speed_radps,
                            "rad/s",
                            "max_wheel_speed_radps",
                            "the mean wheel speed of the rotation",
                        );
                        if let Some(y) = d.limits.max_yaw_rate_radps {
                            self.limit_check(
                                ViolationKind::YawRateExceeded,
                                i,
                                omega.abs(),
                                y,
                                "rad/s",
                                "max_yaw_rate_radps",
                                "the mean yaw rate",
                            );
                        }
                    }
                }
                Step::Drive {
                    sigma,
                    length_m,
                    kappa_per_m,
                    ..
                } => {
                    let v = sigma * length_m / dt[i];
                    speed[i] = v;
                    let (limit, key) = match platform {
                        Platform::DiffDrive(d) => {
                            if sigma > 0.0 {
                                (d.max_speed_mps(), "max_speed_mps")
                            } else {
                                (d.max_reverse_speed_mps(), "max_reverse_speed_mps")
                            }
                        }
                        Platform::Car(c) => {
                            if sigma > 0.0 {
                                (c.max_speed_mps, "max_speed_mps")
                            } else {
                                (c.reverse_speed_limit_mps(), "max_reverse_speed_mps")
                            }
                        }
                    };
                    if limit > 0.0 {
                        self.speed_margin(v.abs(), limit);
                        self.limit_check(
                            ViolationKind::SpeedExceeded,
                            i,
                            v.abs(),
                            limit,
                            "m/s",
                            key,
                            "the mean speed",
                        );
                    }
                    let lat = kappa_per_m.abs() * v * v;
                    match platform {
                        Platform::Car(c) => {
                            self.limit_check(
                                ViolationKind::LateralAccelExceeded,
                                i,
                                lat,
                                c.max_lateral_accel_mps2,
                                "m/s^2",
                                "max_lateral_accel_mps2",
                                "the lateral acceleration at the mean speed",
                            );
                        }
                        Platform::DiffDrive(d) => {
                            let (wl, wr) = d.wheels_of_twist(v, kappa_per_m * v);
                            wheels[i] = Some((wl, wr));
                            let w = wl.abs().max(wr.abs());
                            self.wheel_margin(d.max_wheel_speed_radps - w);
                            self.limit_check(
                                ViolationKind::WheelSpeedExceeded,
                                i,
                                w,
                                d.max_wheel_speed_radps,
                                "rad/s",
                                "max_wheel_speed_radps",
                                "the mean speed of the outer wheel",
                            );
                            if let Some(y) = d.limits.max_yaw_rate_radps {
                                self.limit_check(
                                    ViolationKind::YawRateExceeded,
                                    i,
                                    (kappa_per_m * v).abs(),
                                    y,
                                    "rad/s",
                                    "max_yaw_rate_radps",
                                    "the mean yaw rate",
                                );
                            }
                            if let Some(a) = d.limits.max_lateral_accel_mps2 {
                                self.limit_check(
                                    ViolationKind::LateralAccelExceeded,
                                    i,
                                    lat,
                                    a,
                                    "m/s^2",
                                    "max_lateral_accel_mps2",
                                    "the lateral acceleration at the mean speed",
                                );
                            }
                        }
                    }
                }
            }
        }
        // Accelerations.
        let (acc, dec) = match platform {
            Platform::Car(c) => (Some(c.max_accel_mps2), Some(c.max_decel_mps2)),
            Platform::DiffDrive(d) => (d.limits.max_accel_mps2, d.limits.max_decel_mps2),
        };
        let wheel_acc = match platform {
            Platform::DiffDrive(d) => Some(d.max_wheel_accel_radps2),
            Platform::Car(_) => None,
        };
        let mode = |st: &Step| -> i8 {
            match *st {
                Step::Still => 0,
                Step::Rotate { angle_rad } => {
                    if angle_rad > 0.0 {
                        2
                    } else {
                        -2
                    }
                }
                Step::Drive { sigma, .. } => {
                    if sigma > 0.0 {
                        1
                    } else {
                        -1
                    }
                }
            }
        };
        // rest[j]: the robot is at rest at pose j.
        let mut rest = vec![false; n + 1];
        for (j, r) in rest.iter_mut().enumerate() {
            let before = if j > 0 {
                Some(&self.steps[j - 1])
            } else {
                None
            };
            let after = self.steps.get(j);
            *r = match (before, after) {
                (None, _) | (_, None) => o.rest_at_ends,
                (Some(b), Some(a)) => mode(b) != mode(a) || mode(a) == 0,
            };
        }
        for i in 0..n {
            if !ok[i] || self.steps[i] == Step::Still {
                continue;
            }
            let m = speed[i].abs();
            // From or to rest within one step.
            let need = 2.0 * m / dt[i];
            if rest[i]
                && let Some(a) = acc
            {
                self.limit_check(
                    ViolationKind::AccelExceeded,
                    i,
                    need,
                    a,
                    "m/s^2",
                    "max_accel_mps2",
                    "the acceleration from rest needed",
                );
            }
            if rest[i + 1]
                && let Some(d) = dec
            {
                self.limit_check(
                    ViolationKind::AccelExceeded,
                    i,
                    need,
                    d,
                    "m/s^2",
                    "max_decel_mps2",
                    "the deceleration to rest needed",
                );
            }
            if let (Some(alpha), Some((wl, wr))) = (wheel_acc, wheels[i]) {
                let w = wl.abs().max(wr.abs());
                let need_w = 2.0 * w / dt[i];
                if rest[i] || rest[i + 1] {
                    self.limit_check(
                        ViolationKind::WheelAccelExceeded,
                        i,
                        need_w,
                        alpha,
                        "rad/s^2",
                        "max_wheel_accel_radps2",
                        "the wheel acceleration to or from rest needed",
                    );
                }
            }
            // Across to the next step (same mode, no rest between).
            if i + 1 < n && ok[i + 1] && !rest[i + 1] {
                let mid = 0.5 * (dt[i] + dt[i + 1]);
                let dm = speed[i + 1].abs() - m;
                let a = dm / mid;
                if a > 0.0 {
                    if let Some(lim) = acc {
                        self.limit_check(
                            ViolationKind::AccelExceeded,
                            i,
                            a,
                            lim,
                            "m/s^2",
                            "max_accel_mps2",
                            "the acceleration",
                        );
                    }
                } else if let Some(lim) = dec {
                    self.limit_check(
                        ViolationKind::AccelExceeded,
                        i,
                        -a,
                        lim,
                        "m/s^2",
                        "max_decel_mps2",
                        "the deceleration",
                    );
                }
                let same_curvature = match (self.steps[i], self.steps[i + 1]) {
                    (
                        Step::Drive {
                            kappa_per_m: k0, ..
                        },
                        Step::Drive {
                            kappa_per_m: k1, ..
                        },
                    ) => (k0 - k1).abs() <= 1e-9 + 1e-6 * k0.abs().max(k1.abs()),
                    (Step::Rotate { .. }, Step::Rotate { .. }) => true,
                    _ => false,
                };
                if let (Some(alpha), Some((l0, r0)), Some((l1, r1)), true) =
                    (wheel_acc, wheels[i], wheels[i + 1], same_curvature)
                {
                    let aw = (l1 - l0).abs().max((r1 - r0).abs()) / mid;
                    self.limit_check(
                        ViolationKind::WheelAccelExceeded,
                        i,
                        aw,
                        alpha,
                        "rad/s^2",
                        "max_wheel_accel_radps2",
                        "the wheel acceleration",
                    );
                }
            }
        }
        // Steering rate (car).
        if let Platform::Car(c) = platform
            && let Some(rate) = c.max_steer_rate_radps
        {
            let drives: Vec<(usize, f64)> = self
                .steps
                .iter()
                .enumerate()
                .filter_map(|(i, st)| match *st {
                    Step::Drive { kappa_per_m, .. } => Some((i, c.steer_of_curvature(kappa_per_m))),
                    _ => None,
                })
                .collect();
            for w in drives.windows(2) {
                let ((i, d0), (j, d1)) = (w[0], w[1]);
                let span = self.t(j) - self.t(i);
                let dd = (d1 - d0).abs();
                if dd <= o.heading_noise_rad {
                    continue;
                }
                if span <= 0.0 {
                    continue; // reported as time_not_increasing
                }
                self.limit_check(
                    ViolationKind::SteerRateExceeded,
                    i,
                    dd / span,
                    rate,
                    "rad/s",
                    "max_steer_rate_radps",
                    &format!(
                        "the steering rate ({:.4} rad to {:.4} rad in {span:.4} s)",
                        d0, d1
                    ),
                );
            }
        }
    }

    fn speed_margin(&mut self, v: f64, limit: f64) {
        self.margins.speed_margin_mps = min_opt(self.margins.speed_margin_mps, limit - v);
        self.margins.max_speed_fraction = max_opt(self.margins.max_speed_fraction, v / limit);
    }

    fn wheel_margin(&mut self, margin: f64) {
        self.margins.wheel_speed_margin_radps =
            min_opt(self.margins.wheel_speed_margin_radps, margin);
    }

    /// Curvatures of the motions arriving at and leaving pose `j`, and their rotation signs.
    fn adjacent(&self, j: usize) -> Vec<Step> {
        let mut v = Vec::with_capacity(2);
        if j > 0 {
            v.push(self.steps[j - 1]);
        }
        if let Some(s) = self.steps.get(j) {
            v.push(*s);
        }
        v
    }

    fn commands(&mut self, trajectory: &Trajectory) {
        let o = *self.o;
        let platform = self.robot.platform;
        let samples = &trajectory.samples;
        let tol = o.limit_tolerance;
        for (j, smp) in samples.iter().enumerate() {
            let v = smp.v_mps;
            // Speed at the sample.
            let (limit, key) = match platform {
                Platform::DiffDrive(d) => {
                    if v >= 0.0 {
                        (d.max_speed_mps(), "max_speed_mps")
                    } else {
                        (d.max_reverse_speed_mps(), "max_reverse_speed_mps")
                    }
                }
                Platform::Car(c) => {
                    if v >= 0.0 {
                        (c.max_speed_mps, "max_speed_mps")
                    } else {
                        (c.reverse_speed_limit_mps(), "max_reverse_speed_mps")
                    }
                }
            };
            if v != 0.0 {
                if limit > 0.0 {
                    self.speed_margin(v.abs(), limit);
                }
                if v.abs() > limit * (1.0 + tol) + 1e-12 {
                    self.push_sample(
                        ViolationKind::SpeedExceeded,
                        j,
                        v.abs(),
                        limit,
                        "m/s",
                        format!(
                            "the commanded speed at sample {j} is {:.5} m/s, above {key} {limit} m/s",
                            v.abs()
                        ),
                    );
                }
            }
            let adjacent = self.adjacent(j);
            // Durations of the adjacent steps, in the order of `adjacent`.
            let adjacent_dt: Vec<f64> = [
                j.checked_sub(1).map(|i| smp.t_s - samples[i].t_s),
                samples.get(j + 1).map(|b| b.t_s - smp.t_s),
            ]
            .into_iter()
            .flatten()
            .take(adjacent.len())
            .collect();
            match platform {
                Platform::DiffDrive(d) => {
                    let (Some(wl), Some(wr)) = (smp.wheel_left_radps, smp.wheel_right_radps) else {
                        continue;
                    };
                    let w = wl.abs().max(wr.abs());
                    self.wheel_margin(d.max_wheel_speed_radps - w);
                    if w > d.max_wheel_speed_radps * (1.0 + tol) + 1e-12 {
                        self.push_sample(
                            ViolationKind::WheelSpeedExceeded,
                            j,
                            w,
                            d.max_wheel_speed_radps,
                            "rad/s",
                            format!(
                                "the wheel commands at sample {j} are {wl:.4} / {wr:.4} rad/s (left / right), above max_wheel_speed_radps {}",
                                d.max_wheel_speed_radps
                            ),
                        );
                    }
                    let (vc, wc) = d.twist_of_wheels(wl, wr);
                    let scale = vc.abs() + wc.abs() * 0.5 * d.track_width_m;
                    if scale <= 1e-9 {
                        continue;
                    }
                    // The wheel commands must drive one of the adjacent motions.
                    // A still step (a heading change within heading_noise_rad, a tiny rotation
                    // sampled finely) fits commands that turn the robot by at most twice that
                    // over the step (a ramp from rest peaks at twice its mean).
                    let fits = adjacent
                        .iter()
                        .zip(&adjacent_dt)
                        .any(|(st, &dt)| match *st {
                            Step::Still => {
                                vc.abs() * dt <= 2.0 * o.position_tolerance_m
                                    && wc.abs() * dt <= 2.0 * o.heading_noise_rad * (1.0 + tol)
                            }
                            Step::Rotate { angle_rad } => {
                                vc.abs() <= o.command_tolerance * scale + 1e-9
                                    && wc * angle_rad >= 0.0
                            }
                            Step::Drive {
                                sigma, kappa_per_m, ..
                            } => {
                                vc * sigma >= -1e-9
                                    && (wc - kappa_per_m * vc).abs() * 0.5 * d.track_width_m
                                        <= o.command_tolerance * scale + 1e-9
                            }
                        });
                    if !fits {
                        let want = adjacent
                            .iter()
                            .map(|st| match *st {
                                Step::Drive { kappa_per_m, .. } => {
                                    format!("yaw rate {:.4} rad/s", kappa_per_m * vc)
                                }
                                Step::Rotate { angle_rad } => {
                                    format!("a rotation of sign {}", angle_rad.signum())
                                }
                                Step::Still => format!(
                                    "no motion (a heading change within heading_noise_rad = {} rad)",
                                    o.heading_noise_rad
                                ),
                            })
                            .fold(Vec::<String>::new(), |mut v, w| {
                                if !v.contains(&w) {
                                    v.push(w);
                                }
                                v
                            })
                            .join(" or ");
                        self.push_sample(
                            ViolationKind::CommandMismatch,
                            j,
                            wc,
                            vc,
                            "rad/s",
                            format!(
                                "the wheel commands at sample {j} ({wl:.4} / {wr:.4} rad/s left / right) give v = {vc:.4} m/s, yaw rate {wc:.4} rad/s, but the path needs {want}"
                            ),
                        );
                    }
                }
                Platform::Car(c) => {
                    let Some(steer) = smp.steer_rad else {
                        continue;
                    };
                    if steer.abs() > c.max_steer_rad * (1.0 + tol) + 1e-12 {
                        self.push_sample(
                            ViolationKind::CurvatureExceeded,
                            j,
                            steer.abs(),
                            c.max_steer_rad,
                            "rad",
                            format!(
                                "the steering command at sample {j} is {steer:.4} rad, beyond max_steer_rad {}",
                                c.max_steer_rad
                            ),
                        );
                    }
                    if let (Some(r), Some(lim)) = (smp.steer_rate_radps, c.max_steer_rate_radps)
                        && r.abs() > lim * (1.0 + tol) + 1e-12
                    {
                        self.push_sample(
                                ViolationKind::SteerRateExceeded,
                                j,
                                r.abs(),
                                lim,
                                "rad/s",
                                format!(
                                    "the steering rate at sample {j} is {r:.4} rad/s, above max_steer_rate_radps {lim}"
                                ),
                            );
                    }
                    let drives: Vec<f64> = adjacent
                        .iter()
                        .filter_map(|st| match *st {
                            Step::Drive { kappa_per_m, .. } => Some(kappa_per_m),
                            _ => None,
                        })
                        .collect();
                    if drives.is_empty() {
                        continue;
                    }
                    let kc = c.curvature_of_steer(steer);
                    let fits = drives.iter().any(|&k| {
                        (c.steer_of_curvature(k) - steer).abs()
                            <= o.command_tolerance * c.max_steer_rad + 1e-9
                    });
                    if !fits {
                        self.push_sample(
                            ViolationKind::CommandMismatch,
                            j,
                            kc,
                            drives[0],
                            "1/m",
                            format!(
                                "the steering command at sample {j} ({steer:.4} rad) drives curvature {kc:.5} 1/m, but the path has {}",
                                drives
                                    .iter()
                                    .map(|k| format!("{k:.5} 1/m"))
                                    .collect::<Vec<_>>()
                                    .join(" or ")
                            ),
                        );
                    }
                }
            }
        }
        // Speeds must carry the robot along the path in the time given.
        for (i, w) in samples.windows(2).enumerate() {
            let Some(Step::Drive {
                sigma, length_m, ..
            }) = self.steps.get(i).copied()
            else {
                continue;
            };
            let dt = w[1].t_s - w[0].t_s;
            if dt <= 0.0 {
                continue;
            }
            let mean = 0.5 * (w[0].v_mps + w[1].v_mps);
            let need = sigma * length_m / dt;
            if (mean - need).abs() > o.command_tolerance * need.abs().max(mean.abs()) + 1e-9 {
                self.push_sample(
                    ViolationKind::CommandMismatch,
                    i,
                    mean,
                    need,
                    "m/s",
                    format!(
                        "the speeds at samples {i} and {} ({:.4}, {:.4} m/s) do not cover the {length_m:.4} m between them in {dt:.4} s (mean {need:.4} m/s needed)",
                        i + 1,
                        w[0].v_mps,
                        w[1].v_mps
                    ),
                );
            }
        }
    }

    fn push_sample(
        &mut self,
        kind: ViolationKind,
        j: usize,
        value: f64,
        limit: f64,
        unit: &'static str,
        message: String,
    ) {
        let s = self.s[j.min(self.s.len() - 1)];
        let pose = self.poses.get(j).map(|p| p.pose);
        self.out.push(kind, j, s, value, limit, unit, pose, message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reconstruction_of_an_arc_and_its_long_reading() {
        let o = CheckOptions::default();
        let r = 2.0;
        let a = Pose2::new(0.0, 0.0, 0.0);
        // Forward left arc of 4 rad (229 degrees).
        let b = Pose2::new(r * 4f64.sin(), r * (1.0 - 4f64.cos()), 4.0).normalized();
        match reconstruct(&a, &b, None, 0.0, &o) {
            Step::Drive {
                sigma,
                kappa_per_m,
                length_m,
                lateral_m,
                ..
            } => {
                // Short reading: the rest of the circle in reverse.
                assert_eq!(sigma, -1.0);
                assert!((kappa_per_m - 0.5).abs() < 1e-12);
                assert!((length_m - r * (std::f64::consts::TAU - 4.0)).abs() < 1e-12);
                assert!(lateral_m.abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        match reconstruct(&a, &b, Some(Motion::Forward), 0.0, &o) {
            Step::Drive {
                sigma,
                kappa_per_m,
                length_m,
                ..
            } => {
                assert_eq!(sigma, 1.0);
                assert!((kappa_per_m - 0.5).abs() < 1e-12);
                assert!((length_m - 4.0 * r).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn reconstruction_of_straights_rotations_and_offsets() {
        let o = CheckOptions::default();
        let a = Pose2::new(1.0, 2.0, 0.5);
        let (s, c) = 0.5f64.sin_cos();
        // 0.3 m backwards along the heading.
        let b = Pose2::new(1.0 - 0.3 * c, 2.0 - 0.3 * s, 0.5);
        match reconstruct(&a, &b, None, 0.0, &o) {
            Step::Drive {
                sigma,
                length_m,
                kappa_per_m,
                lateral_m,
                ..
            } => {
                assert_eq!(sigma, -1.0);
                assert!((length_m - 0.3).abs() < 1e-12);
                assert!(kappa_per_m.abs() < 1e-12 && lateral_m.abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        // A forward-only robot keeps reading it as reverse: the circle would be infinite.
        assert!(matches!(
            reconstruct(&a, &b, Some(Motion::Forward), 5.0, &o),
            Step::Drive { sigma, .. } if sigma < 0.0
        ));
        // 0.1 m forward and 0.02 m to the left, heading unchanged: a lateral offset.
        let b = Pose2::new(1.0 + 0.1 * c - 0.02 * s, 2.0 + 0.1 * s + 0.02 * c, 0.5);
        match reconstruct(&a, &b, None, 0.0, &o) {
            Step::Drive { lateral_m, .. } => assert!((lateral_m - 0.02).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
        // Same position: a rotation (shortest way), or nothing.
        let b = Pose2::new(1.0, 2.0, 0.5 - 3.0);
        assert_eq!(
            reconstruct(&a, &b, None, 0.0, &o),
            Step::Rotate { angle_rad: -3.0 }
        );
        assert_eq!(reconstruct(&a, &a, None, 0.0, &o), Step::Still);
    }

    #[test]
    fn grouping_merges_consecutive_runs() {
        let mut c = Collector::default();
        for i in [3, 4, 5, 9] {
            c.push(
                ViolationKind::LateralMotion,
                i,
                i as f64,
                0.01 * i as f64,
                0.002,
                "m",
                None,
                String::new(),
            );
        }
        let v = c.finish(false);
        assert_eq!(v.len(), 2);
        assert_eq!((v[0].index, v[0].count, v[0].end_index), (3, 3, 5));
        assert_eq!(v[0].worst_index, 5);
        assert!((v[0].value - 0.05).abs() < 1e-15);
        assert_eq!((v[1].index, v[1].count), (9, 1));
        assert_eq!(v[0].label, Label::PlanningError);
    }
}

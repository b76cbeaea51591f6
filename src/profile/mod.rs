//! Velocity profiles: a near time-optimal, smooth speed schedule along a fixed path, within
//! every platform limit, solved as a convex program with clarabel.
//!
//! Entry points: [`profile_path`] (path + robot -> [`Trajectory`]), [`ProfileOptions`],
//! [`Trajectory::hold_commands`] (zero-order-hold commands for
//! [`crate::robot::kinematics::rollout`]), and [`minimum_time_bound_s`] (an independent
//! forward/backward-integration reference).
//!
//! # Formulation
//!
//! The path is split at every stop: start, goal, cusp (gear change), each end of an in-place
//! rotation, a change of rotation direction, and, for a car with a steering-rate limit, every
//! steering jump larger than [`ProfileOptions::steer_jump_rad`] (the car stops there and
//! steers at standstill for `|d delta| / max_steer_rate`). Each stop-to-stop segment is
//! resampled to at most [`ProfileOptions::max_spacing_m`] (exact arcs) and solved as one
//! program over `b = sdot^2` at the samples and a constant path acceleration `a` per
//! interval, the classic convex form of Verscheure et al. (IEEE TAC 2009) and Lipp & Boyd
//! (Int. J. Control 2014): `b_{i+1} - b_i = 2 ds_i a_i` exactly, so speed varies linearly in
//! time inside each interval and `dt_i = 2 ds_i / (sqrt b_i + sqrt b_{i+1})`.
//!
//! The default objective ([`Objective::MaxSpeed`]) is the LP surrogate `max sum w_j b_j`,
//! which is exactly time-optimal for these constraint sets (they form a lattice: the
//! pointwise maximum of feasible profiles is feasible); [`Objective::MinTime`] minimises the
//! exact duration as a second-order-cone program instead (same optimum, about four times the
//! solve time; the tests check LP = SOCP = TOPP-RA). Both add a convex jerk surrogate
//! `lambda sum omega_i (a_{i+1} - a_i)^2 / J_ref` with `omega_i = (v_ref + v_floor) / ds_mid`
//! from a forward/backward reference `v_ref`, normalised by its value `J_ref` at that
//! reference (a penalty, not a hard jerk limit; see [`ProfileOptions::jerk_weight`]).
//! Each segment's program is scaled by the largest `b` it can reach and by its length, so
//! that a 1 mm segment is solved as accurately as a 100 m one.
//!
//! Constraints (all hard; a limit absent from the robot file is not imposed). Between two
//! samples the curvature is constant (see [`crate::path`]); the limits are stated for the
//! samples and for the finite differences between consecutive samples, which is also what
//! [`Trajectory`] reports:
//!
//! - differential drive: wheel speeds `|v (1 +- kappa L/2)| / r <= w_max` at both ends of every
//!   interval; wheel accelerations `|dw/dt| <= alpha_max` between consecutive samples
//!   (exact `|c a|` inside an arc; where the curvature changes at a sample, two linear rows
//!   bound the coupled term from both sides, which is sound and slightly conservative);
//!   through rotations `omega L / (2 r) <= w_max` and the same acceleration limit; optional
//!   body limits: speed (forward/reverse), accel/decel of `|v|`, yaw rate, lateral accel
//!   `|v omega|`;
//! - car: forward/reverse speed, accel/decel of `|v|`, lateral `v^2 |kappa| <= a_lat`,
//!   curvature `|kappa| <= tan(delta_max) / L` (a path property, checked before solving),
//!   and the steering rate: `|d delta| (sdot_i + sdot_{i+1}) / (2 ds_i) <= delta_dot_max`
//!   between samples, imposed as the sound per-sample caps `sdot <= ds delta_dot_max / |d delta|`
//!   at both ends.
//!
//! Limits are shrunk by [`ProfileOptions::limit_margin`] before solving, and every solution
//! is checked against the constraints again (with the solver out of the loop) before it is
//! returned: a profile that breaks a limit is an error, never a silent result.

mod solve;

use serde::Serialize;

use crate::failure::Label;
use crate::geom::{Pose2, angle_diff, normalize_angle};
use crate::path::{Motion, Path, PathError};
use crate::robot::kinematics::{Command, TimedCommand, integrate_exact};
use crate::robot::{Car, DiffDrive, Platform, Robot, RobotError};

/// The objective of the speed program.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Maximise `sum w_j b_j` (an LP, or a QP with the jerk penalty): exactly time-optimal
    /// for these constraint sets, and the faster program. The default.
    #[default]
    MaxSpeed,
    /// Minimise the exact duration (an SOCP with two 3-D cones per sample and interval).
    MinTime,
}

/// Options of [`profile_path`]. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProfileOptions {
    /// Weight lambda of the jerk surrogate, relative to the time surrogate (0 = exactly
    /// time-optimal, no smoothing; the smoothing gives up at most about lambda of the time
    /// surrogate). Default 1e-2: on the test paths it costs 0.02-0.4 % of time and lowers
    /// the peak jerk 1.1-6x.
    pub jerk_weight: f64,
    /// Longest interval between samples along a translation, metres; longer intervals are
    /// subdivided along their exact arc. Default 0.05 m.
    pub max_spacing_m: f64,
    /// Largest heading step between samples through a rotation in place, radians.
    /// Default 0.05 rad.
    pub max_rotation_step_rad: f64,
    /// Fewest intervals per stop-to-stop segment (short segments are subdivided further;
    /// at least 2 are needed for a finite time). Default 8.
    pub min_segment_intervals: usize,
    /// For a car with a steering-rate limit: steering changes between two samples larger
    /// than this are steered at standstill (the car stops there). Default 0.1 rad.
    pub steer_jump_rad: f64,
    /// Speed floor v_floor of the jerk weights, m/s (capped at a tenth of a segment's
    /// reachable speed). Default 0.05 m/s.
    pub speed_floor_mps: f64,
    /// Relative margin by which every limit is shrunk inside the program, so that solver
    /// tolerances never show as violations. Default 1e-7.
    pub limit_margin: f64,
    /// Iteration limit of the interior-point solver per segment. Default 200.
    pub max_iterations: u32,
    /// The objective. Default [`Objective::MaxSpeed`].
    pub objective: Objective,
    /// Most samples after resampling (a guard against absurd inputs such as a 1e9 m path).
    /// Default 1,000,000.
    pub max_samples: usize,
}

impl Default for ProfileOptions {
    fn default() -> Self {
        Self {
            jerk_weight: 1e-2,
            max_spacing_m: 0.05,
            max_rotation_step_rad: 0.05,
            min_segment_intervals: 8,
            steer_jump_rad: 0.1,
            speed_floor_mps: 0.05,
            limit_margin: 1e-7,
            max_iterations: 200,
            objective: Objective::MaxSpeed,
            max_samples: 1_000_000,
        }
    }
}

/// A platform limit, named as in robot files and violation kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// Wheel speed limit (diff-drive `max_wheel_speed_radps`).
    WheelSpeed,
    /// Wheel acceleration limit (diff-drive `max_wheel_accel_radps2`).
    WheelAccel,
    /// Forward speed limit (`max_speed_mps`).
    Speed,
    /// Reverse speed limit (`max_reverse_speed_mps`).
    ReverseSpeed,
    /// Acceleration limit of `|v|` (`max_accel_mps2`).
    Accel,
    /// Deceleration limit of `|v|` (`max_decel_mps2`).
    Decel,
    /// Yaw-rate limit (`max_yaw_rate_radps`).
    YawRate,
    /// Lateral acceleration limit (`max_lateral_accel_mps2`).
    LateralAccel,
    /// Steering-rate limit (`max_steer_rate_radps`).
    SteerRate,
}

impl Limit {
    /// The robot-file key of the limit.
    pub fn key(self) -> &'static str {
        match self {
            Limit::WheelSpeed => "max_wheel_speed_radps",
            Limit::WheelAccel => "max_wheel_accel_radps2",
            Limit::Speed => "max_speed_mps",
            Limit::ReverseSpeed => "max_reverse_speed_mps",
            Limit::Accel => "max_accel_mps2",
            Limit::Decel => "max_decel_mps2",
            Limit::YawRate => "max_yaw_rate_radps",
            Limit::LateralAccel => "max_lateral_accel_mps2",
            Limit::SteerRate => "max_steer_rate_radps",
        }
    }
}

/// One sample of a trajectory: the state at `t_s` and the platform command there.
///
/// `motion`, `kappa_per_m` and `steer_rate_radps` describe the motion leaving the sample (as
/// in [`crate::path`]). The command fields are the instantaneous commands at `t_s`
/// (`wheels_of_twist(v, omega)` or `atan(L kappa)`); [`Trajectory::hold_commands`] gives the
/// zero-order-hold commands that reproduce the path exactly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct TrajectorySample {
    /// Time from the start, seconds.
    pub t_s: f64,
    /// The pose.
    #[serde(flatten)]
    pub pose: Pose2,
    /// Distance travelled, metres.
    pub s_m: f64,
    /// The motion leaving this sample.
    pub motion: Motion,
    /// Curvature of the motion leaving this sample, 1/m (`None` through rotations).
    pub kappa_per_m: Option<f64>,
    /// Signed speed of the reference point (negative in reverse), m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub omega_radps: f64,
    /// Left wheel speed, rad/s (differential drive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_left_radps: Option<f64>,
    /// Right wheel speed, rad/s (differential drive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_right_radps: Option<f64>,
    /// Steering angle, radians (car).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steer_rad: Option<f64>,
    /// Steering rate to the next sample, rad/s (car; 0 at the last sample).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steer_rate_radps: Option<f64>,
}

/// What the solver did, summed over the stop-to-stop segments.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SolverReport {
    /// The solver.
    pub solver: &'static str,
    /// The program solved: `"lp"` (time surrogate), `"qp"` (surrogate + jerk penalty) or
    /// `"socp"` (exact time, with or without the jerk penalty).
    pub program: &'static str,
    /// The worst status over the segments: `"solved"` or `"almost_solved"`.
    pub status: &'static str,
    /// Interior-point iterations, summed over segments.
    pub iterations: u32,
    /// Objective value, summed over segments (dimensionless).
    pub objective: f64,
    /// Number of stop-to-stop segments (one program each).
    pub segments: usize,
    /// Decision variables, summed.
    pub variables: usize,
    /// Constraint rows, summed.
    pub constraints: usize,
}

/// A time-parameterised path with its platform commands.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Trajectory {
    /// The robot model: `"diff-drive"` or `"car"`.
    pub model: &'static str,
    /// Samples in time order.
    pub samples: Vec<TrajectorySample>,
    /// Total duration, seconds.
    pub duration_s: f64,
    /// Solver summary.
    pub solver: SolverReport,
}

/// Why no profile was produced. Each variant names the place (path sample index and `s_m`)
/// and the values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// The path is malformed.
    #[error("invalid path: {0}")]
    InvalidPath(#[from] PathError),
    /// The robot's parameters are invalid.
    #[error("invalid robot: {0}")]
    InvalidRobot(#[from] RobotError),
    /// An option is out of range.
    #[error("invalid profile option {field} = {value}: {reason}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value.
        value: String,
        /// The valid range.
        reason: &'static str,
    },
    /// Resampling would need more samples than [`ProfileOptions::max_samples`].
    #[error(
        "the path needs {count} samples at max_spacing_m / max_rotation_step_rad, more than max_samples = {limit}"
    )]
    TooManySamples {
        /// Samples needed.
        count: f64,
        /// The limit.
        limit: usize,
    },
    /// A car path contains a rotation in place.
    #[error("path sample {index} (s = {s_m} m) rotates in place, which a car cannot drive")]
    RotationInPlaceForbidden {
        /// Path sample index.
        index: usize,
        /// Distance along the path, metres.
        s_m: f64,
    },
    /// The path reverses but the robot may not.
    #[error(
        "path sample {index} (s = {s_m} m) drives in reverse but the robot has reverse = false"
    )]
    ReverseForbidden {
        /// Path sample index.
        index: usize,
        /// Distance along the path, metres.
        s_m: f64,
    },
    /// A car path is tighter than the steering allows.
    #[error(
        "path sample {index} (s = {s_m} m): curvature {kappa_per_m} 1/m exceeds the car's limit {limit_per_m} 1/m"
    )]
    CurvatureExceeded {
        /// Path sample index.
        index: usize,
        /// Distance along the path, metres.
        s_m: f64,
        /// The path curvature, 1/m.
        kappa_per_m: f64,
        /// `tan(max_steer_rad) / wheelbase_m`, 1/m.
        limit_per_m: f64,
    },
    /// The solver did not reach a solution.
    #[error(
        "solver status {status} on segment {segment} (path samples {first_index}..{last_index}, s = {s_from_m}..{s_to_m} m); tightest limit there: {binding}"
    )]
    SolverFailed {
        /// The clarabel status.
        status: &'static str,
        /// Segment number (0-based).
        segment: usize,
        /// First path sample of the segment.
        first_index: usize,
        /// Last path sample of the segment.
        last_index: usize,
        /// Start of the segment, metres.
        s_from_m: f64,
        /// End of the segment, metres.
        s_to_m: f64,
        /// The limit that is tightest in the segment (from the reference profile), and where.
        binding: String,
    },
    /// The solution breaks a limit beyond the tolerance (a bug or numerical trouble; never
    /// returned silently).
    #[error(
        "profile breaks {} near path sample {index} (s = {s_m} m): {value} beyond the limit {bound}",
        .limit.key()
    )]
    LimitViolated {
        /// The limit.
        limit: Limit,
        /// Path sample index.
        index: usize,
        /// Distance along the path, metres.
        s_m: f64,
        /// The value reached (in the program's units).
        value: f64,
        /// The bound.
        bound: f64,
    },
}

impl Limit {
    /// The violation kind of DESIGN §7 that breaking this limit is reported as.
    pub fn violation_kind(self) -> &'static str {
        match self {
            Limit::WheelSpeed => "wheel_speed_exceeded",
            Limit::Speed | Limit::ReverseSpeed | Limit::YawRate => "speed_exceeded",
            Limit::WheelAccel | Limit::Accel | Limit::Decel => "accel_exceeded",
            Limit::LateralAccel => "lateral_accel_exceeded",
            Limit::SteerRate => "steer_rate_exceeded",
        }
    }
}

impl ProfileError {
    /// The failure label of DESIGN §7: `planning_error` when the path itself cannot be
    /// driven by the platform (rotation in place for a car, reverse when forbidden,
    /// curvature beyond the steering), `control_error` when no trajectory within the limits
    /// was produced (solver failure, a limit broken after solving), and `invalid_input` for
    /// a malformed path, robot or option (the plan record's `status` of that name).
    pub fn label(&self) -> Label {
        match self {
            ProfileError::InvalidPath(_)
            | ProfileError::InvalidRobot(_)
            | ProfileError::InvalidOption { .. }
            | ProfileError::TooManySamples { .. } => Label::InvalidInput,
            ProfileError::RotationInPlaceForbidden { .. }
            | ProfileError::ReverseForbidden { .. }
            | ProfileError::CurvatureExceeded { .. } => Label::PlanningError,
            ProfileError::SolverFailed { .. } | ProfileError::LimitViolated { .. } => {
                Label::ControlError
            }
        }
    }

    /// A machine-readable kind: the DESIGN §7 violation kind where one fits
    /// (`rotation_in_place_forbidden`, `reverse_forbidden`, `curvature_exceeded`,
    /// `wheel_speed_exceeded`, ...), otherwise `invalid_path`, `invalid_robot`,
    /// `invalid_option`, `too_many_samples` or `solver_failed`.
    pub fn kind(&self) -> &'static str {
        match self {
            ProfileError::InvalidPath(_) => "invalid_path",
            ProfileError::InvalidRobot(_) => "invalid_robot",
            ProfileError::InvalidOption { .. } => "invalid_option",
            ProfileError::TooManySamples { .. } => "too_many_samples",
            ProfileError::RotationInPlaceForbidden { .. } => "rotation_in_place_forbidden",
            ProfileError::ReverseForbidden { .. } => "reverse_forbidden",
            ProfileError::CurvatureExceeded { .. } => "curvature_exceeded",
            ProfileError::SolverFailed { .. } => "solver_failed",
            ProfileError::LimitViolated { limit, .. } => limit.violation_kind(),
        }
    }
}

/// A bound with the limit it comes from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bound {
    pub value: f64,
    pub limit: Limit,
}

impl Bound {
    fn tighten(&mut self, value: f64, limit: Limit) {
        if value < self.value {
            *self = Bound { value, limit };
        }
    }
}

/// `coef_a a_i + coef_b0 b_i + coef_b1 b_{i+1} <= limit`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinearRow {
    pub interval: usize,
    pub coef_a: f64,
    pub coef_b0: f64,
    pub coef_b1: f64,
    pub limit: f64,
    pub kind: Limit,
}

/// One stop-to-stop program.
#[derive(Debug, Clone)]
pub(crate) struct SegmentProblem {
    /// Parameter length of each interval (metres of path, or of wheel-rim travel through a
    /// rotation).
    pub ds: Vec<f64>,
    /// Cap on b at each sample.
    pub cap: Vec<Bound>,
    /// Bounds on a per interval.
    pub a_lo: Vec<Bound>,
    /// Bounds on a per interval.
    pub a_hi: Vec<Bound>,
    /// Extra linear rows.
    pub rows: Vec<LinearRow>,
    /// Scale of the surrogate objective: 1 / (b_ref * segment length).
    pub objective_scale: f64,
    /// Scale of the time objective: sqrt(b_ref) / segment length.
    pub time_scale: f64,
    /// The largest b the segment can reach (forward/backward envelope).
    pub b_ref: f64,
}

/// A resampled node of a segment.
#[derive(Debug, Clone, Copy)]
struct Node {
    pose: Pose2,
    s_m: f64,
    /// Original path sample index of the interval this node starts (or ends, for the last).
    source: usize,
    /// Curvature of the interval leaving the node (arriving, for the last node).
    kappa: f64,
    /// Rotation direction (+1 left, -1 right) of the interval leaving (arriving) the node.
    turn: f64,
}

#[derive(Debug, Clone)]
struct Segment {
    motion: Motion,
    nodes: Vec<Node>,
    first_index: usize,
    last_index: usize,
}

fn check_options(o: &ProfileOptions) -> Result<(), ProfileError> {
    let bad = |field, value: f64, reason| {
        Err(ProfileError::InvalidOption {
            field,
            value: value.to_string(),
            reason,
        })
    };
    if !(o.jerk_weight.is_finite() && o.jerk_weight >= 0.0) {
        return bad("jerk_weight", o.jerk_weight, "must be a finite number >= 0");
    }
    if !(o.max_spacing_m.is_finite() && o.max_spacing_m > 0.0) {
        return bad(
            "max_spacing_m",
            o.max_spacing_m,
            "must be a positive length",
        );
    }
    if !(o.max_rotation_step_rad.is_finite() && o.max_rotation_step_rad > 0.0) {
        return bad(
            "max_rotation_step_rad",
            o.max_rotation_step_rad,
            "must be a positive angle",
        );
    }
    if o.min_segment_intervals < 2 {
        return bad(
            "min_segment_intervals",
            o.min_segment_intervals as f64,
            "must be at least 2",
        );
    }
    if !(o.steer_jump_rad.is_finite() && o.steer_jump_rad >= 0.0) {
        return bad("steer_jump_rad", o.steer_jump_rad, "must be >= 0");
    }
    if !(o.speed_floor_mps.is_finite() && o.speed_floor_mps >= 0.0) {
        return bad("speed_floor_mps", o.speed_floor_mps, "must be >= 0");
    }
    if !(o.limit_margin.is_finite() && (0.0..1e-3).contains(&o.limit_margin)) {
        return bad("limit_margin", o.limit_margin, "must lie in [0, 1e-3)");
    }
    if o.max_iterations == 0 {
        return bad("max_iterations", 0.0, "must be at least 1");
    }
    Ok(())
}

/// Checks the robot, the size of the resampled path, and the path against what the platform
/// can drive at all.
fn check_path(robot: &Robot, path: &Path, o: &ProfileOptions) -> Result<(), ProfileError> {
    robot.validate()?;
    if !path.is_at_rest() {
        Path::from_samples(path.samples.clone())?;
    }
    let needed: f64 = path.length_m() / o.max_spacing_m
        + path.rotation_rad() / o.max_rotation_step_rad
        + path.samples.len() as f64;
    if needed.is_nan() || needed > o.max_samples as f64 {
        return Err(ProfileError::TooManySamples {
            count: needed.ceil(),
            limit: o.max_samples,
        });
    }
    let n = path.samples.len();
    for (index, s) in path.samples[..n - 1].iter().enumerate() {
        let s_m = s.s_m;
        if s.motion == Motion::Rotate && !robot.platform.can_rotate_in_place() {
            return Err(ProfileError::RotationInPlaceForbidden { index, s_m });
        }
        if s.motion == Motion::Reverse && !robot.platform.allows_reverse() {
            return Err(ProfileError::ReverseForbidden { index, s_m });
        }
        if let (Platform::Car(c), Some(k)) = (&robot.platform, s.kappa_per_m) {
            let limit = c.max_curvature_per_m();
            if k.abs() > limit * (1.0 + 1e-9) {
                return Err(ProfileError::CurvatureExceeded {
                    index,
                    s_m,
                    kappa_per_m: k,
                    limit_per_m: limit,
                });
            }
        }
    }
    Ok(())
}

fn steer_of(car: &Car, kappa: f64) -> f64 {
    car.steer_of_curvature(kappa)
}

/// Splits the path into stop-to-stop segments and resamples each.
fn segments(robot: &Robot, path: &Path, o: &ProfileOptions) -> Vec<Segment> {
    let samples = &path.samples;
    let n = samples.len();
    // Interval i runs from sample i to i + 1; drop rotations by a zero angle.
    let turn_of = |i: usize| {
        let d = angle_diff(samples[i + 1].pose.theta, samples[i].pose.theta);
        if d > 0.0 { 1.0 } else { -1.0 }
    };
    let intervals: Vec<usize> = (0..n - 1)
        .filter(|&i| {
            samples[i].motion != Motion::Rotate
                || angle_diff(samples[i + 1].pose.theta, samples[i].pose.theta).abs() > 1e-12
        })
        .collect();
    let rate_limited_car = match &robot.platform {
        Platform::Car(c) if c.max_steer_rate_radps.is_some() => Some(*c),
        _ => None,
    };
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for &i in &intervals {
        let split = match groups.last().and_then(|g| g.last()) {
            None => true,
            Some(&prev) => {
                let (a, b) = (&samples[prev], &samples[i]);
                a.motion != b.motion
                    || (a.motion == Motion::Rotate && turn_of(prev) != turn_of(i))
                    || rate_limited_car.is_some_and(|c| {
                        let da = steer_of(&c, a.kappa_per_m.unwrap_or(0.0));
                        let db = steer_of(&c, b.kappa_per_m.unwrap_or(0.0));
                        (db - da).abs() > o.steer_jump_rad
                    })
            }
        };
        if split {
            groups.push(vec![i]);
        } else if let Some(g) = groups.last_mut() {
            g.push(i);
        }
    }
    groups
        .into_iter()
        .map(|g| {
            let motion = samples[g[0]].motion;
            let lens: Vec<f64> = g
                .iter()
                .map(|&i| match motion {
                    Motion::Rotate => {
                        angle_diff(samples[i + 1].pose.theta, samples[i].pose.theta).abs()
                    }
                    _ => samples[i + 1].s_m - samples[i].s_m,
                })
                .collect();
            let step = match motion {
                Motion::Rotate => o.max_rotation_step_rad,
                _ => o.max_spacing_m,
            };
            let mut pieces: Vec<usize> = lens
                .iter()
                .map(|&l| ((l / step - 1e-9).ceil() as usize).max(1))
                .collect();
            let total: usize = pieces.iter().sum();
            if total < o.min_segment_intervals {
                let factor = o.min_segment_intervals.div_ceil(total);
                for p in pieces.iter_mut() {
                    *p *= factor;
                }
            }
            let mut nodes = Vec::new();
            for (k, &i) in g.iter().enumerate() {
                let a = samples[i];
                let kappa = a.kappa_per_m.unwrap_or(0.0);
                let turn = if motion == Motion::Rotate {
                    turn_of(i)
                } else {
                    0.0
                };
                let sigma = motion.sign();
                for m in 0..pieces[k] {
                    let u = lens[k] * m as f64 / pieces[k] as f64;
                    let pose = match motion {
                        Motion::Rotate => {
                            Pose2::new(a.pose.x, a.pose.y, normalize_angle(a.pose.theta + turn * u))
                        }
                        _ => integrate_exact(a.pose, sigma, sigma * kappa, u),
                    };
                    let s_m = if motion == Motion::Rotate {
                        a.s_m
                    } else {
                        a.s_m + u
                    };
                    nodes.push(Node {
                        pose,
                        s_m,
                        source: i,
                        kappa,
                        turn,
                    });
                }
            }
            let last = g[g.len() - 1];
            let end = samples[last + 1];
            let prev = nodes[nodes.len() - 1];
            nodes.push(Node {
                pose: end.pose,
                s_m: end.s_m,
                source: last + 1,
                ..prev
            });
            Segment {
                motion,
                nodes,
                first_index: g[0],
                last_index: last + 1,
            }
        })
        .collect()
}

/// Builds the program of one segment (limits shrunk by the margin).
fn build_problem(robot: &Robot, seg: &Segment, o: &ProfileOptions) -> SegmentProblem {
    let shrink = 1.0 - o.limit_margin;
    let nodes = &seg.nodes;
    let n = nodes.len();
    let sigma = seg.motion.sign();
    let inf = Bound {
        value: f64::INFINITY,
        limit: Limit::Speed,
    };
    let mut cap = vec![inf; n];
    let mut a_lo = vec![
        Bound {
            value: f64::NEG_INFINITY,
            limit: Limit::Decel,
        };
        n - 1
    ];
    let mut a_hi = vec![
        Bound {
            value: f64::INFINITY,
            limit: Limit::Accel,
        };
        n - 1
    ];
    let mut rows = Vec::new();
    let mut ds = Vec::with_capacity(n - 1);
    // Caps that hold on a whole interval are applied at both of its ends.
    let cap_interval = |cap: &mut Vec<Bound>, i: usize, value: f64, limit: Limit| {
        cap[i].tighten(value, limit);
        cap[i + 1].tighten(value, limit);
    };
    match (&robot.platform, seg.motion) {
        (Platform::DiffDrive(d), Motion::Rotate) => {
            let half = 0.5 * d.track_width_m;
            let rim = d.max_rim_speed_mps() * shrink;
            let rim_acc = d.wheel_radius_m * d.max_wheel_accel_radps2 * shrink;
            for i in 0..n - 1 {
                ds.push(half * angle_diff(nodes[i + 1].pose.theta, nodes[i].pose.theta).abs());
                cap_interval(&mut cap, i, rim * rim, Limit::WheelSpeed);
                if let Some(w) = d.limits.max_yaw_rate_radps {
                    let p = w * half * shrink;
                    cap_interval(&mut cap, i, p * p, Limit::YawRate);
                }
                a_hi[i].tighten(rim_acc, Limit::WheelAccel);
                a_lo[i] = Bound {
                    value: -rim_acc,
                    limit: Limit::WheelAccel,
                };
            }
        }
        (Platform::DiffDrive(d), _) => {
            diff_drive_translation(d, seg, shrink, &mut cap, &mut a_lo, &mut a_hi, &mut rows);
            for i in 0..n - 1 {
                ds.push(nodes[i + 1].s_m - nodes[i].s_m);
            }
            // Coupled wheel-acceleration rows need ds: fill them now.
            for row in rows.iter_mut() {
                let dsi = ds[row.interval];
                row.coef_b0 /= dsi;
                row.coef_b1 /= dsi;
            }
        }
        (Platform::Car(c), _) => {
            let vmax = if sigma > 0.0 {
                (c.max_speed_mps, Limit::Speed)
            } else {
                (c.reverse_speed_limit_mps(), Limit::ReverseSpeed)
            };
            let steer: Vec<f64> = nodes.iter().map(|nd| steer_of(c, nd.kappa)).collect();
            for i in 0..n - 1 {
                let dsi = nodes[i + 1].s_m - nodes[i].s_m;
                ds.push(dsi);
                let v = vmax.0 * shrink;
                cap_interval(&mut cap, i, v * v, vmax.1);
                let k = nodes[i].kappa.abs();
                if k > 0.0 {
                    cap_interval(
                        &mut cap,
                        i,
                        c.max_lateral_accel_mps2 * shrink / k,
                        Limit::LateralAccel,
                    );
                }
                if let Some(rate) = c.max_steer_rate_radps {
                    // The last node carries the arriving steering angle: no change there.
                    let dd = if i + 1 == n - 1 {
                        0.0
                    } else {
                        (steer[i + 1] - steer[i]).abs()
                    };
                    if dd > 0.0 {
                        let v = dsi * rate * shrink / dd;
                        cap_interval(&mut cap, i, v * v, Limit::SteerRate);
                    }
                }
                a_hi[i].tighten(c.max_accel_mps2 * shrink, Limit::Accel);
                a_lo[i] = Bound {
                    value: -c.max_decel_mps2 * shrink,
                    limit: Limit::Decel,
                };
            }
        }
    }
    let mut problem = SegmentProblem {
        ds,
        cap,
        a_lo,
        a_hi,
        rows,
        objective_scale: 1.0,
        time_scale: 1.0,
        b_ref: 1.0,
    };
    // Scale the objective by what this segment can reach (not by the caps alone), so that a
    // 1 mm segment is solved as accurately as a 100 m one.
    let reachable = forward_backward(&problem)
        .into_iter()
        .fold(0.0f64, f64::max);
    let length: f64 = problem.ds.iter().sum();
    if reachable > 0.0 && length > 0.0 {
        problem.b_ref = reachable;
        problem.objective_scale = 1.0 / (reachable * length);
        problem.time_scale = reachable.sqrt() / length;
    }
    problem
}

fn diff_drive_translation(
    d: &DiffDrive,
    seg: &Segment,
    shrink: f64,
    cap: &mut [Bound],
    a_lo: &mut [Bound],
    a_hi: &mut [Bound],
    rows: &mut Vec<LinearRow>,
) {
    let nodes = &seg.nodes;
    let n = nodes.len();
    let sigma = seg.motion.sign();
    let half = 0.5 * d.track_width_m;
    let rim = d.max_rim_speed_mps() * shrink;
    let rim_acc = d.wheel_radius_m * d.max_wheel_accel_radps2 * shrink;
    let l = &d.limits;
    let (vmax, vlimit) = if sigma > 0.0 {
        (l.max_speed_mps, Limit::Speed)
    } else {
        (l.max_reverse_speed_mps, Limit::ReverseSpeed)
    };
    for i in 0..n - 1 {
        let k = nodes[i].kappa;
        let mut cap_both = |value: f64, limit: Limit| {
            cap[i].tighten(value, limit);
            cap[i + 1].tighten(value, limit);
        };
        let u = rim / (1.0 + k.abs() * half);
        cap_both(u * u, Limit::WheelSpeed);
        if let Some(v) = vmax {
            cap_both((v * shrink).powi(2), vlimit);
        }
        if k != 0.0 {
            if let Some(w) = l.max_yaw_rate_radps {
                cap_both((w * shrink / k.abs()).powi(2), Limit::YawRate);
            }
            if let Some(a) = l.max_lateral_accel_mps2 {
                cap_both(a * shrink / k.abs(), Limit::LateralAccel);
            }
        }
        if let Some(a) = l.max_accel_mps2 {
            a_hi[i].tighten(a * shrink, Limit::Accel);
        }
        if let Some(a) = l.max_decel_mps2 {
            a_lo[i] = Bound {
                value: -a * shrink,
                limit: Limit::Decel,
            };
        }
        // Wheel accelerations between samples i and i + 1. Rim speed at a sample is
        // c sdot with c = sigma (1 +- kappa L/2) of the interval leaving it. The finite
        // difference over dt_i is c_i a_i + dc g / ds_i with g = sdot_{i+1} (sdot_i +
        // sdot_{i+1}) / 2, which lies in [b_{i+1} / 2, (b_i + 3 b_{i+1}) / 4]; the extremes
        // are linear in b and bound it from both sides.
        let k_next = if i + 1 == n - 1 {
            k
        } else {
            nodes[i + 1].kappa
        };
        // A coupled term that is tiny even at the largest speed (curvature noise of a
        // reconstructed arc) is folded into the bound on a instead: |c a| <= A - |dc| g_max / ds.
        let ds = nodes[i + 1].s_m - nodes[i].s_m;
        let g_max = cap[i].value.max(cap[i + 1].value);
        let mut a_bound = f64::INFINITY;
        for w in [1.0, -1.0] {
            let c = sigma * (1.0 + w * k * half);
            let dc = sigma * w * (k_next - k) * half;
            let coupled = dc.abs() * g_max / ds;
            if coupled <= 1e-3 * rim_acc {
                a_bound = a_bound.min((rim_acc - coupled) / c.abs());
                continue;
            }
            for (g0, g1) in [(0.0, 0.5), (0.25, 0.75)] {
                for side in [1.0, -1.0] {
                    rows.push(LinearRow {
                        interval: i,
                        coef_a: side * c,
                        coef_b0: side * dc * g0,
                        coef_b1: side * dc * g1,
                        limit: rim_acc,
                        kind: Limit::WheelAccel,
                    });
                }
            }
        }
        if a_bound.is_finite() {
            a_hi[i].tighten(a_bound, Limit::WheelAccel);
            if -a_bound > a_lo[i].value {
                a_lo[i] = Bound {
                    value: -a_bound,
                    limit: Limit::WheelAccel,
                };
            }
        }
    }
}

/// Forward/backward integration over caps and acceleration bounds (no coupled rows): the
/// greatest profile under those constraints, an upper bound on any feasible `b`.
fn forward_backward(p: &SegmentProblem) -> Vec<f64> {
    let n = p.cap.len();
    let mut f = vec![0.0; n];
    for i in 0..n - 1 {
        let reach = f[i] + 2.0 * p.ds[i] * p.a_hi[i].value.max(0.0);
        f[i + 1] = reach.min(p.cap[i + 1].value);
    }
    f[n - 1] = 0.0;
    let mut g = f.clone();
    for i in (0..n - 1).rev() {
        let reach = g[i + 1] - 2.0 * p.ds[i] * p.a_lo[i].value.min(0.0);
        g[i] = g[i].min(reach);
    }
    g[0] = 0.0;
    g
}

/// Weights of `(a_{i+1} - a_i)^2` in the objective. The jerk surrogate
/// `J = sum omega_i (a_{i+1} - a_i)^2` with `omega_i = (v_ref + v_floor) / ds_mid` (about
/// `integral jerk^2 dt`, Lipp & Boyd style) is normalised by its value `J_ref` at the
/// forward/backward reference profile, so that `jerk_weight * J / J_ref` is compared with the
/// time surrogate `sum w b / (b_ref S)` (at most 1). The smoothing can then give up at most
/// about `jerk_weight` of that surrogate, for a 1 mm segment as for a 100 m one, for a
/// 0.2 m/s robot as for a 3 m/s car. `v_floor` is capped at a tenth of the segment's
/// reachable speed.
fn jerk_weights(p: &SegmentProblem, reference: &[f64], o: &ProfileOptions) -> Vec<f64> {
    let m = p.ds.len();
    if o.jerk_weight <= 0.0 || m < 2 {
        return Vec::new();
    }
    let floor = o.speed_floor_mps.min(0.1 * p.b_ref.sqrt());
    let a_ref: Vec<f64> = (0..m)
        .map(|i| (reference[i + 1] - reference[i]) / (2.0 * p.ds[i]))
        .collect();
    let omega: Vec<f64> = (0..m - 1)
        .map(|i| (reference[i + 1].max(0.0).sqrt() + floor) / (0.5 * (p.ds[i] + p.ds[i + 1])))
        .collect();
    let j_ref: f64 = omega
        .iter()
        .enumerate()
        .map(|(i, w)| w * (a_ref[i + 1] - a_ref[i]).powi(2))
        .sum();
    if !(j_ref.is_finite() && j_ref > 0.0) {
        return Vec::new();
    }
    omega
        .into_iter()
        .map(|w| o.jerk_weight * w / j_ref)
        .collect()
}

fn interval_time(ds: f64, b0: f64, b1: f64) -> f64 {
    2.0 * ds / (b0.max(0.0).sqrt() + b1.max(0.0).sqrt())
}

/// Time to steer from `from` to `to` at standstill, seconds (0 without a rate limit).
fn dwell_s(robot: &Robot, from_kappa: f64, to_kappa: f64) -> f64 {
    match &robot.platform {
        Platform::Car(c) => match c.max_steer_rate_radps {
            Some(rate) => {
                (steer_of(c, to_kappa) - steer_of(c, from_kappa)).abs() / rate * (1.0 + 1e-9)
            }
            None => 0.0,
        },
        Platform::DiffDrive(_) => 0.0,
    }
}

/// The minimum duration under the caps and acceleration bounds of [`profile_path`], on the
/// same grid, by forward/backward integration (the classic two-pass TOPP; no solver). It
/// leaves out the coupled wheel-acceleration rows at curvature changes, so it is a lower
/// bound on the duration of any feasible profile on that grid, and exact for paths whose
/// curvature changes only at stops. Standstill steering dwells are included.
pub fn minimum_time_bound_s(
    robot: &Robot,
    path: &Path,
    options: &ProfileOptions,
) -> Result<f64, ProfileError> {
    check_options(options)?;
    check_path(robot, path, options)?;
    let segs = segments(robot, path, options);
    let mut total = 0.0;
    for (k, seg) in segs.iter().enumerate() {
        let p = build_problem(robot, seg, options);
        let b = forward_backward(&p);
        total += (0..p.ds.len())
            .map(|i| interval_time(p.ds[i], b[i], b[i + 1]))
            .sum::<f64>();
        if k + 1 < segs.len() {
            let next = &segs[k + 1];
            total += dwell_s(
                robot,
                seg.nodes[seg.nodes.len() - 1].kappa,
                next.nodes[0].kappa,
            );
        }
    }
    Ok(total)
}

/// Checks a solved `b` against the program's constraints with the solver out of the loop.
fn verify(p: &SegmentProblem, seg: &Segment, b: &[f64]) -> Result<(), ProfileError> {
    const TOL: f64 = 1e-6;
    let violated = |limit, i: usize, value: f64, bound: f64| ProfileError::LimitViolated {
        limit,
        index: seg.nodes[i].source,
        s_m: seg.nodes[i].s_m,
        value,
        bound,
    };
    for (j, c) in p.cap.iter().enumerate() {
        if b[j] > c.value * (1.0 + TOL) {
            return Err(violated(c.limit, j, b[j], c.value));
        }
    }
    let a: Vec<f64> = (0..p.ds.len())
        .map(|i| (b[i + 1] - b[i]) / (2.0 * p.ds[i]))
        .collect();
    for (i, (&ai, (lo, hi))) in a.iter().zip(p.a_lo.iter().zip(&p.a_hi)).enumerate() {
        let scale = hi.value.abs().min(lo.value.abs()).max(1e-12);
        if ai > hi.value + TOL * scale {
            return Err(violated(hi.limit, i, ai, hi.value));
        }
        if ai < lo.value - TOL * scale {
            return Err(violated(lo.limit, i, ai, lo.value));
        }
    }
    for r in &p.rows {
        let i = r.interval;
        let value = r.coef_a * a[i] + r.coef_b0 * b[i] + r.coef_b1 * b[i + 1];
        if value > r.limit * (1.0 + TOL) {
            return Err(violated(r.kind, i, value, r.limit));
        }
    }
    Ok(())
}

/// The limit that binds the reference profile at the most samples of a segment, with the
/// first place where it binds.
fn binding_description(p: &SegmentProblem, seg: &Segment) -> String {
    let b = forward_backward(p);
    let mut counts: Vec<(Limit, usize, usize)> = Vec::new();
    for (j, (bj, cap)) in b.iter().zip(&p.cap).enumerate() {
        if cap.value.is_finite() && *bj > 0.0 && *bj >= cap.value * (1.0 - 1e-9) {
            match counts.iter_mut().find(|(l, _, _)| *l == cap.limit) {
                Some(entry) => entry.1 += 1,
                None => counts.push((cap.limit, 1, j)),
            }
        }
    }
    match counts.iter().max_by_key(|(_, n, _)| *n) {
        Some(&(limit, n, j)) => format!(
            "{} at {n} samples, first at path sample {} (s = {} m)",
            limit.key(),
            seg.nodes[j].source,
            seg.nodes[j].s_m
        ),
        None => "the acceleration limits (no speed cap is reached)".to_string(),
    }
}

/// Computes a near time-optimal, smooth velocity profile of `path` for `robot` within every
/// platform limit (see the module docs for the program). Zero speed at start, goal, cusps
/// and rotation pivots.
pub fn profile_path(
    robot: &Robot,
    path: &Path,
    options: &ProfileOptions,
) -> Result<Trajectory, ProfileError> {
    check_options(options)?;
    check_path(robot, path, options)?;
    let segs = segments(robot, path, options);
    if segs.is_empty() {
        // Only rotations by a zero angle: the robot stays where it is.
        let first = path.samples[0];
        let node = Node {
            pose: first.pose,
            s_m: first.s_m,
            source: 0,
            kappa: first.kappa_per_m.unwrap_or(0.0),
            turn: 0.0,
        };
        let sample = make_sample(robot, 0.0, &node, first.motion, first.kappa_per_m, 0.0, 0.0);
        return Ok(Trajectory {
            model: robot.platform.model_name(),
            samples: vec![sample],
            duration_s: 0.0,
            solver: SolverReport {
                solver: "clarabel",
                program: program_name(options),
                status: "solved",
                iterations: 0,
                objective: 0.0,
                segments: 0,
                variables: 0,
                constraints: 0,
            },
        });
    }
    let mut report = SolverReport {
        solver: "clarabel",
        program: program_name(options),
        status: "solved",
        iterations: 0,
        objective: 0.0,
        segments: segs.len(),
        variables: 0,
        constraints: 0,
    };
    let mut samples: Vec<TrajectorySample> = Vec::new();
    let mut t = 0.0;
    for (k, seg) in segs.iter().enumerate() {
        let p = build_problem(robot, seg, options);
        let reference = forward_backward(&p);
        let jerk = jerk_weights(&p, &reference, options);
        let min_time = options.objective == Objective::MinTime;
        let fail = |status| ProfileError::SolverFailed {
            status,
            segment: k,
            first_index: seg.first_index,
            last_index: seg.last_index,
            s_from_m: seg.nodes[0].s_m,
            s_to_m: seg.nodes[seg.nodes.len() - 1].s_m,
            binding: binding_description(&p, seg),
        };
        let out = solve::solve_segment(&p, &jerk, options.max_iterations, min_time)
            .map_err(|_| fail("setup_failed"))?;
        if !out.ok {
            return Err(fail(out.status));
        }
        if out.status != "solved" {
            report.status = out.status;
        }
        report.iterations += out.iterations;
        report.objective += out.objective;
        report.variables += out.variables;
        report.constraints += out.rows;
        // Project away solver noise: 0 <= b <= cap (caps are already shrunk by the margin).
        let b: Vec<f64> = out
            .b
            .iter()
            .zip(&p.cap)
            .map(|(&b, c)| b.clamp(0.0, c.value))
            .collect();
        verify(&p, seg, &b)?;
        if b[1..b.len() - 1].iter().any(|&bj| bj <= 0.0) {
            return Err(fail("zero_speed"));
        }
        // Emit samples.
        let n = seg.nodes.len();
        if k > 0 {
            let prev = samples.pop();
            if let Some(prev) = prev {
                let dwell = dwell_s(robot, prev.kappa_per_m.unwrap_or(0.0), seg.nodes[0].kappa);
                if dwell > 0.0 {
                    samples.push(prev);
                    t += dwell;
                }
            }
        }
        for (j, nd) in seg.nodes.iter().enumerate() {
            if j > 0 {
                t += interval_time(p.ds[j - 1], b[j - 1], b[j]);
            }
            let sdot = b[j].sqrt();
            let (v, omega, kappa) = match seg.motion {
                Motion::Rotate => {
                    let half = robot.as_diff_drive().map_or(1.0, |d| 0.5 * d.track_width_m);
                    (0.0, nd.turn * sdot / half, None)
                }
                m => {
                    let v = m.sign() * sdot;
                    (v, nd.kappa * v, Some(nd.kappa))
                }
            };
            let motion = if j + 1 == n && k + 1 < segs.len() {
                segs[k + 1].motion
            } else {
                seg.motion
            };
            samples.push(make_sample(robot, t, nd, motion, kappa, v, omega));
        }
    }
    // Steering rates to the next sample.
    if let Platform::Car(_) = robot.platform {
        for i in 0..samples.len() {
            let rate = if i + 1 < samples.len() {
                let (a, b) = (&samples[i], &samples[i + 1]);
                (b.steer_rad.unwrap_or(0.0) - a.steer_rad.unwrap_or(0.0)) / (b.t_s - a.t_s)
            } else {
                0.0
            };
            samples[i].steer_rate_radps = Some(rate);
        }
    }
    Ok(Trajectory {
        model: robot.platform.model_name(),
        duration_s: t,
        samples,
        solver: report,
    })
}

fn program_name(o: &ProfileOptions) -> &'static str {
    match (o.objective, o.jerk_weight > 0.0) {
        (Objective::MinTime, _) => "socp",
        (Objective::MaxSpeed, false) => "lp",
        (Objective::MaxSpeed, true) => "qp",
    }
}

fn make_sample(
    robot: &Robot,
    t_s: f64,
    nd: &Node,
    motion: Motion,
    kappa: Option<f64>,
    v: f64,
    omega: f64,
) -> TrajectorySample {
    let mut s = TrajectorySample {
        t_s,
        pose: nd.pose,
        s_m: nd.s_m,
        motion,
        kappa_per_m: kappa,
        v_mps: v,
        omega_radps: omega,
        wheel_left_radps: None,
        wheel_right_radps: None,
        steer_rad: None,
        steer_rate_radps: None,
    };
    match &robot.platform {
        Platform::DiffDrive(d) => {
            let (wl, wr) = d.wheels_of_twist(v, omega);
            s.wheel_left_radps = Some(wl);
            s.wheel_right_radps = Some(wr);
        }
        Platform::Car(c) => {
            s.steer_rad = Some(steer_of(c, kappa.unwrap_or(0.0)));
        }
    }
    s
}

impl Trajectory {
    /// Zero-order-hold commands (DESIGN §5 `rollout` semantics: a row holds until the next
    /// row's `t_s`; the last row marks the end) that reproduce the path exactly under
    /// [`crate::robot::kinematics::rollout`] with exact integration. Between two samples the
    /// held twist is the interval mean: speed `(v_k + v_{k+1}) / 2` (speed is linear in time
    /// inside an interval) with the interval's curvature, or for a rotation the mean yaw rate
    /// `(omega_k + omega_{k+1}) / 2`. Cars get `steer_rad` of the sample.
    pub fn hold_commands(&self, robot: &Robot) -> Vec<TimedCommand> {
        let mut out = Vec::with_capacity(self.samples.len());
        for w in self.samples.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let v = 0.5 * (a.v_mps + b.v_mps);
            let command = match (&robot.platform, a.kappa_per_m) {
                (Platform::DiffDrive(d), Some(k)) => {
                    let (l, r) = d.wheels_of_twist(v, k * v);
                    Command::Wheels {
                        wheel_left_radps: l,
                        wheel_right_radps: r,
                    }
                }
                (Platform::DiffDrive(d), None) => {
                    let (l, r) = d.wheels_of_twist(0.0, 0.5 * (a.omega_radps + b.omega_radps));
                    Command::Wheels {
                        wheel_left_radps: l,
                        wheel_right_radps: r,
                    }
                }
                (Platform::Car(_), _) => Command::Steer {
                    v_mps: v,
                    steer_rad: a.steer_rad.unwrap_or(0.0),
                },
            };
            out.push(TimedCommand {
                t_s: a.t_s,
                command,
            });
        }
        if let Some(last) = self.samples.last() {
            let command = match &robot.platform {
                Platform::DiffDrive(_) => Command::Wheels {
                    wheel_left_radps: 0.0,
                    wheel_right_radps: 0.0,
                },
                Platform::Car(_) => Command::Steer {
                    v_mps: 0.0,
                    steer_rad: last.steer_rad.unwrap_or(0.0),
                },
            };
            out.push(TimedCommand {
                t_s: last.t_s,
                command,
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_backward_is_bang_bang_on_a_straight() {
        // 10 intervals of 0.1 m, accel 1, decel 2, cap 1: b rises 0.2 per interval.
        let p = SegmentProblem {
            ds: vec![0.1; 10],
            cap: vec![
                Bound {
                    value: 1.0,
                    limit: Limit::Speed
                };
                11
            ],
            a_lo: vec![
                Bound {
                    value: -2.0,
                    limit: Limit::Decel
                };
                10
            ],
            a_hi: vec![
                Bound {
                    value: 1.0,
                    limit: Limit::Accel
                };
                10
            ],
            rows: vec![],
            objective_scale: 1.0,
            time_scale: 1.0,
            b_ref: 1.0,
        };
        let b = forward_backward(&p);
        assert!((b[1] - 0.2).abs() < 1e-12 && (b[4] - 0.8).abs() < 1e-12);
        assert_eq!(b[5], 1.0);
        assert!((b[9] - 0.4).abs() < 1e-12 && b[10] == 0.0);
    }
}

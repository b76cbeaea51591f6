//! Why no profile was produced: [`ProfileError`], its failure label and kind, and the
//! violation kind of each [`Limit`].

use super::Limit;
use crate::failure::Label;
use crate::path::PathError;
use crate::robot::RobotError;

/// Why no profile was produced. Each variant names the place (path sample index and `s_m`)
/// and the values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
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
    /// Resampling would need more samples than [`ProfileOptions::max_samples`](super::ProfileOptions::max_samples).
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
    /// Neither the solver nor the exact time-optimal pass gave a profile that passes the
    /// verification (a bug or numerical trouble; a solver failure alone falls back to the
    /// pass and is reported in [`SolverReport::status`](super::SolverReport::status)).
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
    /// curvature beyond the steering), `evaluation_error` when kinoplan failed itself (the
    /// solver and the exact pass both failed, or a profile broke a limit after solving: a
    /// bug or numerical trouble, never a claim that the path is infeasible, since every path
    /// that passes the checks above has a feasible profile), and `invalid_input` for a
    /// malformed path, robot or option (the plan record's `status` of that name).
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
                Label::EvaluationError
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

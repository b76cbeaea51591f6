//! Reading the motion between two consecutive poses: the one reading that
//! [`crate::path::Path::from_poses`] (and so the velocity profile) and the feasibility checker
//! both use.

use crate::geom::{Pose2, angle_diff};

use super::Motion;

/// Positions closer than this (metres) are read as the same point by default (see
/// [`ReadingOptions`]): the motion between them is a rotation in place, or nothing.
pub const DEFAULT_POSITION_TOLERANCE_M: f64 = 1e-6;

/// Heading changes up to this (radians) are read as no change by default (poses written with
/// 5 or more decimals, float32 quaternions).
pub const DEFAULT_HEADING_NOISE_RAD: f64 = 1e-5;

/// How two consecutive poses are read as a motion: the one reading that [`crate::path::Path::from_poses`]
/// (and so the velocity profile) and the feasibility checker both use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadingOptions {
    /// Positions closer than this are the same point, metres.
    /// Default [`DEFAULT_POSITION_TOLERANCE_M`].
    pub position_tolerance_m: f64,
    /// At the same point, heading changes up to this are no motion, radians; on translations
    /// they decide whether the long reading is considered. Default
    /// [`DEFAULT_HEADING_NOISE_RAD`].
    pub heading_noise_rad: f64,
    /// The gear the robot must keep, if any: `Some(Motion::Forward)` for a forward-only robot.
    /// Default `None`.
    pub gear: Option<Motion>,
    /// With a gear to keep: a step that looks like the other gear is read as the rest of its
    /// circle in the kept gear when that circle's radius is at most this, metres, or the
    /// heading turns by more than 90 degrees. Default 0 (only the 90-degree rule).
    pub loop_radius_m: f64,
}

impl Default for ReadingOptions {
    fn default() -> Self {
        ReadingOptions {
            position_tolerance_m: DEFAULT_POSITION_TOLERANCE_M,
            heading_noise_rad: DEFAULT_HEADING_NOISE_RAD,
            gear: None,
            loop_radius_m: 0.0,
        }
    }
}

/// One motion read from two consecutive poses (see [`read_step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepReading {
    /// No motion.
    Still,
    /// Rotation in place by a signed angle.
    Rotate {
        /// The angle, radians (positive counter-clockwise).
        angle_rad: f64,
    },
    /// A translation along an arc (or a straight, curvature 0).
    Drive {
        /// +1 forward, -1 reverse.
        sigma: f64,
        /// Travelled length (positive), metres.
        length_m: f64,
        /// Curvature (the sign convention of [`super::PathSample::kappa_per_m`]), 1/m.
        kappa_per_m: f64,
        /// Heading change of the reading used, radians (may exceed pi in magnitude).
        dtheta_rad: f64,
        /// Displacement across the mean heading, metres: 0 for poses on an exact arc.
        lateral_m: f64,
        /// Displacement along the mean heading (absolute), metres.
        along_m: f64,
        /// Chord length, metres.
        chord_m: f64,
    },
}

impl StepReading {
    /// The travelled length, metres (0 unless driving).
    pub fn length_m(&self) -> f64 {
        match *self {
            StepReading::Drive { length_m, .. } => length_m,
            _ => 0.0,
        }
    }
}

/// Reads the motion from `a` to `b` (`dtheta` = the shortest signed heading change):
/// - positions closer than [`ReadingOptions::position_tolerance_m`]: a rotation in place by
///   `dtheta`, or no motion when `|dtheta| <=` [`ReadingOptions::heading_noise_rad`];
/// - otherwise the constant-curvature arc whose chord points along the *mean* heading
///   `theta_a + dtheta / 2`: the gear is the sign of the displacement along it, the length
///   `chord * (dtheta/2) / sin(dtheta/2)`, the curvature `dtheta / (signed length)`; the
///   displacement across the mean heading is the lateral offset (none on an exact arc).
///
/// From two poses alone, an arc turning by `dtheta` in one gear and the rest of the same
/// circle (turning by `dtheta -+ 2 pi`) in the other gear are both possible. The short reading
/// is used, except when the robot must keep a gear ([`ReadingOptions::gear`]), the short
/// reading has the other gear, and the step turns by more than 90 degrees or lies on a circle
/// of radius at most [`ReadingOptions::loop_radius_m`]: then the long reading in the kept gear.
pub fn read_step(a: &Pose2, b: &Pose2, o: &ReadingOptions) -> StepReading {
    let r = a.relative(b);
    let chord = r.x.hypot(r.y);
    let dth = angle_diff(b.theta, a.theta);
    if chord <= o.position_tolerance_m {
        return if dth.abs() <= o.heading_noise_rad {
            StepReading::Still
        } else {
            StepReading::Rotate { angle_rad: dth }
        };
    }
    let reading = |dth: f64| {
        let half = 0.5 * dth;
        let (s, c) = half.sin_cos();
        let along = r.x * c + r.y * s;
        let lateral = -r.x * s + r.y * c;
        let sigma = if along >= 0.0 { 1.0 } else { -1.0 };
        let ratio = if half.abs() < 1e-6 {
            1.0 + half * half / 6.0
        } else {
            (half / s).abs()
        };
        let length = chord * ratio;
        StepReading::Drive {
            sigma,
            length_m: length,
            kappa_per_m: sigma * dth / length,
            dtheta_rad: dth,
            lateral_m: lateral,
            along_m: along.abs(),
            chord_m: chord,
        }
    };
    let short = reading(dth);
    if let (StepReading::Drive { sigma, .. }, Some(gear)) = (short, o.gear) {
        let gear_sign = gear.sign();
        if gear_sign != 0.0 && sigma != gear_sign && dth.abs() > o.heading_noise_rad {
            let long = reading(dth - std::f64::consts::TAU * dth.signum());
            let loop_ok = match long {
                StepReading::Drive { kappa_per_m, .. } => {
                    kappa_per_m.abs() * o.loop_radius_m >= 1.0
                }
                _ => false,
            };
            if dth.abs() > std::f64::consts::FRAC_PI_2 || loop_ok {
                return long;
            }
        }
    }
    short
}

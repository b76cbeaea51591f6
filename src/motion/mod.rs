//! One motion vocabulary: the motions a planar robot drives (a straight, a constant-curvature
//! arc, a rotation in place), their one closed form, the reading of a motion from two poses,
//! and the sampling of motions into path samples.
//!
//! Entry points: [`Primitive`] (a motion from a start pose: [`Primitive::pose_at`],
//! [`Primitive::end_pose`]), [`displace`] (the closed form every integrator of the crate uses:
//! primitives, steering curves, constant body twists), [`read_step`] (two poses -> the motion
//! between them, [`StepReading`]), [`sample_chain`] and [`poses_along`] (motions -> samples),
//! [`Motion`] and [`PathSample`] (the sample of DESIGN §6).
//!
//! Sign conventions: lengths are signed (negative = reverse gear), angles counter-clockwise;
//! a positive curvature turns left when driving forward, and `kappa = dtheta / d(signed
//! displacement)` (so the yaw rate is `kappa v` with the signed speed `v`).

mod read;
mod sample;

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::geom::Pose2;

pub use read::{
    DEFAULT_HEADING_NOISE_RAD, DEFAULT_POSITION_TOLERANCE_M, ReadingOptions, StepReading, read_step,
};
pub use sample::{poses_along, sample_chain};

/// `sin(u) / u`, accurate for every `u` including 0.
#[inline]
pub fn sinc(u: f64) -> f64 {
    if u.abs() < 1e-4 {
        let u2 = u * u;
        1.0 - u2 / 6.0 + u2 * u2 / 120.0
    } else {
        u.sin() / u
    }
}

/// The pose after moving the reference point by the signed length `ds_m` while the heading
/// turns by `dtheta_rad` at a constant rate: a straight (`dtheta = 0`), an exact circular
/// arc, or a rotation in place (`ds = 0`). Written through the chord `ds sinc(dtheta / 2)`
/// along the mean heading, so it stays exact as the curvature goes to 0. The heading is not
/// normalised.
#[inline]
pub fn displace(start: &Pose2, ds_m: f64, dtheta_rad: f64) -> Pose2 {
    let chord = ds_m * sinc(0.5 * dtheta_rad);
    let mid = start.theta + 0.5 * dtheta_rad;
    Pose2::new(
        start.x + chord * mid.cos(),
        start.y + chord * mid.sin(),
        start.theta + dtheta_rad,
    )
}

/// How the robot moves from one sample to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// Driving forward along the heading.
    Forward,
    /// Driving backward along the heading.
    Reverse,
    /// Rotating in place (differential drive only).
    Rotate,
}

impl Motion {
    /// The direction sign: +1 forward, -1 reverse, 0 rotate.
    pub fn sign(self) -> f64 {
        match self {
            Motion::Forward => 1.0,
            Motion::Reverse => -1.0,
            Motion::Rotate => 0.0,
        }
    }

    /// The name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            Motion::Forward => "forward",
            Motion::Reverse => "reverse",
            Motion::Rotate => "rotate",
        }
    }
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One sample of a path: exactly the `path` sample of the plan record (DESIGN §6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PathSample {
    /// The pose of the reference point.
    #[serde(flatten)]
    pub pose: Pose2,
    /// Distance travelled by the reference point from the start, metres.
    pub s_m: f64,
    /// Curvature of the motion leaving this sample, 1/m; `None` for a rotation in place.
    pub kappa_per_m: Option<f64>,
    /// The motion leaving this sample.
    pub motion: Motion,
}

/// One motion primitive from a start pose. Signed lengths: negative = reverse gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// A straight segment along the heading.
    Straight {
        /// Signed length, metres (negative = backwards).
        length_m: f64,
    },
    /// A constant-curvature arc (positive curvature turns left when driving forward).
    Arc {
        /// Curvature, 1/m.
        curvature_per_m: f64,
        /// Signed arc length of the reference point, metres (negative = backwards).
        length_m: f64,
    },
    /// An in-place rotation about the reference point.
    Rotate {
        /// Signed angle, radians (positive = counter-clockwise).
        angle_rad: f64,
    },
}

impl Primitive {
    /// Whether every parameter is finite.
    pub fn is_finite(&self) -> bool {
        match *self {
            Primitive::Straight { length_m } => length_m.is_finite(),
            Primitive::Arc {
                curvature_per_m,
                length_m,
            } => curvature_per_m.is_finite() && length_m.is_finite(),
            Primitive::Rotate { angle_rad } => angle_rad.is_finite(),
        }
    }

    /// The pose after the signed parameter `at` (arc length, or angle for rotations) from
    /// `start`, in closed form ([`displace`]). The heading is not normalised.
    pub fn pose_at(&self, start: &Pose2, at: f64) -> Pose2 {
        match *self {
            Primitive::Straight { .. } => displace(start, at, 0.0),
            Primitive::Arc {
                curvature_per_m, ..
            } => displace(start, at, curvature_per_m * at),
            Primitive::Rotate { .. } => displace(start, 0.0, at),
        }
    }

    /// The motion kind: forward or reverse by the sign of the length, or a rotation.
    #[inline]
    pub fn motion(&self) -> Motion {
        match *self {
            Primitive::Rotate { .. } => Motion::Rotate,
            Primitive::Straight { length_m } | Primitive::Arc { length_m, .. } => {
                if length_m < 0.0 {
                    Motion::Reverse
                } else {
                    Motion::Forward
                }
            }
        }
    }

    /// The curvature of a translation (0 on a straight), 1/m; `None` for a rotation.
    pub fn curvature_per_m(&self) -> Option<f64> {
        match *self {
            Primitive::Straight { .. } => Some(0.0),
            Primitive::Arc {
                curvature_per_m, ..
            } => Some(curvature_per_m),
            Primitive::Rotate { .. } => None,
        }
    }

    /// The end pose (heading normalised).
    pub fn end_pose(&self, start: &Pose2) -> Pose2 {
        self.pose_at(start, self.signed_extent()).normalized()
    }

    /// The signed length (m) or angle (rad) of the primitive.
    pub fn signed_extent(&self) -> f64 {
        match *self {
            Primitive::Straight { length_m } | Primitive::Arc { length_m, .. } => length_m,
            Primitive::Rotate { angle_rad } => angle_rad,
        }
    }

    /// Speed of the body point `q` per unit of the motion parameter.
    #[inline]
    pub fn point_speed(&self, q: [f64; 2]) -> f64 {
        match *self {
            Primitive::Straight { .. } => 1.0,
            Primitive::Arc {
                curvature_per_m: k, ..
            } => {
                let (a, b) = (1.0 - k * q[1], k * q[0]);
                (a * a + b * b).sqrt()
            }
            Primitive::Rotate { .. } => (q[0] * q[0] + q[1] * q[1]).sqrt(),
        }
    }

    /// |yaw rate| per unit parameter.
    pub fn yaw_rate(&self) -> f64 {
        match *self {
            Primitive::Straight { .. } => 0.0,
            Primitive::Arc {
                curvature_per_m, ..
            } => curvature_per_m.abs(),
            Primitive::Rotate { .. } => 1.0,
        }
    }
}

//! Planar geometry: poses in SE(2), normalised angles and discrete heading bins.
//!
//! Entry points: [`Pose2`], [`normalize_angle`], [`angle_diff`], [`HeadingBins`].
//!
//! Conventions (DESIGN §3): metres and radians; world frame x east, y north; headings
//! counter-clockwise from +x, normalised to (-pi, pi]. This module depends on `std` and
//! nalgebra only.

pub(crate) mod polygon;

use std::f64::consts::{PI, TAU};

use nalgebra::{Isometry2, Point2, Vector2};
use serde::{Deserialize, Serialize};

/// Normalises an angle to the half-open interval (-pi, pi].
///
/// Non-finite input is returned unchanged (NaN stays NaN) so that callers can detect it.
#[inline]
pub fn normalize_angle(theta_rad: f64) -> f64 {
    if !theta_rad.is_finite() {
        return theta_rad;
    }
    let mut a = theta_rad;
    if !(-PI < a && a <= PI) {
        a = a.rem_euclid(TAU); // [0, 2pi)
        if a > PI {
            a -= TAU;
        }
    }
    a
}

/// The signed smallest rotation from `from_rad` to `to_rad`, in (-pi, pi].
#[inline]
pub fn angle_diff(to_rad: f64, from_rad: f64) -> f64 {
    let d = to_rad - from_rad;
    if d.is_finite() || !(to_rad.is_finite() && from_rad.is_finite()) {
        normalize_angle(d)
    } else {
        // Two finite headings whose difference overflows (such as 1e308 and -1e308).
        normalize_angle(normalize_angle(to_rad) - normalize_angle(from_rad))
    }
}

/// A pose in SE(2): position in metres and heading in radians.
///
/// The heading is kept as given; [`Pose2::normalized`] maps it to (-pi, pi]. Serialised with
/// unit-suffixed keys `x_m`, `y_m`, `theta_rad`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
pub struct Pose2 {
    /// x position, metres.
    #[serde(rename = "x_m")]
    pub x: f64,
    /// y position, metres.
    #[serde(rename = "y_m")]
    pub y: f64,
    /// Heading, radians, counter-clockwise from +x.
    #[serde(rename = "theta_rad")]
    pub theta: f64,
}

impl Pose2 {
    /// A pose from x (m), y (m) and heading (rad).
    #[inline]
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The same pose with its heading normalised to (-pi, pi].
    #[inline]
    pub fn normalized(self) -> Self {
        Self::new(self.x, self.y, normalize_angle(self.theta))
    }

    /// True when all three components are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// The position as a point.
    #[inline]
    pub fn position(&self) -> Point2<f64> {
        Point2::new(self.x, self.y)
    }

    /// The unit heading vector (cos theta, sin theta).
    #[inline]
    pub fn heading_vector(&self) -> Vector2<f64> {
        Vector2::new(self.theta.cos(), self.theta.sin())
    }

    /// The pose as a nalgebra isometry (base frame -> world frame).
    #[inline]
    pub fn to_isometry(&self) -> Isometry2<f64> {
        Isometry2::new(Vector2::new(self.x, self.y), self.theta)
    }

    /// The pose of a nalgebra isometry; the heading is normalised.
    #[inline]
    pub fn from_isometry(iso: &Isometry2<f64>) -> Self {
        Self::new(
            iso.translation.vector.x,
            iso.translation.vector.y,
            iso.rotation.angle(),
        )
    }

    /// Composition `self * local`: the pose `local`, given in this pose's frame, in the
    /// frame this pose is expressed in. The heading is normalised.
    #[inline]
    pub fn compose(&self, local: &Pose2) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        Pose2::new(
            self.x + c * local.x - s * local.y,
            self.y + s * local.x + c * local.y,
            normalize_angle(self.theta + local.theta),
        )
    }

    /// The pose `other` expressed in this pose's frame: `self^-1 * other`. The heading is
    /// normalised. Working relative to a nearby pose keeps precision for large coordinates.
    #[inline]
    pub fn relative(&self, other: &Pose2) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        let dx = other.x - self.x;
        let dy = other.y - self.y;
        Pose2::new(
            c * dx + s * dy,
            -s * dx + c * dy,
            angle_diff(other.theta, self.theta),
        )
    }

    /// Transforms a point from this pose's frame into the outer frame.
    #[inline]
    pub fn transform_point(&self, local: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.theta.sin_cos();
        [
            self.x + c * local[0] - s * local[1],
            self.y + s * local[0] + c * local[1],
        ]
    }

    /// Euclidean distance between the positions of two poses, metres.
    #[inline]
    pub fn distance_m(&self, other: &Pose2) -> f64 {
        (other.x - self.x).hypot(other.y - self.y)
    }
}

/// A uniform partition of headings into `count` bins, bin 0 centred on heading 0.
///
/// Discrete bins and radians never mix silently: convert with [`HeadingBins::bin_of`] and
/// [`HeadingBins::heading_rad`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HeadingBins {
    count: u32,
}

impl HeadingBins {
    /// A partition into `count` bins; `None` when `count` is zero.
    pub fn new(count: u32) -> Option<Self> {
        (count > 0).then_some(Self { count })
    }

    /// The number of bins.
    #[inline]
    pub fn count(&self) -> u32 {
        self.count
    }

    /// The angular width of one bin, radians.
    #[inline]
    pub fn width_rad(&self) -> f64 {
        TAU / self.count as f64
    }

    /// The bin whose centre is nearest to `theta_rad` (any real angle).
    #[inline]
    pub fn bin_of(&self, theta_rad: f64) -> u32 {
        let k = (theta_rad / self.width_rad()).round() as i64;
        k.rem_euclid(self.count as i64) as u32
    }

    /// The heading of the centre of `bin`, normalised to (-pi, pi].
    #[inline]
    pub fn heading_rad(&self, bin: u32) -> f64 {
        normalize_angle((bin % self.count) as f64 * self.width_rad())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_is_half_open() {
        assert_eq!(normalize_angle(PI), PI);
        assert_eq!(normalize_angle(-PI), PI);
        assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(-0.5) + 0.5).abs() < 1e-15);
        assert!((normalize_angle(7.0) - (7.0 - TAU)).abs() < 1e-12);
        assert!(normalize_angle(f64::NAN).is_nan());
    }

    #[test]
    fn compose_and_relative_are_inverse() {
        let a = Pose2::new(1e9, -2e9 + 0.5, 2.9);
        let b = Pose2::new(1e9 + 3.25, -2e9 - 1.0, -3.0);
        let r = a.relative(&b);
        let back = a.compose(&r);
        assert!((back.x - b.x).abs() < 1e-6);
        assert!((back.y - b.y).abs() < 1e-6);
        assert!(angle_diff(back.theta, b.theta).abs() < 1e-12);
        // Precision of the relative pose itself is not lost for large coordinates.
        assert!((r.distance_m(&Pose2::default()) - 3.25f64.hypot(1.5)).abs() < 1e-9);
    }

    #[test]
    fn heading_bins_round_trip() {
        let bins = HeadingBins::new(72).unwrap();
        for k in 0..72 {
            assert_eq!(bins.bin_of(bins.heading_rad(k)), k);
        }
        assert_eq!(bins.bin_of(-bins.width_rad()), 71);
        assert!(HeadingBins::new(0).is_none());
    }
}

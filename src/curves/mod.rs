//! Shortest paths of bounded curvature: Dubins (forward only) and Reeds-Shepp (forward and
//! reverse) steering functions, with exact closed-form poses along the curves.
//!
//! Entry points:
//! - Dubins (Dubins 1957; word classification of Shkel & Lumelsky 2001):
//!   [`dubins_shortest`], [`dubins_all`], [`dubins_length`].
//! - Reeds-Shepp (Reeds & Shepp 1990, all 48 words): [`reeds_shepp_shortest`],
//!   [`reeds_shepp_all`], [`reeds_shepp_length`], [`reeds_shepp_length_bounded`].
//! - Either model by value: [`CurveModel`], [`steer`], [`steer_length`], or a validated
//!   [`Steering`] (model + radius) for callers that query many pairs.
//! - A curve: [`Curve`] with [`Curve::length_m`], [`Curve::pose_at`], [`Curve::end_pose`],
//!   [`Curve::sample`]; its parts [`Segment`], [`Steer`], [`Gear`], [`CurveSample`].
//!
//! References:
//! - L. E. Dubins, "On curves of minimal length with a constraint on average curvature, and
//!   with prescribed initial and terminal positions and tangents", American Journal of
//!   Mathematics 79(3), 1957.
//! - J. A. Reeds and L. A. Shepp, "Optimal paths for a car that goes both forwards and
//!   backwards", Pacific Journal of Mathematics 145(2), 1990.
//! - A. M. Shkel and V. Lumelsky, "Classification of the Dubins set", Robotics and
//!   Autonomous Systems 34, 2001.
//!
//! Conventions. Every query is solved in the frame of the start pose, scaled by the radius
//! (so poses with coordinates near 1e9 m lose no precision in the solver); the answer is in
//! metres. A segment's `length_m` is metres of travel (never negative); its [`Gear`] says
//! whether it is driven forwards or in reverse; its [`Steer`] is the turn direction of the
//! *path* (`Left` = counter-clockwise heading change when driven forwards). Every arc has
//! curvature exactly `1 / radius_m`.
//!
//! Words. [`Curve::word`] names the segment sequence: for Dubins the three letters
//! (`"LSL"`, `"LSR"`, `"RSL"`, `"RSR"`, `"RLR"`, `"LRL"`); for Reeds-Shepp each letter
//! followed by `p` (forward) or `m` (reverse), e.g. `"LpSpRm"`, as in Reeds & Shepp's
//! `L+ S+ R-`. Segments of zero length are kept in the word, so the family is visible.
//!
//! Invalid input (a non-finite pose component, a radius that is not a finite positive
//! number): the `*_shortest` functions return `None`, the `*_all` functions an empty
//! vector, the `*_length` functions `f64::INFINITY`; [`steer`] returns the reason as a
//! [`CurveError`]. Nothing here panics.
//!
//! Endpoint exactness: in the start frame, the end pose of every returned curve equals the
//! goal within about 1e-12 (1 + length) m and 1e-12 rad. In world coordinates the error is
//! that plus the rounding of the coordinates themselves (one ulp of 1e9 m is 1.2e-7 m).

mod curve;
pub mod dubins;
pub mod reeds_shepp;

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::geom::{Pose2, normalize_angle};

pub use curve::{Curve, CurveSample};
pub use dubins::{dubins_all, dubins_length, dubins_shortest};
pub use reeds_shepp::{
    reeds_shepp_all, reeds_shepp_length, reeds_shepp_length_bounded, reeds_shepp_shortest,
};

/// Turn direction of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Steer {
    /// Arc of radius `radius_m` turning left (counter-clockwise when driven forwards).
    Left,
    /// Straight line.
    Straight,
    /// Arc of radius `radius_m` turning right (clockwise when driven forwards).
    Right,
}

impl Steer {
    /// +1 for left, 0 for straight, -1 for right: the curvature of the segment in units of
    /// `1 / radius_m`, along the direction of travel of the *vehicle's heading* when driven
    /// forwards.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Steer::Left => 1.0,
            Steer::Straight => 0.0,
            Steer::Right => -1.0,
        }
    }

    /// The letter used in words: `L`, `S` or `R`.
    #[inline]
    pub fn letter(self) -> char {
        match self {
            Steer::Left => 'L',
            Steer::Straight => 'S',
            Steer::Right => 'R',
        }
    }

    /// Left <-> right (a reflection about the heading axis).
    #[inline]
    pub fn mirrored(self) -> Steer {
        match self {
            Steer::Left => Steer::Right,
            Steer::Straight => Steer::Straight,
            Steer::Right => Steer::Left,
        }
    }
}

/// Direction of travel along a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Gear {
    /// Driven forwards (along the heading).
    Forward,
    /// Driven in reverse (against the heading).
    Reverse,
}

impl Gear {
    /// +1 forwards, -1 in reverse.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Gear::Forward => 1.0,
            Gear::Reverse => -1.0,
        }
    }
}

/// One piece of a curve: an arc of radius `radius_m` or a straight line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Turn direction.
    pub steer: Steer,
    /// Forwards or in reverse.
    pub gear: Gear,
    /// Metres of travel along the segment, >= 0.
    pub length_m: f64,
}

/// The steering model of a curve family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CurveModel {
    /// Dubins: forwards only.
    #[serde(rename = "dubins")]
    Dubins,
    /// Reeds-Shepp: forwards and in reverse.
    #[serde(rename = "reeds-shepp")]
    ReedsShepp,
}

impl CurveModel {
    /// The name used in files and on the command line: `"dubins"` or `"reeds-shepp"`.
    pub fn name(self) -> &'static str {
        match self {
            CurveModel::Dubins => "dubins",
            CurveModel::ReedsShepp => "reeds-shepp",
        }
    }

    /// Parses `"dubins"` or `"reeds-shepp"` (also `"reeds_shepp"`).
    pub fn from_name(name: &str) -> Option<CurveModel> {
        match name {
            "dubins" => Some(CurveModel::Dubins),
            "reeds-shepp" | "reeds_shepp" => Some(CurveModel::ReedsShepp),
            _ => None,
        }
    }
}

/// Why a steering query cannot be answered.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CurveError {
    /// The radius is not a finite positive number.
    #[error("radius_m {radius_m} is not a finite positive number of metres")]
    BadRadius {
        /// The offending radius, metres.
        radius_m: f64,
    },
    /// A pose component is NaN or infinite.
    #[error("{which} pose ({x_m}, {y_m}, {theta_rad}) has a non-finite component")]
    NonFinitePose {
        /// `"start"` or `"goal"`.
        which: &'static str,
        /// x, metres.
        x_m: f64,
        /// y, metres.
        y_m: f64,
        /// heading, radians.
        theta_rad: f64,
    },
}

/// Checks a query: both poses finite, radius finite and positive.
pub fn validate(start: &Pose2, goal: &Pose2, radius_m: f64) -> Result<(), CurveError> {
    if !(radius_m.is_finite() && radius_m > 0.0) {
        return Err(CurveError::BadRadius { radius_m });
    }
    for (which, p) in [("start", start), ("goal", goal)] {
        if !p.is_finite() {
            return Err(CurveError::NonFinitePose {
                which,
                x_m: p.x,
                y_m: p.y,
                theta_rad: p.theta,
            });
        }
    }
    Ok(())
}

/// The shortest curve of `model` from `start` to `goal` with turning radius `radius_m`.
pub fn steer(
    model: CurveModel,
    start: &Pose2,
    goal: &Pose2,
    radius_m: f64,
) -> Result<Curve, CurveError> {
    validate(start, goal, radius_m)?;
    let curve = match model {
        CurveModel::Dubins => dubins_shortest(start, goal, radius_m),
        CurveModel::ReedsShepp => reeds_shepp_shortest(start, goal, radius_m),
    };
    // Both families always have a solution for valid input; the fallback keeps this total.
    curve.ok_or(CurveError::BadRadius { radius_m })
}

/// The length of the shortest curve of `model` (metres; `INFINITY` on invalid input).
#[inline]
pub fn steer_length(model: CurveModel, start: &Pose2, goal: &Pose2, radius_m: f64) -> f64 {
    match model {
        CurveModel::Dubins => dubins_length(start, goal, radius_m),
        CurveModel::ReedsShepp => reeds_shepp_length(start, goal, radius_m),
    }
}

/// A steering function: a model and a turning radius, validated once, for callers that
/// steer between many pairs of poses (lattice heuristics, analytic expansion, checkers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    model: CurveModel,
    radius_m: f64,
}

impl Steering {
    /// A steering function; `Err` when the radius is not a finite positive number.
    pub fn new(model: CurveModel, radius_m: f64) -> Result<Steering, CurveError> {
        if radius_m.is_finite() && radius_m > 0.0 {
            Ok(Steering { model, radius_m })
        } else {
            Err(CurveError::BadRadius { radius_m })
        }
    }

    /// The model.
    pub fn model(&self) -> CurveModel {
        self.model
    }

    /// The turning radius, metres.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Length of the shortest curve, metres (`INFINITY` for a non-finite pose).
    /// Allocation-free.
    #[inline]
    pub fn length_m(&self, start: &Pose2, goal: &Pose2) -> f64 {
        steer_length(self.model, start, goal, self.radius_m)
    }

    /// Length of the shortest curve if it is at most `bound_m`, else `INFINITY`. For Dubins
    /// the bound is applied after the (already cheap) search.
    #[inline]
    pub fn length_bounded_m(&self, start: &Pose2, goal: &Pose2, bound_m: f64) -> f64 {
        match self.model {
            CurveModel::ReedsShepp => {
                reeds_shepp_length_bounded(start, goal, self.radius_m, bound_m)
            }
            CurveModel::Dubins => {
                let l = dubins_length(start, goal, self.radius_m);
                if l <= bound_m { l } else { f64::INFINITY }
            }
        }
    }

    /// The shortest curve (`None` for a non-finite pose).
    pub fn shortest(&self, start: &Pose2, goal: &Pose2) -> Option<Curve> {
        match self.model {
            CurveModel::Dubins => dubins_shortest(start, goal, self.radius_m),
            CurveModel::ReedsShepp => reeds_shepp_shortest(start, goal, self.radius_m),
        }
    }

    /// Every feasible word's curve.
    pub fn all(&self, start: &Pose2, goal: &Pose2) -> Vec<Curve> {
        match self.model {
            CurveModel::Dubins => dubins_all(start, goal, self.radius_m),
            CurveModel::ReedsShepp => reeds_shepp_all(start, goal, self.radius_m),
        }
    }
}

/// The goal in the normalised start frame: `(x / R, y / R, phi)`.
#[inline]
pub(crate) fn normalized_goal(start: &Pose2, goal: &Pose2, radius_m: f64) -> Option<[f64; 3]> {
    if !(radius_m.is_finite() && radius_m > 0.0 && start.is_finite() && goal.is_finite()) {
        return None;
    }
    let rel = start.relative(goal);
    let inv = 1.0 / radius_m;
    Some([rel.x * inv, rel.y * inv, rel.theta])
}

/// Forward arcs this close below a full turn (radians) are taken as zero: the goal then
/// differs from the curve's end by at most this angle (and `radius * SNAP_RAD` metres),
/// inside the endpoint tolerance, instead of a needless loop caused by the rounding of a
/// goal that lies exactly ahead.
pub(crate) const SNAP_RAD: f64 = 1e-12;

/// `a` mapped to `[0, 2 pi)`, with values within [`SNAP_RAD`] below `2 pi` mapped to 0.
#[inline]
pub(crate) fn mod_two_pi(a: f64) -> f64 {
    let tau = 2.0 * PI;
    // Branches instead of a floating-point remainder (a libm call) for the usual range.
    let r = if (0.0..tau).contains(&a) {
        a
    } else if (-tau..0.0).contains(&a) {
        a + tau
    } else if (tau..2.0 * tau).contains(&a) {
        a - tau
    } else {
        a.rem_euclid(tau)
    };
    if r >= tau - SNAP_RAD || r >= tau {
        0.0
    } else {
        r
    }
}

/// `a` mapped to `(-pi, pi]` (fast for arguments within a few turns).
#[inline]
pub(crate) fn mod_pi(a: f64) -> f64 {
    let tau = 2.0 * PI;
    let mut r = a;
    if r > PI {
        r -= tau;
        if r > PI {
            r = normalize_angle(r);
        }
    } else if r <= -PI {
        r += tau;
        if r <= -PI {
            r = normalize_angle(r);
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn left_arc_quarter_turn_ends_at_radius_offset() {
        let c = Curve::from_signed(2.0, &[Steer::Left], &[PI / 2.0], false);
        let e = c.local_end_pose();
        assert!((e.x - 2.0).abs() < 1e-12 && (e.y - 2.0).abs() < 1e-12);
        assert!((e.theta - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn reverse_right_arc_moves_backwards_and_turns_left() {
        // Reversing while steering right: the heading increases.
        let c = Curve::from_signed(1.0, &[Steer::Right], &[-PI / 2.0], true);
        assert_eq!(c.word, "Rm");
        let e = c.local_end_pose();
        assert!((e.x + 1.0).abs() < 1e-12, "{e:?}");
        assert!((e.y + 1.0).abs() < 1e-12, "{e:?}");
        assert!((e.theta - PI / 2.0).abs() < 1e-12, "{e:?}");
    }

    #[test]
    fn sample_includes_junctions_and_end() {
        let c = Curve::from_signed(1.0, &[Steer::Left, Steer::Straight], &[1.0, -2.5], true);
        let s = c.sample(&Pose2::new(5.0, -3.0, 1.0), 1.0);
        let ss: Vec<f64> = s.iter().map(|x| x.s_m).collect();
        assert_eq!(ss, vec![0.0, 1.0, 1.0 + 2.5 / 3.0, 1.0 + 5.0 / 3.0, 3.5]);
        assert_eq!(s[1].gear, Gear::Reverse);
        assert_eq!(s[0].kappa_per_m, 1.0);
        assert_eq!(s[1].kappa_per_m, 0.0);
        let end = c.end_pose(&Pose2::new(5.0, -3.0, 1.0));
        assert_eq!(s.last().map(|x| x.pose), Some(end));
    }

    #[test]
    fn zero_length_segments_add_no_samples() {
        let c = Curve::from_signed(
            1.0,
            &[Steer::Left, Steer::Straight, Steer::Right],
            &[0.0, 2.0, 0.0],
            false,
        );
        let s = c.sample(&Pose2::default(), 1.0);
        let ss: Vec<(f64, f64)> = s.iter().map(|x| (x.s_m, x.kappa_per_m)).collect();
        assert_eq!(ss, vec![(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
        let z = Curve::from_signed(1.0, &[Steer::Left, Steer::Straight], &[0.0, 0.0], false);
        assert_eq!(z.sample(&Pose2::new(1.0, 2.0, 3.0), 0.5).len(), 1);
    }

    #[test]
    fn steering_validates_the_radius_and_dispatches() {
        assert!(Steering::new(CurveModel::Dubins, 0.0).is_err());
        assert!(Steering::new(CurveModel::Dubins, f64::NAN).is_err());
        let s = Steering::new(CurveModel::ReedsShepp, 2.0).expect("valid radius");
        let (a, b) = (Pose2::new(0.0, 0.0, 0.0), Pose2::new(-4.0, 0.0, 0.0));
        assert!((s.length_m(&a, &b) - 4.0).abs() < 1e-12);
        assert_eq!(s.length_bounded_m(&a, &b, 3.9), f64::INFINITY);
        assert_eq!(s.shortest(&a, &b).map(|c| c.cusps()), Some(0));
        let d = Steering::new(CurveModel::Dubins, 2.0).expect("valid radius");
        assert!(d.length_m(&a, &b) > 4.0 + 2.0 * PI);
        assert_eq!(d.length_bounded_m(&a, &b, 5.0), f64::INFINITY);
        assert_eq!(d.all(&a, &b).len(), dubins_all(&a, &b, 2.0).len());
    }

    #[test]
    fn mod_helpers_stay_in_range() {
        for a in [-7.0, -PI, -1e-300, 0.0, PI, 2.0 * PI, 1e6] {
            let m = mod_two_pi(a);
            assert!((0.0..2.0 * PI).contains(&m), "{a} -> {m}");
            let p = mod_pi(a);
            assert!(p > -PI && p <= PI, "{a} -> {p}");
        }
    }
}

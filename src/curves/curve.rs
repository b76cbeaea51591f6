//! A curve of bounded curvature as a value: its segments, its word, and exact poses and
//! samples along it (the closed form of [`displace`]).

use serde::{Deserialize, Serialize};

use super::{Gear, Segment, Steer};
use crate::geom::Pose2;
use crate::motion::{Primitive, displace};

/// A curve of bounded curvature: a sequence of arcs of radius `radius_m` and straight lines.
///
/// The curve is a shape, placed by the start pose given to [`Curve::pose_at`],
/// [`Curve::end_pose`] and [`Curve::sample`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Turning radius of every arc, metres.
    pub radius_m: f64,
    /// The word, e.g. `"LSL"` (Dubins) or `"LpSpRm"` (Reeds-Shepp); see the module docs.
    pub word: String,
    /// The segments in driving order.
    pub segments: Vec<Segment>,
}

/// One sample of a curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveSample {
    /// Pose at this sample (world frame of the start pose).
    pub pose: Pose2,
    /// Arc length from the start of the curve, metres of travel.
    pub s_m: f64,
    /// Signed curvature of the path, 1/m (positive = heading increases per metre driven
    /// forwards), of the segment that starts at (or contains) this sample; at the end, of
    /// the last segment of nonzero length.
    pub kappa_per_m: f64,
    /// Gear of that same segment.
    pub gear: Gear,
}

impl Curve {
    /// Total length, metres of travel.
    pub fn length_m(&self) -> f64 {
        self.segments.iter().map(|s| s.length_m).sum()
    }

    /// Number of changes of gear along the curve (zero-length segments ignored).
    pub fn cusps(&self) -> usize {
        let mut last: Option<Gear> = None;
        let mut n = 0;
        for s in self.segments.iter().filter(|s| s.length_m > 0.0) {
            if let Some(g) = last
                && g != s.gear
            {
                n += 1;
            }
            last = Some(s.gear);
        }
        n
    }

    /// The pose at arc length `s_m` (clamped to `[0, length]`; NaN counts as 0), placed at
    /// `start`. Exact closed form.
    pub fn pose_at(&self, start: &Pose2, s_m: f64) -> Pose2 {
        start.compose(&self.local_pose_at(s_m))
    }

    /// The end pose, placed at `start`.
    pub fn end_pose(&self, start: &Pose2) -> Pose2 {
        start.compose(&self.local_end_pose())
    }

    /// The end pose in the start frame (start = origin, heading 0).
    pub fn local_end_pose(&self) -> Pose2 {
        let mut p = Pose2::default();
        for seg in &self.segments {
            p = advance(&p, seg, seg.length_m, self.radius_m);
        }
        p
    }

    /// The pose at arc length `s_m` in the start frame.
    pub fn local_pose_at(&self, s_m: f64) -> Pose2 {
        let mut rest = if s_m.is_nan() { 0.0 } else { s_m.max(0.0) };
        let mut p = Pose2::default();
        for seg in &self.segments {
            let d = rest.min(seg.length_m);
            p = advance(&p, seg, d, self.radius_m);
            rest -= d;
            if rest <= 0.0 {
                break;
            }
        }
        p
    }

    /// The curve as motion primitives (zero-length segments dropped): straights and arcs of
    /// curvature `+-1 / radius_m`, lengths signed by the gear.
    pub fn primitives(&self) -> Vec<Primitive> {
        self.segments
            .iter()
            .filter(|s| s.length_m > 0.0)
            .map(|s| {
                let length_m = s.length_m * s.gear.sign();
                match s.steer {
                    Steer::Straight => Primitive::Straight { length_m },
                    Steer::Left | Steer::Right => Primitive::Arc {
                        curvature_per_m: s.steer.sign() / self.radius_m,
                        length_m,
                    },
                }
            })
            .collect()
    }

    /// Samples placed at `start`, at most `step_m` apart along the curve, including `s = 0`,
    /// every segment junction and the exact end. Zero-length segments are skipped (a curve
    /// of length 0 gives one sample). A `step_m` that is not a finite positive
    /// number gives the junctions only. The number of samples is at most
    /// `length / step_m + 2 * segments + 1`; callers with untrusted input bound it first.
    pub fn sample(&self, start: &Pose2, step_m: f64) -> Vec<CurveSample> {
        let step_ok = step_m.is_finite() && step_m > 0.0;
        let mut out = Vec::new();
        let mut local = Pose2::default();
        let mut s0 = 0.0;
        for seg in &self.segments {
            if seg.length_m <= 0.0 {
                continue; // a zero-length segment adds no sample (and no curvature change)
            }
            let kappa = seg.steer.sign() / self.radius_m;
            let n = if step_ok {
                (seg.length_m / step_m).ceil().max(1.0) as usize
            } else {
                1
            };
            for i in 0..n {
                let d = seg.length_m * (i as f64) / (n as f64);
                let p = advance(&local, seg, d, self.radius_m);
                out.push(CurveSample {
                    pose: start.compose(&p),
                    s_m: s0 + d,
                    kappa_per_m: kappa,
                    gear: seg.gear,
                });
            }
            local = advance(&local, seg, seg.length_m, self.radius_m);
            s0 += seg.length_m;
        }
        let (kappa, gear) = self
            .segments
            .iter()
            .rev()
            .find(|s| s.length_m > 0.0)
            .or(self.segments.last())
            .map(|s| (s.steer.sign() / self.radius_m, s.gear))
            .unwrap_or((0.0, Gear::Forward));
        out.push(CurveSample {
            pose: start.compose(&local),
            s_m: s0,
            kappa_per_m: kappa,
            gear,
        });
        out
    }

    /// Builds a curve from signed normalised segment values: `vals[i] * radius_m` metres,
    /// the sign being the gear.
    pub(crate) fn from_signed(
        radius_m: f64,
        steers: &[Steer],
        vals: &[f64],
        with_gears_in_word: bool,
    ) -> Curve {
        let mut word = String::with_capacity(2 * steers.len());
        let mut segments = Vec::with_capacity(steers.len());
        for (&steer, &v) in steers.iter().zip(vals) {
            let gear = if v < 0.0 {
                Gear::Reverse
            } else {
                Gear::Forward
            };
            word.push(steer.letter());
            if with_gears_in_word {
                word.push(if gear == Gear::Forward { 'p' } else { 'm' });
            }
            segments.push(Segment {
                steer,
                gear,
                length_m: v.abs() * radius_m,
            });
        }
        Curve {
            radius_m,
            word,
            segments,
        }
    }
}

/// Drives `d_m` metres (>= 0) along `seg` from the local pose `p`; exact closed form
/// ([`displace`]).
#[inline]
fn advance(p: &Pose2, seg: &Segment, d_m: f64, radius_m: f64) -> Pose2 {
    let signed = seg.gear.sign() * d_m;
    let dtheta = seg.steer.sign() * signed / radius_m;
    displace(p, signed, dtheta).normalized()
}

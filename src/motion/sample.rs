//! Sampling motions: the path samples of a chain of motions, and the poses along one motion.

use crate::geom::Pose2;

use super::{Motion, PathSample, Primitive};

/// Samples a chain of motions (each from its start pose) into path samples at most `step_m`
/// apart along translations and `step_rad` apart in heading through rotations, ending
/// exactly at `end` (the exact goal or lattice pose, which absorbs rounding). Each sample
/// carries the motion leaving it (the convention of [`crate::path`]); the last repeats the
/// motion arriving at it.
pub fn sample_chain(
    motions: &[(Pose2, Primitive)],
    end: Pose2,
    step_m: f64,
    step_rad: f64,
) -> Vec<PathSample> {
    let mut out: Vec<PathSample> = Vec::new();
    let mut s_m = 0.0;
    for (start, p) in motions {
        let e = p.signed_extent();
        let n = match *p {
            Primitive::Straight { length_m } | Primitive::Arc { length_m, .. } => {
                (length_m.abs() / step_m).ceil() as usize
            }
            Primitive::Rotate { angle_rad } => (angle_rad.abs() / step_rad).ceil() as usize,
        };
        let n = n.max(1);
        let motion = p.motion();
        let kappa = p.curvature_per_m();
        let travel = if motion == Motion::Rotate {
            0.0
        } else {
            e.abs()
        };
        for k in 0..n {
            let u = e * k as f64 / n as f64;
            out.push(PathSample {
                pose: p.pose_at(start, u).normalized(),
                s_m: s_m + travel * k as f64 / n as f64,
                kappa_per_m: kappa,
                motion,
            });
        }
        s_m += travel;
    }
    let last = out.last().copied();
    out.push(PathSample {
        pose: end.normalized(),
        s_m,
        kappa_per_m: last.and_then(|l| l.kappa_per_m),
        motion: last.map_or(Motion::Forward, |l| l.motion),
    });
    out
}

/// The poses along `p` from `start`, both ends included, at most `step_m` apart in position
/// and `step_rad` apart in heading (an arc honours both). Headings are not normalised. The
/// count is `ceil(max(travel / step_m, turn / step_rad))` intervals, at least one; callers
/// with untrusted input bound the steps first (the cast saturates).
pub fn poses_along(start: &Pose2, p: &Primitive, step_m: f64, step_rad: f64) -> Vec<Pose2> {
    let (travel_m, turn_rad) = match *p {
        Primitive::Straight { length_m } => (length_m.abs(), 0.0),
        Primitive::Arc {
            curvature_per_m,
            length_m,
        } => (length_m.abs(), (curvature_per_m * length_m).abs()),
        Primitive::Rotate { angle_rad } => (0.0, angle_rad.abs()),
    };
    let n = (travel_m / step_m).max(turn_rad / step_rad).ceil().max(1.0) as usize;
    let extent = p.signed_extent();
    (0..=n)
        .map(|i| p.pose_at(start, extent * i as f64 / n as f64))
        .collect()
}

//! The smoothing step after the exact pass: its trust box, the time a smoothed segment may
//! lose, and the emitting of a segment's samples.

use super::TrajectorySample;
use super::bounds::{dwell_s, interval_time};
use super::program::Segment;
use super::trajectory::make_sample;
use crate::path::Motion;
use crate::robot::Robot;

/// How far below the time-optimal speed the smoothing program may go at any sample, as a
/// fraction (its trust box is `(1 - SMOOTHING_BOX)^2 b* <= b <= b*`).
pub(super) const SMOOTHING_BOX: f64 = 0.1;

/// Duration of a segment's profile.
fn duration(ds: &[f64], b: &[f64]) -> f64 {
    (0..ds.len())
        .map(|i| interval_time(ds[i], b[i], b[i + 1]))
        .sum()
}

/// The smoothed profile `b`, or if it costs more than `loss` of the time-optimal duration, the
/// mix `best + theta (b - best)` with the largest `theta` in [0, 1] (to 2^-40) that does not.
/// Both are feasible and the constraints are convex, so the mix is feasible; the duration is
/// convex in `theta`, so the admissible `theta` form an interval from 0.
pub(super) fn limit_time_loss(ds: &[f64], best: &[f64], b: Vec<f64>, loss: f64) -> Vec<f64> {
    let budget = duration(ds, best) * (1.0 + loss);
    if duration(ds, &b) <= budget {
        return b;
    }
    let mix = |theta: f64| -> Vec<f64> {
        best.iter()
            .zip(&b)
            .map(|(&s, &x)| s + theta * (x - s))
            .collect()
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if duration(ds, &mix(mid)) <= budget {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    mix(lo)
}

/// Appends the samples of segment `k` with profile `b` (and the standstill steering dwell
/// before it) to `samples`, advancing the clock `t`.
pub(super) fn emit(
    robot: &Robot,
    segs: &[Segment],
    k: usize,
    b: &[f64],
    ds: &[f64],
    samples: &mut Vec<TrajectorySample>,
    t: &mut f64,
) {
    let seg = &segs[k];
    let n = seg.nodes.len();
    if k > 0
        && let Some(prev) = samples.pop()
    {
        let dwell = dwell_s(robot, prev.kappa_per_m.unwrap_or(0.0), seg.nodes[0].kappa);
        if dwell > 0.0 {
            samples.push(prev);
            *t += dwell;
        }
    }
    for (j, nd) in seg.nodes.iter().enumerate() {
        if j > 0 {
            *t += interval_time(ds[j - 1], b[j - 1], b[j]);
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
        samples.push(make_sample(robot, *t, nd, motion, kappa, v, omega));
    }
}

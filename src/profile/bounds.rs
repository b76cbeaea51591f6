//! Profiles without the solver: the forward/backward reference, the jerk weights, the
//! minimum-time bound, and the verification of a solved profile.

use super::*;

/// Forward/backward integration over caps and acceleration bounds (no coupled rows): the
/// greatest profile under those constraints, an upper bound on any feasible `b`.
pub(super) fn forward_backward(p: &SegmentProblem) -> Vec<f64> {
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
pub(super) fn jerk_weights(p: &SegmentProblem, reference: &[f64], o: &ProfileOptions) -> Vec<f64> {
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

pub(super) fn interval_time(ds: f64, b0: f64, b1: f64) -> f64 {
    2.0 * ds / (b0.max(0.0).sqrt() + b1.max(0.0).sqrt())
}

/// Time to steer from `from` to `to` at standstill, seconds (0 without a rate limit).
pub(super) fn dwell_s(robot: &Robot, from_kappa: f64, to_kappa: f64) -> f64 {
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
pub(super) fn verify(p: &SegmentProblem, seg: &Segment, b: &[f64]) -> Result<(), ProfileError> {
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
pub(super) fn binding_description(p: &SegmentProblem, seg: &Segment) -> String {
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

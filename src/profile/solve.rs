//! The clarabel back end: one speed program over one stop-to-stop segment. This file is the
//! only place in the crate that names clarabel types.
//!
//! Variables: `b = sdot^2` at the interior samples (the ends are pinned to zero and left out).
//! The path acceleration, constant on each interval (Verscheure et al. 2009, Lipp & Boyd
//! 2014), is eliminated through the exact coupling `a_i = (b_{i+1} - b_i) / (2 ds_i)`, so every
//! constraint is a row in at most two neighbouring `b` (clarabel form
//! `min 1/2 x'Px + q'x  s.t.  Ax + s = h, s in K`, here with one nonnegative cone):
//!
//! - `0 <= b_j <= cap_j`, `lo_i <= a_i <= hi_i`, and the extra linear rows of the segment;
//! - objective: `-sum w_j b_j` (w_j = half the two neighbouring intervals: maximising it is
//!   exactly time-optimal for these constraint sets, see the design note) plus the convex jerk
//!   surrogate `sum omega_i (a_{i+1} - a_i)^2`, a pentadiagonal P given as its upper triangle.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::SegmentProblem;

/// What one solve returned.
pub(crate) struct SolveOutput {
    /// `b` at every sample (pinned ends exactly zero).
    pub b: Vec<f64>,
    /// Solver status as text (snake_case).
    pub status: &'static str,
    /// Whether the status counts as success.
    pub ok: bool,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Objective value.
    pub objective: f64,
    /// Number of variables.
    pub variables: usize,
    /// Number of constraint rows.
    pub rows: usize,
}

fn status_name(s: SolverStatus) -> (&'static str, bool) {
    match s {
        SolverStatus::Solved => ("solved", true),
        SolverStatus::AlmostSolved => ("almost_solved", true),
        SolverStatus::PrimalInfeasible => ("primal_infeasible", false),
        SolverStatus::AlmostPrimalInfeasible => ("almost_primal_infeasible", false),
        SolverStatus::DualInfeasible => ("dual_infeasible", false),
        SolverStatus::AlmostDualInfeasible => ("almost_dual_infeasible", false),
        SolverStatus::MaxIterations => ("max_iterations", false),
        SolverStatus::MaxTime => ("max_time", false),
        SolverStatus::NumericalError => ("numerical_error", false),
        SolverStatus::InsufficientProgress => ("insufficient_progress", false),
        SolverStatus::CallbackTerminated => ("callback_terminated", false),
        SolverStatus::Unsolved => ("unsolved", false),
    }
}

/// A trust region of the smoothing program: `lo_j <= b_j <= hi_j` at every sample (the pinned
/// ends are zero whatever these say).
pub(crate) struct Trust {
    /// Lower bounds on `b`.
    pub lo: Vec<f64>,
    /// Upper bounds on `b`.
    pub hi: Vec<f64>,
}

/// Solves one segment. `jerk_omega[i]` weighs `(a_{i+1} - a_i)^2` (length n-2, already
/// scaled); an empty slice means no smoothing.
///
/// With `min_time`, the objective is the exact duration instead (the second-order-cone
/// epigraph of Verscheure et al. / Lipp & Boyd): extra variables `c_j` (interior samples) and
/// `d_i` (intervals), `minimise sum 2 ds_i d_i` subject to `c_j^2 <= b_j`, written as the cone
/// `(1 + b_j, 2 c_j, b_j - 1)`, and `d_i (c_i + c_{i+1}) >= 1`, written as
/// `(d_i + c_i + c_{i+1}, 2, d_i - c_i - c_{i+1})`. The pinned ends have `c = 0` and are left
/// out of the program altogether, which keeps a strict interior (the b = 0 pinning pitfall of
/// the design note).
pub(crate) fn solve_segment(
    seg: &SegmentProblem,
    jerk_omega: &[f64],
    max_iter: u32,
    min_time: bool,
    trust: Option<&Trust>,
) -> Result<SolveOutput, String> {
    let n = seg.ds.len() + 1;
    if n < 3 {
        return Err(format!("a segment needs at least 3 samples, got {n}"));
    }
    let nb = n - 2;
    let nv = if min_time { nb + nb + (n - 1) } else { nb };
    // Columns of c_j (interior) and d_i.
    let col_c = |j: usize| (j >= 1 && j + 1 < n).then(|| nb + j - 1);
    let col_d = |i: usize| 2 * nb + i;
    // Column of b_j, or None for the pinned ends.
    let col = |j: usize| (j >= 1 && j + 1 < n).then(|| j - 1);

    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut vals = Vec::new();
    let mut h = Vec::new();
    let mut r = 0usize;
    // One row `c0 b_i + c1 b_{i+1} <= limit` (pinned b contribute nothing).
    let mut row2 = |i: usize, c0: f64, c1: f64, limit: f64, r: &mut usize, h: &mut Vec<f64>| {
        for (j, c) in [(i, c0), (i + 1, c1)] {
            if let Some(k) = col(j).filter(|_| c != 0.0) {
                rows.push(*r);
                cols.push(k);
                vals.push(c);
            }
        }
        h.push(limit);
        *r += 1;
    };
    // The box of every sample: [lo, hi] of the trust region, else [0, cap] (pinned ends 0).
    let lo_of = |j: usize| match trust {
        Some(t) if j >= 1 && j + 1 < n => t.lo[j],
        _ => 0.0,
    };
    let hi_of = |j: usize| {
        if j == 0 || j + 1 == n {
            0.0
        } else {
            trust.map_or(seg.cap[j].value, |t| t.hi[j].min(seg.cap[j].value))
        }
    };
    // A row `c0 b_i + c1 b_{i+1} <= limit` that every point of the trust box satisfies with
    // room to spare is left out (only with a trust region: the box rows imply it).
    let implied = |i: usize, c0: f64, c1: f64, limit: f64| {
        trust.is_some() && {
            let end = |j: usize, c: f64| c * if c > 0.0 { hi_of(j) } else { lo_of(j) };
            let most = end(i, c0) + end(i + 1, c1);
            let scale = limit.abs() + c0.abs() * hi_of(i) + c1.abs() * hi_of(i + 1);
            most <= limit - 1e-9 * scale
        }
    };
    for j in 1..n - 1 {
        row2(j, -1.0, 0.0, -lo_of(j), &mut r, &mut h);
        row2(j, 1.0, 0.0, hi_of(j), &mut r, &mut h);
    }
    for i in 0..n - 1 {
        let g = 0.5 / seg.ds[i];
        if !implied(i, -g, g, seg.a_hi[i].value) {
            row2(i, -g, g, seg.a_hi[i].value, &mut r, &mut h);
        }
        if !implied(i, g, -g, -seg.a_lo[i].value) {
            row2(i, g, -g, -seg.a_lo[i].value, &mut r, &mut h);
        }
    }
    for row in &seg.rows {
        let i = row.interval;
        let g = 0.5 / seg.ds[i];
        let (c0, c1) = (row.coef_b0 - row.coef_a * g, row.coef_b1 + row.coef_a * g);
        if !implied(i, c0, c1, row.limit) {
            row2(i, c0, c1, row.limit, &mut r, &mut h);
        }
    }
    let n_lin = r;
    let mut cones = vec![SupportedConeT::NonnegativeConeT(n_lin)];
    let mut q = vec![0.0; nv];
    if min_time {
        let mut entry = |row: usize, c: usize, v: f64| {
            rows.push(row);
            cols.push(c);
            vals.push(v);
        };
        // c_j^2 <= b_j.
        for j in 1..n - 1 {
            let (kb, kc) = (j - 1, nb + j - 1);
            entry(r, kb, -1.0);
            h.push(1.0);
            entry(r + 1, kc, -2.0);
            h.push(0.0);
            entry(r + 2, kb, -1.0);
            h.push(-1.0);
            r += 3;
            cones.push(SupportedConeT::SecondOrderConeT(3));
        }
        // d_i (c_i + c_{i+1}) >= 1.
        for i in 0..n - 1 {
            entry(r, col_d(i), -1.0);
            entry(r + 2, col_d(i), -1.0);
            for j in [i, i + 1] {
                if let Some(kc) = col_c(j) {
                    entry(r, kc, -1.0);
                    entry(r + 2, kc, 1.0);
                }
            }
            h.extend([0.0, 2.0, 0.0]);
            r += 3;
            cones.push(SupportedConeT::SecondOrderConeT(3));
            q[col_d(i)] = 2.0 * seg.ds[i] * seg.time_scale;
        }
    } else {
        // -scale sum w_j b_j.
        for i in 0..n - 1 {
            for j in [i, i + 1] {
                if let Some(k) = col(j) {
                    q[k] -= 0.5 * seg.ds[i] * seg.objective_scale;
                }
            }
        }
    }
    let a = CscMatrix::new_from_triplets(r, nv, rows, cols, vals);
    // Jerk: (a_{i+1} - a_i) = g0 b_i + g1 b_{i+1} + g2 b_{i+2}; 1/2 x'Px += w (g'b)^2.
    let (mut pr, mut pc, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for (i, &w) in jerk_omega.iter().enumerate() {
        let g0 = 0.5 / seg.ds[i];
        let g2 = 0.5 / seg.ds[i + 1];
        let g = [(i, g0), (i + 1, -g0 - g2), (i + 2, g2)];
        for (x, &(jx, gx)) in g.iter().enumerate() {
            for &(jy, gy) in &g[x..] {
                if let (Some(kx), Some(ky)) = (col(jx), col(jy)) {
                    pr.push(kx.min(ky));
                    pc.push(kx.max(ky));
                    pv.push(2.0 * w * gx * gy);
                }
            }
        }
    }
    let p = CscMatrix::new_from_triplets(nv, nv, pr, pc, pv);

    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(max_iter)
        // Refining each KKT solve to 1e-10 instead of the default 1e-13 / 1e-12 saves about a
        // quarter of the time (profiled: refinement solves dominate) with no visible change
        // in the profile (the TOPP-RA agreement stays below 2e-7).
        .iterative_refinement_reltol(1e-10)
        .iterative_refinement_abstol(1e-10)
        .build()
        .map_err(|e| format!("invalid solver settings: {e:?}"))?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &h, &cones, settings)
        .map_err(|e| format!("solver setup failed: {e}"))?;
    solver.solve();
    let sol = &solver.solution;
    let (status, ok) = status_name(sol.status);
    let mut b = vec![0.0; n];
    b[1..n - 1].copy_from_slice(&sol.x[..nb]);
    Ok(SolveOutput {
        b,
        status,
        ok,
        iterations: sol.iterations,
        objective: sol.obj_val,
        variables: nv,
        rows: r,
    })
}

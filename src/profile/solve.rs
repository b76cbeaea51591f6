//! The clarabel back end: one speed program over one stop-to-stop segment. This file is the
//! only place in the crate that names clarabel types.
//!
//! Variables `x = [b_0 .. b_{n-1}, a_0 .. a_{n-2}]` with `b = sdot^2` at the samples and the
//! path acceleration `a` constant on each interval (Verscheure et al. 2009, Lipp & Boyd 2014).
//! Problem (clarabel form `min 1/2 x'Px + q'x  s.t.  Ax + s = h, s in K`):
//!
//! - zero cone: `b_{i+1} - b_i - 2 ds_i a_i = 0` (exact coupling) and `b_0 = b_{n-1} = 0`;
//! - nonnegative cone: `0 <= b_j <= cap_j` at the interior samples, `lo_i <= a_i <= hi_i`,
//!   and the extra linear rows of the segment;
//! - objective: `-sum w_j b_j` (w_j = half the two neighbouring intervals: maximising it is
//!   exactly time-optimal for these constraint sets, see the design note) plus the convex jerk
//!   surrogate `lambda sum omega_i (a_{i+1} - a_i)^2`, with P given as its upper triangle.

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

/// Solves one segment. `jerk_omega[i]` weighs `(a_{i+1} - a_i)^2` (length n-2) and is already
/// multiplied by lambda; an empty slice means no smoothing.
pub(crate) fn solve_segment(
    seg: &SegmentProblem,
    jerk_omega: &[f64],
    max_iter: u32,
) -> Result<SolveOutput, String> {
    let n = seg.ds.len() + 1;
    let m_int = n - 1;
    let nv = n + m_int;
    let ia = |i: usize| n + i;

    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut vals = Vec::new();
    let mut h = Vec::new();
    let mut r = 0usize;
    let mut push = |row: usize, col: usize, v: f64, rows: &mut Vec<usize>| {
        rows.push(row);
        cols.push(col);
        vals.push(v);
    };

    // Zero cone: dynamics and pins.
    for i in 0..m_int {
        push(r, i + 1, 1.0, &mut rows);
        push(r, i, -1.0, &mut rows);
        push(r, ia(i), -2.0 * seg.ds[i], &mut rows);
        h.push(0.0);
        r += 1;
    }
    for j in [0, n - 1] {
        push(r, j, 1.0, &mut rows);
        h.push(0.0);
        r += 1;
    }
    let n_zero = r;

    // Nonnegative cone: A x <= h.
    for j in 1..n - 1 {
        push(r, j, -1.0, &mut rows);
        h.push(0.0);
        r += 1;
        push(r, j, 1.0, &mut rows);
        h.push(seg.cap[j].value);
        r += 1;
    }
    for i in 0..m_int {
        push(r, ia(i), 1.0, &mut rows);
        h.push(seg.a_hi[i].value);
        r += 1;
        push(r, ia(i), -1.0, &mut rows);
        h.push(-seg.a_lo[i].value);
        r += 1;
    }
    for row in &seg.rows {
        let i = row.interval;
        if row.coef_a != 0.0 {
            push(r, ia(i), row.coef_a, &mut rows);
        }
        if row.coef_b0 != 0.0 && i != 0 {
            push(r, i, row.coef_b0, &mut rows);
        }
        if row.coef_b1 != 0.0 && i + 1 != n - 1 {
            push(r, i + 1, row.coef_b1, &mut rows);
        }
        h.push(row.limit);
        r += 1;
    }
    let n_nonneg = r - n_zero;
    let a = CscMatrix::new_from_triplets(r, nv, rows, cols, vals);

    // Objective.
    let mut q = vec![0.0; nv];
    for i in 0..m_int {
        q[i] -= 0.5 * seg.ds[i];
        q[i + 1] -= 0.5 * seg.ds[i];
    }
    let scale = seg.objective_scale;
    for v in q.iter_mut() {
        *v *= scale;
    }
    let (mut pr, mut pc, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    if !jerk_omega.is_empty() {
        // 1/2 x'Px = sum w (a_{i+1} - a_i)^2  =>  P += 2w [[1, -1], [-1, 1]] (upper part).
        let mut diag = vec![0.0; m_int];
        for (i, &w) in jerk_omega.iter().enumerate() {
            diag[i] += 2.0 * w;
            diag[i + 1] += 2.0 * w;
            pr.push(ia(i));
            pc.push(ia(i + 1));
            pv.push(-2.0 * w);
        }
        for (i, d) in diag.into_iter().enumerate() {
            pr.push(ia(i));
            pc.push(ia(i));
            pv.push(d);
        }
    }
    let p = CscMatrix::new_from_triplets(nv, nv, pr, pc, pv);

    let cones = [
        SupportedConeT::ZeroConeT(n_zero),
        SupportedConeT::NonnegativeConeT(n_nonneg),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(max_iter)
        .build()
        .map_err(|e| format!("invalid solver settings: {e:?}"))?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &h, &cones, settings)
        .map_err(|e| format!("solver setup failed: {e}"))?;
    solver.solve();
    let sol = &solver.solution;
    let (status, ok) = status_name(sol.status);
    let mut b = sol.x[..n].to_vec();
    b[0] = 0.0;
    b[n - 1] = 0.0;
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

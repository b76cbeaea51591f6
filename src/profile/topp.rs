//! The exact time-optimal pass over one segment's program, without a solver: the classic
//! forward/backward integration of time-optimal path parameterisation (the bound TOPP-RA
//! computes; Pham & Pham, IEEE T-RO 2018), over every constraint of [`SegmentProblem`].
//!
//! Interval `i` couples `x = b_i` and `y = b_{i+1}` through half-planes
//! `alpha x + beta y <= limit`: the caps `x <= cap_i`, `y <= cap_{i+1}`, the acceleration
//! bounds `-x + y <= 2 ds hi` and `x - y <= -2 ds lo`, and the segment's extra rows (with
//! `a = (y - x) / (2 ds)` substituted). Both ends are pinned to `b = 0`.
//!
//! 1. Backward pass: the largest `b_i` from which the goal stop is still reachable,
//!    `k_i = max { x : (x, y) feasible on interval i, 0 <= y <= k_{i+1} }`, with `k_{n-1} = 0`.
//!    Without extra rows this is the closed form `min(cap_i, k_{i+1} - 2 ds lo)`; with them a
//!    two-variable LP, solved by enumerating the vertices of the (small) polygon.
//! 2. Forward pass from `b_0 = 0`: the largest `b_{i+1} <= k_{i+1}` that interval `i` allows
//!    from `b_i` (a minimum of linear bounds).
//!
//! The result is feasible by construction. It is the greatest feasible profile, and so the
//! exact minimum of the duration (and of every objective that decreases in each `b`), when
//! the constraint set is a lattice: every half-plane has coefficients of opposite signs (or a
//! zero one). The acceleration bounds always do; an extra row with two positive coefficients
//! (a wheel-acceleration row of a very tight arc) breaks the argument, and the pass is then
//! only feasible. Proof of the lattice case: by induction the greedy `b_i` equals the greatest
//! profile's `b*_i`; `b*_{i+1}` is a candidate of the forward step from `b*_i`, so the step
//! reaches at least `b*_{i+1}`, and no feasible profile exceeds `b*`.

use super::SegmentProblem;

/// The time-optimal pass of one segment.
pub(crate) struct Pass {
    /// `b = sdot^2` at every sample (both ends exactly zero).
    pub b: Vec<f64>,
    /// Whether `b` is provably the greatest feasible profile (the lattice case), and so
    /// exactly time-optimal.
    pub exact: bool,
}

/// One half-plane `alpha x + beta y <= limit` of an interval.
#[derive(Debug, Clone, Copy)]
struct Half {
    alpha: f64,
    beta: f64,
    limit: f64,
}

/// The half-planes of interval `i` that come from the extra rows, appended to `out`.
fn row_halves(p: &SegmentProblem, rows: &[usize], out: &mut Vec<Half>) {
    for &r in rows {
        let row = &p.rows[r];
        let g = 0.5 / p.ds[row.interval];
        out.push(Half {
            alpha: row.coef_b0 - row.coef_a * g,
            beta: row.coef_b1 + row.coef_a * g,
            limit: row.limit,
        });
    }
}

/// All half-planes of interval `i` with extra rows: caps, acceleration bounds, rows, and
/// `x >= 0`, `0 <= y <= k_next`.
fn all_halves(p: &SegmentProblem, i: usize, rows: &[usize], k_next: f64, out: &mut Vec<Half>) {
    out.clear();
    let mut push = |alpha: f64, beta: f64, limit: f64| {
        if limit.is_finite() {
            out.push(Half { alpha, beta, limit });
        }
    };
    push(1.0, 0.0, p.cap[i].value);
    push(0.0, 1.0, p.cap[i + 1].value.min(k_next));
    push(-1.0, 1.0, 2.0 * p.ds[i] * p.a_hi[i].value);
    push(1.0, -1.0, -2.0 * p.ds[i] * p.a_lo[i].value);
    push(-1.0, 0.0, 0.0);
    push(0.0, -1.0, 0.0);
    row_halves(p, rows, out);
}

fn satisfies(h: &[Half], x: f64, y: f64) -> bool {
    h.iter().all(|c| {
        let lhs = c.alpha * x + c.beta * y;
        let scale = (c.alpha * x).abs() + (c.beta * y).abs() + c.limit.abs();
        lhs <= c.limit + 1e-12 * scale
    })
}

/// `max x` over the polygon `h` (which contains the origin), by vertex enumeration.
fn max_x(h: &[Half]) -> f64 {
    let mut best = 0.0f64;
    for (j, p) in h.iter().enumerate() {
        for q in &h[j + 1..] {
            let det = p.alpha * q.beta - p.beta * q.alpha;
            if det.abs() <= 1e-300 {
                continue;
            }
            let x = (p.limit * q.beta - p.beta * q.limit) / det;
            let y = (p.alpha * q.limit - p.limit * q.alpha) / det;
            if x > best && x.is_finite() && y.is_finite() && satisfies(h, x, y) {
                best = x;
            }
        }
    }
    best
}

/// The exact time-optimal pass of `p` (see the module docs).
pub(crate) fn time_optimal(p: &SegmentProblem) -> Pass {
    let n = p.cap.len();
    let m = n - 1;
    // Extra rows by interval.
    let mut order: Vec<usize> = (0..p.rows.len()).collect();
    order.sort_by_key(|&r| p.rows[r].interval);
    let mut start = vec![0usize; m + 1];
    for &r in &order {
        start[p.rows[r].interval + 1] += 1;
    }
    for i in 0..m {
        start[i + 1] += start[i];
    }
    let rows_of = |i: usize| &order[start[i]..start[i + 1]];
    let mut exact = true;
    let mut halves = Vec::new();
    for i in 0..m {
        row_halves(p, rows_of(i), &mut halves);
    }
    if halves.iter().any(|h| h.alpha > 0.0 && h.beta > 0.0) {
        exact = false;
    }
    // Backward: k_i.
    let mut k = vec![0.0; n];
    for i in (0..m).rev() {
        let rows = rows_of(i);
        k[i] = if rows.is_empty() {
            let reach = k[i + 1] - 2.0 * p.ds[i] * p.a_lo[i].value.min(0.0);
            p.cap[i].value.min(reach)
        } else {
            all_halves(p, i, rows, k[i + 1], &mut halves);
            max_x(&halves)
        };
        if k[i].is_nan() || k[i] < 0.0 {
            k[i] = 0.0;
        }
    }
    // Forward.
    let mut b = vec![0.0; n];
    for i in 0..m {
        let x = b[i];
        let mut y = k[i + 1].min(p.cap[i + 1].value);
        y = y.min(x + 2.0 * p.ds[i] * p.a_hi[i].value.max(0.0));
        halves.clear();
        row_halves(p, rows_of(i), &mut halves);
        for h in &halves {
            if h.beta > 0.0 {
                y = y.min((h.limit - h.alpha * x) / h.beta);
            }
        }
        b[i + 1] = if y >= 0.0 { y } else { 0.0 };
    }
    b[n - 1] = 0.0;
    Pass { b, exact }
}

#[cfg(test)]
mod tests {
    use super::super::program::{Bound, LinearRow};
    use super::*;
    use crate::profile::Limit;

    fn straight(n: usize, ds: f64, cap: f64, hi: f64, lo: f64) -> SegmentProblem {
        SegmentProblem {
            ds: vec![ds; n - 1],
            cap: vec![
                Bound {
                    value: cap,
                    limit: Limit::Speed
                };
                n
            ],
            a_lo: vec![
                Bound {
                    value: lo,
                    limit: Limit::Decel
                };
                n - 1
            ],
            a_hi: vec![
                Bound {
                    value: hi,
                    limit: Limit::Accel
                };
                n - 1
            ],
            rows: vec![],
            objective_scale: 1.0,
            time_scale: 1.0,
            b_ref: 1.0,
        }
    }

    #[test]
    fn bang_coast_bang_on_a_straight() {
        // 10 intervals of 0.1 m, accel 1, decel 2, cap 1: b rises 0.2 per interval, falls 0.4.
        let pass = time_optimal(&straight(11, 0.1, 1.0, 1.0, -2.0));
        let b = &pass.b;
        assert!(pass.exact);
        assert!((b[1] - 0.2).abs() < 1e-12 && (b[4] - 0.8).abs() < 1e-12);
        assert_eq!(b[5], 1.0);
        assert!((b[9] - 0.4).abs() < 1e-12 && b[10] == 0.0 && b[0] == 0.0);
    }

    /// A row that couples both ends (`0.5 x + 0.5 y <= 0.3` on the middle interval, a cap on
    /// the mean) is honoured, and the pass says it may not be the greatest profile.
    #[test]
    fn coupled_rows_are_honoured() {
        let mut p = straight(11, 0.1, 1.0, 1.0, -2.0);
        p.rows.push(LinearRow {
            interval: 5,
            coef_a: 0.0,
            coef_b0: 0.5,
            coef_b1: 0.5,
            limit: 0.3,
            kind: Limit::WheelAccel,
        });
        let pass = time_optimal(&p);
        assert!(!pass.exact);
        let b = &pass.b;
        assert!(0.5 * b[5] + 0.5 * b[6] <= 0.3 + 1e-12, "{b:?}");
        for i in 0..10 {
            let a = (b[i + 1] - b[i]) / 0.2;
            assert!((-2.0 - 1e-12..=1.0 + 1e-12).contains(&a), "{i}: {a}");
        }
        assert!(b[1..10].iter().all(|&x| x > 0.0));
    }

    /// A lattice row (opposite signs: `b_{i+1} <= b_i + 0.05`, a tighter acceleration bound)
    /// gives the same profile as the equivalent acceleration bound.
    #[test]
    fn lattice_rows_match_the_equivalent_bound() {
        let mut p = straight(11, 0.1, 1.0, 1.0, -2.0);
        for i in 0..10 {
            p.rows.push(LinearRow {
                interval: i,
                coef_a: 0.2,
                coef_b0: 0.0,
                coef_b1: 0.0,
                limit: 0.05,
                kind: Limit::WheelAccel,
            });
        }
        let with_rows = time_optimal(&p);
        let plain = time_optimal(&straight(11, 0.1, 1.0, 0.25, -2.0));
        assert!(with_rows.exact);
        for (a, b) in with_rows.b.iter().zip(&plain.b) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }
}

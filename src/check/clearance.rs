//! The path's smallest clearance: exact at every pose, branch and bound over the motions.

use crate::motion::StepReading as Step;

use super::CLEARANCE_ACCURACY_M;
use super::context::{Context, primitive_of, sweep_motion};
use super::report::min_opt;

#[derive(Debug, Clone, Copy)]
struct Interval {
    lb: f64,
    m: usize,
    u0: f64,
    u1: f64,
    c0: f64,
    c1: f64,
}

impl PartialEq for Interval {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}

impl Eq for Interval {}

impl PartialOrd for Interval {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Interval {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.lb
            .total_cmp(&other.lb)
            .then(self.m.cmp(&other.m))
            .then(self.u0.total_cmp(&other.u0))
    }
}

impl Context<'_> {
    /// The path's smallest clearance within [`CLEARANCE_ACCURACY_M`] of the true minimum over
    /// the continuous motions: exact clearances at every pose, then branch and bound over
    /// the motions (the clearance changes at most `V` per unit of a motion's parameter, `V`
    /// the fastest footprint point, so an interval with end clearances `ca`, `cb` and extent
    /// `d` holds nothing below `(ca + cb - V d) / 2`).
    pub(super) fn clearance_margin(&mut self) {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let n = self.poses.len();
        if n == 0 {
            return;
        }
        let c: Vec<f64> = (0..n)
            .map(|i| self.checker.clearance_m(&self.pose(i)))
            .collect();
        let mut best = c.iter().copied().fold(f64::INFINITY, f64::min);
        let mut heap = BinaryHeap::new();
        let mut motions = Vec::new();
        for (i, step) in self.steps.iter().enumerate() {
            let Some(p) = primitive_of(step) else {
                continue;
            };
            let inconsistent = matches!(step, Step::Drive { lateral_m, along_m, .. }
                if lateral_m.abs() > self.o.lateral_tolerance_m
                    + along_m * (0.5 * self.o.angle_tolerance_rad).tan());
            if inconsistent {
                continue; // not a motion this robot drives: its poses count, nothing between
            }
            let v = self.body.max_speed(sweep_motion(&p).shape);
            let extent = p.signed_extent().abs();
            if !(v.is_finite() && extent.is_finite()) {
                continue;
            }
            let m = motions.len();
            motions.push((i, p, v));
            let lb = 0.5 * (c[i] + c[i + 1] - v * extent);
            heap.push(Reverse(Interval {
                lb,
                m,
                u0: 0.0,
                u1: extent,
                c0: c[i],
                c1: c[i + 1],
            }));
        }
        let mut budget = 20_000usize;
        while let Some(&Reverse(iv)) = heap.peek() {
            // (A NaN bound ends the refinement too.)
            if iv.lb.is_nan() || iv.lb >= best - CLEARANCE_ACCURACY_M || budget == 0 {
                break;
            }
            heap.pop();
            budget -= 1;
            let (i, p, v) = motions[iv.m];
            let sign = p.signed_extent().signum();
            let mid = 0.5 * (iv.u0 + iv.u1);
            let cm = self
                .checker
                .clearance_m(&p.pose_at(&self.pose(i), sign * mid).normalized());
            best = best.min(cm);
            for (u0, u1, c0, c1) in [(iv.u0, mid, iv.c0, cm), (mid, iv.u1, cm, iv.c1)] {
                let lb = 0.5 * (c0 + c1 - v * (u1 - u0));
                if lb < best - CLEARANCE_ACCURACY_M {
                    heap.push(Reverse(Interval {
                        lb,
                        m: iv.m,
                        u0,
                        u1,
                        c0,
                        c1,
                    }));
                }
            }
        }
        // Past the work cap, the unrefined intervals still bound the minimum from below.
        let floor = match heap.peek() {
            Some(Reverse(iv)) if budget == 0 => best.min(iv.lb),
            _ => best,
        };
        self.stats.clearance_evaluations = n + (20_000 - budget);
        self.margins.min_clearance_m = min_opt(self.margins.min_clearance_m, floor);
    }
}

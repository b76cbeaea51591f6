//! The car's moves (hybrid A*): arcs of radius `R_min` and straights of one length, forward
//! and (when allowed) reverse; headings stay exact multiples of the bin width.

use super::{LatticeEdge, LatticeHeading, LatticeProblem, LatticeState};
use crate::motion::Primitive;

/// The car lattice's parameters (see [`super::LatticeKind::Car`]).
pub(super) struct CarMoves {
    pub(super) heading_bins: u32,
    pub(super) arc_bins: u32,
    pub(super) step_m: f64,
    pub(super) min_radius_m: f64,
    pub(super) reverse: bool,
}

impl CarMoves {
    /// The successors of `s`: every gear and turn (straight, left, right) whose motion is free
    /// and keeps the gear-change limit.
    pub(super) fn successors(
        &self,
        problem: &mut LatticeProblem<'_>,
        s: &LatticeState,
        out: &mut Vec<(LatticeState, f64, LatticeEdge)>,
    ) {
        let LatticeHeading::Bin(bin) = s.heading else {
            return; // a car state always has a bin
        };
        let gears: &[f64] = if self.reverse { &[1.0, -1.0] } else { &[1.0] };
        for &g in gears {
            for turn in [0i32, 1, -1] {
                let length_m = g * self.step_m;
                let p = if turn == 0 {
                    Primitive::Straight { length_m }
                } else {
                    Primitive::Arc {
                        curvature_per_m: turn as f64 / self.min_radius_m,
                        length_m,
                    }
                };
                let (cost, gear, cusp) = problem.costs.motion_cost(&p, s.gear);
                let cusps = s.cusps + cusp as u32;
                if problem.max_gear_changes.is_some_and(|m| cusps > m) {
                    continue;
                }
                // Heading change in bins: turn * gear * arc_bins.
                let change = turn * (g as i32) * (self.arc_bins as i32);
                let next = (i64::from(bin) + i64::from(change))
                    .rem_euclid(i64::from(self.heading_bins)) as u32;
                let mut end = p.end_pose(&s.pose);
                end.theta = problem.spec.car_heading(next);
                if !problem.check(&s.pose, &p) {
                    continue;
                }
                let (ix, iy) = problem.key_of(&end);
                out.push((
                    LatticeState {
                        ix,
                        iy,
                        heading: LatticeHeading::Bin(next),
                        gear,
                        key_gear: gear,
                        pose: end,
                        cusps,
                    },
                    cost,
                    LatticeEdge::One((s.pose, p)),
                ));
            }
        }
    }
}

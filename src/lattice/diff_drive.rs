//! The differential drive's moves on the state lattice: straights along the 16 lattice
//! directions (forward and, when allowed, reverse) and rotations in place between them.

use super::{
    ArrivalGear, LATTICE_DIRECTIONS, LatticeEdge, LatticeHeading, LatticeProblem, LatticeSpec,
    LatticeState,
};
use crate::geom::{Pose2, angle_diff};
use crate::motion::Primitive;

/// The successors of `s`: from the free start heading, a rotation onto each lattice
/// direction; otherwise one straight per gear along the heading's direction and the rotations
/// by `rotation_steps` direction steps.
pub(super) fn successors(
    problem: &mut LatticeProblem<'_>,
    rotation_steps: &[i32],
    reverse: bool,
    s: &LatticeState,
    out: &mut Vec<(LatticeState, f64, LatticeEdge)>,
) {
    let spec = problem.spec;
    let c = spec.cell_m;
    let lattice_pose = |ix: i32, iy: i32, d: usize| {
        Pose2::new(
            spec.anchor.x + ix as f64 * c,
            spec.anchor.y + iy as f64 * c,
            LatticeSpec::direction_heading(d),
        )
    };
    let mut push = |this: &mut LatticeProblem<'_>, p: Primitive, ix: i32, iy: i32, d: usize| {
        let end = lattice_pose(ix, iy, d);
        let (cost, gear, cusp) = this.costs.motion_cost(&p, s.gear);
        if !this.check(&s.pose, &p) {
            return;
        }
        out.push((
            LatticeState {
                ix,
                iy,
                heading: LatticeHeading::Direction(d as u8),
                gear,
                key_gear: ArrivalGear::None,
                pose: end,
                cusps: s.cusps + cusp as u32,
            },
            cost,
            LatticeEdge::One((s.pose, p)),
        ));
    };
    let d = match s.heading {
        LatticeHeading::Direction(d) => d as usize,
        LatticeHeading::Free => {
            // The free start heading: rotate onto each lattice direction.
            for d in 0..LATTICE_DIRECTIONS.len() {
                let p = Primitive::Rotate {
                    angle_rad: angle_diff(LatticeSpec::direction_heading(d), s.pose.theta),
                };
                push(problem, p, s.ix, s.iy, d);
            }
            return;
        }
        LatticeHeading::Bin(_) => return, // a differential-drive state never has a car bin
    };
    let (dx, dy) = LATTICE_DIRECTIONS[d];
    let len = c * ((dx * dx + dy * dy) as f64).sqrt();
    let gears: &[i32] = if reverse { &[1, -1] } else { &[1] };
    for &g in gears {
        let p = Primitive::Straight {
            length_m: g as f64 * len,
        };
        push(problem, p, s.ix + g * dx, s.iy + g * dy, d);
    }
    let n = LATTICE_DIRECTIONS.len() as i32;
    for &k in rotation_steps {
        let nd = (d as i32 + k).rem_euclid(n) as usize;
        let mut a = angle_diff(LatticeSpec::direction_heading(nd), s.pose.theta);
        if k == n / 2 {
            a = std::f64::consts::PI; // a half turn, counter-clockwise
        }
        push(problem, Primitive::Rotate { angle_rad: a }, s.ix, s.iy, nd);
    }
}

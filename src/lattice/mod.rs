//! The search lattice: motion primitives per platform, their costs, the heuristics, analytic
//! expansion, and the [`SearchProblem`] the planner hands to [`crate::search::astar`].
//!
//! Entry points: [`LatticeSpec`], [`CostModel`], [`LatticeProblem`] (with its [`LatticeRoles`]), [`MotionValidator`],
//! [`ObstacleHeuristic`], [`Heuristic`] (a pluggable cost-to-go, [`FnHeuristic`] for closures,
//! combined per [`HeuristicMode`]). Motions are [`Primitive`]s of [`crate::motion`] (signed
//! lengths and angles).
//!
//! - Differential drive: a state lattice (Pivtoraiko & Kelly 2005) on 16 heading directions
//!   whose straight moves are integer cell vectors (`(1,0)`, `(2,1)`, `(1,1)`, `(1,2)`, ...),
//!   so every straight lands exactly on a lattice point; in-place rotations join the headings.
//!   The lattice is anchored at the start position; the start heading connects to the lattice
//!   headings by rotations. Analytic expansion: rotate, drive straight, rotate.
//! - Car: a hybrid-A* lattice (Dolgov et al. 2008): arcs of radius `R_min` and straights of one
//!   length, forward and (when allowed) reverse, never a rotation. Headings are exact multiples
//!   of the bin width from the start heading; positions are continuous and binned into cells.
//!   Analytic expansion: the shortest Dubins (forward-only) or Reeds-Shepp (Reeds & Shepp 1990)
//!   curve to the exact goal, swept-checked.
//!
//! Costs (equal for search edges and analytic shots): length, times `reverse_factor` in
//! reverse and `turn_factor` on arcs, plus `gear_change_m` per change of gear, plus
//! `rotation_m_per_rad` per radian rotated in place (a time cost in metres: the distance the
//! robot would have driven at full speed in the time the rotation takes, times a weight).

mod car;
mod diff_drive;
mod heuristic;
mod spec;

pub use heuristic::{ObstacleHeuristic, STOP_POLL_CELLS};
pub use spec::{
    LATTICE_DIRECTIONS, LatticeEdge, LatticeHeading, LatticeKind, LatticeSpec, LatticeState,
};

use std::hash::Hash;

use crate::collision::MotionValidator;
use crate::curves;
use crate::geom::{Pose2, angle_diff, normalize_angle};
use crate::motion::Primitive;
use crate::problem::GoalTolerance;
use crate::search::SearchProblem;

/// A cost-to-go estimate a caller plugs into the search (for example a navigation stack's
/// own distance map or a learned estimate); a closure works through [`FnHeuristic`].
///
/// The value is in the units of the search cost: metres of driven length, times the
/// configured reverse and turn penalties, plus gear-change and rotation costs (see
/// [`CostModel`]). How it combines with the built-in heuristic is set by [`HeuristicMode`].
/// An estimate that never exceeds the true remaining cost (admissible) keeps A* optimal up to
/// the configured heuristic weight; any other estimate only costs optimality (and maybe
/// expansions), never soundness: every motion of a returned path is still collision-checked.
pub trait Heuristic: Sync {
    /// The estimated remaining cost from `pose` to `goal`, in cost metres. NaN and negative
    /// values count as 0; `+inf` marks states the search should expand last.
    fn cost_to_go_m(&self, pose: &Pose2, goal: &Pose2) -> f64;
}

/// A [`Heuristic`] from a closure `(pose, goal) -> cost metres`.
pub struct FnHeuristic<F>(pub F);

impl<F: Fn(&Pose2, &Pose2) -> f64 + Sync> Heuristic for FnHeuristic<F> {
    fn cost_to_go_m(&self, pose: &Pose2, goal: &Pose2) -> f64 {
        (self.0)(pose, goal)
    }
}

/// How a caller's [`Heuristic`] combines with the built-in one (the max of the Dubins /
/// Reeds-Shepp or Euclidean length, the obstacle-aware 2D table, and the remaining rotation
/// cost). In both modes the configured `heuristic_weight` multiplies the result, states the
/// built-in sound 2D table proves cut off from the goal keep an infinite heuristic, and
/// analytic-shot pruning and the `goal_unreachable` test use the built-in admissible bounds
/// only.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeuristicMode {
    /// Use the caller's estimate instead of the built-in one.
    Replace,
    /// Use the larger of both: never weaker than the built-in heuristic; admissible when
    /// both are.
    Max,
}

/// Edge costs. All factors are >= 1 so that cost >= length and the length-based heuristics stay
/// admissible.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CostModel {
    /// Multiplier on reverse length (>= 1).
    pub reverse_factor: f64,
    /// Multiplier on arc length (>= 1).
    pub turn_factor: f64,
    /// Cost of each change between forward and reverse, metres.
    pub gear_change_m: f64,
    /// Cost of rotating in place, metres per radian.
    pub rotation_m_per_rad: f64,
}

/// The arrival gear of a state: none at the start and after a rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ArrivalGear {
    /// At the start, or after a rotation in place.
    None,
    /// Arrived driving forward.
    Forward,
    /// Arrived driving backward.
    Reverse,
}

impl CostModel {
    /// The cost of `primitive` when the robot arrives with `gear`; returns the cost, the new
    /// arrival gear and whether the motion changes gear (a cusp).
    pub fn motion_cost(
        &self,
        primitive: &Primitive,
        gear: ArrivalGear,
    ) -> (f64, ArrivalGear, bool) {
        match *primitive {
            Primitive::Rotate { angle_rad } => (
                angle_rad.abs() * self.rotation_m_per_rad,
                ArrivalGear::None,
                false,
            ),
            Primitive::Straight { length_m } | Primitive::Arc { length_m, .. } => {
                let reverse = length_m < 0.0;
                let mut c = length_m.abs();
                if reverse {
                    c *= self.reverse_factor;
                }
                if matches!(primitive, Primitive::Arc { .. }) {
                    c *= self.turn_factor;
                }
                let new = if reverse {
                    ArrivalGear::Reverse
                } else {
                    ArrivalGear::Forward
                };
                let cusp = gear != ArrivalGear::None && gear != new;
                if cusp {
                    c += self.gear_change_m;
                }
                (c, new, cusp)
            }
        }
    }

    /// The cost of a chain of primitives from `gear`: cost, final gear, number of cusps.
    pub fn chain_cost(&self, chain: &[Primitive], gear: ArrivalGear) -> (f64, ArrivalGear, u32) {
        let mut total = 0.0;
        let mut g = gear;
        let mut cusps = 0;
        for p in chain {
            let (c, ng, cusp) = self.motion_cost(p, g);
            total += c;
            g = ng;
            cusps += cusp as u32;
        }
        (total, g, cusps)
    }
}

/// What a lattice search asks of its caller: which motions are free, a sound 2D lower bound
/// on the remaining length, and whether to stop.
#[derive(Clone, Copy)]
pub struct LatticeRoles<'a> {
    /// Motion validity.
    pub validator: &'a dyn MotionValidator,
    /// The obstacle-aware 2D lower bound.
    pub heuristic2d: &'a ObstacleHeuristic,
    /// Returns true to stop (time budget, cancellation).
    pub stop: &'a dyn Fn() -> bool,
}

/// The lattice search problem for one query.
pub struct LatticeProblem<'a> {
    /// The lattice.
    pub spec: &'a LatticeSpec,
    /// Edge costs.
    pub costs: CostModel,
    /// Motion validity.
    pub validator: &'a dyn MotionValidator,
    /// The obstacle-aware 2D lower bound.
    pub heuristic2d: &'a ObstacleHeuristic,
    /// The goal pose.
    pub goal: Pose2,
    /// Goal tolerance.
    pub tolerance: GoalTolerance,
    /// Maximum number of gear changes (cusps); `None` = unlimited. Set after construction.
    pub max_gear_changes: Option<u32>,
    /// Try analytic expansion at all. Set after construction.
    pub analytic: bool,
    /// Weight on the heuristic (>= 1; 1 keeps it admissible). Set after construction.
    pub heuristic_weight: f64,
    /// The caller's heuristic and how it combines with the built-in one; `None` = built-in
    /// only. Set after construction.
    pub custom_heuristic: Option<(&'a dyn Heuristic, HeuristicMode)>,
    /// Returns true to stop (time budget, cancellation).
    pub stop: &'a dyn Fn() -> bool,
    /// Motion checks performed.
    pub motion_checks: usize,
    /// Analytic shots attempted.
    pub shots_tried: usize,
    /// Expansions since the last analytic shot.
    since_shot: usize,
}

impl<'a> LatticeProblem<'a> {
    /// A problem for `goal` within `tolerance`; unlimited gear changes, analytic expansion
    /// on, heuristic weight 1, the built-in heuristic only (set the public fields to change
    /// them); counters start at zero.
    pub fn new(
        spec: &'a LatticeSpec,
        costs: CostModel,
        roles: LatticeRoles<'a>,
        goal: Pose2,
        tolerance: GoalTolerance,
    ) -> Self {
        Self {
            spec,
            costs,
            validator: roles.validator,
            heuristic2d: roles.heuristic2d,
            goal,
            tolerance,
            max_gear_changes: None,
            analytic: true,
            heuristic_weight: 1.0,
            custom_heuristic: None,
            stop: roles.stop,
            motion_checks: 0,
            shots_tried: 0,
            since_shot: usize::MAX / 2,
        }
    }

    /// The start state at the anchor.
    pub fn start_state(&self) -> LatticeState {
        let heading = match self.spec.kind {
            LatticeKind::Car { .. } => LatticeHeading::Bin(0),
            LatticeKind::DiffDrive { .. } => (0..LATTICE_DIRECTIONS.len())
                .find(|&d| {
                    angle_diff(LatticeSpec::direction_heading(d), self.spec.anchor.theta).abs()
                        < 1e-12
                })
                .map_or(LatticeHeading::Free, |d| LatticeHeading::Direction(d as u8)),
        };
        LatticeState {
            ix: 0,
            iy: 0,
            heading,
            gear: ArrivalGear::None,
            key_gear: ArrivalGear::None,
            pose: self.spec.anchor,
            cusps: 0,
        }
    }

    fn check(&mut self, start: &Pose2, p: &Primitive) -> bool {
        self.motion_checks += 1;
        self.validator.is_motion_free(start, p)
    }

    fn key_of(&self, pose: &Pose2) -> (i32, i32) {
        let c = self.spec.cell_m;
        (
            ((pose.x - self.spec.anchor.x) / c).floor() as i32,
            ((pose.y - self.spec.anchor.y) / c).floor() as i32,
        )
    }

    /// The geometric (obstacle-free) lower bound from `pose`.
    fn geometric_bound(&self, pose: &Pose2) -> f64 {
        match self.spec.kind {
            LatticeKind::Car {
                min_radius_m,
                reverse,
                ..
            } => {
                if reverse {
                    curves::reeds_shepp_length(pose, &self.goal, min_radius_m)
                } else {
                    curves::dubins_length(pose, &self.goal, min_radius_m)
                }
            }
            LatticeKind::DiffDrive { .. } => pose.distance_m(&self.goal),
        }
    }

    /// A lower bound on the rotation cost still to pay: straights keep the heading, so a
    /// differential drive must still rotate at least by the heading error at the goal.
    fn rotation_bound(&self, pose: &Pose2) -> f64 {
        match self.spec.kind {
            LatticeKind::DiffDrive { .. } => {
                self.costs.rotation_m_per_rad * angle_diff(self.goal.theta, pose.theta).abs()
            }
            LatticeKind::Car { .. } => 0.0,
        }
    }

    /// The analytic shot from `state` to the exact goal, as primitives.
    fn shot(&self, state: &LatticeState) -> Option<Vec<Primitive>> {
        let pose = state.pose;
        match self.spec.kind {
            LatticeKind::Car {
                min_radius_m,
                reverse,
                ..
            } => {
                let curve = if reverse {
                    curves::reeds_shepp_shortest(&pose, &self.goal, min_radius_m)
                } else {
                    curves::dubins_shortest(&pose, &self.goal, min_radius_m)
                }?;
                Some(curve.primitives())
            }
            LatticeKind::DiffDrive { reverse, .. } => {
                let d = pose.distance_m(&self.goal);
                if d < 1e-9 {
                    let a = angle_diff(self.goal.theta, pose.theta);
                    return Some(if a.abs() > 0.0 {
                        vec![Primitive::Rotate { angle_rad: a }]
                    } else {
                        vec![]
                    });
                }
                let bearing = (self.goal.y - pose.y).atan2(self.goal.x - pose.x);
                let forward = [
                    Primitive::Rotate {
                        angle_rad: angle_diff(bearing, pose.theta),
                    },
                    Primitive::Straight { length_m: d },
                    Primitive::Rotate {
                        angle_rad: angle_diff(self.goal.theta, bearing),
                    },
                ];
                let mut best = forward.to_vec();
                if reverse {
                    let back = normalize_angle(bearing + std::f64::consts::PI);
                    let backward = [
                        Primitive::Rotate {
                            angle_rad: angle_diff(back, pose.theta),
                        },
                        Primitive::Straight { length_m: -d },
                        Primitive::Rotate {
                            angle_rad: angle_diff(self.goal.theta, back),
                        },
                    ];
                    let cf = self.costs.chain_cost(&forward, state.gear).0;
                    let cb = self.costs.chain_cost(&backward, state.gear).0;
                    if cb < cf {
                        best = backward.to_vec();
                    }
                }
                best.retain(|p| p.signed_extent() != 0.0);
                Some(best)
            }
        }
    }
}

impl SearchProblem for LatticeProblem<'_> {
    type State = LatticeState;
    type Edge = LatticeEdge;

    fn successors(&mut self, s: &LatticeState, out: &mut Vec<(LatticeState, f64, LatticeEdge)>) {
        match &self.spec.kind {
            LatticeKind::Car {
                heading_bins,
                arc_bins,
                step_m,
                min_radius_m,
                reverse,
            } => {
                let car = car::CarMoves {
                    heading_bins: *heading_bins,
                    arc_bins: *arc_bins,
                    step_m: *step_m,
                    min_radius_m: *min_radius_m,
                    reverse: *reverse,
                };
                car.successors(self, s, out)
            }
            LatticeKind::DiffDrive {
                rotation_steps,
                reverse,
            } => diff_drive::successors(self, rotation_steps, *reverse, s, out),
        }
    }

    fn heuristic(&mut self, s: &LatticeState) -> f64 {
        let geometric = self.geometric_bound(&s.pose);
        let h2d = self.heuristic2d.estimate_m([s.pose.x, s.pose.y]);
        let built_in = geometric.max(h2d) + self.rotation_bound(&s.pose);
        let h = match self.custom_heuristic {
            None => built_in,
            // Proven unreachable (the sound 2D table) stays infinite in every mode.
            Some(_) if h2d == f64::INFINITY => f64::INFINITY,
            Some((custom, mode)) => {
                let c = custom.cost_to_go_m(&s.pose, &self.goal);
                // NaN and negative estimates count as 0.
                let c = if c >= 0.0 { c } else { 0.0 };
                match mode {
                    HeuristicMode::Replace => c,
                    HeuristicMode::Max => built_in.max(c),
                }
            }
        };
        self.heuristic_weight * h
    }

    fn is_goal(&mut self, s: &LatticeState) -> bool {
        s.pose.distance_m(&self.goal) <= self.tolerance.position_m
            && angle_diff(s.pose.theta, self.goal.theta).abs() <= self.tolerance.heading_rad
    }

    fn finish(&mut self, s: &LatticeState, _g: f64) -> Option<(f64, LatticeEdge)> {
        if !self.analytic {
            return None;
        }
        // Try more often near the goal: every expansion within a few cells, up to every 8th.
        let h = self.geometric_bound(&s.pose);
        let interval = ((h / (4.0 * self.spec.cell_m)) as usize).clamp(1, 8);
        self.since_shot += 1;
        if self.since_shot < interval {
            return None;
        }
        self.since_shot = 0;
        // Sound pruning: a free shot of length L would make every free path at least as short
        // as L, so a 2D lower bound above L proves the shot collides.
        if self.heuristic2d.lower_bound_m([s.pose.x, s.pose.y]) > h + 1e-9 {
            return None;
        }
        self.shots_tried += 1;
        let chain = self.shot(s)?;
        let (cost, _, cusps) = self.costs.chain_cost(&chain, s.gear);
        if self.max_gear_changes.is_some_and(|m| s.cusps + cusps > m) {
            return None;
        }
        let mut edge = Vec::with_capacity(chain.len());
        let mut pose = s.pose;
        for p in chain {
            if !self.check(&pose, &p) {
                return None;
            }
            edge.push((pose, p));
            pose = p.end_pose(&pose);
        }
        Some((cost, LatticeEdge::Chain(edge)))
    }

    fn should_stop(&mut self) -> bool {
        (self.stop)()
    }
}

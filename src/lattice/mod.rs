//! The search lattice: motion primitives per platform, their costs, the heuristics, analytic
//! expansion, and the [`SearchProblem`] the planner hands to [`crate::search::astar`].
//!
//! Entry points: [`LatticeSpec`], [`CostModel`], [`LatticeProblem`], [`MotionValidator`],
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

mod heuristic;

pub use heuristic::{ObstacleHeuristic, STOP_POLL_CELLS};

use std::f64::consts::TAU;
use std::hash::{Hash, Hasher};

/// Re-exported from [`crate::collision::validity`], their home (kept here for one release).
pub use crate::collision::{FnValidator, MotionValidator};
use crate::curves;
use crate::geom::{Pose2, angle_diff, normalize_angle};
use crate::motion::Primitive;
pub use crate::problem::GoalTolerance;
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

/// The 16 lattice directions of the differential-drive lattice, as integer cell vectors,
/// counter-clockwise from +x.
pub const LATTICE_DIRECTIONS: [(i32, i32); 16] = [
    (1, 0),
    (2, 1),
    (1, 1),
    (1, 2),
    (0, 1),
    (-1, 2),
    (-1, 1),
    (-2, 1),
    (-1, 0),
    (-2, -1),
    (-1, -1),
    (-1, -2),
    (0, -1),
    (1, -2),
    (1, -1),
    (2, -1),
];

/// The platform-specific part of the lattice.
#[derive(Debug, Clone, PartialEq)]
pub enum LatticeKind {
    /// Differential drive on [`LATTICE_DIRECTIONS`]; rotations by these many direction steps.
    DiffDrive {
        /// Rotation steps offered at every state (e.g. `[1, 2, 4, 8]` and their negatives).
        rotation_steps: Vec<i32>,
        /// Whether straights may be driven backwards.
        reverse: bool,
    },
    /// Car (hybrid A*): `heading_bins` bins anchored at the start heading; arcs change the
    /// heading by `arc_bins` bins over `step_m` of travel.
    Car {
        /// Number of heading bins over a full turn.
        heading_bins: u32,
        /// Bins of heading change per arc primitive.
        arc_bins: u32,
        /// Travel per primitive, metres (`arc_bins * bin width * R_min`).
        step_m: f64,
        /// Tightest turning radius, metres.
        min_radius_m: f64,
        /// Reverse allowed (Reeds-Shepp) or not (Dubins).
        reverse: bool,
    },
}

/// A lattice: its anchor, cell size and primitives.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeSpec {
    /// The start pose; the lattice is anchored at its position (and, for cars, its heading).
    pub anchor: Pose2,
    /// Cell size of the search key, metres.
    pub cell_m: f64,
    /// Platform-specific primitives.
    pub kind: LatticeKind,
}

impl LatticeSpec {
    /// A differential-drive lattice with cells of `cell_m`.
    pub fn diff_drive(anchor: Pose2, cell_m: f64, reverse: bool) -> Self {
        Self {
            anchor,
            cell_m,
            kind: LatticeKind::DiffDrive {
                rotation_steps: vec![1, -1, 2, -2, 4, -4, 8],
                reverse,
            },
        }
    }

    /// A car lattice: `heading_bins` bins, arcs of `min_radius_m` that change the heading by
    /// the fewest bins that carry the robot at least one cell diagonal.
    pub fn car(
        anchor: Pose2,
        cell_m: f64,
        heading_bins: u32,
        min_radius_m: f64,
        reverse: bool,
    ) -> Self {
        let bin = TAU / heading_bins as f64;
        let arc_bins = ((std::f64::consts::SQRT_2 * cell_m) / (bin * min_radius_m))
            .ceil()
            .max(1.0) as u32;
        Self {
            anchor,
            cell_m,
            kind: LatticeKind::Car {
                heading_bins,
                arc_bins,
                step_m: arc_bins as f64 * bin * min_radius_m,
                min_radius_m,
                reverse,
            },
        }
    }

    fn direction_heading(d: usize) -> f64 {
        let (dx, dy) = LATTICE_DIRECTIONS[d];
        (dy as f64).atan2(dx as f64)
    }

    /// The heading of car bin `k`.
    fn car_heading(&self, k: i32) -> f64 {
        match self.kind {
            LatticeKind::Car { heading_bins, .. } => normalize_angle(
                self.anchor.theta
                    + k.rem_euclid(heading_bins as i32) as f64 * TAU / heading_bins as f64,
            ),
            LatticeKind::DiffDrive { .. } => self.anchor.theta,
        }
    }
}

/// A node of the lattice search. Equality and hashing use only the discrete key; the pose and
/// the counters ride along (the cheapest arrival's are kept).
#[derive(Debug, Clone, Copy)]
pub struct LatticeState {
    /// Cell x index relative to the anchor.
    pub ix: i32,
    /// Cell y index relative to the anchor.
    pub iy: i32,
    /// Heading index: a car bin, a lattice direction (0..16), or 16 for the free start
    /// heading of a differential drive.
    pub heading: i32,
    /// How the robot arrived.
    pub gear: ArrivalGear,
    /// The gear as part of the key: the arrival gear for a car (a cusp costs, so arriving
    /// forward and in reverse are different states); always `None` for a differential drive,
    /// which stops and pivots anyway (its gear changes are still charged along the path).
    pub key_gear: ArrivalGear,
    /// The exact pose.
    pub pose: Pose2,
    /// Gear changes so far.
    pub cusps: u32,
}

impl PartialEq for LatticeState {
    fn eq(&self, other: &Self) -> bool {
        (self.ix, self.iy, self.heading, self.gear)
            == (other.ix, other.iy, other.heading, other.gear)
    }
}
impl Eq for LatticeState {}
impl Hash for LatticeState {
    fn hash<H: Hasher>(&self, state: &mut H) {
        (self.ix, self.iy, self.heading, self.key_gear).hash(state)
    }
}

/// An edge: the motions it drives, each from its start pose. A search edge is one motion and
/// is stored inline (no allocation per generated node, so a large search is also freed in
/// one go when it stops); an analytic finishing edge holds its whole chain. Derefs to the
/// slice of motions.
#[derive(Debug, Clone, PartialEq)]
pub enum LatticeEdge {
    /// One motion.
    One((Pose2, Primitive)),
    /// A chain of motions (an analytic shot).
    Chain(Vec<(Pose2, Primitive)>),
}

impl std::ops::Deref for LatticeEdge {
    type Target = [(Pose2, Primitive)];
    fn deref(&self) -> &Self::Target {
        match self {
            LatticeEdge::One(m) => std::slice::from_ref(m),
            LatticeEdge::Chain(v) => v,
        }
    }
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
    /// Maximum number of gear changes (cusps); `None` = unlimited.
    pub max_gear_changes: Option<u32>,
    /// Try analytic expansion at all.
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
    /// A problem; counters start at zero.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        spec: &'a LatticeSpec,
        costs: CostModel,
        validator: &'a dyn MotionValidator,
        heuristic2d: &'a ObstacleHeuristic,
        goal: Pose2,
        tolerance: GoalTolerance,
        max_gear_changes: Option<u32>,
        analytic: bool,
        stop: &'a dyn Fn() -> bool,
    ) -> Self {
        Self {
            spec,
            costs,
            validator,
            heuristic2d,
            goal,
            tolerance,
            max_gear_changes,
            analytic,
            heuristic_weight: 1.0,
            custom_heuristic: None,
            stop,
            motion_checks: 0,
            shots_tried: 0,
            since_shot: usize::MAX / 2,
        }
    }

    /// The start state at the anchor.
    pub fn start_state(&self) -> LatticeState {
        let heading = match self.spec.kind {
            LatticeKind::Car { .. } => 0,
            LatticeKind::DiffDrive { .. } => (0..16)
                .find(|&d| {
                    angle_diff(LatticeSpec::direction_heading(d), self.spec.anchor.theta).abs()
                        < 1e-12
                })
                .map_or(16, |d| d as i32),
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
        let spec = self.spec;
        match &spec.kind {
            LatticeKind::Car {
                arc_bins,
                step_m,
                min_radius_m,
                reverse,
                ..
            } => {
                let gears: &[f64] = if *reverse { &[1.0, -1.0] } else { &[1.0] };
                for &g in gears {
                    for turn in [0i32, 1, -1] {
                        let length_m = g * step_m;
                        let p = if turn == 0 {
                            Primitive::Straight { length_m }
                        } else {
                            Primitive::Arc {
                                curvature_per_m: turn as f64 / min_radius_m,
                                length_m,
                            }
                        };
                        let (cost, gear, cusp) = self.costs.motion_cost(&p, s.gear);
                        let cusps = s.cusps + cusp as u32;
                        if self.max_gear_changes.is_some_and(|m| cusps > m) {
                            continue;
                        }
                        // Heading change in bins: turn * gear * arc_bins.
                        let heading = s.heading + turn * (g as i32) * (*arc_bins as i32);
                        let mut end = p.end_pose(&s.pose);
                        end.theta = spec.car_heading(heading);
                        if !self.check(&s.pose, &p) {
                            continue;
                        }
                        let (ix, iy) = self.key_of(&end);
                        let heading = heading.rem_euclid(match spec.kind {
                            LatticeKind::Car { heading_bins, .. } => heading_bins as i32,
                            _ => 1,
                        });
                        out.push((
                            LatticeState {
                                ix,
                                iy,
                                heading,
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
            LatticeKind::DiffDrive {
                rotation_steps,
                reverse,
            } => {
                let c = spec.cell_m;
                let lattice_pose = |ix: i32, iy: i32, d: usize| {
                    Pose2::new(
                        spec.anchor.x + ix as f64 * c,
                        spec.anchor.y + iy as f64 * c,
                        LatticeSpec::direction_heading(d),
                    )
                };
                let mut push =
                    |this: &mut Self, p: Primitive, ix: i32, iy: i32, heading: i32, end: Pose2| {
                        let (cost, gear, cusp) = this.costs.motion_cost(&p, s.gear);
                        if !this.check(&s.pose, &p) {
                            return;
                        }
                        out.push((
                            LatticeState {
                                ix,
                                iy,
                                heading,
                                gear,
                                key_gear: ArrivalGear::None,
                                pose: end,
                                cusps: s.cusps + cusp as u32,
                            },
                            cost,
                            LatticeEdge::One((s.pose, p)),
                        ));
                    };
                if s.heading == 16 {
                    // The free start heading: rotate onto each lattice direction.
                    for d in 0..16 {
                        let end = lattice_pose(s.ix, s.iy, d);
                        let p = Primitive::Rotate {
                            angle_rad: angle_diff(end.theta, s.pose.theta),
                        };
                        push(self, p, s.ix, s.iy, d as i32, end);
                    }
                    return;
                }
                let d = s.heading as usize;
                let (dx, dy) = LATTICE_DIRECTIONS[d];
                let len = c * ((dx * dx + dy * dy) as f64).sqrt();
                let gears: &[i32] = if *reverse { &[1, -1] } else { &[1] };
                for &g in gears {
                    let (ix, iy) = (s.ix + g * dx, s.iy + g * dy);
                    let end = lattice_pose(ix, iy, d);
                    push(
                        self,
                        Primitive::Straight {
                            length_m: g as f64 * len,
                        },
                        ix,
                        iy,
                        d as i32,
                        end,
                    );
                }
                for &k in rotation_steps {
                    let nd = (d as i32 + k).rem_euclid(16) as usize;
                    let end = lattice_pose(s.ix, s.iy, nd);
                    let mut a = angle_diff(end.theta, s.pose.theta);
                    if k == 8 {
                        a = std::f64::consts::PI; // a half turn, counter-clockwise
                    }
                    push(
                        self,
                        Primitive::Rotate { angle_rad: a },
                        s.ix,
                        s.iy,
                        nd as i32,
                        end,
                    );
                }
            }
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

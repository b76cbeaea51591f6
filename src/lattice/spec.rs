//! The lattice itself: its directions (differential drive) and heading bins (car), the spec
//! of one query's lattice, its states, headings and edges.

use std::f64::consts::TAU;
use std::hash::{Hash, Hasher};

use super::ArrivalGear;
use crate::geom::{Pose2, normalize_angle};
use crate::motion::Primitive;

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

    /// The heading of lattice direction `d`.
    pub(super) fn direction_heading(d: usize) -> f64 {
        let (dx, dy) = LATTICE_DIRECTIONS[d];
        (dy as f64).atan2(dx as f64)
    }

    /// The heading of car bin `k` (`0 <= k < heading_bins`).
    pub(super) fn car_heading(&self, k: u32) -> f64 {
        match self.kind {
            LatticeKind::Car { heading_bins, .. } => {
                normalize_angle(self.anchor.theta + k as f64 * TAU / heading_bins as f64)
            }
            LatticeKind::DiffDrive { .. } => self.anchor.theta,
        }
    }
}

/// The heading part of a lattice state's key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LatticeHeading {
    /// A differential drive's start heading when it lies on none of the lattice directions
    /// (the robot leaves it by rotating onto one).
    Free,
    /// A differential drive heading along [`LATTICE_DIRECTIONS`]`[d]`.
    Direction(u8),
    /// A car's heading bin, counted counter-clockwise from the start heading.
    Bin(u32),
}

/// A node of the lattice search. Equality and hashing use only the discrete key; the pose and
/// the counters ride along (the cheapest arrival's are kept).
#[derive(Debug, Clone, Copy)]
pub struct LatticeState {
    /// Cell x index relative to the anchor.
    pub ix: i32,
    /// Cell y index relative to the anchor.
    pub iy: i32,
    /// The heading part of the key.
    pub heading: LatticeHeading,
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

//! Footprint collision checking against a [`World`]: exact pose checks and sound swept checks
//! of straight segments, constant-curvature arcs and in-place rotations.
//!
//! Entry points:
//! - [`CollisionChecker::new`]: builds, once per world and footprint, a distance field of the
//!   obstacle cells and the parry2d shapes of obstacles and footprint. The checker is
//!   `Send + Sync`; share it by reference across rayon threads.
//! - [`CollisionChecker::is_pose_free`] (fast, exact), [`CollisionChecker::check_pose`] (which
//!   cause, which polygon, how deep), [`CollisionChecker::clearance_m`] (signed, exact).
//! - [`CollisionChecker::check_motion`] with a [`Primitive`] -> [`MotionVerdict`].
//! - [`CollisionChecker::is_pose_free_counted`], [`CollisionChecker::check_motion_counted`]:
//!   the same answers with the work each query did ([`CollisionStats`], per query: a checker
//!   shared across threads keeps no shared counters).
//! - [`CollisionChecker::update_cells`]: after grid cells of a [`crate::map::CellRegion`] changed (see
//!   [`World::set_cells`]), brings the checker to exactly the state a rebuild would give, doing
//!   only local work ([`CheckerUpdate`] reports it); [`CollisionChecker::has_same_state_as`]
//!   compares two checkers bit for bit.
//!
//! This module is the only place in the crate that names parry2d types (parry2d-f64 0.25.3,
//! nalgebra 0.34).
//!
//! # Pose checks
//! A pose collides when the closed footprint intersects an obstacle (occupied cell square,
//! unknown cell square unless [`World::allow_unknown`], solid polygon) or leaves the world's
//! bounds. Before parry's exact narrow phase is asked, a distance field decides most poses:
//! the exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012) of the blocked
//! cells gives, at a point p in a cell with centre c and stored value D, the sound bounds
//! `D - |p - c| - h/sqrt(2)` (to the nearest blocked square) and `D + |p - c|` (to the nearest
//! blocked cell centre). If the circumscribed disk or a disk cover of the footprint is clear,
//! the pose is free; if a blocked cell centre lies strictly inside the inscribed disk, it
//! collides; otherwise parry decides. Every decision equals parry's (tested on random poses).
//! Polygon obstacles enter the distance field as a conservative raster (every cell within
//! `h/sqrt(2)` of the polygon is blocked), so the lower bounds stay sound.
//!
//! # Swept checks
//! Conservative advancement (as in Mirtich's time-of-impact scheme, and the disk-cover variant
//! of the project's design study): if the footprint's clearance at parameter u is d and no
//! footprint point moves faster than V per unit parameter, the motion is free on `[u, u + d/V]`.
//! Far from obstacles, disks of the cover (each needs only its centre's speed, since a disk is
//! rotation-invariant) give long steps from the distance field. Near obstacles, the exact
//! distance from parry gives the step. Every certificate keeps [`CollisionOptions::tolerance_m`]
//! in reserve: from a pose with clearance d the step is `(d - tolerance_m) / V` (at least
//! `tolerance_m / V`, so the loop ends after at most `length x V / tolerance_m` steps), and a
//! pose closer than the tolerance to an obstacle or the bounds ends the check as a hit; the end
//! pose is evaluated too. Soundness: a motion reported free never overlaps an obstacle or
//! leaves the bounds at any pose of the continuous motion, and keeps the tolerance at every pose
//! it evaluated, the end included; a hit is a pose closer than the tolerance (a near miss
//! counts as a collision). The feasibility checker
//! ([`crate::check`]) re-decides every motion by a second, independent method.
//!
//! # Local updates
//! The distance transform is separable: a column pass (each column on its own) and a row pass
//! (each row on its own, from that row's column values). An update re-runs the column pass on
//! the columns under the region and the row pass on the rows where a column value changed, so
//! the field stays bit-equal to a rebuild, however far a change propagates. The exact shapes
//! are stacks of equal row runs; a stack depends only on its cells, their left and right
//! neighbours and the rows just above and below, so only stacks near the region are
//! recomputed, and parts are kept in a canonical order so the BVH is the one a rebuild makes.
//! Cost: the columns under the region times the map height, plus the changed rows times the
//! map width, plus rebuilding the BVH over all parts; memory: 4 bytes per field cell for the
//! kept column pass.

mod build;
mod esdf;
mod footprint;
mod pose;
mod shapes;
mod sweep;
pub mod validity;

use std::f64::consts::FRAC_1_SQRT_2;

use build::{GridInfo, RejectField};
use esdf::DistanceField;
use footprint::FootprintModel;
use shapes::Obstacles;

use crate::geom::Pose2;
use crate::map::World;
use crate::map::runs::RowRuns;
use crate::motion::Primitive;
pub use validity::{
    FnStateValidator, FnValidator, MotionValidator, SampledMotions, StateValidator, WorldValidator,
};

/// Settings of the collision checker, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionOptions {
    /// Swept checks report a hit where the footprint comes closer than this to an obstacle
    /// or to the bounds at an evaluated pose, metres; a motion reported free never touches
    /// one. Default 0.001 (1 mm). Smaller values cost more steps only where the footprint
    /// grazes an obstacle.
    pub tolerance_m: f64,
    /// Cell size of the distance field of a polygon-only world, metres. Default 0.05. (Grid
    /// worlds use the grid's cells.)
    pub polygon_field_resolution_m: f64,
    /// The largest distance field built for a polygon-only world, cells; the resolution is
    /// doubled until the field fits. Default 4,000,000.
    pub max_polygon_field_cells: usize,
    /// Each grid cell is split into `k x k` distance-field cells (1..=4), which shrinks the
    /// slack of the distance lower bound (`h/k * sqrt(2)` at most). Default 2. Lowered
    /// automatically so that the field has at most 16 million cells. Polygon-only worlds
    /// use `polygon_field_resolution_m` instead.
    pub field_subdivision: usize,
}

impl Default for CollisionOptions {
    fn default() -> Self {
        CollisionOptions {
            tolerance_m: 1e-3,
            polygon_field_resolution_m: 0.05,
            max_polygon_field_cells: 4_000_000,
            field_subdivision: 2,
        }
    }
}

/// Errors of building a checker.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// An option is out of range.
    #[error("collision option `{field}` = {value}: {reason}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A local update does not fit the checker.
    #[error("map update rejected: {reason}")]
    Update {
        /// Why.
        reason: String,
    },
    /// The footprint cannot be turned into a collision shape.
    #[error("footprint cannot be used for collision checking: {reason}")]
    Footprint {
        /// Why.
        reason: String,
    },
}

/// What [`CollisionChecker::update_cells`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CheckerUpdate {
    /// Grid cells of the region whose blocked status flipped (free/allowed-unknown vs
    /// occupied/forbidden-unknown).
    pub blocked_cells_changed: usize,
    /// Distance-field rows whose row pass was re-run (summed over both fields when polygons
    /// are present).
    pub field_rows_recomputed: usize,
    /// Distance-field cells whose stored value changed.
    pub field_cells_changed: usize,
    /// Exact obstacle parts (grid stacks) removed and added.
    pub parts_removed: usize,
    /// See `parts_removed`.
    pub parts_added: usize,
    /// A world rectangle `[min_x, min_y, max_x, max_y]` outside which
    /// [`CollisionChecker::obstacle_distance_lower_bound_m`] and
    /// [`CollisionChecker::obstacle_distance_upper_bound_m`] are unchanged; `None` when no
    /// distance changed.
    pub changed_bounds_m: Option<[f64; 4]>,
}

/// Why a pose or motion collides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HitCause {
    /// An occupied cell or a polygon obstacle.
    Obstacle,
    /// The footprint leaves the world's bounds (or the input is not finite).
    OutOfMap,
    /// An unknown cell, unknown space not being allowed.
    Unknown,
}

/// The verdict on one motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionVerdict {
    /// No pose of the motion overlaps an obstacle or leaves the bounds.
    Free {
        /// The smallest clearance lower bound found at the evaluated poses, metres (each is
        /// at most the true clearance there).
        min_clearance_m: f64,
    },
    /// The motion collides.
    Hit {
        /// Signed parameter of the first evaluated pose found overlapping, or closer than
        /// `tolerance_m` to, an obstacle or the bounds (arc length in m, or angle in rad for
        /// rotations; same sign as the primitive).
        at: f64,
        /// The pose there (world frame, heading normalised).
        pose: Pose2,
        /// Why.
        cause: HitCause,
    },
}

impl MotionVerdict {
    /// True for [`MotionVerdict::Free`].
    pub fn is_free(&self) -> bool {
        matches!(self, MotionVerdict::Free { .. })
    }
}

/// The verdict on one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseVerdict {
    /// The footprint touches nothing.
    Free,
    /// The footprint collides.
    Collision {
        /// Why (out of map has priority over obstacles, obstacles over unknown space).
        cause: HitCause,
        /// Index into [`World::polygons`] when the obstacle is a polygon.
        polygon_index: Option<usize>,
        /// Penetration depth of the deepest contact with that kind of obstacle, metres
        /// (parry's contact depth; for out-of-map, how far the footprint sticks out).
        depth_m: Option<f64>,
    },
}

/// The work of one query, or of many summed with `+=`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CollisionStats {
    /// Pose checks asked for (`is_pose_free`, `check_pose`).
    pub pose_checks: u64,
    /// Pose checks that needed parry's exact narrow phase.
    pub exact_pose_checks: u64,
    /// Swept motion checks asked for.
    pub motion_checks: u64,
    /// Poses evaluated inside swept checks (all steps).
    pub motion_steps: u64,
    /// Steps that needed parry's exact distance.
    pub exact_motion_steps: u64,
}

impl std::ops::AddAssign for CollisionStats {
    fn add_assign(&mut self, o: Self) {
        self.pose_checks += o.pose_checks;
        self.exact_pose_checks += o.exact_pose_checks;
        self.motion_checks += o.motion_checks;
        self.motion_steps += o.motion_steps;
        self.exact_motion_steps += o.exact_motion_steps;
    }
}

/// Footprint vs world checker. See the module docs.
pub struct CollisionChecker {
    origin: [f64; 2],
    size: [f64; 2],
    field: DistanceField,
    /// Distance field of real obstacle cells only (for the inscribed-disk reject), when it
    /// differs from `field` (polygons present); `None` with polygons and no blocked cells.
    reject_field: RejectField,
    obstacles: Obstacles,
    fp: FootprintModel,
    options: CollisionOptions,
    /// The grid the checker was built from (for local updates), `None` for polygon worlds.
    grid: Option<GridInfo>,
    /// The polygon obstacles in the local frame (their raster is redone in updated regions).
    polygons_local: Vec<Vec<[f64; 2]>>,
    /// Number of blocked grid cells (occupied, and unknown unless allowed).
    blocked_grid_cells: usize,
    /// The world the checker answers for, and its blocked cells as row runs: the map as
    /// loaded, for the independent feasibility checker (which shares nothing else with this
    /// module).
    world: World,
    runs: Option<RowRuns>,
}

impl CollisionChecker {
    /// The distance-field values, metres, row-major with row 0 at the bottom (field cells of
    /// [`CollisionChecker::field_resolution_m`]): for each cell, the distance from its centre
    /// to the nearest blocked field-cell centre. For equality checks and debugging.
    pub fn distance_field_m(&self) -> &[f32] {
        self.field.values()
    }

    /// True when both checkers hold bit-equal distance fields (including the cells-only field
    /// used when polygons are present), the same exact obstacle parts in the same order, and
    /// the same options: then every query answers identically. For testing local updates
    /// against a rebuild.
    pub fn has_same_state_as(&self, other: &CollisionChecker) -> bool {
        let bits = |f: &DistanceField| f.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let reject_same = match (&self.reject_field, &other.reject_field) {
            (RejectField::Same, RejectField::Same) | (RejectField::None, RejectField::None) => true,
            (RejectField::Own(a), RejectField::Own(b)) => bits(a) == bits(b),
            _ => false,
        };
        self.origin == other.origin
            && self.size == other.size
            && self.options == other.options
            && self.field.width == other.field.width
            && self.field.height == other.field.height
            && self.field.h_m.to_bits() == other.field.h_m.to_bits()
            && bits(&self.field) == bits(&other.field)
            && reject_same
            && self.obstacles.same_parts_as(&other.obstacles)
    }

    /// The world this checker answers for (as given to [`CollisionChecker::new`], with the
    /// cells of every [`CollisionChecker::update_cells`] since).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world's blocked grid cells as sorted runs per row (`None` without a grid): the
    /// view of the map the independent feasibility checker decides collisions on.
    pub fn row_runs(&self) -> Option<&RowRuns> {
        self.runs.as_ref()
    }

    /// The options in use.
    pub fn options(&self) -> &CollisionOptions {
        &self.options
    }

    /// The world frame point that internal computations subtract first (the lower-left
    /// corner of the world's bounds).
    pub fn local_origin_m(&self) -> [f64; 2] {
        self.origin
    }

    /// The world's bounds `[min_x, min_y, max_x, max_y]`, metres.
    pub fn bounds_m(&self) -> [f64; 4] {
        [
            self.origin[0],
            self.origin[1],
            self.origin[0] + self.size[0],
            self.origin[1] + self.size[1],
        ]
    }

    /// Cell size of the distance field, metres (the map cell divided by the subdivision).
    pub fn field_resolution_m(&self) -> f64 {
        self.field.h_m
    }

    /// The number of convex obstacle parts given to parry (cell rectangles and polygon
    /// pieces).
    pub fn obstacle_part_count(&self) -> usize {
        self.obstacles.len()
    }

    /// A lower bound on the distance from a world point to the nearest obstacle or to the
    /// world's boundary, metres (negative outside the bounds). Cheap: one distance-field
    /// lookup. Useful for heuristics and inflation.
    pub fn obstacle_distance_lower_bound_m(&self, p_m: [f64; 2]) -> f64 {
        self.lb([p_m[0] - self.origin[0], p_m[1] - self.origin[1]])
    }

    /// An upper bound on the distance from a world point to the nearest obstacle or to the
    /// world's boundary, metres (zero outside the bounds): the distance to the nearest blocked
    /// distance-field cell centre, plus half a field cell's diagonal when polygons are present
    /// (a polygon cell is blocked when the polygon comes within that of its centre). Used to
    /// block heuristic cells soundly.
    pub fn obstacle_distance_upper_bound_m(&self, p_m: [f64; 2]) -> f64 {
        let p = [p_m[0] - self.origin[0], p_m[1] - self.origin[1]];
        let bd = p[0]
            .min(p[1])
            .min(self.size[0] - p[0])
            .min(self.size[1] - p[1]);
        if bd <= 0.0 {
            return 0.0;
        }
        let polygon_slack = match self.reject_field {
            RejectField::Same => 0.0,
            _ => self.field.h_m * FRAC_1_SQRT_2,
        };
        (self.field.upper_bound_to_center_m(p) + polygon_slack).min(bd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_pose_matches_the_circle() {
        let start = Pose2::new(1.0, 2.0, 0.3);
        let arc = Primitive::Arc {
            curvature_per_m: 0.5,
            length_m: 2.0,
        };
        let p = arc.pose_at(&start, 2.0);
        // Centre of the turning circle at distance 1/k to the left.
        let cx = start.x - 2.0 * start.theta.sin();
        let cy = start.y + 2.0 * start.theta.cos();
        assert!(((p.x - cx).hypot(p.y - cy) - 2.0).abs() < 1e-12);
        assert!((p.theta - (0.3 + 1.0)).abs() < 1e-12);
        let straight = Primitive::Arc {
            curvature_per_m: 0.0,
            length_m: -1.0,
        };
        let q = straight.pose_at(&start, -1.0);
        assert!((q.x - (1.0 - 0.3f64.cos())).abs() < 1e-12);
        assert!((q.y - (2.0 - 0.3f64.sin())).abs() < 1e-12);
    }

    #[test]
    fn point_speed_of_an_arc_is_distance_to_the_icr_times_curvature() {
        let arc = Primitive::Arc {
            curvature_per_m: 0.25,
            length_m: 1.0,
        };
        let q = [1.5, -0.7];
        // ICR at (0, 4) in the body frame.
        let expect = 0.25 * (q[0] - 0.0f64).hypot(q[1] - 4.0);
        assert!((arc.point_speed(q) - expect).abs() < 1e-12);
    }
}

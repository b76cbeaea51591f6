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
//! - [`CollisionChecker::stats`]: counters of the checks performed.
//! - [`CollisionChecker::update_cells`]: after grid cells of a [`CellRegion`] changed (see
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

mod esdf;
mod shapes;

use std::f64::consts::{FRAC_1_SQRT_2, TAU};
use std::sync::atomic::{AtomicU64, Ordering};

use esdf::DistanceField;
use shapes::{FootprintShape, Obstacles, PartTag};

use crate::geom::Pose2;
use crate::map::polygon::{boundary_distance, contains_point};
use crate::map::runs::RowRuns;
use crate::map::{Cell, CellRegion, World};
use crate::robot::Footprint;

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

/// One motion primitive from a start pose. Signed lengths: negative = reverse gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// A straight segment along the heading.
    Straight {
        /// Signed length, metres (negative = backwards).
        length_m: f64,
    },
    /// A constant-curvature arc (positive curvature turns left when driving forward).
    Arc {
        /// Curvature, 1/m.
        curvature_per_m: f64,
        /// Signed arc length of the reference point, metres (negative = backwards).
        length_m: f64,
    },
    /// An in-place rotation about the reference point.
    Rotate {
        /// Signed angle, radians (positive = counter-clockwise).
        angle_rad: f64,
    },
}

impl Primitive {
    fn is_finite(&self) -> bool {
        match *self {
            Primitive::Straight { length_m } => length_m.is_finite(),
            Primitive::Arc {
                curvature_per_m,
                length_m,
            } => curvature_per_m.is_finite() && length_m.is_finite(),
            Primitive::Rotate { angle_rad } => angle_rad.is_finite(),
        }
    }

    /// The pose after the signed parameter `at` (arc length, or angle for rotations) from
    /// `start`, in closed form. The heading is not normalised.
    pub fn pose_at(&self, start: &Pose2, at: f64) -> Pose2 {
        match *self {
            Primitive::Straight { .. } => Pose2::new(
                start.x + at * start.theta.cos(),
                start.y + at * start.theta.sin(),
                start.theta,
            ),
            Primitive::Arc {
                curvature_per_m, ..
            } => {
                let half = 0.5 * curvature_per_m * at;
                let sinc = if half.abs() < 1e-8 {
                    1.0 - half * half / 6.0
                } else {
                    half.sin() / half
                };
                let mid = start.theta + half;
                Pose2::new(
                    start.x + at * sinc * mid.cos(),
                    start.y + at * sinc * mid.sin(),
                    start.theta + 2.0 * half,
                )
            }
            Primitive::Rotate { .. } => Pose2::new(start.x, start.y, start.theta + at),
        }
    }

    /// The end pose (heading normalised).
    pub fn end_pose(&self, start: &Pose2) -> Pose2 {
        self.pose_at(start, self.signed_extent()).normalized()
    }

    /// The signed length (m) or angle (rad) of the primitive.
    pub fn signed_extent(&self) -> f64 {
        match *self {
            Primitive::Straight { length_m } | Primitive::Arc { length_m, .. } => length_m,
            Primitive::Rotate { angle_rad } => angle_rad,
        }
    }

    /// Speed of the body point `q` per unit of the motion parameter.
    #[inline]
    fn point_speed(&self, q: [f64; 2]) -> f64 {
        match *self {
            Primitive::Straight { .. } => 1.0,
            Primitive::Arc {
                curvature_per_m: k, ..
            } => {
                let (a, b) = (1.0 - k * q[1], k * q[0]);
                (a * a + b * b).sqrt()
            }
            Primitive::Rotate { .. } => (q[0] * q[0] + q[1] * q[1]).sqrt(),
        }
    }

    /// |yaw rate| per unit parameter.
    fn yaw_rate(&self) -> f64 {
        match *self {
            Primitive::Straight { .. } => 0.0,
            Primitive::Arc {
                curvature_per_m, ..
            } => curvature_per_m.abs(),
            Primitive::Rotate { .. } => 1.0,
        }
    }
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

/// Counters of the checks a checker performed (since construction or the last reset).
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

/// The most disks in a footprint's cover.
const MAX_COVER: usize = 8;

#[derive(Debug, Clone, Copy)]
struct Disk {
    c: [f64; 2],
    r: f64,
}

struct FootprintModel {
    /// Polygon vertices in the body frame (empty for a circle).
    vertices: Vec<[f64; 2]>,
    circle_r: Option<f64>,
    circ: Disk,
    inscribed: Option<Disk>,
    cover: Vec<Disk>,
    shape: FootprintShape,
}

impl FootprintModel {
    fn new(fp: &Footprint) -> Result<Self, CollisionError> {
        match fp {
            Footprint::Circle { radius_m } => {
                let r = *radius_m;
                if !(r.is_finite() && r > 0.0) {
                    return Err(CollisionError::Footprint {
                        reason: format!("circle radius {r} m"),
                    });
                }
                let d = Disk { c: [0.0, 0.0], r };
                Ok(FootprintModel {
                    vertices: Vec::new(),
                    circle_r: Some(r),
                    circ: d,
                    inscribed: Some(d),
                    cover: vec![d],
                    shape: FootprintShape::circle(r),
                })
            }
            Footprint::Polygon { vertices_m } => {
                let v = vertices_m.clone();
                let shape =
                    FootprintShape::polygon(&v).ok_or_else(|| CollisionError::Footprint {
                        reason: "the polygon is degenerate".to_string(),
                    })?;
                let b = crate::map::polygon::bounds_of(&v);
                let centre = [(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0];
                let circ_r = v
                    .iter()
                    .map(|p| (p[0] - centre[0]).hypot(p[1] - centre[1]))
                    .fold(0.0, f64::max);
                let (lx, ly) = (b[2] - b[0], b[3] - b[1]);
                let (long, short) = (lx.max(ly), lx.min(ly));
                let k = ((long / short).round() as usize + 1).clamp(1, MAX_COVER);
                let seg = long / k as f64;
                let r = (seg / 2.0).hypot(short / 2.0);
                let cover = (0..k)
                    .map(|i| {
                        let t = (i as f64 + 0.5) * seg;
                        let c = if lx >= ly {
                            [b[0] + t, centre[1]]
                        } else {
                            [centre[0], b[1] + t]
                        };
                        Disk { c, r }
                    })
                    .collect();
                let inscribed = if matches!(shape, FootprintShape::Cuboid(..)) {
                    Some(Disk {
                        c: centre,
                        r: short / 2.0,
                    })
                } else {
                    let mut best: Option<Disk> = None;
                    let n = 24;
                    for i in 0..=n {
                        for j in 0..=n {
                            let p = [
                                b[0] + lx * i as f64 / n as f64,
                                b[1] + ly * j as f64 / n as f64,
                            ];
                            if contains_point(&v, p) {
                                let r = boundary_distance(&v, p);
                                if r > best.map_or(0.0, |d| d.r) {
                                    best = Some(Disk { c: p, r });
                                }
                            }
                        }
                    }
                    best
                };
                Ok(FootprintModel {
                    vertices: v,
                    circle_r: None,
                    circ: Disk {
                        c: centre,
                        r: circ_r,
                    },
                    inscribed,
                    cover,
                    shape,
                })
            }
        }
    }

    /// The largest speed of any footprint point under the primitive.
    fn max_speed(&self, p: &Primitive) -> f64 {
        match self.circle_r {
            Some(r) => p.point_speed([0.0, 0.0]) + p.yaw_rate() * r,
            None => self
                .vertices
                .iter()
                .map(|&q| p.point_speed(q))
                .fold(0.0, f64::max),
        }
    }
}

#[inline]
fn tf(x: f64, y: f64, c: f64, s: f64, q: [f64; 2]) -> [f64; 2] {
    [x + c * q[0] - s * q[1], y + s * q[0] + c * q[1]]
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
    pose_checks: AtomicU64,
    exact_pose_checks: AtomicU64,
    motion_checks: AtomicU64,
    motion_steps: AtomicU64,
    exact_motion_steps: AtomicU64,
}

/// The shape of the grid a checker was built from.
#[derive(Debug, Clone, Copy, PartialEq)]
struct GridInfo {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin_m: [f64; 2],
    /// Field cells per grid cell along each axis.
    k: usize,
    allow_unknown: bool,
}

/// Whether a grid cell blocks, and as what.
#[inline]
fn blocked_tag(c: Cell, allow_unknown: bool) -> Option<PartTag> {
    match c {
        Cell::Free => None,
        Cell::Occupied => Some(PartTag::Occupied),
        Cell::Unknown if allow_unknown => None,
        Cell::Unknown => Some(PartTag::Unknown),
    }
}

/// True when row `row` has the maximal run `[c0, c1)` of `tag` (same tag in every cell, a
/// different one, or the grid edge, on both sides).
fn has_run(
    w: usize,
    tag_at: &impl Fn(usize, usize) -> Option<PartTag>,
    row: usize,
    c0: usize,
    c1: usize,
    tag: PartTag,
) -> bool {
    (c0 == 0 || tag_at(c0 - 1, row) != Some(tag))
        && (c1 == w || tag_at(c1, row) != Some(tag))
        && (c0..c1).all(|c| tag_at(c, row) == Some(tag))
}

/// The obstacle decomposition of a grid: every *stack* (a maximal run of equally tagged
/// blocked cells in a row, extended up and down over the rows that have exactly the same
/// maximal run) as grid cells `[col0, row0, col1, row1)`. Returns the stacks that have a run
/// in one of `rows` and whose columns with their two neighbours, `[col0 - 1, col1]`, meet
/// `cols`; with all rows and columns, the whole decomposition.
///
/// A stack is fixed by the cells it covers and their left/right neighbours, and by the rows
/// just below and above it; so after cells of the box `cols x rows'` change, exactly the
/// stacks meeting rows `rows'.start - 1 ..= rows'.end` and columns as above can differ.
fn grid_stacks(
    w: usize,
    h: usize,
    tag_at: &impl Fn(usize, usize) -> Option<PartTag>,
    rows: std::ops::Range<usize>,
    cols: std::ops::Range<usize>,
) -> Vec<([usize; 4], PartTag)> {
    let mut out = Vec::new();
    for row in rows.start..rows.end.min(h) {
        let mut col = 0;
        while col < w {
            let Some(tag) = tag_at(col, row) else {
                col += 1;
                continue;
            };
            let c0 = col;
            while col < w && tag_at(col, row) == Some(tag) {
                col += 1;
            }
            let c1 = col;
            if c0 > cols.end || c1 < cols.start {
                continue;
            }
            let below = row > 0 && has_run(w, tag_at, row - 1, c0, c1, tag);
            if below && row > rows.start {
                continue; // found from the row below already
            }
            let mut r0 = row;
            while r0 > 0 && has_run(w, tag_at, r0 - 1, c0, c1, tag) {
                r0 -= 1;
            }
            let mut r1 = row + 1;
            while r1 < h && has_run(w, tag_at, r1, c0, c1, tag) {
                r1 += 1;
            }
            out.push(([c0, r0, c1, r1], tag));
        }
    }
    out
}

/// Half a field cell's diagonal, slightly widened: a polygon blocks every field cell whose
/// centre it comes within this of.
fn polygon_reach(res: f64) -> f64 {
    res * FRAC_1_SQRT_2 * (1.0 + 1e-9) + 1e-12
}

/// The field cells `[col0, row0, col1, row1)` a polygon (local frame) can block.
fn polygon_raster_box(v: &[[f64; 2]], res: f64, w: usize, h: usize) -> [usize; 4] {
    let pb = crate::map::polygon::bounds_of(v);
    let reach = polygon_reach(res);
    let c0 = (((pb[0] - reach) / res).floor().max(0.0)) as usize;
    let r0 = (((pb[1] - reach) / res).floor().max(0.0)) as usize;
    let c1 = ((((pb[2] + reach) / res).ceil()).max(0.0) as usize).min(w);
    let r1 = ((((pb[3] + reach) / res).ceil()).max(0.0) as usize).min(h);
    [c0, r0, c1, r1]
}

/// Whether the polygon blocks field cell `(col, row)` (its centre lies inside or within
/// [`polygon_reach`] of it).
fn polygon_blocks(v: &[[f64; 2]], res: f64, col: usize, row: usize) -> bool {
    let c = [(col as f64 + 0.5) * res, (row as f64 + 0.5) * res];
    contains_point(v, c) || boundary_distance(v, c) <= polygon_reach(res)
}

enum RejectField {
    Same,
    Own(DistanceField),
    None,
}

impl CollisionChecker {
    /// Builds the checker for `footprint` in `world`.
    ///
    /// Errors on an out-of-range option or a footprint without area.
    pub fn new(
        world: &World,
        footprint: &Footprint,
        options: CollisionOptions,
    ) -> Result<Self, CollisionError> {
        if !(options.tolerance_m.is_finite() && options.tolerance_m > 0.0) {
            return Err(CollisionError::InvalidOption {
                field: "tolerance_m",
                value: options.tolerance_m,
                reason: "must be a finite positive number of metres",
            });
        }
        if !(options.polygon_field_resolution_m.is_finite()
            && options.polygon_field_resolution_m > 0.0)
        {
            return Err(CollisionError::InvalidOption {
                field: "polygon_field_resolution_m",
                value: options.polygon_field_resolution_m,
                reason: "must be a finite positive number of metres",
            });
        }
        if !(1..=4).contains(&options.field_subdivision) {
            return Err(CollisionError::InvalidOption {
                field: "field_subdivision",
                value: options.field_subdivision as f64,
                reason: "must be 1, 2, 3 or 4",
            });
        }
        if options.max_polygon_field_cells == 0 {
            return Err(CollisionError::InvalidOption {
                field: "max_polygon_field_cells",
                value: 0.0,
                reason: "must be positive",
            });
        }
        let fp = FootprintModel::new(footprint)?;
        let b = world.bounds_m();
        let origin = [b[0], b[1]];
        let size = [b[2] - b[0], b[3] - b[1]];
        let mut parts = Vec::new();
        let (w, h, res, mut blocked) = match world.grid() {
            Some(grid) => {
                let (w, h, res) = (grid.width(), grid.height(), grid.resolution_m());
                let cells = grid.cells();
                let allow = world.allow_unknown;
                let tag_at = |col: usize, row: usize| blocked_tag(cells[row * w + col], allow);
                let blocked: Vec<bool> = cells
                    .iter()
                    .map(|&c| blocked_tag(c, allow).is_some())
                    .collect();
                for (run, tag) in grid_stacks(w, h, &tag_at, 0..h, 0..w) {
                    parts.push(Obstacles::cell_run(run, res, tag));
                }
                (w, h, res, blocked)
            }
            None => {
                let mut res = options.polygon_field_resolution_m;
                let cells = |r: f64| ((size[0] / r).ceil() * (size[1] / r).ceil()).max(1.0);
                while cells(res) > options.max_polygon_field_cells as f64 {
                    res *= 2.0;
                }
                let w = ((size[0] / res).ceil() as usize).max(1);
                let h = ((size[1] / res).ceil() as usize).max(1);
                (w, h, res, vec![false; w * h])
            }
        };
        let blocked_grid_cells = blocked.iter().filter(|&&b| b).count();
        let (gw, gh) = (w, h);
        // Refine the field: k x k field cells per map cell.
        // Polygon-only worlds are rasterised at `polygon_field_resolution_m` directly.
        let mut k = if world.grid().is_some() {
            options.field_subdivision
        } else {
            1
        };
        while k > 1 && w * h * k * k > 16_000_000 {
            k -= 1;
        }
        let (w, h, res) = if k > 1 {
            let (fw, fh) = (w * k, h * k);
            let mut fine = vec![false; fw * fh];
            for row in 0..fh {
                for col in 0..fw {
                    fine[row * fw + col] = blocked[(row / k) * w + col / k];
                }
            }
            blocked = fine;
            (fw, fh, res / k as f64)
        } else {
            (w, h, res)
        };
        let cells_only = blocked.clone();
        let any_cells = blocked_grid_cells > 0;
        let mut polygons_local = Vec::with_capacity(world.polygons().len());
        for (i, poly) in world.polygons().iter().enumerate() {
            let v = poly.translated(origin);
            parts.extend(Obstacles::polygon_parts(&v, PartTag::Polygon(i)));
            let r = polygon_raster_box(&v, res, w, h);
            for row in r[1]..r[3] {
                for col in r[0]..r[2] {
                    if polygon_blocks(&v, res, col, row) {
                        blocked[row * w + col] = true;
                    }
                }
            }
            polygons_local.push(v);
        }
        let field = DistanceField::new(w, h, res, &blocked);
        let reject_field = if world.polygons().is_empty() {
            RejectField::Same
        } else if any_cells {
            RejectField::Own(DistanceField::new(w, h, res, &cells_only))
        } else {
            RejectField::None
        };
        shapes::sort_canonical(&mut parts);
        let grid = world.grid().map(|g| GridInfo {
            width: gw,
            height: gh,
            resolution_m: g.resolution_m(),
            origin_m: g.origin_m(),
            k,
            allow_unknown: world.allow_unknown,
        });
        Ok(CollisionChecker {
            world: world.clone(),
            runs: world.grid().map(|g| RowRuns::new(g, world.allow_unknown)),
            origin,
            size,
            field,
            reject_field,
            obstacles: Obstacles::new(parts),
            fp,
            options,
            grid,
            polygons_local,
            blocked_grid_cells,
            pose_checks: AtomicU64::new(0),
            exact_pose_checks: AtomicU64::new(0),
            motion_checks: AtomicU64::new(0),
            motion_steps: AtomicU64::new(0),
            exact_motion_steps: AtomicU64::new(0),
        })
    }

    /// Brings the checker to the state [`CollisionChecker::new`] would build for `world`,
    /// which must be the world this checker was built from (same grid shape, resolution,
    /// origin, polygons and unknown-space policy) with changes only to the grid cells inside
    /// `region` (for example after [`World::set_cells`]). Cells outside `region` are not
    /// read; if they differ, the checker no longer matches `world` (this is not detected).
    ///
    /// Work done, and why the result equals a rebuild:
    /// - Distance field: the columns under `region` are re-run in full (the column pass
    ///   depends on its own column only), and the row pass is re-run on exactly the rows where
    ///   a column value changed (the row pass depends on its own row only). Values are
    ///   bit-equal to a rebuild; see `esdf.rs`. The same for the obstacle-cells-only field
    ///   used when polygons are present.
    /// - Exact shapes: the grid decomposition into stacks of row runs changes only for
    ///   stacks meeting rows `row0 - 1 ..= row_end` and columns `col0 - 1 ..= col_end`; those
    ///   are removed and recomputed from `world`, and the BVH is rebuilt over the parts in the
    ///   canonical order `new` uses, so every query visits the same parts in the same order.
    ///
    /// Errors, changing nothing, when the world is not compatible with the checker or
    /// `region` leaves the grid.
    pub fn update_cells(
        &mut self,
        world: &World,
        region: CellRegion,
    ) -> Result<CheckerUpdate, CollisionError> {
        let bad = |reason: String| Err(CollisionError::Update { reason });
        let Some(info) = self.grid else {
            return bad("the checker was built for a world without a grid".into());
        };
        let Some(grid) = world.grid() else {
            return bad("the world has no grid".into());
        };
        if grid.width() != info.width
            || grid.height() != info.height
            || grid.resolution_m().to_bits() != info.resolution_m.to_bits()
            || grid.origin_m() != info.origin_m
        {
            return bad(format!(
                "the world's grid ({} x {} cells of {} m at {:?}) is not the one the checker \
                 was built from ({} x {} cells of {} m at {:?})",
                grid.width(),
                grid.height(),
                grid.resolution_m(),
                grid.origin_m(),
                info.width,
                info.height,
                info.resolution_m,
                info.origin_m
            ));
        }
        if world.allow_unknown != info.allow_unknown {
            return bad(format!(
                "allow_unknown changed from {} to {}; build a new checker",
                info.allow_unknown, world.allow_unknown
            ));
        }
        if world.polygons().len() != self.polygons_local.len()
            || world.bounds_m() != self.bounds_m()
        {
            return bad("the world's polygons or bounds differ from the checker's".into());
        }
        if let Err(e) = grid.check_region(region) {
            return bad(e.to_string());
        }
        let (gw, gh, k) = (info.width, info.height, info.k);
        let allow = info.allow_unknown;
        let cells = grid.cells();
        let tag_at = |col: usize, row: usize| blocked_tag(cells[row * gw + col], allow);
        let (uc0, ur0, uc1, ur1) = (region.col0, region.row0, region.col_end(), region.row_end());
        let mut out = CheckerUpdate::default();

        // Blocked grid cells before and after (for the choice of reject field, and stats).
        let cells_field = match &self.reject_field {
            RejectField::Same => Some(&self.field),
            RejectField::Own(f) => Some(f),
            RejectField::None => None,
        };
        let mut flips = 0usize;
        let mut now_blocked = 0usize;
        let mut was_blocked = 0usize;
        for row in ur0..ur1 {
            for col in uc0..uc1 {
                let was = cells_field.is_some_and(|f| f.is_blocked(col * k, row * k));
                let now = tag_at(col, row).is_some();
                was_blocked += usize::from(was);
                now_blocked += usize::from(now);
                flips += usize::from(was != now);
            }
        }
        out.blocked_cells_changed = flips;
        let blocked_after = self.blocked_grid_cells - was_blocked + now_blocked;

        // Distance fields over the field cells under the region.
        let res = self.field.h_m;
        let (fc0, fr0, fc1, fr1) = (uc0 * k, ur0 * k, uc1 * k, ur1 * k);
        let fw = fc1 - fc0;
        let mut poly = vec![false; fw * (fr1 - fr0)];
        for v in &self.polygons_local {
            let r = polygon_raster_box(v, res, self.field.width, self.field.height);
            for row in r[1].max(fr0)..r[3].min(fr1) {
                for col in r[0].max(fc0)..r[2].min(fc1) {
                    let i = (row - fr0) * fw + col - fc0;
                    if !poly[i] && polygon_blocks(v, res, col, row) {
                        poly[i] = true;
                    }
                }
            }
        }
        let cell_blocked = |col: usize, row: usize| tag_at(col / k, row / k).is_some();
        let mut changed_box: Option<[usize; 4]> = None;
        let mut merge = |c: esdf::FieldChange, out: &mut CheckerUpdate| {
            out.field_rows_recomputed += c.rows_recomputed;
            out.field_cells_changed += c.cells_changed;
            if let Some(b) = c.changed_box {
                changed_box = Some(match changed_box {
                    None => b,
                    Some(a) => [
                        a[0].min(b[0]),
                        a[1].min(b[1]),
                        a[2].max(b[2]),
                        a[3].max(b[3]),
                    ],
                });
            }
        };
        let c = self.field.update(fc0, fr0, fc1, fr1, |col, row| {
            cell_blocked(col, row) || poly[(row - fr0) * fw + col - fc0]
        });
        merge(c, &mut out);
        let fresh_reject = match std::mem::replace(&mut self.reject_field, RejectField::None) {
            RejectField::Same => RejectField::Same,
            _ if blocked_after == 0 => RejectField::None,
            RejectField::Own(mut f) => {
                // Only the inscribed-disk reject reads this field, not the distance bounds:
                // its changes count in the stats, not in `changed_bounds_m`.
                let c = f.update(fc0, fr0, fc1, fr1, cell_blocked);
                out.field_rows_recomputed += c.rows_recomputed;
                out.field_cells_changed += c.cells_changed;
                RejectField::Own(f)
            }
            RejectField::None => {
                // The first blocked cells of a polygon world: build the cells-only field.
                let (w, h) = (self.field.width, self.field.height);
                let mut mask = vec![false; w * h];
                for row in 0..h {
                    for col in 0..w {
                        mask[row * w + col] = cell_blocked(col, row);
                    }
                }
                out.field_rows_recomputed += h;
                RejectField::Own(DistanceField::new(w, h, res, &mask))
            }
        };
        self.reject_field = fresh_reject;
        self.blocked_grid_cells = blocked_after;
        out.changed_bounds_m = changed_box.map(|b| {
            // One field cell wider on each side: covers every point whose (clamped) lookup
            // cell changed, whatever the rounding of the cell index.
            let o = self.origin;
            [
                o[0] + (b[0] as f64 - 1.0) * res,
                o[1] + (b[1] as f64 - 1.0) * res,
                o[0] + (b[2] as f64 + 1.0) * res,
                o[1] + (b[3] as f64 + 1.0) * res,
            ]
        });

        // Exact shapes.
        let rows = ur0.saturating_sub(1)..(ur1 + 1).min(gh);
        let stacks = grid_stacks(gw, gh, &tag_at, rows, uc0..uc1);
        let gres = info.resolution_m;
        let added: Vec<_> = stacks
            .into_iter()
            .map(|(run, tag)| Obstacles::cell_run(run, gres, tag))
            .collect();
        out.parts_added = added.len();
        out.parts_removed = self.obstacles.replace_grid_parts(
            |c| c[3] >= ur0 && c[1] <= ur1 && c[0] <= uc1 && c[2] >= uc0,
            added,
        );
        // The loaded map the independent checker reads: the region's cells and rows.
        let cells: Vec<Cell> = (region.row0..region.row_end())
            .flat_map(|r| (region.col0..region.col_end()).map(move |c| (c, r)))
            .map(|(c, r)| grid.cell(c, r).unwrap_or(Cell::Free))
            .collect();
        // The world's grid was checked above to have this shape, so the region fits.
        self.world
            .set_cells(region, &cells)
            .map_err(|e| CollisionError::Update {
                reason: e.to_string(),
            })?;
        if let (Some(runs), Some(g)) = (self.runs.as_mut(), self.world.grid()) {
            runs.update_rows(g, region.row0..region.row_end());
        }
        Ok(out)
    }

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

    /// A snapshot of the counters.
    pub fn stats(&self) -> CollisionStats {
        CollisionStats {
            pose_checks: self.pose_checks.load(Ordering::Relaxed),
            exact_pose_checks: self.exact_pose_checks.load(Ordering::Relaxed),
            motion_checks: self.motion_checks.load(Ordering::Relaxed),
            motion_steps: self.motion_steps.load(Ordering::Relaxed),
            exact_motion_steps: self.exact_motion_steps.load(Ordering::Relaxed),
        }
    }

    /// Sets all counters to zero.
    pub fn reset_stats(&self) {
        for c in [
            &self.pose_checks,
            &self.exact_pose_checks,
            &self.motion_checks,
            &self.motion_steps,
            &self.exact_motion_steps,
        ] {
            c.store(0, Ordering::Relaxed);
        }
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

    /// Local-frame lower bound on the distance to obstacles and the bounds.
    #[inline]
    fn lb(&self, p: [f64; 2]) -> f64 {
        let bd = p[0]
            .min(p[1])
            .min(self.size[0] - p[0])
            .min(self.size[1] - p[1]);
        if bd <= 0.0 {
            return bd;
        }
        self.field.lower_bound_m(p).min(bd)
    }

    /// Exact distance from the footprint at a local pose to the world's boundary (negative
    /// when it sticks out).
    #[inline]
    fn boundary_clearance(&self, x: f64, y: f64, c: f64, s: f64) -> f64 {
        let gap = |p: [f64; 2]| {
            p[0].min(p[1])
                .min(self.size[0] - p[0])
                .min(self.size[1] - p[1])
        };
        match self.fp.circle_r {
            Some(r) => gap([x, y]) - r,
            None => self
                .fp
                .vertices
                .iter()
                .map(|&q| gap(tf(x, y, c, s, q)))
                .fold(f64::INFINITY, f64::min),
        }
    }

    fn local(&self, pose: &Pose2) -> (f64, f64, f64) {
        (pose.x - self.origin[0], pose.y - self.origin[1], pose.theta)
    }

    fn global(&self, x: f64, y: f64, theta: f64) -> Pose2 {
        Pose2::new(x + self.origin[0], y + self.origin[1], theta).normalized()
    }

    /// True when the footprint at `pose` touches no obstacle and stays inside the bounds.
    /// Exact (agrees with [`CollisionChecker::is_pose_free_exact`]); a non-finite pose is not
    /// free.
    pub fn is_pose_free(&self, pose: &Pose2) -> bool {
        self.pose_checks.fetch_add(1, Ordering::Relaxed);
        if !pose.is_finite() {
            return false;
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        let cc = tf(x, y, c, s, self.fp.circ.c);
        if self.lb(cc) > self.fp.circ.r {
            return true;
        }
        if let Some(ins) = self.fp.inscribed {
            let field = match &self.reject_field {
                RejectField::Same => Some(&self.field),
                RejectField::Own(f) => Some(f),
                RejectField::None => None,
            };
            if let Some(f) = field
                && f.upper_bound_to_center_m(tf(x, y, c, s, ins.c)) < ins.r
            {
                return false;
            }
        }
        if self
            .fp
            .cover
            .iter()
            .all(|d| self.lb(tf(x, y, c, s, d.c)) > d.r)
        {
            return true;
        }
        self.exact_pose_checks.fetch_add(1, Ordering::Relaxed);
        self.exact_free(x, y, th, c, s)
    }

    fn exact_free(&self, x: f64, y: f64, th: f64, c: f64, s: f64) -> bool {
        self.boundary_clearance(x, y, c, s) >= 0.0
            && !self.obstacles.any_hit(&self.fp.shape, x, y, th)
    }

    /// The same answer as [`CollisionChecker::is_pose_free`] from the plain exact queries
    /// (bounds test and parry intersection tests against every nearby part), without the
    /// distance-field shortcuts. For cross-checks and debugging.
    pub fn is_pose_free_exact(&self, pose: &Pose2) -> bool {
        if !pose.is_finite() {
            return false;
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        self.exact_free(x, y, th, c, s)
    }

    /// Which cause, which polygon, how deep: the pose-level verdict for error messages.
    pub fn check_pose(&self, pose: &Pose2) -> PoseVerdict {
        self.pose_checks.fetch_add(1, Ordering::Relaxed);
        self.exact_pose_checks.fetch_add(1, Ordering::Relaxed);
        if !pose.is_finite() {
            return PoseVerdict::Collision {
                cause: HitCause::OutOfMap,
                polygon_index: None,
                depth_m: None,
            };
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        let bd = self.boundary_clearance(x, y, c, s);
        if bd < 0.0 {
            return PoseVerdict::Collision {
                cause: HitCause::OutOfMap,
                polygon_index: None,
                depth_m: Some(-bd),
            };
        }
        match self.obstacles.first_hit(&self.fp.shape, x, y, th) {
            None => PoseVerdict::Free,
            Some(tag) => PoseVerdict::Collision {
                cause: cause_of(tag),
                polygon_index: match tag {
                    PartTag::Polygon(i) => Some(i),
                    _ => None,
                },
                depth_m: self.obstacles.depth(&self.fp.shape, x, y, th, tag),
            },
        }
    }

    /// Signed clearance of the footprint at `pose`, metres: the exact distance to the nearest
    /// obstacle or to the world's boundary when free; minus the penetration depth when
    /// colliding (minus how far it sticks out of the bounds when it does). `-inf` for a
    /// non-finite pose.
    pub fn clearance_m(&self, pose: &Pose2) -> f64 {
        if !pose.is_finite() {
            return f64::NEG_INFINITY;
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        let bd = self.boundary_clearance(x, y, c, s);
        if bd < 0.0 {
            return bd;
        }
        if let Some(tag) = self.obstacles.first_hit(&self.fp.shape, x, y, th) {
            let depth = [PartTag::Occupied, PartTag::Unknown, tag]
                .iter()
                .filter_map(|&t| self.obstacles.depth(&self.fp.shape, x, y, th, t))
                .fold(0.0, f64::max);
            return -depth;
        }
        let mut radius = self.field.h_m.max(1e-3);
        loop {
            let q = self.obstacles.near(&self.fp.shape, x, y, th, radius);
            if q.distance_m < radius || radius >= bd {
                return q.distance_m.min(bd);
            }
            radius *= 4.0;
        }
    }

    /// Sound swept check of `primitive` from `start`; see the module docs. A non-finite input,
    /// or a curvature so large that point speeds overflow, is a hit at 0 with cause
    /// [`HitCause::OutOfMap`]. Arcs and rotations longer than a full turn are checked over
    /// one full turn (the poses repeat).
    pub fn check_motion(&self, start: &Pose2, primitive: &Primitive) -> MotionVerdict {
        self.motion_checks.fetch_add(1, Ordering::Relaxed);
        if !start.is_finite() || !primitive.is_finite() {
            return MotionVerdict::Hit {
                at: 0.0,
                pose: *start,
                cause: HitCause::OutOfMap,
            };
        }
        let extent = primitive.signed_extent();
        let sign = if extent < 0.0 { -1.0 } else { 1.0 };
        // Poses repeat after a full turn.
        let period = match *primitive {
            Primitive::Straight { .. } => f64::INFINITY,
            Primitive::Arc {
                curvature_per_m, ..
            } => TAU / curvature_per_m.abs(),
            Primitive::Rotate { .. } => TAU,
        };
        let total = extent.abs().min(period);
        let (x0, y0, th0) = self.local(start);
        let local_start = Pose2::new(x0, y0, th0);
        let v_max = self.fp.max_speed(primitive);
        if !(v_max.is_finite() && total.is_finite()) {
            // Point speeds overflow (an absurd curvature): not a motion that can be checked.
            return MotionVerdict::Hit {
                at: 0.0,
                pose: *start,
                cause: HitCause::OutOfMap,
            };
        }
        let mut disk_speeds = [0.0; MAX_COVER];
        for (v, d) in disk_speeds.iter_mut().zip(&self.fp.cover) {
            *v = primitive.point_speed(d.c);
        }
        let circ_speed = primitive.point_speed(self.fp.circ.c);
        let tol = self.options.tolerance_m;
        let switch_m = 0.25 * self.field.h_m;
        let search_m = 3.0 * self.field.h_m;
        let step_of = |gap: f64, speed: f64| {
            if speed > 0.0 {
                gap / speed
            } else if gap > 0.0 {
                f64::INFINITY
            } else {
                0.0
            }
        };
        let eval = PoseEval::new(primitive, local_start);
        let mut u = 0.0;
        let mut min_clear = f64::INFINITY;
        let mut steps = 0u64;
        let mut exact_steps = 0u64;
        let verdict = loop {
            steps += 1;
            let (p, s, c) = eval.at(sign * u);
            if !p.is_finite() {
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: *start,
                    cause: HitCause::OutOfMap,
                };
            }
            // Distance-field certificates (the circumscribed disk, or all disks of the cover)
            // that the footprint keeps the tolerance over the step.
            let circ_gap = self.lb(tf(p.x, p.y, c, s, self.fp.circ.c)) - self.fp.circ.r - tol;
            if circ_gap > 0.0 {
                let circ_step = step_of(circ_gap, circ_speed);
                if u + circ_step >= total {
                    min_clear = min_clear.min(circ_gap + tol);
                    break MotionVerdict::Free {
                        min_clearance_m: min_clear,
                    };
                }
            }
            let mut cover_gap = f64::INFINITY;
            let mut cover_step = f64::INFINITY;
            for (d, &v) in self.fp.cover.iter().zip(&disk_speeds) {
                let gap = self.lb(tf(p.x, p.y, c, s, d.c)) - d.r - tol;
                cover_gap = cover_gap.min(gap);
                cover_step = cover_step.min(step_of(gap, v));
            }
            let field_step = step_of(circ_gap, circ_speed).max(cover_step);
            let field_gap = circ_gap.max(cover_gap);
            if field_gap > 0.0 && (field_step * v_max >= switch_m || u + field_step >= total) {
                min_clear = min_clear.min(field_gap + tol);
                if u + field_step >= total {
                    break MotionVerdict::Free {
                        min_clearance_m: min_clear,
                    };
                }
                u += field_step;
                continue;
            }
            exact_steps += 1;
            let bd = self.boundary_clearance(p.x, p.y, c, s);
            if bd < 0.0 {
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: self.global(p.x, p.y, p.theta),
                    cause: HitCause::OutOfMap,
                };
            }
            let q = self
                .obstacles
                .near(&self.fp.shape, p.x, p.y, p.theta, search_m);
            if let Some(tag) = q.hit {
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: self.global(p.x, p.y, p.theta),
                    cause: cause_of(tag),
                };
            }
            let d = q.distance_m.min(bd);
            if d < tol {
                // Closer than the tolerance: a hit (the motion never overlaps what it passes).
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: self.global(p.x, p.y, p.theta),
                    cause: if bd <= q.distance_m {
                        HitCause::OutOfMap
                    } else {
                        q.nearest.map_or(HitCause::Obstacle, cause_of)
                    },
                };
            }
            min_clear = min_clear.min(d);
            if u >= total {
                break MotionVerdict::Free {
                    min_clearance_m: min_clear,
                };
            }
            // Over `keep / V` the footprint keeps the tolerance; a step of at least
            // `tol / V` (clearance `d - tol >= 0` kept) ends the loop, and the end pose itself
            // is evaluated unless the tolerance is kept up to it.
            let keep = d - tol;
            if keep > 0.0 && u + step_of(keep, v_max) >= total {
                break MotionVerdict::Free {
                    min_clearance_m: min_clear,
                };
            }
            u = (u + step_of(keep.max(tol), v_max)).min(total);
        };
        self.motion_steps.fetch_add(steps, Ordering::Relaxed);
        self.exact_motion_steps
            .fetch_add(exact_steps, Ordering::Relaxed);
        verdict
    }
}

/// Closed-form poses along one primitive, with the heading's sine and cosine (one `sin_cos`
/// per pose: arcs are evaluated about their instantaneous centre of rotation).
struct PoseEval {
    start: Pose2,
    prim: Primitive,
    /// `(centre_x, centre_y, 1/kappa)` for arcs with |kappa| >= 1e-3 (the centre formula
    /// then loses at most ~1e-13 m).
    icr: Option<(f64, f64, f64)>,
    sc0: (f64, f64),
}

impl PoseEval {
    fn new(prim: &Primitive, start: Pose2) -> Self {
        let sc0 = start.theta.sin_cos();
        let icr = match *prim {
            Primitive::Arc {
                curvature_per_m, ..
            } if curvature_per_m.abs() >= 1e-3 => {
                let r = 1.0 / curvature_per_m;
                Some((start.x - r * sc0.0, start.y + r * sc0.1, r))
            }
            _ => None,
        };
        PoseEval {
            start,
            prim: *prim,
            icr,
            sc0,
        }
    }

    #[inline]
    fn at(&self, at: f64) -> (Pose2, f64, f64) {
        match (self.prim, self.icr) {
            (Primitive::Straight { .. }, _) => (
                Pose2::new(
                    self.start.x + at * self.sc0.1,
                    self.start.y + at * self.sc0.0,
                    self.start.theta,
                ),
                self.sc0.0,
                self.sc0.1,
            ),
            (Primitive::Arc { .. }, Some((cx, cy, r))) => {
                let theta = self.start.theta + at / r;
                let (s, c) = theta.sin_cos();
                (Pose2::new(cx + r * s, cy - r * c, theta), s, c)
            }
            _ => {
                let p = self.prim.pose_at(&self.start, at);
                let (s, c) = p.theta.sin_cos();
                (p, s, c)
            }
        }
    }
}

fn cause_of(tag: PartTag) -> HitCause {
    match tag {
        PartTag::Occupied | PartTag::Polygon(_) => HitCause::Obstacle,
        PartTag::Unknown => HitCause::Unknown,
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

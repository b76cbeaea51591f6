//! The planning facade: a robot, a world and a configuration in; a drivable path, or the
//! exact reason there is none, out.
//!
//! Entry points: [`Planner`], [`PlannerConfig`], [`Plan`], [`PlanError`], [`Budget`]; the
//! pipeline search -> velocity profile -> independent check is [`Planner::solve`]
//! ([`PlanningProblem`](crate::problem::PlanningProblem) in, [`Outcome`] with its [`PlanStatus`] out; see [`solve`]).
//! [`Planner::plan`] is the search alone.
//!
//! A [`Planner`] is built once per robot and world (it builds the collision checker and its
//! distance field) and answers many queries; the obstacle-aware heuristic table is cached per
//! goal cell, so replanning to the same goal on the same map reuses it. The search is
//! [`crate::search::astar`] over [`crate::lattice`]; see there for primitives and costs.
//!
//! # Map updates
//! [`Planner::update_cells`] (and [`Planner::fill_cells`]) overwrite a rectangle of grid cells
//! ([`CellRegion`]) and bring the planner to the state [`Planner::new`] would build on the
//! updated world, without rebuilding it: the collision checker re-runs its distance transform
//! only on the affected columns and rows and recomputes only the obstacle shapes near the
//! region ([`CollisionChecker::update_cells`] explains why the result is bit-equal to a
//! rebuild), and a cached heuristic table is kept only when the update provably leaves it
//! unchanged ([`ObstacleHeuristic::is_unchanged_by`]); the others are dropped and rebuilt on
//! the next query to their goal. Plans after an update are therefore identical to plans of a
//! fresh planner on the updated world.
//!
//! Threading: [`Planner::plan`] takes `&self` and may run on many threads at once; an update
//! takes `&mut self`, so the borrow checker guarantees that no query runs during an update
//! (share a planner that is updated as `Arc<RwLock<Planner>>`: queries take the read lock,
//! updates the write lock). A query never sees a half-updated map.
//!
//! ```
//! use kinoplan::map::{Cell, CellRegion, OccupancyGrid, World};
//! use kinoplan::planner::{Planner, PlannerConfig};
//! use kinoplan::problem::Budget;
//! use kinoplan::robot::load_robot;
//! use kinoplan::problem::GoalTolerance;
//! use kinoplan::Pose2;
//!
//! let robot_file = concat!(env!("CARGO_MANIFEST_DIR"), "/maps/robots/warehouse-amr.toml");
//! let robot = load_robot(std::path::Path::new(robot_file)).unwrap();
//! // A 6 m x 5 m empty room at 5 cm.
//! let grid = OccupancyGrid::new(120, 100, 0.05, [0.0, 0.0], Cell::Free).unwrap();
//! let mut planner = Planner::new(robot, World::from_grid(grid), PlannerConfig::default()).unwrap();
//! let (start, goal) = (Pose2::new(0.8, 2.5, 0.0), Pose2::new(5.2, 2.5, 0.0));
//! let first = planner.plan(start, goal, GoalTolerance::default(), &Budget::default()).unwrap();
//! // A 0.5 m x 2 m box appears across the straight line, 1.5 m from either wall.
//! let stats = planner.fill_cells(CellRegion::new(55, 30, 10, 40), Cell::Occupied).unwrap();
//! assert_eq!(stats.cells_changed, 400);
//! assert!(first.motions.iter().any(|(p, m)| !planner.checker().check_motion(p, m).is_free()));
//! let second = planner.plan(start, goal, GoalTolerance::default(), &Budget::default()).unwrap();
//! assert!(second.motions.iter().all(|(p, m)| planner.checker().check_motion(p, m).is_free()));
//! ```

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::collision::{
    CheckerUpdate, CollisionChecker, CollisionOptions, HitCause, MotionValidator, PoseVerdict,
    WorldValidator,
};
use crate::failure::Label;
use crate::geom::Pose2;
use crate::lattice::{
    CostModel, Heuristic, HeuristicMode, LatticeProblem, LatticeRoles, LatticeSpec,
    ObstacleHeuristic,
};
use crate::map::{Cell, CellRegion, World};
use crate::motion::Primitive;
use crate::path::Path;
use crate::robot::{Platform, Robot};
use crate::search::{SearchOptions, SearchStatus, astar};

mod config;
mod error;
mod search;
pub mod solve;

pub use config::{MAX_BUDGET_MS, PlannerConfig};
pub use error::{BudgetLimit, ObstacleRef, PlanError, PoseProblem};

use crate::problem::{Budget, GoalTolerance};
pub use solve::{Failure, Metrics, Outcome, PlanStatus, StageTimings};

/// Estimated memory of one heuristic-table cell while it is built (two `f64` clearance
/// bounds, two `f32` distances, masks and the Dijkstra queue), bytes.
pub const TABLE_BYTES_PER_CELL: u64 = 32;

/// At most this many heuristic tables (one per goal cell) are cached per planner.
pub const MAX_CACHED_TABLES: usize = 16;

/// At most this many heuristic-table cells, summed over the cached tables, are kept per
/// planner (about 10 bytes each).
pub const MAX_CACHED_TABLE_CELLS: usize = 64_000_000;

/// How often the search looks at the clock and the cancellation flag, in expansions. One
/// expansion generates and checks a few dozen swept motions and at most one analytic shot
/// (tens of microseconds on a 2 GHz core), so a time budget is overshot by well under a
/// millisecond of search; see [`PlannerConfig::time_budget_ms`] for what else counts.
pub const POLL_EVERY_EXPANSIONS: usize = 16;

/// Counters and timings of one query.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, schemars::JsonSchema)]
pub struct PlanStats {
    /// Lattice states expanded.
    pub expansions: usize,
    /// Successor edges generated.
    pub generated: usize,
    /// Swept motion checks asked by the search.
    pub motion_checks: usize,
    /// Analytic shots attempted.
    pub analytic_shots: usize,
    /// Cells of the 2D heuristic table.
    pub heuristic_cells: usize,
    /// Whether the heuristic table came from the cache.
    pub heuristic_cached: bool,
    /// Building the heuristic table, ms.
    pub heuristic_ms: f64,
    /// The search, ms.
    pub search_ms: f64,
}

/// A plan: the path as motions and as samples, with its metrics and stats.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Start pose.
    pub start: Pose2,
    /// Goal pose.
    pub goal: Pose2,
    /// The motions, each with its start pose.
    pub motions: Vec<(Pose2, Primitive)>,
    /// The sampled path (DESIGN §6).
    pub path: Path,
    /// Total cost under the configured cost model.
    pub cost: f64,
    /// Counters and timings.
    pub stats: PlanStats,
    /// Lattice cell used, metres.
    pub lattice_cell_m: f64,
}

/// A planner for one robot in one world.
pub struct Planner {
    robot: Robot,
    world: World,
    config: PlannerConfig,
    checker: CollisionChecker,
    heuristics: Mutex<HashMap<(i64, i64, u64), Arc<ObstacleHeuristic>>>,
    validator: Option<Arc<dyn MotionValidator + Send + Sync>>,
    max_table_cells: usize,
    heuristic: Option<(Arc<dyn Heuristic + Send + Sync>, HeuristicMode)>,
}

/// What [`Planner::update_cells`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MapUpdate {
    /// Grid cells whose state changed.
    pub cells_changed: usize,
    /// The collision checker's work (zero when no cell changed).
    pub checker: CheckerUpdate,
    /// Cached heuristic tables kept because the update provably leaves them unchanged.
    pub heuristics_kept: usize,
    /// Cached heuristic tables dropped (rebuilt on the next query to their goal).
    pub heuristics_dropped: usize,
}

impl Planner {
    /// Builds the collision checker (distance field and exact shapes) once.
    pub fn new(robot: Robot, world: World, config: PlannerConfig) -> Result<Self, PlanError> {
        config.validate()?;
        let checker = CollisionChecker::new(&world, &robot.footprint, CollisionOptions::default())
            .map_err(|e| PlanError::InvalidWorld(e.to_string()))?;
        Ok(Self {
            robot,
            world,
            config,
            checker,
            heuristics: Mutex::new(HashMap::new()),
            validator: None,
            max_table_cells: crate::map::MAX_MAP_CELLS,
            heuristic: None,
        })
    }

    /// Plugs the caller's cost-to-go estimate into the search, combined with the built-in
    /// heuristic as `mode` says (see [`HeuristicMode`]; the configured `heuristic_weight`
    /// still multiplies it). An inadmissible estimate may cost optimality, never soundness:
    /// every motion of a returned path passes the swept collision check.
    pub fn with_heuristic(
        mut self,
        heuristic: Arc<dyn Heuristic + Send + Sync>,
        mode: HeuristicMode,
    ) -> Self {
        self.heuristic = Some((heuristic, mode));
        self
    }

    /// Overwrites the grid cells of `region` with `cells` (row-major, `region.width` per row,
    /// bottom row first) and updates the collision checker and the heuristic cache locally;
    /// afterwards the planner answers exactly as one built by [`Planner::new`] on the updated
    /// world (see the module docs). Errors ([`PlanError::InvalidWorld`]), changing nothing,
    /// when the world has no grid, the region is empty or leaves the grid, or `cells` has the
    /// wrong length.
    pub fn update_cells(
        &mut self,
        region: CellRegion,
        cells: &[Cell],
    ) -> Result<MapUpdate, PlanError> {
        let cells_changed = self
            .world
            .set_cells(region, cells)
            .map_err(|e| PlanError::InvalidWorld(e.to_string()))?;
        let mut out = MapUpdate {
            cells_changed,
            ..MapUpdate::default()
        };
        if cells_changed == 0 {
            let n = self.heuristics.get_mut().map_or(0, |m| m.len());
            out.heuristics_kept = n;
            return Ok(out);
        }
        out.checker = self
            .checker
            .update_cells(&self.world, region)
            .map_err(|e| PlanError::InvalidWorld(e.to_string()))?;
        let bounds = self.world.bounds_m();
        let checker = &self.checker;
        let cache = match self.heuristics.get_mut() {
            Ok(m) => m,
            Err(poisoned) => poisoned.into_inner(),
        };
        let before = cache.len();
        match out.checker.changed_bounds_m {
            None => {}
            Some(r) => cache.retain(|_, table| {
                table.is_unchanged_by(
                    bounds,
                    |p| p[0] >= r[0] && p[0] <= r[2] && p[1] >= r[1] && p[1] <= r[3],
                    |p| {
                        (
                            checker.obstacle_distance_lower_bound_m(p),
                            checker.obstacle_distance_upper_bound_m(p),
                        )
                    },
                )
            }),
        }
        out.heuristics_kept = cache.len();
        out.heuristics_dropped = before - cache.len();
        Ok(out)
    }

    /// Sets every cell of `region` to `cell`; see [`Planner::update_cells`].
    pub fn fill_cells(&mut self, region: CellRegion, cell: Cell) -> Result<MapUpdate, PlanError> {
        self.update_cells(region, &vec![cell; region.cell_count()])
    }

    /// Adds the caller's own validity check (for example over a navigation stack's costmap):
    /// a motion is taken only when both the world's swept collision check and `validator`
    /// call it free. To rely on the caller's check alone, build the planner on a world with
    /// bounds and no obstacles (`World::from_polygons(bounds, vec![])`). The validator must
    /// be sound for the whole continuous motion, as the built-in one is.
    pub fn with_validator(mut self, validator: Arc<dyn MotionValidator + Send + Sync>) -> Self {
        self.validator = Some(validator);
        self
    }

    /// Sets the largest heuristic table a query may build (default
    /// [`crate::map::MAX_MAP_CELLS`] cells, about [`TABLE_BYTES_PER_CELL`] bytes each). The
    /// table covers the world's bounds at [`Planner::heuristic_cell_m`]; a query that would
    /// need more fails with `invalid_input` before allocating, naming the size it would need.
    pub fn with_max_table_cells(mut self, max_cells: usize) -> Self {
        self.max_table_cells = max_cells;
        self
    }

    /// The cell of the obstacle-aware heuristic table, metres: the lattice cell clamped to
    /// [0.1, 0.5] m.
    pub fn heuristic_cell_m(&self) -> f64 {
        self.lattice_cell_m().clamp(0.1, 0.5)
    }

    /// The number of cells of the heuristic table over the world's bounds (a float: a world
    /// with huge bounds may exceed any integer type).
    pub fn heuristic_table_cells(&self) -> f64 {
        let b = self.world.bounds_m();
        let cell = self.heuristic_cell_m();
        ((b[2] - b[0]) / cell).ceil().max(1.0) * ((b[3] - b[1]) / cell).ceil().max(1.0)
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The settings.
    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }

    /// The collision checker (shared with the feasibility check).
    pub fn checker(&self) -> &CollisionChecker {
        &self.checker
    }

    /// The lattice cell size this planner uses, metres.
    pub fn lattice_cell_m(&self) -> f64 {
        let map_res = self.world.grid().map_or(0.0, |g| g.resolution_m());
        let auto = match &self.robot.platform {
            Platform::Car(c) => (c.min_turn_radius_m() / 8.0).clamp(0.1, 0.5),
            Platform::DiffDrive(_) => self.robot.footprint.inscribed_radius_m().clamp(0.05, 0.25),
        };
        self.config.lattice_cell_m.unwrap_or(auto).max(map_res)
    }

    fn sample_step_m(&self) -> f64 {
        self.config.sample_step_m.unwrap_or_else(|| {
            let half_cell = self.world.grid().map_or(0.05, |g| 0.5 * g.resolution_m());
            half_cell.min(0.05)
        })
    }

    fn cost_model(&self) -> CostModel {
        let rotation_m_per_rad = match &self.robot.platform {
            Platform::DiffDrive(d) => {
                self.config.rotation_penalty * d.max_speed_mps() / d.max_yaw_rate_radps()
            }
            Platform::Car(_) => 0.0,
        };
        CostModel {
            reverse_factor: self.config.reverse_penalty,
            turn_factor: self.config.turn_penalty,
            gear_change_m: self.config.gear_change_penalty_m,
            rotation_m_per_rad,
        }
    }

    /// Where the footprint at `pose` meets an obstacle, for messages: the occupied cell
    /// deepest inside it and that cell's centre, or the centre of polygon obstacle
    /// `polygon`'s bounds.
    fn obstacle_spot(
        &self,
        pose: &Pose2,
        polygon: Option<usize>,
    ) -> (Option<[usize; 2]>, Option<[f64; 2]>) {
        if let Some(i) = polygon {
            let at = self.world.polygons().get(i).map(|p| {
                let v = p.vertices_m();
                let fold = |k: usize, f: fn(f64, f64) -> f64, init: f64| {
                    v.iter().map(|q| q[k]).fold(init, f)
                };
                [
                    0.5 * (fold(0, f64::min, f64::INFINITY) + fold(0, f64::max, f64::NEG_INFINITY)),
                    0.5 * (fold(1, f64::min, f64::INFINITY) + fold(1, f64::max, f64::NEG_INFINITY)),
                ]
            });
            return (None, at);
        }
        let Some(grid) = self.world.grid() else {
            return (None, None);
        };
        let r = self.robot.footprint.max_radius_m();
        let (sin, cos) = pose.theta.sin_cos();
        let depth = |p: [f64; 2]| {
            let (dx, dy) = (p[0] - pose.x, p[1] - pose.y);
            self.robot
                .footprint
                .depth_m([cos * dx + sin * dy, -sin * dx + cos * dy])
        };
        let rect = [pose.x - r, pose.y - r, pose.x + r, pose.y + r];
        match grid.deepest_occupied_cell(rect, depth) {
            Some([c, row]) => (
                Some([c, row]),
                Some(grid.cell_center_m(c as i64, row as i64)),
            ),
            None => (None, None),
        }
    }

    /// Why `pose` cannot start or end a plan, if it cannot.
    pub fn pose_problem(&self, pose: &Pose2) -> Option<PoseProblem> {
        if !pose.is_finite() {
            return Some(PoseProblem::NotFinite);
        }
        match self.checker.check_pose(pose) {
            PoseVerdict::Free => {
                let tolerance_m = self.checker.options().tolerance_m;
                let clearance_m = self.checker.clearance_m(pose);
                (clearance_m < tolerance_m).then_some(PoseProblem::TooClose {
                    clearance_m,
                    tolerance_m,
                })
            }
            PoseVerdict::Collision {
                cause,
                polygon_index,
                depth_m,
            } => Some(match cause {
                HitCause::OutOfMap => PoseProblem::OutOfMap { depth_m },
                HitCause::Unknown => PoseProblem::UnknownSpace,
                HitCause::Obstacle => {
                    let (cell, at_m) = self.obstacle_spot(pose, polygon_index);
                    PoseProblem::InCollision {
                        obstacle: polygon_index.map_or(ObstacleRef::MapCells, ObstacleRef::Polygon),
                        depth_m,
                        cell,
                        at_m,
                    }
                }
            }),
        }
    }
}

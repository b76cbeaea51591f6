//! The planning facade: a robot, a world and a configuration in; a drivable path, or the
//! exact reason there is none, out.
//!
//! Entry points: [`Planner`], [`PlannerConfig`], [`Plan`], [`PlanError`], [`Budget`]; the
//! pipeline search -> velocity profile -> independent check is [`Planner::solve`]
//! ([`PlanningProblem`] in, [`Outcome`] with its [`PlanStatus`] out; see [`solve`]).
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
//! use kinoplan::planner::{Budget, Planner, PlannerConfig};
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
    CostModel, Heuristic, HeuristicMode, LatticeProblem, LatticeSpec, ObstacleHeuristic,
};
use crate::map::{Cell, CellRegion, World};
use crate::motion::Primitive;
use crate::path::Path;
use crate::robot::{Platform, Robot};
use crate::search::{SearchOptions, SearchStatus, astar};

pub mod solve;

/// Re-exported from [`crate::problem`], their home.
pub use crate::problem::{Budget, GoalTolerance, PlanningProblem};
pub use solve::{Failure, Metrics, Outcome, PlanStatus, StageTimings};

/// Planner settings. Every field has a documented default; a scenario's `[planner]` table
/// overrides them by name (unknown names are errors).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerConfig {
    /// Cell size of the search lattice, metres; `None` = automatic: for a car
    /// `clamp(R_min / 8, 0.1, 0.5)`, for a differential drive `clamp(inscribed radius, 0.05,
    /// 0.25)`, never finer than the map.
    pub lattice_cell_m: Option<f64>,
    /// Heading bins of the car lattice. Default 72 (5 degrees).
    pub heading_bins: u32,
    /// Multiplier on reverse length (>= 1). Default 1.5.
    pub reverse_penalty: f64,
    /// Multiplier on arc length (>= 1). Default 1.05.
    pub turn_penalty: f64,
    /// Cost of each gear change, metres. Default 2.0.
    pub gear_change_penalty_m: f64,
    /// Weight of the time cost of in-place rotations (>= 0). A rotation of `a` radians costs
    /// `weight * a / max_yaw_rate * max_speed` metres. Default 1.0.
    pub rotation_penalty: f64,
    /// Weight on the heuristic, >= 1: weighted A*. The heuristic is the max of admissible
    /// bounds and of an estimate that sees passages too narrow for the footprint (see
    /// [`ObstacleHeuristic::estimate_m`]); the weight trades path cost for expansions. Measured
    /// on a 45 m Willow Garage route of the Burger: 1.05 -> 103k expansions, 1.1 -> 11k
    /// (path 0.2 % longer), 1.2 -> 4k (3 % longer). Default 1.1.
    pub heuristic_weight: f64,
    /// Maximum number of gear changes; `None` = unlimited.
    pub max_gear_changes: Option<u32>,
    /// Expansion budget. Default 200,000.
    pub max_expansions: usize,
    /// Wall-time budget of one [`Planner::plan`] call, milliseconds. Default 10,000.
    ///
    /// It counts from the call's entry and covers the heuristic table, the search and, for a
    /// forward-only robot that found no path, the probe that asks whether reverse would help.
    /// The search polls the clock every [`POLL_EVERY_EXPANSIONS`] expansions, so it stops
    /// within one such batch after the deadline (`cargo bench --bench time_budget` measures
    /// how late calls return; README, "Time budget").
    /// The heuristic table build polls the same deadline every
    /// [`crate::lattice::STOP_POLL_CELLS`] cells; a build cut short is not cached.
    /// Building the [`Planner`] (the collision checker's
    /// distance field) and, in the CLI, the profile and re-check afterwards are not counted.
    pub time_budget_ms: f64,
    /// Try analytic expansions (a Dubins / Reeds-Shepp or rotate-straight-rotate shot to the
    /// exact goal). Default true.
    pub analytic_expansion: bool,
    /// Return the first collision-free analytic shot instead of waiting until no open node
    /// could beat it. Default true (as hybrid A* does); false gives shorter paths in clutter
    /// at the price of more expansions.
    pub accept_first_solution: bool,
    /// Spacing of the output path samples, metres; `None` = half a map cell (at most 0.05).
    pub sample_step_m: Option<f64>,
    /// Seed recorded with the plan. The search itself uses no randomness.
    pub seed: u64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            lattice_cell_m: None,
            heading_bins: 72,
            reverse_penalty: 1.5,
            turn_penalty: 1.05,
            gear_change_penalty_m: 2.0,
            rotation_penalty: 1.0,
            heuristic_weight: 1.1,
            max_gear_changes: None,
            max_expansions: 200_000,
            time_budget_ms: 10_000.0,
            analytic_expansion: true,
            accept_first_solution: true,
            sample_step_m: None,
            seed: 0,
        }
    }
}

impl PlannerConfig {
    /// Checks every setting; the error names the field and value.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |field: &'static str, value: String, reason: &'static str| {
            Err(PlanError::InvalidConfig {
                field,
                value,
                reason,
            })
        };
        if let Some(c) = self.lattice_cell_m
            && !(c.is_finite() && c > 0.0)
        {
            return bad(
                "lattice_cell_m",
                c.to_string(),
                "must be a positive number of metres",
            );
        }
        if !(4..=720).contains(&self.heading_bins) {
            return bad(
                "heading_bins",
                self.heading_bins.to_string(),
                "must be between 4 and 720",
            );
        }
        for (field, v) in [
            ("reverse_penalty", self.reverse_penalty),
            ("turn_penalty", self.turn_penalty),
            ("heuristic_weight", self.heuristic_weight),
        ] {
            if !(v.is_finite() && v >= 1.0) {
                return bad(field, v.to_string(), "must be a finite number >= 1");
            }
        }
        for (field, v) in [
            ("gear_change_penalty_m", self.gear_change_penalty_m),
            ("rotation_penalty", self.rotation_penalty),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, v.to_string(), "must be a finite number >= 0");
            }
        }
        if self.max_expansions == 0 {
            return bad("max_expansions", "0".into(), "must be at least 1");
        }
        if !(self.time_budget_ms.is_finite() && self.time_budget_ms > 0.0) {
            return bad(
                "time_budget_ms",
                self.time_budget_ms.to_string(),
                "must be a positive number of milliseconds",
            );
        }
        if let Some(s) = self.sample_step_m
            && !(s.is_finite() && s > 0.0)
        {
            return bad(
                "sample_step_m",
                s.to_string(),
                "must be a positive number of metres",
            );
        }
        Ok(())
    }

    /// Settings from a TOML table (a scenario's `[planner]`), over the defaults.
    pub fn from_toml_table(table: &toml::Table) -> Result<Self, String> {
        let parse = |t: &toml::Table| -> Result<PlannerConfig, String> {
            toml::Value::Table(t.clone())
                .try_into()
                .map_err(|e: toml::de::Error| e.message().trim().to_string())
        };
        let config = parse(table).map_err(|message| {
            // Name the key at fault: the first key that fails on its own.
            let culprit = table.iter().find(|(k, v)| {
                let mut one = toml::Table::new();
                one.insert((*k).clone(), (*v).clone());
                parse(&one).is_err()
            });
            match culprit {
                Some((k, v)) => format!("[planner] `{k}` = {v}: {message}"),
                None => format!("[planner]: {message}"),
            }
        })?;
        config.validate().map_err(|e| format!("[planner]: {e}"))?;
        Ok(config)
    }
}

/// Why a pose cannot start or end a plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "problem", rename_all = "snake_case")]
pub enum PoseProblem {
    /// A coordinate is NaN or infinite.
    NotFinite,
    /// The footprint sticks out of the map.
    OutOfMap {
        /// How far, metres, when known.
        depth_m: Option<f64>,
    },
    /// The footprint overlaps an obstacle.
    InCollision {
        /// Which obstacle: `"map"` (occupied cells) or `"obstacle N"` (a polygon, 0-based).
        obstacle: String,
        /// Penetration depth, metres, when known.
        depth_m: Option<f64>,
    },
    /// The footprint overlaps unknown space, which is not allowed.
    UnknownSpace,
    /// The footprint is free but closer to an obstacle or the map's edge than the collision
    /// checker's tolerance ([`crate::collision::CollisionOptions::tolerance_m`]): no motion
    /// can leave or reach it.
    TooClose {
        /// The footprint's clearance, metres.
        clearance_m: f64,
        /// The tolerance, metres.
        tolerance_m: f64,
    },
}

impl std::fmt::Display for PoseProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let depth = |d: &Option<f64>| d.map(|d| format!(" by {d:.3} m")).unwrap_or_default();
        match self {
            PoseProblem::NotFinite => f.write_str("is not a finite pose"),
            PoseProblem::OutOfMap { depth_m } => {
                write!(f, "puts the footprint outside the map{}", depth(depth_m))
            }
            PoseProblem::InCollision { obstacle, depth_m } => {
                write!(f, "puts the footprint into {obstacle}{}", depth(depth_m))
            }
            PoseProblem::UnknownSpace => {
                f.write_str("puts the footprint into unknown space (allow_unknown is off)")
            }
            PoseProblem::TooClose {
                clearance_m,
                tolerance_m,
            } => write!(
                f,
                "leaves the footprint only {clearance_m:.4} m from an obstacle or the map's edge, \
                 less than the collision tolerance {tolerance_m} m that every motion keeps"
            ),
        }
    }
}

/// The failures a navigation stack handles, one variant each.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A planner setting is out of range.
    #[error("planner setting `{field}` = {value}: {reason}")]
    InvalidConfig {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: String,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The world cannot be used (the collision checker could not be built).
    #[error("the world cannot be used for collision checking: {0}")]
    InvalidWorld(String),
    /// A bug: the planner produced something its own invariants reject.
    #[error("internal error (a bug, please report it): {0}")]
    Internal(String),
    /// The start pose is invalid.
    #[error("start pose ({:.3}, {:.3}, {:.4}) {problem}", pose.x, pose.y, pose.theta)]
    StartInvalid {
        /// The pose.
        pose: Pose2,
        /// What is wrong with it.
        problem: PoseProblem,
    },
    /// The goal pose is invalid.
    #[error("goal pose ({:.3}, {:.3}, {:.4}) {problem}", pose.x, pose.y, pose.theta)]
    GoalInvalid {
        /// The pose.
        pose: Pose2,
        /// What is wrong with it.
        problem: PoseProblem,
    },
    /// No obstacle-free corridor joins start and goal, even for a robot that could move in any
    /// direction: the goal is unreachable in any heading.
    #[error(
        "the goal is unreachable in any heading: no corridor wide enough for the footprint's inscribed disk joins start and goal"
    )]
    GoalUnreachable,
    /// The search expanded every reachable lattice state without reaching the goal.
    #[error("no path: all {} reachable lattice states were expanded without reaching the goal{}", .stats.expansions, reverse_hint(.reverse_would_help))]
    NoPath {
        /// Counters and timings of the search.
        stats: PlanStats,
        /// For a forward-only robot: whether a search that may reverse found a path.
        reverse_would_help: Option<bool>,
    },
    /// The expansion or time budget ran out.
    #[error("search budget exhausted: {budget} after {} expansions{}", .stats.expansions, reverse_hint(.reverse_would_help))]
    BudgetExhausted {
        /// Which budget: `"max_expansions = N"` or `"time_budget_ms = T"`.
        budget: String,
        /// Counters and timings of the search.
        stats: PlanStats,
        /// For a forward-only robot: whether a search that may reverse found a path.
        reverse_would_help: Option<bool>,
    },
    /// The caller cancelled the search.
    #[error("cancelled after {} expansions", .stats.expansions)]
    Cancelled {
        /// Counters and timings of the search.
        stats: PlanStats,
    },
}

fn reverse_hint(h: &Option<bool>) -> &'static str {
    match h {
        Some(true) => "; allowing reverse would have found a path",
        Some(false) => "; allowing reverse would not have helped",
        None => "",
    }
}

impl PlanError {
    /// The failure label of DESIGN §7.
    pub fn label(&self) -> Label {
        match self {
            PlanError::InvalidConfig { .. } => Label::InvalidInput,
            PlanError::InvalidWorld(_) => Label::PerceptionError,
            PlanError::Internal(_) => Label::EvaluationError,
            PlanError::StartInvalid { .. } | PlanError::GoalInvalid { .. } => Label::StateError,
            PlanError::GoalUnreachable
            | PlanError::NoPath { .. }
            | PlanError::BudgetExhausted { .. }
            | PlanError::Cancelled { .. } => Label::PlanningError,
        }
    }

    /// Counters and timings of the search, when one ran.
    pub fn stats(&self) -> Option<PlanStats> {
        match self {
            PlanError::NoPath { stats, .. }
            | PlanError::BudgetExhausted { stats, .. }
            | PlanError::Cancelled { stats } => Some(*stats),
            _ => None,
        }
    }

    /// A finer, stable kind: `start_in_collision`, `goal_out_of_map`, `no_path`, ...
    pub fn kind(&self) -> String {
        let pose_kind = |which: &str, p: &PoseProblem| {
            let what = match p {
                PoseProblem::NotFinite => "not_finite",
                PoseProblem::OutOfMap { .. } => "out_of_map",
                PoseProblem::InCollision { .. } => "in_collision",
                PoseProblem::UnknownSpace => "in_unknown_space",
                PoseProblem::TooClose { .. } => "too_close",
            };
            format!("{which}_{what}")
        };
        match self {
            PlanError::InvalidConfig { .. } => "invalid_config".into(),
            PlanError::InvalidWorld(_) => "invalid_world".into(),
            PlanError::Internal(_) => "internal".into(),
            PlanError::StartInvalid { problem, .. } => pose_kind("start", problem),
            PlanError::GoalInvalid { problem, .. } => pose_kind("goal", problem),
            PlanError::GoalUnreachable => "goal_unreachable".into(),
            PlanError::NoPath { .. } => "no_path".into(),
            PlanError::BudgetExhausted { .. } => "budget_exhausted".into(),
            PlanError::Cancelled { .. } => "cancelled".into(),
        }
    }
}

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
                HitCause::Obstacle => PoseProblem::InCollision {
                    obstacle: polygon_index.map_or_else(
                        || "occupied map cells".to_string(),
                        |i| format!("obstacle {i}"),
                    ),
                    depth_m,
                },
            }),
        }
    }

    /// The heuristic table for `goal`, from the cache or built (`None` when `stop` ended the
    /// build), and whether it came from the cache.
    fn heuristic_for(
        &self,
        goal: &Pose2,
        cell_m: f64,
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<(Arc<ObstacleHeuristic>, bool)> {
        let key = (
            (goal.x / cell_m).floor() as i64,
            (goal.y / cell_m).floor() as i64,
            cell_m.to_bits(),
        );
        if let Some(h) = self
            .heuristics
            .lock()
            .ok()
            .and_then(|m| m.get(&key).cloned())
        {
            return Some((h, true));
        }
        let bounds = self.world.bounds_m();
        let inscribed = self.robot.footprint.inscribed_radius_m();
        let checker = &self.checker;
        let table = Arc::new(ObstacleHeuristic::build_until(
            bounds,
            cell_m,
            [goal.x, goal.y],
            inscribed,
            |p| {
                (
                    checker.obstacle_distance_lower_bound_m(p),
                    checker.obstacle_distance_upper_bound_m(p),
                )
            },
            stop,
        )?);
        if let Ok(mut m) = self.heuristics.lock() {
            // Bounded: a planner asked for many distinct goals starts its cache afresh rather
            // than growing without limit (a table is a pure function of world and goal, so
            // this changes timings only, never a plan).
            let cached_cells: usize = m.values().map(|t| t.cell_count()).sum();
            if m.len() >= MAX_CACHED_TABLES
                || cached_cells.saturating_add(table.cell_count()) > MAX_CACHED_TABLE_CELLS
            {
                m.clear();
            }
            m.insert(key, table.clone());
        }
        Some((table, false))
    }

    /// Plans from `start` to `goal` within `tolerance` and `budget`: the search alone, with
    /// no velocity profile and no independent check ([`Planner::solve`] runs all three).
    pub fn plan(
        &self,
        start: Pose2,
        goal: Pose2,
        tolerance: GoalTolerance,
        budget: &Budget,
    ) -> Result<Plan, PlanError> {
        if !(tolerance.position_m.is_finite() && tolerance.position_m >= 0.0) {
            return Err(PlanError::InvalidConfig {
                field: "goal_tolerance.position_m",
                value: tolerance.position_m.to_string(),
                reason: "must be a finite number of metres >= 0",
            });
        }
        if !(tolerance.heading_rad.is_finite() && tolerance.heading_rad >= 0.0) {
            return Err(PlanError::InvalidConfig {
                field: "goal_tolerance.heading_rad",
                value: tolerance.heading_rad.to_string(),
                reason: "must be a finite number of radians >= 0",
            });
        }
        // One deadline for the whole query: heuristic table, search and the reverse probe.
        let own_deadline =
            Instant::now() + Duration::from_secs_f64(self.config.time_budget_ms / 1e3);
        let deadline = budget
            .deadline
            .map_or(own_deadline, |d| d.min(own_deadline));
        let start = start.normalized();
        let goal = goal.normalized();
        if let Some(problem) = self.pose_problem(&start) {
            return Err(PlanError::StartInvalid {
                pose: start,
                problem,
            });
        }
        if let Some(problem) = self.pose_problem(&goal) {
            return Err(PlanError::GoalInvalid {
                pose: goal,
                problem,
            });
        }
        let reverse = self.robot.platform.allows_reverse();
        let result = self.search(start, goal, tolerance, budget, deadline, reverse);
        match result {
            Err(PlanError::NoPath { stats, .. }) if !reverse => Err(PlanError::NoPath {
                stats,
                reverse_would_help: self
                    .reverse_would_help(start, goal, tolerance, budget, deadline),
            }),
            Err(PlanError::BudgetExhausted {
                budget: b, stats, ..
            }) if !reverse => Err(PlanError::BudgetExhausted {
                budget: b,
                stats,
                reverse_would_help: self
                    .reverse_would_help(start, goal, tolerance, budget, deadline),
            }),
            other => other,
        }
    }

    /// For a forward-only robot that found no path: whether a search that may reverse finds
    /// one within what is left of the same budget. `None` when that search ran out of budget
    /// (or was cancelled) too: unknown.
    fn reverse_would_help(
        &self,
        start: Pose2,
        goal: Pose2,
        tol: GoalTolerance,
        budget: &Budget,
        deadline: Instant,
    ) -> Option<bool> {
        match self.search(start, goal, tol, budget, deadline, true) {
            Ok(_) => Some(true),
            Err(PlanError::NoPath { .. } | PlanError::GoalUnreachable) => Some(false),
            Err(_) => None,
        }
    }

    fn search(
        &self,
        start: Pose2,
        goal: Pose2,
        tolerance: GoalTolerance,
        budget: &Budget,
        deadline: Instant,
        reverse: bool,
    ) -> Result<Plan, PlanError> {
        let cell_m = self.lattice_cell_m();
        let table_cells = self.heuristic_table_cells();
        if table_cells.is_nan() || table_cells > self.max_table_cells as f64 {
            let b = self.world.bounds_m();
            return Err(PlanError::InvalidConfig {
                field: "lattice_cell_m",
                value: format!(
                    "{} (the heuristic table over the world's {} m x {} m has {} cells and needs about {})",
                    self.heuristic_cell_m(),
                    b[2] - b[0],
                    b[3] - b[1],
                    crate::map::human_count(table_cells),
                    crate::map::human_bytes(table_cells * TABLE_BYTES_PER_CELL as f64)
                ),
                reason: "the table exceeds the planner's max_table_cells limit; use a coarser lattice_cell_m, smaller bounds or Planner::with_max_table_cells",
            });
        }
        let cancelled = AtomicBool::new(false);
        let stop = || {
            if budget
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::Relaxed))
            {
                cancelled.store(true, Ordering::Relaxed);
                return true;
            }
            Instant::now() >= deadline
        };
        let t0 = Instant::now();
        let heuristic = self.heuristic_for(&goal, self.heuristic_cell_m(), &stop);
        let heuristic_ms = t0.elapsed().as_secs_f64() * 1e3;
        // A stop by `stop`, during the table build or the search: cancelled, or out of time.
        let stopped = |stats: PlanStats| {
            if cancelled.load(Ordering::Relaxed) {
                PlanError::Cancelled { stats }
            } else {
                PlanError::BudgetExhausted {
                    budget: format!("time_budget_ms = {}", self.config.time_budget_ms),
                    stats,
                    reverse_would_help: None,
                }
            }
        };
        let Some((h2d, cached)) = heuristic else {
            return Err(stopped(PlanStats {
                heuristic_ms,
                ..PlanStats::default()
            }));
        };
        if !h2d.is_reachable([start.x, start.y]) {
            return Err(PlanError::GoalUnreachable);
        }
        let spec = match &self.robot.platform {
            Platform::Car(c) => LatticeSpec::car(
                start,
                cell_m,
                self.config.heading_bins,
                c.min_turn_radius_m(),
                reverse,
            ),
            Platform::DiffDrive(_) => LatticeSpec::diff_drive(start, cell_m, reverse),
        };
        let validator = WorldValidator {
            checker: &self.checker,
            round: matches!(self.robot.footprint, crate::robot::Footprint::Circle { .. }),
            extra: self.validator.as_deref(),
        };
        let t1 = Instant::now();
        let max_gear_changes = self.config.max_gear_changes;
        let mut problem = LatticeProblem::new(
            &spec,
            self.cost_model(),
            &validator,
            &h2d,
            goal,
            tolerance,
            max_gear_changes,
            self.config.analytic_expansion,
            &stop,
        );
        problem.heuristic_weight = self.config.heuristic_weight;
        problem.custom_heuristic = self
            .heuristic
            .as_ref()
            .map(|(h, mode)| (h.as_ref() as &dyn Heuristic, *mode));
        let start_state = problem.start_state();
        let options = SearchOptions {
            max_expansions: self.config.max_expansions,
            accept_first_finish: self.config.accept_first_solution,
            poll_every: POLL_EVERY_EXPANSIONS,
        };
        let outcome = astar(&mut problem, start_state, &options);
        let search_ms = t1.elapsed().as_secs_f64() * 1e3;
        let stats = PlanStats {
            expansions: outcome.stats.expansions,
            generated: outcome.stats.generated,
            motion_checks: problem.motion_checks,
            analytic_shots: problem.shots_tried,
            heuristic_cells: h2d.cell_count(),
            heuristic_cached: cached,
            heuristic_ms,
            search_ms,
        };
        match outcome.status {
            SearchStatus::Found => {}
            SearchStatus::Exhausted => {
                return Err(PlanError::NoPath {
                    stats,
                    reverse_would_help: None,
                });
            }
            SearchStatus::ExpansionBudget => {
                return Err(PlanError::BudgetExhausted {
                    budget: format!("max_expansions = {}", self.config.max_expansions),
                    stats,
                    reverse_would_help: None,
                });
            }
            SearchStatus::Stopped => return Err(stopped(stats)),
        }
        let mut motions: Vec<(Pose2, Primitive)> = Vec::new();
        for (_, edge) in &outcome.path {
            if let Some(edge) = edge {
                motions.extend(edge.iter().copied());
            }
        }
        let end = match &outcome.finish {
            Some(edge) => {
                motions.extend(edge.iter().copied());
                goal
            }
            None => outcome.path.last().map_or(start, |(s, _)| s.pose),
        };
        let step_m = self.sample_step_m();
        let r_max = self.robot.footprint.max_radius_m().max(1e-3);
        let step_rad = (step_m / r_max).min(0.1);
        let samples = if motions.is_empty() {
            vec![]
        } else {
            crate::motion::sample_chain(&motions, end, step_m, step_rad)
        };
        let path = if samples.len() >= 2 {
            Path::from_samples(samples).map_err(|e| PlanError::Internal(e.to_string()))?
        } else {
            // The start already satisfies the goal tolerance: nothing to drive.
            Path::at_rest(start)
        };
        Ok(Plan {
            start,
            goal,
            motions,
            path,
            cost: outcome.cost,
            stats,
            lattice_cell_m: cell_m,
        })
    }
}

//! Why a plan cannot be made: the failures a navigation stack handles, one variant each.

use super::*;

/// Which obstacle a pose overlaps. Written `occupied map cells` or `obstacle N` (a polygon,
/// 0-based) in messages and records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObstacleRef {
    /// Occupied cells of the map.
    MapCells,
    /// Polygon obstacle `N` (0-based, in file order).
    Polygon(usize),
}

impl std::fmt::Display for ObstacleRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ObstacleRef::MapCells => f.write_str("occupied map cells"),
            ObstacleRef::Polygon(i) => write!(f, "obstacle {i}"),
        }
    }
}

impl Serialize for ObstacleRef {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Which search budget ran out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BudgetLimit {
    /// [`PlannerConfig::max_expansions`] expansions.
    MaxExpansions(usize),
    /// [`PlannerConfig::time_budget_ms`] milliseconds (or the caller's deadline).
    TimeBudgetMs(f64),
    /// [`PlannerConfig::cpu_budget_ms`] milliseconds of the planning thread's CPU time.
    CpuBudgetMs(f64),
}

impl std::fmt::Display for BudgetLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BudgetLimit::MaxExpansions(n) => write!(f, "max_expansions = {n}"),
            BudgetLimit::TimeBudgetMs(t) => write!(f, "time_budget_ms = {t}"),
            BudgetLimit::CpuBudgetMs(t) => write!(f, "cpu_budget_ms = {t}"),
        }
    }
}

/// Why a pose cannot start or end a plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "problem", rename_all = "snake_case")]
#[non_exhaustive]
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
        /// Which obstacle.
        obstacle: ObstacleRef,
        /// Penetration depth, metres, when known.
        depth_m: Option<f64>,
        /// Where: for map cells, the occupied cell `[col, row]` (row 0 at the bottom) whose
        /// centre lies deepest inside the footprint, when found.
        cell: Option<[usize; 2]>,
        /// Where, in the world frame, metres: that cell's centre, or the centre of a polygon
        /// obstacle's bounds.
        at_m: Option<[f64; 2]>,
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
            PoseProblem::InCollision {
                obstacle,
                depth_m,
                cell,
                at_m,
            } => {
                write!(f, "puts the footprint into {obstacle}{}", depth(depth_m))?;
                match (cell, at_m) {
                    (Some([c, r]), Some([x, y])) => write!(
                        f,
                        ", deepest into cell (col {c}, row {r}) centred at ({x:.3}, {y:.3}) m"
                    ),
                    (None, Some([x, y])) => write!(f, ", centred at ({x:.3}, {y:.3}) m"),
                    _ => Ok(()),
                }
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
#[non_exhaustive]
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
    /// The expansion, wall-time or CPU-time budget ran out (`budget` says which).
    #[error("search budget exhausted: {budget} after {} expansions{}", .stats.expansions, reverse_hint(.reverse_would_help))]
    BudgetExhausted {
        /// Which budget.
        budget: BudgetLimit,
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

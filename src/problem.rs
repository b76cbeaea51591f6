//! The planning problem as a value: where from, where to, how close ([`PlanningProblem`],
//! [`GoalTolerance`]), and the external limits of one query ([`Budget`]). Shared by the
//! scenario files, the lattice search, the checker, the planner's pipeline, the CLI and the C
//! ABI.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::geom::Pose2;

/// Default goal position tolerance, metres.
pub const DEFAULT_GOAL_POSITION_TOLERANCE_M: f64 = 0.05;
/// Default goal heading tolerance, radians.
pub const DEFAULT_GOAL_HEADING_TOLERANCE_RAD: f64 = 0.02;

/// How close to the goal counts as arrived.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GoalTolerance {
    /// Position tolerance, metres.
    pub position_m: f64,
    /// Heading tolerance, radians.
    pub heading_rad: f64,
}

impl Default for GoalTolerance {
    fn default() -> Self {
        GoalTolerance {
            position_m: DEFAULT_GOAL_POSITION_TOLERANCE_M,
            heading_rad: DEFAULT_GOAL_HEADING_TOLERANCE_RAD,
        }
    }
}

/// One planning request: where from, where to, how close.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanningProblem {
    /// Start pose.
    pub start: Pose2,
    /// Goal pose.
    pub goal: Pose2,
    /// How close to the goal the path must end.
    pub tolerance: GoalTolerance,
}

impl PlanningProblem {
    /// A problem from its three parts.
    pub fn new(start: Pose2, goal: Pose2, tolerance: GoalTolerance) -> Self {
        Self {
            start,
            goal,
            tolerance,
        }
    }
}

/// External limits of one query: a deadline and a cancellation flag, both optional.
#[derive(Debug, Clone, Default)]
pub struct Budget {
    /// Stop at this instant (in addition to the configured time budget).
    pub deadline: Option<Instant>,
    /// Set to true from another thread to cancel.
    pub cancel: Option<Arc<AtomicBool>>,
}

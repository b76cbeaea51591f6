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

/// CPU time the calling thread has used so far (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`), or
/// `None` where the clock is not available. Unlike wall time it does not grow while the thread
/// waits for a core, so a CPU-time budget
/// ([`crate::planner::PlannerConfig::cpu_budget_ms`]) gives the same verdict on a loaded
/// machine as on an idle one.
#[allow(unsafe_code)]
pub fn thread_cpu_time() -> Option<std::time::Duration> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the call writes only into it.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0 && ts.tv_sec >= 0 && ts.tv_nsec >= 0)
        .then(|| std::time::Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thread_cpu_clock_advances_with_work_not_with_sleep() {
        let t0 = thread_cpu_time().expect("the clock exists on Linux");
        std::thread::sleep(std::time::Duration::from_millis(50));
        let slept = thread_cpu_time().expect("clock") - t0;
        assert!(slept.as_millis() < 25, "sleeping used {slept:?} of CPU");
        let mut x = 0u64;
        let t1 = thread_cpu_time().expect("clock");
        while thread_cpu_time().expect("clock") - t1 < std::time::Duration::from_millis(20) {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
        }
        assert!(thread_cpu_time().expect("clock") - t1 >= std::time::Duration::from_millis(20));
        std::hint::black_box(x);
    }
}

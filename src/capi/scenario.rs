//! Scenario files: [`kp_scenario_load`], [`kp_scenario_query`], [`kp_scenario_robot`],
//! [`kp_scenario_world`], [`kp_planner_from_scenario`], [`kp_scenario_free`].

use std::ffi::c_char;

use super::args::{boxed, free_handle, handle, out_slot, str_arg};
use super::labels::{kind, label};
use super::status::{Failure, boundary};
use super::types::kp_pose;
use super::*;
use crate::planner::{Planner, PlannerConfig};
use crate::scenario::{Scenario, load_scenario};

/// A scenario file: robot, world, start, goal, tolerance and planner settings (opaque).
pub struct KpScenario {
    scenario: Scenario,
}

/// Loads a scenario file (DESIGN §4; paths inside are relative to the file).
///
/// # Safety
/// `path` is a NUL-terminated string; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_scenario_load(
    path: *const c_char,
    out: *mut *mut KpScenario,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let path = unsafe { str_arg(path, "path") }?;
        let scenario = load_scenario(std::path::Path::new(path)).map_err(|e| {
            Failure::new(
                KpStatus::KP_ERR_SCENARIO,
                label::INVALID_INPUT,
                kind::INVALID_SCENARIO,
                e.to_string(),
            )
        })?;
        boxed(slot, KpScenario { scenario });
        Ok(())
    })
}

/// The scenario's start, goal and goal tolerance. Any of the outputs may be NULL.
///
/// # Safety
/// `scenario` is a live scenario; each output is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_scenario_query(
    scenario: *const KpScenario,
    start: *mut KpPose,
    goal: *mut KpPose,
    tolerance: *mut KpGoalTolerance,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let s = &unsafe { handle(scenario, "scenario") }?.scenario;
        if let Some(start) = unsafe { start.as_mut() } {
            *start = kp_pose(&s.start);
        }
        if let Some(goal) = unsafe { goal.as_mut() } {
            *goal = kp_pose(&s.goal);
        }
        if let Some(t) = unsafe { tolerance.as_mut() } {
            *t = KpGoalTolerance {
                position_m: s.goal_tolerance.position_m,
                heading_rad: s.goal_tolerance.heading_rad,
            };
        }
        Ok(())
    })
}

/// A copy of the scenario's robot (free it with [`kp_robot_free`]).
///
/// # Safety
/// `scenario` is a live scenario; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_scenario_robot(
    scenario: *const KpScenario,
    out: *mut *mut KpRobot,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let s = &unsafe { handle(scenario, "scenario") }?.scenario;
        boxed(
            slot,
            KpRobot {
                robot: s.robot.clone(),
            },
        );
        Ok(())
    })
}

/// A copy of the scenario's world: map, polygon obstacles, unknown-space policy (free it with
/// [`kp_world_free`]).
///
/// # Safety
/// `scenario` is a live scenario; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_scenario_world(
    scenario: *const KpScenario,
    out: *mut *mut KpWorld,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let s = &unsafe { handle(scenario, "scenario") }?.scenario;
        boxed(
            slot,
            KpWorld {
                world: s.world.clone(),
            },
        );
        Ok(())
    })
}

/// A planner for the scenario's robot and world with its `[planner]` settings.
///
/// # Safety
/// `scenario` is a live scenario; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_planner_from_scenario(
    scenario: *const KpScenario,
    out: *mut *mut KpPlanner,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let s = &unsafe { handle(scenario, "scenario") }?.scenario;
        let config = PlannerConfig::from_toml_table(&s.planner).map_err(|e| {
            Failure::new(
                KpStatus::KP_ERR_CONFIG,
                label::INVALID_INPUT,
                kind::INVALID_CONFIG,
                e,
            )
        })?;
        let planner = Planner::new(s.robot.clone(), s.world.clone(), config)
            .map_err(|e| Failure::plan(&e))?;
        boxed(
            slot,
            KpPlanner {
                planner,
                validator: None,
            },
        );
        Ok(())
    })
}

/// Frees a scenario (NULL is ignored).
///
/// # Safety
/// `scenario` is NULL or a live scenario not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_scenario_free(scenario: *mut KpScenario) {
    free_handle(scenario);
}

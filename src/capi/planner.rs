//! The planner handle: [`kp_planner_new`], [`kp_plan`], cancellation ([`kp_cancel_new`],
//! [`kp_cancel_request`], [`kp_cancel_reset`], [`kp_cancel_free`]), map updates
//! ([`kp_planner_update_cells`]) and [`kp_planner_free`].

use std::ffi::c_char;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use super::args::{boxed, free_handle, handle, out_slot, slice_arg, str_arg};
use super::labels::{kind, label};
use super::plan::kp_plan_of_outcome;
use super::status::{Failure, boundary};
use super::types::{classify, finite_pose};
use super::validity::CValidator;
use super::*;
use crate::map::{Cell, CellRegion};
use crate::planner::{Planner, PlannerConfig};
use crate::problem::GoalTolerance;
use crate::problem::{Budget, PlanningProblem};

/// A planner for one robot in one world (opaque). Thread-safe.
pub struct KpPlanner {
    pub(super) planner: Planner,
    /// The caller's callbacks, when made by [`kp_planner_with_validator`] (the planner holds
    /// the same validator; this copy checks start and goal with the pose callback).
    pub(super) validator: Option<Arc<CValidator>>,
}

/// A cancellation flag shared between the thread that plans and the one that cancels
/// (opaque, thread-safe).
pub struct KpCancel {
    flag: Arc<AtomicBool>,
}

/// A planner for `robot` in `world` (both copied: free them whenever you like). `config_toml`
/// is NULL for the defaults, or TOML text with the keys of a scenario's `[planner]` table
/// (e.g. `"time_budget_ms = 500\nmax_expansions = 50000"`); unknown keys are errors.
/// Building the planner builds the collision checker and its distance field once.
///
/// # Safety
/// `robot` and `world` are live handles; `config_toml` is NULL or a NUL-terminated string;
/// `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_planner_new(
    robot: *const KpRobot,
    world: *const KpWorld,
    config_toml: *const c_char,
    out: *mut *mut KpPlanner,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let robot = &unsafe { handle(robot, "robot") }?.robot;
        let world = &unsafe { handle(world, "world") }?.world;
        let config = if config_toml.is_null() {
            PlannerConfig::default()
        } else {
            let text = unsafe { str_arg(config_toml, "config_toml") }?;
            let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
                Failure::new(
                    KpStatus::KP_ERR_CONFIG,
                    label::INVALID_INPUT,
                    kind::INVALID_CONFIG,
                    format!("planner settings: {}", e.message().trim()),
                )
            })?;
            PlannerConfig::from_toml_table(&table).map_err(|e| {
                Failure::new(
                    KpStatus::KP_ERR_CONFIG,
                    label::INVALID_INPUT,
                    kind::INVALID_CONFIG,
                    e,
                )
            })?
        };
        let planner =
            Planner::new(robot.clone(), world.clone(), config).map_err(|e| Failure::plan(&e))?;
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

/// Plans from `start` to `goal` within `*tolerance` (NULL: [`kp_goal_tolerance_default`]),
/// profiles the path into a trajectory and re-checks both with the independent feasibility
/// checker: the library pipeline [`Planner::solve`], as `kinoplan plan` runs it. Only a plan
/// that passes its check is handed out ([`kp_plan_check`] gives the check's numbers); one
/// that fails it is [`KpStatus::KP_ERR_SELF_CHECK_FAILED`] (label `evaluation_error`, kind
/// `self_check_failed`, the first violation in the message). `timeout_ms > 0` adds a deadline to the planner's own
/// `time_budget_ms`; `timeout_ms <= 0` adds none. `cancel` is NULL or a flag another thread
/// may raise with [`kp_cancel_request`] to stop the search ([`KpStatus::KP_ERR_CANCELLED`]). On failure `*out` stays NULL and the status
/// says why: [`KpStatus::KP_ERR_START_INVALID`], [`KpStatus::KP_ERR_GOAL_INVALID`],
/// [`KpStatus::KP_ERR_NO_PATH`], [`KpStatus::KP_ERR_BUDGET_EXHAUSTED`],
/// [`KpStatus::KP_ERR_PROFILE`], [`KpStatus::KP_ERR_SELF_CHECK_FAILED`], ... with the details
/// in the last-error getters. A planner made
/// by [`kp_planner_with_validator`] calls the caller's callbacks during this call, on this
/// thread (see [`KpValidator`]); with a pose callback, a start or goal it rejects is
/// [`KpStatus::KP_ERR_START_INVALID`] / [`KpStatus::KP_ERR_GOAL_INVALID`] (kind
/// `start_rejected_by_validator` / `goal_rejected_by_validator`, label `state_error`).
///
/// # Safety
/// `planner` is a live planner; `tolerance` is NULL or readable; `cancel` is NULL or a live
/// flag; `out` is valid for one pointer write. The callbacks of a validator planner uphold the
/// contract of [`KpValidator`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan(
    planner: *const KpPlanner,
    start: KpPose,
    goal: KpPose,
    tolerance: *const KpGoalTolerance,
    timeout_ms: f64,
    cancel: *const KpCancel,
    out: *mut *mut KpPlan,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let kp = unsafe { handle(planner, "planner") }?;
        let planner = &kp.planner;
        let tol = match unsafe { tolerance.as_ref() } {
            Some(t) => GoalTolerance {
                position_m: t.position_m,
                heading_rad: t.heading_rad,
            },
            None => GoalTolerance::default(),
        };
        if timeout_ms.is_nan() {
            return Err(Failure::invalid(
                kind::NOT_FINITE,
                "timeout_ms is NaN".to_string(),
            ));
        }
        let start = finite_pose(&start, "start")?;
        let goal = finite_pose(&goal, "goal")?;
        // The world's verdict on start and goal comes first (Planner::plan reports it).
        if let Some(v) = &kp.validator
            && planner.pose_problem(&start).is_none()
            && planner.pose_problem(&goal).is_none()
        {
            v.check_endpoint(
                &start,
                "start",
                KpStatus::KP_ERR_START_INVALID,
                kind::START_REJECTED_BY_VALIDATOR,
            )?;
            v.check_endpoint(
                &goal,
                "goal",
                KpStatus::KP_ERR_GOAL_INVALID,
                kind::GOAL_REJECTED_BY_VALIDATOR,
            )?;
        }
        let budget = Budget {
            deadline: (timeout_ms > 0.0 && timeout_ms.is_finite())
                .then(|| Instant::now().checked_add(Duration::from_secs_f64(timeout_ms / 1e3)))
                .flatten(),
            // SAFETY: the caller's contract.
            cancel: unsafe { cancel.as_ref() }.map(|c| c.flag.clone()),
        };
        // The library pipeline: search, profile, independent check (Planner::solve).
        let outcome = planner.solve(&PlanningProblem::new(start, goal, tol), &budget);
        boxed(slot, kp_plan_of_outcome(outcome)?);
        Ok(())
    })
}

/// A new, lowered cancellation flag for [`kp_plan`].
///
/// # Safety
/// `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_cancel_new(out: *mut *mut KpCancel) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        boxed(
            slot,
            KpCancel {
                flag: Arc::new(AtomicBool::new(false)),
            },
        );
        Ok(())
    })
}

/// Raises the flag (from any thread): searches using it stop at their next poll.
///
/// # Safety
/// `cancel` is a live flag.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_cancel_request(cancel: *const KpCancel) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        unsafe { handle(cancel, "cancel") }?
            .flag
            .store(true, Ordering::Relaxed);
        Ok(())
    })
}

/// Lowers the flag again, for the next query.
///
/// # Safety
/// `cancel` is a live flag.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_cancel_reset(cancel: *const KpCancel) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        unsafe { handle(cancel, "cancel") }?
            .flag
            .store(false, Ordering::Relaxed);
        Ok(())
    })
}

/// Frees a cancellation flag (NULL is ignored) once no search uses it.
///
/// # Safety
/// `cancel` is NULL or a live flag not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_cancel_free(cancel: *mut KpCancel) {
    free_handle(cancel);
}

/// What [`kp_planner_update_cells`] did.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct KpMapUpdate {
    /// Grid cells whose state changed.
    pub cells_changed: usize,
    /// Rows of the collision checker's distance field recomputed.
    pub field_rows_recomputed: usize,
    /// Cached heuristic tables kept (provably unchanged by the update).
    pub heuristics_kept: usize,
    /// Cached heuristic tables dropped (rebuilt on the next query to their goal).
    pub heuristics_dropped: usize,
}

/// Overwrites a rectangle of the planner's occupancy grid, the way a costmap update arrives:
/// `width x height` cells whose lower-left cell is `(col0, row0)`, `data` row-major with row 0
/// at the bottom (the order of [`KpGridSpec`]), each byte classified by `spec`'s
/// `occupied_min` and `unknown_value` (its other fields are ignored). The collision checker's
/// distance field, its exact shapes and the cached heuristic tables are updated locally;
/// afterwards the planner answers exactly as one built afresh on the updated map. `out` may
/// be NULL; otherwise it receives what the update did.
///
/// Errors (`KP_ERR_MAP`, nothing changed): the planner's world has no grid, the region is
/// empty or leaves the grid, or `data_len != width * height`.
///
/// # Safety
/// `planner` is a live planner that no other thread uses during the call (an update is the
/// one call that changes a planner: serialise it with your planning calls, as a navigation
/// stack does with its costmap lock; planners made from it by [`kp_planner_with_validator`]
/// are separate copies and are not updated). `data` is valid for reading `data_len` bytes;
/// `spec` is readable; `out` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_planner_update_cells(
    planner: *mut KpPlanner,
    col0: u32,
    row0: u32,
    width: u32,
    height: u32,
    data: *const u8,
    data_len: usize,
    spec: *const KpGridSpec,
    out: *mut KpMapUpdate,
) -> KpStatus {
    boundary(|| {
        // SAFETY: by the caller's contract a non-null `planner` is live and not shared
        // during the call.
        let planner = unsafe { planner.as_mut() }.ok_or_else(|| Failure::null("planner"))?;
        let spec = *unsafe { handle(spec, "spec") }?;
        let data = unsafe { slice_arg(data, data_len, "data") }?;
        let (w, h) = (width as usize, height as usize);
        if w.checked_mul(h) != Some(data_len) {
            return Err(Failure::invalid(
                kind::BAD_SIZE,
                format!(
                    "data_len = {data_len} bytes but width x height = {width} x {height} = {} cells",
                    w.saturating_mul(h)
                ),
            ));
        }
        let cells: Vec<Cell> = data.iter().map(|&v| classify(v, &spec)).collect();
        let region = CellRegion::new(col0 as usize, row0 as usize, w, h);
        let update = planner
            .planner
            .update_cells(region, &cells)
            .map_err(|e| Failure::plan(&e))?;
        // SAFETY: by the caller's contract a non-null `out` is writable.
        if let Some(out) = unsafe { out.as_mut() } {
            *out = KpMapUpdate {
                cells_changed: update.cells_changed,
                field_rows_recomputed: update.checker.field_rows_recomputed,
                heuristics_kept: update.heuristics_kept,
                heuristics_dropped: update.heuristics_dropped,
            };
        }
        Ok(())
    })
}

/// Frees a planner (NULL is ignored).
///
/// # Safety
/// `planner` is NULL or a live planner not used afterwards (and not in use on another thread).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_planner_free(planner: *mut KpPlanner) {
    free_handle(planner);
}

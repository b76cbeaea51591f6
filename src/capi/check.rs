//! Checking a path or a timed trajectory from elsewhere with the independent feasibility
//! checker: [`kp_check_options_default`], [`kp_check_path`], [`kp_check_path_with_options`],
//! [`kp_check_trajectory`]; the result is a [`KpReport`].

use std::ptr;

use super::args::{boxed, handle, out_slot, slice_arg};
use super::labels::{kind, label};
use super::status::{Failure, boundary};
use super::*;
use crate::check::{CheckError, CheckOptions, PathRequest, check_path};
use crate::geom::Pose2;
use crate::path::TimedPose;
use crate::planner::Planner;
use crate::problem::GoalTolerance;

/// The requested start and goal a checked path is held to (adds `start_mismatch` and
/// `goal_mismatch`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpCheckRequest {
    /// The requested start.
    pub start: KpPose,
    /// The requested goal.
    pub goal: KpPose,
    /// How far the first / last pose may be from them.
    pub tolerance: KpGoalTolerance,
}

/// The checker's tolerances and switches ([`crate::check::CheckOptions`], same names, units and
/// defaults: [`kp_check_options_default`]). Its `own_plan` switch is not exposed: a path handed
/// in through the C ABI is checked as a path from elsewhere.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpCheckOptions {
    /// Lateral offset allowed on every step, metres. Default 0.002.
    pub lateral_tolerance_m: f64,
    /// Heading disagreement allowed between the chord and the mean heading, radians (< 1).
    /// Default 0.005.
    pub angle_tolerance_rad: f64,
    /// Relative curvature excess allowed over `tan(delta_max)/L`. Default 0.01.
    pub curvature_tolerance: f64,
    /// Headings closer than this are equal, radians. Default 1e-5; raise it for coarse input
    /// (float32 quaternions, few decimals).
    pub heading_noise_rad: f64,
    /// Positions closer than this are the same point (a rotation in place), metres.
    /// Default 1e-6.
    pub position_tolerance_m: f64,
    /// An inconsistent step longer than this is a `pose_jump` (shorter: `lateral_motion`),
    /// metres (> 0). Default 0.5.
    pub max_step_m: f64,
    /// Relative tolerance on every actuator limit checked from time stamps. Default 1e-6.
    pub limit_tolerance: f64,
    /// Relative tolerance of the agreement between commands and motion. Default 0.01.
    pub command_tolerance: f64,
    /// Non-zero: a timed path starts and ends at rest (its ends are rest points of the
    /// acceleration checks). Default 1.
    pub rest_at_ends: u32,
}

/// The checker's default options (those of `kinoplan check`).
#[unsafe(no_mangle)]
pub extern "C" fn kp_check_options_default() -> KpCheckOptions {
    let o = CheckOptions::default();
    KpCheckOptions {
        lateral_tolerance_m: o.lateral_tolerance_m,
        angle_tolerance_rad: o.angle_tolerance_rad,
        curvature_tolerance: o.curvature_tolerance,
        heading_noise_rad: o.heading_noise_rad,
        position_tolerance_m: o.position_tolerance_m,
        max_step_m: o.max_step_m,
        limit_tolerance: o.limit_tolerance,
        command_tolerance: o.command_tolerance,
        rest_at_ends: u32::from(o.rest_at_ends),
    }
}

pub(super) fn check_options(o: Option<&KpCheckOptions>) -> CheckOptions {
    match o {
        None => CheckOptions::default(),
        Some(o) => CheckOptions {
            lateral_tolerance_m: o.lateral_tolerance_m,
            angle_tolerance_rad: o.angle_tolerance_rad,
            curvature_tolerance: o.curvature_tolerance,
            heading_noise_rad: o.heading_noise_rad,
            position_tolerance_m: o.position_tolerance_m,
            max_step_m: o.max_step_m,
            limit_tolerance: o.limit_tolerance,
            command_tolerance: o.command_tolerance,
            rest_at_ends: o.rest_at_ends != 0,
            own_plan: false,
        },
    }
}

/// One pose of a timed trajectory (for example another planner's or a controller's output).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpTimedPose {
    /// Time from the start, seconds (finite, increasing).
    pub t_s: f64,
    /// The pose.
    pub pose: KpPose,
}

/// Runs the checker on `poses` against `planner`'s robot and world and stores the report.
///
/// # Safety
/// `request` and `options` are NULL or readable.
unsafe fn run_check(
    planner: &Planner,
    poses: &[TimedPose],
    request: *const KpCheckRequest,
    options: *const KpCheckOptions,
    slot: &mut *mut KpReport,
) -> Result<(), Failure> {
    // SAFETY: the caller's contract.
    let request = unsafe { request.as_ref() }.map(|r| PathRequest {
        start: Pose2::new(r.start.x_m, r.start.y_m, r.start.theta_rad),
        goal: Pose2::new(r.goal.x_m, r.goal.y_m, r.goal.theta_rad),
        tolerance: GoalTolerance {
            position_m: r.tolerance.position_m,
            heading_rad: r.tolerance.heading_rad,
        },
    });
    // SAFETY: the caller's contract.
    let options = check_options(unsafe { options.as_ref() });
    let report = check_path(
        planner.robot(),
        planner.checker(),
        poses,
        request.as_ref(),
        &options,
    )
    .map_err(|e| {
        let kind = match e {
            CheckError::InvalidOption { .. } => kind::INVALID_CHECK_OPTIONS,
            _ => kind::INVALID_CHECK_INPUT,
        };
        Failure::new(
            KpStatus::KP_ERR_CHECK,
            label::INVALID_INPUT,
            kind,
            e.to_string(),
        )
    })?;
    boxed(slot, KpReport::new(report)?);
    Ok(())
}

/// Checks a path handed in by a navigation stack with the independent feasibility checker
/// ([`crate::check::check_path`]), against the planner's robot and world, with the default
/// options: [`kp_check_path_with_options`] with `options = NULL`.
///
/// # Safety
/// As [`kp_check_path_with_options`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_check_path(
    planner: *const KpPlanner,
    poses: *const KpPose,
    t_s: *const f64,
    n: usize,
    request: *const KpCheckRequest,
    out: *mut *mut KpReport,
) -> KpStatus {
    // SAFETY: the caller's contract.
    unsafe { kp_check_path_with_options(planner, poses, t_s, n, request, ptr::null(), out) }
}

/// Checks a path handed in by a navigation stack with the independent feasibility checker
/// ([`crate::check::check_path`]), against the planner's robot and world (not its
/// [`KpValidator`] callbacks): `n` poses, with `t_s` NULL (geometry only) or `n` time stamps
/// (adds the timing and actuator-limit checks), an optional `request` (NULL: no start/goal
/// comparison) and `options` (NULL: [`kp_check_options_default`]). An infeasible path is a
/// successful check (`KP_OK`) whose report lists the violations; a failing status means the
/// check could not run: NULL pointers ([`KpStatus::KP_ERR_NULL_POINTER`]), non-finite values
/// or `n == 0` ([`KpStatus::KP_ERR_CHECK`], kind `invalid_check_input`), an out-of-range option
/// ([`KpStatus::KP_ERR_CHECK`], kind `invalid_check_options`, the message names it).
///
/// # Safety
/// `planner` is a live planner; `poses` is valid for `n` reads and `t_s` is NULL or valid for
/// `n` reads; `request` and `options` are NULL or readable; `out` is valid for one pointer
/// write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_check_path_with_options(
    planner: *const KpPlanner,
    poses: *const KpPose,
    t_s: *const f64,
    n: usize,
    request: *const KpCheckRequest,
    options: *const KpCheckOptions,
    out: *mut *mut KpReport,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let planner = &unsafe { handle(planner, "planner") }?.planner;
        let poses = unsafe { slice_arg(poses, n, "poses") }?;
        let times = if t_s.is_null() {
            None
        } else {
            Some(unsafe { slice_arg(t_s, n, "t_s") }?)
        };
        let timed: Vec<TimedPose> = poses
            .iter()
            .enumerate()
            .map(|(i, p)| TimedPose {
                pose: Pose2::new(p.x_m, p.y_m, p.theta_rad),
                t_s: times.map(|t| t[i]),
            })
            .collect();
        // SAFETY: the caller's contract.
        unsafe { run_check(planner, &timed, request, options, slot) }
    })
}

/// Checks a timed trajectory (`n` samples of time and pose, for example another planner's or a
/// controller's output) against the planner's robot and world: everything
/// [`kp_check_path_with_options`] checks with time stamps, that is the geometry (collisions,
/// curvature, gear, the nonholonomic constraint) and, from poses and times alone, times
/// increasing and the actuator limits: speed, acceleration, wheel speeds and accelerations,
/// yaw rate, steering rate, lateral acceleration (violations labelled `control_error`; see
/// [`crate::check`] for the bounds, which never reject a feasible motion). Errors as
/// [`kp_check_path_with_options`].
///
/// # Safety
/// `planner` is a live planner; `samples` is valid for `n` reads; `request` and `options` are
/// NULL or readable; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_check_trajectory(
    planner: *const KpPlanner,
    samples: *const KpTimedPose,
    n: usize,
    request: *const KpCheckRequest,
    options: *const KpCheckOptions,
    out: *mut *mut KpReport,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let planner = &unsafe { handle(planner, "planner") }?.planner;
        let samples = unsafe { slice_arg(samples, n, "samples") }?;
        let timed: Vec<TimedPose> = samples
            .iter()
            .map(|s| TimedPose {
                pose: Pose2::new(s.pose.x_m, s.pose.y_m, s.pose.theta_rad),
                t_s: Some(s.t_s),
            })
            .collect();
        // SAFETY: the caller's contract.
        unsafe { run_check(planner, &timed, request, options, slot) }
    })
}

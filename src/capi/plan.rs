//! Plans: what [`kp_plan`] hands out (only a plan that passes its independent check) and
//! [`kp_profile_poses`] makes, and its outputs: [`kp_plan_check`], [`kp_plan_summary`],
//! [`kp_plan_path`], [`kp_plan_motions`], [`kp_plan_trajectory`], [`kp_plan_nav_path_json`],
//! [`kp_plan_free`]. Also [`kp_robot_with_nav2_footprint`] (see the note on it).

use std::ffi::c_char;

use super::args::{boxed, copy_out, free_handle, handle, out_slot, slice_arg, str_arg};
use super::labels::{kind, label};
use super::status::{Failure, boundary};
use super::types::{finite_pose, kp_motion, kp_motion_kind, kp_pose};
use super::*;
use crate::check::PlanCheck;
use crate::geom::Pose2;
use crate::motion::Primitive;
use crate::path::Path;
use crate::planner::{Outcome, PlanStatus};
use crate::profile::{ProfileOptions, Trajectory, profile_path};
use crate::robot::Robot;
use crate::ros::{Stamp, nav_path_of_path, nav_path_of_trajectory, parse_footprint};

/// A plan, or a profiled path: samples, motions and trajectory (opaque).
pub struct KpPlan {
    pub(super) source_path: Path,
    pub(super) source_trajectory: Trajectory,
    path: Vec<KpPathSample>,
    motions: Vec<KpMotion>,
    trajectory: Vec<KpTrajectorySample>,
    summary: KpPlanSummary,
    check: KpPlanCheck,
}

/// Numbers of a plan.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpPlanSummary {
    /// Number of path samples ([`kp_plan_path`]).
    pub path_len: usize,
    /// Number of motions ([`kp_plan_motions`]).
    pub motion_count: usize,
    /// Number of trajectory samples ([`kp_plan_trajectory`]).
    pub trajectory_len: usize,
    /// Path length, metres.
    pub length_m: f64,
    /// Trajectory duration, seconds.
    pub duration_s: f64,
    /// Number of gear changes.
    pub cusps: usize,
    /// Total rotation in place, radians.
    pub rotation_rad: f64,
    /// Search cost under the planner's cost model (NaN for [`kp_profile_poses`]).
    pub cost: f64,
    /// Lattice states expanded (0 for [`kp_profile_poses`]).
    pub expansions: usize,
    /// Search wall time, milliseconds.
    pub search_ms: f64,
}

/// The independent check of a plan's path and trajectory, as [`kp_plan`] ran it
/// ([`kp_plan_check`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpPlanCheck {
    /// 1 when the check ran (every plan of [`kp_plan`]); 0 for a path profiled by
    /// [`kp_profile_poses`], which is not checked (the other fields are then 0 or NaN).
    pub checked: u32,
    /// 1 when path and trajectory pass the check. [`kp_plan`] hands out only such plans: a
    /// plan that fails its check is [`KpStatus::KP_ERR_SELF_CHECK_FAILED`].
    pub feasible: u32,
    /// Violations in the report on the path samples (runs of similar ones count once).
    pub path_violations: usize,
    /// Violations in the report on the trajectory.
    pub trajectory_violations: usize,
    /// Smallest clearance lower bound of the swept checks along the path, metres (NaN when
    /// unknown).
    pub min_clearance_m: f64,
    /// Wall time of the check, milliseconds.
    pub check_ms: f64,
}

fn profile(robot: &Robot, path: &Path) -> Result<Trajectory, Failure> {
    profile_path(robot, path, &ProfileOptions::default())
        .map_err(|e| Failure::new(KpStatus::KP_ERR_PROFILE, e.label(), e.kind(), e.to_string()))
}

fn plan_record(
    path: &Path,
    motions: &[(Pose2, Primitive)],
    trajectory: &Trajectory,
    cost: f64,
    expansions: usize,
    search_ms: f64,
) -> KpPlan {
    let path_samples: Vec<KpPathSample> = path
        .samples
        .iter()
        .map(|s| KpPathSample {
            pose: kp_pose(&s.pose),
            s_m: s.s_m,
            kappa_per_m: s.kappa_per_m.unwrap_or(f64::NAN),
            motion: kp_motion_kind(s.motion),
        })
        .collect();
    let motions: Vec<KpMotion> = motions
        .iter()
        .map(|(start, p)| kp_motion(start, p))
        .collect();
    let traj: Vec<KpTrajectorySample> = trajectory
        .samples
        .iter()
        .map(|s| KpTrajectorySample {
            t_s: s.t_s,
            pose: kp_pose(&s.pose),
            s_m: s.s_m,
            v_mps: s.v_mps,
            omega_radps: s.omega_radps,
            wheel_left_radps: s.wheel_left_radps.unwrap_or(f64::NAN),
            wheel_right_radps: s.wheel_right_radps.unwrap_or(f64::NAN),
            steer_rad: s.steer_rad.unwrap_or(f64::NAN),
            motion: kp_motion_kind(s.motion),
        })
        .collect();
    let summary = KpPlanSummary {
        path_len: path_samples.len(),
        motion_count: motions.len(),
        trajectory_len: traj.len(),
        length_m: path.length_m(),
        duration_s: trajectory.duration_s,
        cusps: path.cusps(),
        rotation_rad: path.rotation_rad(),
        cost,
        expansions,
        search_ms,
    };
    KpPlan {
        source_path: path.clone(),
        source_trajectory: trajectory.clone(),
        path: path_samples,
        motions,
        trajectory: traj,
        summary,
        check: KpPlanCheck {
            checked: 0,
            feasible: 0,
            path_violations: 0,
            trajectory_violations: 0,
            min_clearance_m: f64::NAN,
            check_ms: f64::NAN,
        },
    }
}

/// The numbers of a plan's independent check.
fn kp_plan_check_of(check: &PlanCheck, check_ms: f64) -> KpPlanCheck {
    KpPlanCheck {
        checked: 1,
        feasible: u32::from(check.feasible),
        path_violations: check.path.violations.len(),
        trajectory_violations: check.trajectory.as_ref().map_or(0, |t| t.violations.len()),
        min_clearance_m: check.path.margins.min_clearance_m.unwrap_or(f64::NAN),
        check_ms,
    }
}

/// The C ABI's verdict on a pipeline outcome: the plan handed out, or the failure. A plan
/// whose check fails is [`KpStatus::KP_ERR_SELF_CHECK_FAILED`], never a plan.
pub(super) fn kp_plan_of_outcome(outcome: Outcome) -> Result<KpPlan, Failure> {
    let failure_of = |status: KpStatus, f: &crate::planner::Failure| {
        Failure::new(status, f.label, &f.kind, f.message.clone())
    };
    if let Some(e) = &outcome.error {
        return Err(Failure::plan(e));
    }
    let (Some(plan), Some(trajectory), Some(check)) =
        (&outcome.plan, &outcome.trajectory, &outcome.check)
    else {
        return Err(Failure::new(
            KpStatus::KP_ERR_INTERNAL,
            label::EVALUATION_ERROR,
            kind::INTERNAL,
            format!(
                "internal error (a bug, please report it): the pipeline ended as {} without a plan or an error",
                outcome.status
            ),
        ));
    };
    if outcome.status == PlanStatus::SelfCheckFailed {
        let f = outcome.failure.as_ref().map_or_else(
            || {
                Failure::new(
                    KpStatus::KP_ERR_SELF_CHECK_FAILED,
                    label::EVALUATION_ERROR,
                    kind::SELF_CHECK_FAILED,
                    "the independent check rejects the planner's own plan".to_string(),
                )
            },
            |f| failure_of(KpStatus::KP_ERR_SELF_CHECK_FAILED, f),
        );
        return Err(f);
    }
    let trajectory = trajectory
        .as_ref()
        .map_err(|e| Failure::new(KpStatus::KP_ERR_PROFILE, e.label(), e.kind(), e.to_string()))?;
    let check = match check {
        Ok(c) if c.feasible && outcome.status == PlanStatus::Planned => c,
        _ => {
            return Err(Failure::new(
                KpStatus::KP_ERR_INTERNAL,
                label::EVALUATION_ERROR,
                kind::INTERNAL,
                format!(
                    "internal error (a bug, please report it): the pipeline ended as {} with a plan and a trajectory",
                    outcome.status
                ),
            ));
        }
    };
    let mut record = plan_record(
        &plan.path,
        &plan.motions,
        trajectory,
        plan.cost,
        plan.stats.expansions,
        plan.stats.search_ms,
    );
    record.check = kp_plan_check_of(check, outcome.timings.check_ms);
    Ok(record)
}

/// Profiles an existing path, given as `n >= 2` poses (the motion between two poses is the
/// circular arc tangent to the first heading, or a rotation in place), into a plan whose
/// trajectory is the velocity profile ([`kp_plan_trajectory`]); it has no motions.
///
/// # Safety
/// `robot` is a live robot; `poses` is valid for reading `n` poses; `out` is valid for one
/// pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_profile_poses(
    robot: *const KpRobot,
    poses: *const KpPose,
    n: usize,
    out: *mut *mut KpPlan,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let robot = &unsafe { handle(robot, "robot") }?.robot;
        let poses = unsafe { slice_arg(poses, n, "poses") }?;
        let poses: Vec<Pose2> = poses
            .iter()
            .enumerate()
            .map(|(i, p)| finite_pose(p, &format!("poses[{i}]")))
            .collect::<Result<_, _>>()?;
        let path = Path::from_poses(&poses)
            .map_err(|e| Failure::invalid(kind::INVALID_PATH, e.to_string()))?;
        let trajectory = profile(robot, &path)?;
        boxed(slot, plan_record(&path, &[], &trajectory, f64::NAN, 0, 0.0));
        Ok(())
    })
}

/// Writes the numbers of the plan's independent check into `*check` (for a plan of
/// [`kp_plan`]: `checked = 1`, `feasible = 1`, no violations; for a path profiled by
/// [`kp_profile_poses`]: `checked = 0`).
///
/// # Safety
/// `plan` is a live plan; `check` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan_check(plan: *const KpPlan, check: *mut KpPlanCheck) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let plan = unsafe { handle(plan, "plan") }?;
        let check = unsafe { check.as_mut() }.ok_or_else(|| Failure::null("check"))?;
        *check = plan.check;
        Ok(())
    })
}

/// Writes the plan's numbers into `*summary`.
///
/// # Safety
/// `plan` is a live plan; `summary` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan_summary(
    plan: *const KpPlan,
    summary: *mut KpPlanSummary,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let plan = unsafe { handle(plan, "plan") }?;
        let summary = unsafe { summary.as_mut() }.ok_or_else(|| Failure::null("summary"))?;
        *summary = plan.summary;
        Ok(())
    })
}

/// Copies the path samples into `out[0..capacity]`; `*len` gets their number. `out = NULL` with
/// `capacity = 0` only queries the length.
///
/// # Safety
/// `plan` is a live plan; `out` is NULL or valid for `capacity` writes; `len` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan_path(
    plan: *const KpPlan,
    out: *mut KpPathSample,
    capacity: usize,
    len: *mut usize,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let plan = unsafe { handle(plan, "plan") }?;
        unsafe { copy_out(&plan.path, out, capacity, len) }
    })
}

/// Copies the motions into `out[0..capacity]`; `*len` gets their number (as [`kp_plan_path`]).
///
/// # Safety
/// `plan` is a live plan; `out` is NULL or valid for `capacity` writes; `len` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan_motions(
    plan: *const KpPlan,
    out: *mut KpMotion,
    capacity: usize,
    len: *mut usize,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let plan = unsafe { handle(plan, "plan") }?;
        unsafe { copy_out(&plan.motions, out, capacity, len) }
    })
}

/// Copies the trajectory samples (times, poses, speeds, platform commands) into
/// `out[0..capacity]`; `*len` gets their number (as [`kp_plan_path`]).
///
/// # Safety
/// `plan` is a live plan; `out` is NULL or valid for `capacity` writes; `len` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan_trajectory(
    plan: *const KpPlan,
    out: *mut KpTrajectorySample,
    capacity: usize,
    len: *mut usize,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let plan = unsafe { handle(plan, "plan") }?;
        unsafe { copy_out(&plan.trajectory, out, capacity, len) }
    })
}

/// Copies the plan as `nav_msgs/Path` JSON ([`crate::ros::NavPath`]: header with `frame_id`
/// and stamp, poses with position and orientation quaternion) into `out[0..capacity]`,
/// NUL-terminated; `*len` gets the bytes needed including the NUL (length query and errors as
/// [`kp_plan_path`]). `timed == 0`: the path samples, every stamp `start_s`; `timed != 0`: the
/// trajectory samples, pose `i` stamped `start_s + t_s[i]`.
///
/// # Safety
/// `plan` is a live plan; `frame_id` is a NUL-terminated string; `out` is NULL or valid for
/// `capacity` writes; `len` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan_nav_path_json(
    plan: *const KpPlan,
    frame_id: *const c_char,
    timed: u32,
    start_s: f64,
    out: *mut c_char,
    capacity: usize,
    len: *mut usize,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let plan = unsafe { handle(plan, "plan") }?;
        let frame_id = unsafe { str_arg(frame_id, "frame_id") }?;
        if !start_s.is_finite() {
            return Err(Failure::invalid(
                kind::NOT_FINITE,
                format!("start_s = {start_s} is not finite"),
            ));
        }
        let msg = if timed != 0 {
            nav_path_of_trajectory(&plan.source_trajectory, frame_id, start_s)
        } else {
            nav_path_of_path(&plan.source_path, frame_id, Stamp::from_s(start_s))
        };
        let mut json = serde_json::to_string(&msg)
            .map_err(|e| {
                Failure::new(
                    KpStatus::KP_ERR_INTERNAL,
                    label::EVALUATION_ERROR,
                    kind::INTERNAL,
                    e.to_string(),
                )
            })?
            .into_bytes();
        json.push(0);
        // SAFETY: the caller's contract; c_char and u8 have the same layout.
        unsafe { copy_out(&json, out.cast::<u8>(), capacity, len) }
    })
}

// A robot call, here because the header lists it between `kp_plan_nav_path_json` and
// `kp_plan_free` (cbindgen keeps the functions in source order).
/// A copy of `robot` with its footprint replaced by a Nav2 footprint string
/// (`"[[x, y], [x, y], ...]"`, metres, robot base frame; see [`crate::ros::parse_footprint`]).
///
/// # Safety
/// `robot` is a live robot; `footprint` is a NUL-terminated string; `out` is valid for one
/// pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_robot_with_nav2_footprint(
    robot: *const KpRobot,
    footprint: *const c_char,
    out: *mut *mut KpRobot,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let robot = &unsafe { handle(robot, "robot") }?.robot;
        let text = unsafe { str_arg(footprint, "footprint") }?;
        let fp = parse_footprint(text).map_err(|e| {
            Failure::new(
                KpStatus::KP_ERR_ROBOT,
                label::INVALID_INPUT,
                kind::INVALID_FOOTPRINT,
                e.to_string(),
            )
        })?;
        let mut robot = robot.clone();
        robot.footprint = fp;
        robot.validate().map_err(|e| {
            Failure::new(
                KpStatus::KP_ERR_ROBOT,
                label::INVALID_INPUT,
                kind::INVALID_ROBOT,
                e.to_string(),
            )
        })?;
        boxed(slot, KpRobot { robot });
        Ok(())
    })
}

/// Frees a plan (NULL is ignored).
///
/// # Safety
/// `plan` is NULL or a live plan not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_plan_free(plan: *mut KpPlan) {
    free_handle(plan);
}

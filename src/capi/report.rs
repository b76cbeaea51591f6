//! The checker's report: [`KpReport`] with [`kp_report_summary`], [`kp_report_violation`]
//! (kinds [`KpViolationKind`]), [`kp_report_json`], [`kp_report_free`].

use std::ffi::{CString, c_char};

use super::args::{copy_out, free_handle, handle};
use super::labels::{kind, label};
use super::status::{Failure, boundary, c_string};
use super::types::kp_pose;
use super::*;
use crate::check::{FeasibilityReport, ViolationKind};

/// What breaks in a checked path (DESIGN §7; the names of [`crate::check::ViolationKind`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KpViolationKind {
    /// The first pose is not the requested start.
    KP_VIOLATION_START_MISMATCH = 0,
    /// Motion not along the heading (the nonholonomic constraint).
    KP_VIOLATION_LATERAL_MOTION = 1,
    /// Consecutive poses too far apart to be one motion.
    KP_VIOLATION_POSE_JUMP = 2,
    /// A car rotates in place.
    KP_VIOLATION_ROTATION_IN_PLACE_FORBIDDEN = 3,
    /// The path reverses but the robot may not.
    KP_VIOLATION_REVERSE_FORBIDDEN = 4,
    /// Tighter than the steering allows.
    KP_VIOLATION_CURVATURE_EXCEEDED = 5,
    /// The footprint hits an obstacle.
    KP_VIOLATION_COLLISION = 6,
    /// The footprint leaves the map.
    KP_VIOLATION_OUT_OF_MAP = 7,
    /// The footprint enters unknown space.
    KP_VIOLATION_UNKNOWN_SPACE = 8,
    /// Time stamps do not increase.
    KP_VIOLATION_TIME_NOT_INCREASING = 9,
    /// Speed above its limit.
    KP_VIOLATION_SPEED_EXCEEDED = 10,
    /// Acceleration or deceleration above its limit.
    KP_VIOLATION_ACCEL_EXCEEDED = 11,
    /// A wheel speed above its limit.
    KP_VIOLATION_WHEEL_SPEED_EXCEEDED = 12,
    /// A wheel acceleration above its limit.
    KP_VIOLATION_WHEEL_ACCEL_EXCEEDED = 13,
    /// Yaw rate above its limit.
    KP_VIOLATION_YAW_RATE_EXCEEDED = 14,
    /// Steering rate above its limit.
    KP_VIOLATION_STEER_RATE_EXCEEDED = 15,
    /// Lateral acceleration above its limit.
    KP_VIOLATION_LATERAL_ACCEL_EXCEEDED = 16,
    /// The commands do not reproduce the poses.
    KP_VIOLATION_COMMAND_MISMATCH = 17,
    /// The last pose is not the requested goal.
    KP_VIOLATION_GOAL_MISMATCH = 18,
}

fn kp_violation_kind(k: ViolationKind) -> KpViolationKind {
    use KpViolationKind as K;
    match k {
        ViolationKind::StartMismatch => K::KP_VIOLATION_START_MISMATCH,
        ViolationKind::LateralMotion => K::KP_VIOLATION_LATERAL_MOTION,
        ViolationKind::PoseJump => K::KP_VIOLATION_POSE_JUMP,
        ViolationKind::RotationInPlaceForbidden => K::KP_VIOLATION_ROTATION_IN_PLACE_FORBIDDEN,
        ViolationKind::ReverseForbidden => K::KP_VIOLATION_REVERSE_FORBIDDEN,
        ViolationKind::CurvatureExceeded => K::KP_VIOLATION_CURVATURE_EXCEEDED,
        ViolationKind::Collision => K::KP_VIOLATION_COLLISION,
        ViolationKind::OutOfMap => K::KP_VIOLATION_OUT_OF_MAP,
        ViolationKind::UnknownSpace => K::KP_VIOLATION_UNKNOWN_SPACE,
        ViolationKind::TimeNotIncreasing => K::KP_VIOLATION_TIME_NOT_INCREASING,
        ViolationKind::SpeedExceeded => K::KP_VIOLATION_SPEED_EXCEEDED,
        ViolationKind::AccelExceeded => K::KP_VIOLATION_ACCEL_EXCEEDED,
        ViolationKind::WheelSpeedExceeded => K::KP_VIOLATION_WHEEL_SPEED_EXCEEDED,
        ViolationKind::WheelAccelExceeded => K::KP_VIOLATION_WHEEL_ACCEL_EXCEEDED,
        ViolationKind::YawRateExceeded => K::KP_VIOLATION_YAW_RATE_EXCEEDED,
        ViolationKind::SteerRateExceeded => K::KP_VIOLATION_STEER_RATE_EXCEEDED,
        ViolationKind::LateralAccelExceeded => K::KP_VIOLATION_LATERAL_ACCEL_EXCEEDED,
        ViolationKind::CommandMismatch => K::KP_VIOLATION_COMMAND_MISMATCH,
        ViolationKind::GoalMismatch => K::KP_VIOLATION_GOAL_MISMATCH,
    }
}

/// The verdict in numbers.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpReportSummary {
    /// 1 when the path is feasible (no violation), 0 otherwise.
    pub feasible: u32,
    /// Number of violations ([`kp_report_violation`]); runs of similar consecutive ones count
    /// once.
    pub violation_count: usize,
    /// Poses checked.
    pub poses: usize,
    /// 1 when time stamps were checked.
    pub timed: u32,
    /// Distance travelled by the reference point, metres.
    pub length_m: f64,
    /// Duration, seconds (NaN when untimed).
    pub duration_s: f64,
    /// Gear changes.
    pub cusps: usize,
    /// Smallest clearance lower bound of the swept checks, metres (negative when colliding;
    /// NaN when unknown).
    pub min_clearance_m: f64,
}

/// One violation (or a run of `count` similar consecutive ones). The strings belong to the
/// report and live until [`kp_report_free`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpViolation {
    /// What breaks.
    pub kind: KpViolationKind,
    /// The kind as written in reports (`"collision"`, ...).
    pub kind_name: *const c_char,
    /// The DESIGN §7 label: `"planning_error"` or `"control_error"`.
    pub label: *const c_char,
    /// First pose index where it breaks.
    pub index: usize,
    /// Last pose index of the run.
    pub end_index: usize,
    /// Index where `value` was reached.
    pub worst_index: usize,
    /// Consecutive motions or samples in the run.
    pub count: usize,
    /// Distance travelled where it breaks, metres.
    pub s_m: f64,
    /// The worst value, in `unit` (collisions: signed clearance, negative = depth).
    pub value: f64,
    /// The limit, in `unit`.
    pub limit: f64,
    /// The unit of `value` and `limit`.
    pub unit: *const c_char,
    /// 1 when `pose` is set (where it breaks; for swept hits the first contact found).
    pub has_pose: u32,
    /// The pose where it breaks (zeros when `has_pose == 0`).
    pub pose: KpPose,
    /// One sentence with the values.
    pub message: *const c_char,
}

/// A feasibility report (opaque).
pub struct KpReport {
    report: FeasibilityReport,
    /// kind name, label, unit, message of each violation.
    strings: Vec<[CString; 4]>,
    /// The report as JSON (the schema of `kinoplan check`), NUL-terminated.
    json: Vec<u8>,
}

impl KpReport {
    /// The report with the C strings of its violations and its JSON.
    pub(super) fn new(report: FeasibilityReport) -> Result<Self, Failure> {
        let strings = report
            .violations
            .iter()
            .map(|v| {
                [
                    c_string(v.kind.name()),
                    c_string(v.label.name()),
                    c_string(v.unit),
                    c_string(&v.message),
                ]
            })
            .collect();
        let mut json = serde_json::to_string_pretty(&report)
            .map_err(|e| {
                Failure::new(
                    KpStatus::KP_ERR_INTERNAL,
                    label::EVALUATION_ERROR,
                    kind::INTERNAL,
                    e.to_string(),
                )
            })?
            .replace('\0', "?")
            .into_bytes();
        json.push(0);
        Ok(Self {
            report,
            strings,
            json,
        })
    }
}

/// Writes the report's numbers into `*summary`.
///
/// # Safety
/// `report` is a live report; `summary` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_report_summary(
    report: *const KpReport,
    summary: *mut KpReportSummary,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let r = &unsafe { handle(report, "report") }?.report;
        let summary = unsafe { summary.as_mut() }.ok_or_else(|| Failure::null("summary"))?;
        *summary = KpReportSummary {
            feasible: u32::from(r.feasible),
            violation_count: r.violations.len(),
            poses: r.poses,
            timed: u32::from(r.timed),
            length_m: r.length_m,
            duration_s: r.duration_s.unwrap_or(f64::NAN),
            cusps: r.cusps,
            min_clearance_m: r.margins.min_clearance_m.unwrap_or(f64::NAN),
        };
        Ok(())
    })
}

/// Writes violation `index` (0-based, in path order) into `*violation`; an index at or past
/// the count is [`KpStatus::KP_ERR_INVALID_ARGUMENT`].
///
/// # Safety
/// `report` is a live report; `violation` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_report_violation(
    report: *const KpReport,
    index: usize,
    violation: *mut KpViolation,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let rep = unsafe { handle(report, "report") }?;
        let out = unsafe { violation.as_mut() }.ok_or_else(|| Failure::null("violation"))?;
        let (Some(v), Some(s)) = (rep.report.violations.get(index), rep.strings.get(index)) else {
            return Err(Failure::invalid(
                kind::INDEX_OUT_OF_RANGE,
                format!(
                    "violation index {index} but the report has {} violations",
                    rep.report.violations.len()
                ),
            ));
        };
        *out = KpViolation {
            kind: kp_violation_kind(v.kind),
            kind_name: s[0].as_ptr(),
            label: s[1].as_ptr(),
            index: v.index,
            end_index: v.end_index,
            worst_index: v.worst_index,
            count: v.count,
            s_m: v.s_m,
            value: v.value,
            limit: v.limit,
            unit: s[2].as_ptr(),
            has_pose: u32::from(v.pose.is_some()),
            pose: v.pose.as_ref().map_or(
                KpPose {
                    x_m: 0.0,
                    y_m: 0.0,
                    theta_rad: 0.0,
                },
                kp_pose,
            ),
            message: s[3].as_ptr(),
        };
        Ok(())
    })
}

/// Copies the report as JSON (schema `kinoplan/check/v1`, as `kinoplan check` prints it) into
/// `out[0..capacity]`, NUL-terminated; `*len` gets the bytes needed including the NUL (length
/// query and errors as [`kp_plan_path`]).
///
/// # Safety
/// `report` is a live report; `out` is NULL or valid for `capacity` writes; `len` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_report_json(
    report: *const KpReport,
    out: *mut c_char,
    capacity: usize,
    len: *mut usize,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract; c_char and u8 have the same layout.
        let rep = unsafe { handle(report, "report") }?;
        unsafe { copy_out(&rep.json, out.cast::<u8>(), capacity, len) }
    })
}

/// Frees a report (NULL is ignored).
///
/// # Safety
/// `report` is NULL or a live report not used afterwards (its violation strings die with it).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_report_free(report: *mut KpReport) {
    free_handle(report);
}

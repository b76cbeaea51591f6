//! Robots: [`kp_robot_from_file`], [`kp_robot_from_toml`], [`kp_robot_info`],
//! [`kp_robot_free`].

use std::ffi::c_char;

use super::args::{boxed, free_handle, handle, out_slot, str_arg};
use super::labels::{kind, label};
use super::status::{Failure, boundary};
use super::*;
use crate::robot::{Platform, Robot, load_robot};

/// A robot model (opaque).
pub struct KpRobot {
    pub(super) robot: Robot,
}

/// What a robot is, in numbers.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpRobotInfo {
    /// 0 = differential drive, 1 = car-like.
    pub model: u32,
    /// 1 when the robot may drive in reverse.
    pub allows_reverse: u32,
    /// 1 when the robot can rotate in place (differential drive).
    pub can_rotate_in_place: u32,
    /// Minimum turning radius R_min, metres (0 for a differential drive).
    pub min_turn_radius_m: f64,
    /// Largest distance of a footprint point from the reference point, metres.
    pub max_radius_m: f64,
}

/// Loads a robot file (TOML, DESIGN §4).
///
/// # Safety
/// `path` is a NUL-terminated string; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_robot_from_file(
    path: *const c_char,
    out: *mut *mut KpRobot,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let path = unsafe { str_arg(path, "path") }?;
        let robot = load_robot(std::path::Path::new(path)).map_err(|e| {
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

/// Parses a robot from TOML text (the robot file format of DESIGN §4).
///
/// # Safety
/// `toml` is a NUL-terminated string; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_robot_from_toml(
    toml: *const c_char,
    out: *mut *mut KpRobot,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let text = unsafe { str_arg(toml, "toml") }?;
        let robot = Robot::from_toml_str(text, "<robot toml>").map_err(|e| {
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

/// Writes what the robot is into `*info`.
///
/// # Safety
/// `robot` is NULL or a live robot; `info` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_robot_info(robot: *const KpRobot, info: *mut KpRobotInfo) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let robot = &unsafe { handle(robot, "robot") }?.robot;
        let info = unsafe { info.as_mut() }.ok_or_else(|| Failure::null("info"))?;
        *info = KpRobotInfo {
            model: match robot.platform {
                Platform::DiffDrive(_) => 0,
                Platform::Car(_) => 1,
            },
            allows_reverse: u32::from(robot.platform.allows_reverse()),
            can_rotate_in_place: u32::from(robot.platform.can_rotate_in_place()),
            min_turn_radius_m: robot.as_car().map_or(0.0, |c| c.min_turn_radius_m()),
            max_radius_m: robot.footprint.max_radius_m(),
        };
        Ok(())
    })
}

/// Frees a robot (NULL is ignored).
///
/// # Safety
/// `robot` is NULL or a live robot not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_robot_free(robot: *mut KpRobot) {
    free_handle(robot);
}

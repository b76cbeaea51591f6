//! The boundary: panics and NULL arguments become statuses.

use super::*;
use crate::capi::status::boundary;

#[test]
fn a_panic_becomes_a_status() {
    let status = boundary(|| panic!("boom"));
    assert_eq!(status, KpStatus::KP_ERR_PANIC);
    assert_eq!(last_kind(), "panic");
    // SAFETY: never NULL.
    let msg = unsafe { CStr::from_ptr(kp_last_error_message()) }.to_string_lossy();
    assert!(msg.contains("boom"), "{msg}");
}

#[test]
fn null_arguments_are_errors() {
    let mut robot: *mut KpRobot = ptr::null_mut();
    // SAFETY: NULL string, valid out.
    let s = unsafe { kp_robot_from_toml(ptr::null(), &mut robot) };
    assert_eq!(s, KpStatus::KP_ERR_NULL_POINTER);
    assert!(robot.is_null());
    // SAFETY: NULL out.
    let s = unsafe { kp_robot_from_toml(c"name = 1".as_ptr(), ptr::null_mut()) };
    assert_eq!(s, KpStatus::KP_ERR_NULL_POINTER);
    let mut len = 7usize;
    // SAFETY: NULL plan.
    let s = unsafe { kp_plan_path(ptr::null(), ptr::null_mut(), 0, &mut len) };
    assert_eq!(s, KpStatus::KP_ERR_NULL_POINTER);
}

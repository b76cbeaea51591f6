//! Unit tests of the C ABI, one file per concern of the module; the shared helpers (a disk
//! robot's planner, planning into a path, the last error) are here.

use std::ffi::{CStr, CString};
use std::ptr;

use super::*;

mod check;

mod plan;

mod planner;

mod status;

mod validity;

mod world;

fn last_kind() -> String {
    // SAFETY: never NULL, NUL-terminated.
    unsafe { CStr::from_ptr(kp_last_error_kind()) }
        .to_string_lossy()
        .into_owned()
}

fn last_label() -> String {
    // SAFETY: never NULL, NUL-terminated.
    unsafe { CStr::from_ptr(kp_last_error_label()) }
        .to_string_lossy()
        .into_owned()
}

fn pose(x_m: f64, y_m: f64, theta_rad: f64) -> KpPose {
    KpPose {
        x_m,
        y_m,
        theta_rad,
    }
}

const DISK: &str = r#"name = "disk"
model = "diff-drive"
footprint_radius_m = 0.1
[diff_drive]
wheel_radius_m = 0.05
track_width_m = 0.2
max_wheel_speed_radps = 10.0
max_wheel_accel_radps2 = 20.0
reverse = true
max_speed_mps = 0.3
"#;

/// A planner for the disk robot in a free 4 m x 4 m world.
fn disk_planner() -> *mut KpPlanner {
    let text = CString::new(DISK).expect("no NUL");
    let mut robot: *mut KpRobot = ptr::null_mut();
    // SAFETY: valid arguments.
    assert_eq!(
        unsafe { kp_robot_from_toml(text.as_ptr(), &mut robot) },
        KpStatus::KP_OK
    );
    let data = vec![0u8; 40 * 40];
    let spec = kp_grid_spec_default(40, 40, 0.1, 0.0, 0.0);
    let mut world: *mut KpWorld = ptr::null_mut();
    // SAFETY: valid buffers.
    let s = unsafe { kp_world_from_occupancy(data.as_ptr(), data.len(), &spec, &mut world) };
    assert_eq!(s, KpStatus::KP_OK);
    let mut planner: *mut KpPlanner = ptr::null_mut();
    // SAFETY: live handles, freed once.
    unsafe {
        let s = kp_planner_new(
            robot,
            world,
            c"time_budget_ms = 20000".as_ptr(),
            &mut planner,
        );
        assert_eq!(s, KpStatus::KP_OK, "{}", last_kind());
        kp_robot_free(robot);
        kp_world_free(world);
    }
    planner
}

fn plan_path(
    planner: *const KpPlanner,
    start: KpPose,
    goal: KpPose,
) -> Result<Vec<KpPathSample>, KpStatus> {
    let mut plan: *mut KpPlan = ptr::null_mut();
    // SAFETY: a live planner.
    let s = unsafe {
        kp_plan(
            planner,
            start,
            goal,
            ptr::null(),
            0.0,
            ptr::null(),
            &mut plan,
        )
    };
    if s != KpStatus::KP_OK {
        assert!(plan.is_null());
        return Err(s);
    }
    let mut n = 0usize;
    // SAFETY: a live plan; length query, then a buffer of n samples.
    unsafe {
        assert_eq!(
            kp_plan_path(plan, ptr::null_mut(), 0, &mut n),
            KpStatus::KP_OK
        );
        let mut buf = vec![
            KpPathSample {
                pose: start,
                s_m: 0.0,
                kappa_per_m: 0.0,
                motion: KpMotionKind::KP_MOTION_FORWARD,
            };
            n
        ];
        assert_eq!(
            kp_plan_path(plan, buf.as_mut_ptr(), n, &mut n),
            KpStatus::KP_OK
        );
        kp_plan_free(plan);
        Ok(buf)
    }
}

//! Plans and profiled paths: buffers, the independent check of a plan, a plan failing it.

use super::*;
use crate::capi::plan::kp_plan_of_outcome;
use crate::capi::status::boundary;
use crate::check::CheckOptions;
use crate::geom::Pose2;
use crate::planner::PlanStatus;
use crate::problem::GoalTolerance;
use crate::problem::{Budget, PlanningProblem};
use crate::profile::{ProfileOptions, profile_path};

fn plan_check(plan: *const KpPlan) -> KpPlanCheck {
    let mut c = KpPlanCheck {
        checked: 7,
        feasible: 7,
        path_violations: 7,
        trajectory_violations: 7,
        min_clearance_m: -1.0,
        check_ms: -1.0,
    };
    // SAFETY: a live plan, a writable summary.
    assert_eq!(unsafe { kp_plan_check(plan, &mut c) }, KpStatus::KP_OK);
    c
}

#[test]
fn small_buffers_report_the_needed_length() {
    let robot = r#"name = "disk"
model = "diff-drive"
footprint_radius_m = 0.1
[diff_drive]
wheel_radius_m = 0.05
track_width_m = 0.2
max_wheel_speed_radps = 10.0
max_wheel_accel_radps2 = 20.0
reverse = true
"#;
    let text = CString::new(robot).expect("no NUL");
    let mut r: *mut KpRobot = ptr::null_mut();
    // SAFETY: valid arguments.
    assert_eq!(
        unsafe { kp_robot_from_toml(text.as_ptr(), &mut r) },
        KpStatus::KP_OK
    );
    let poses = [
        KpPose {
            x_m: 0.0,
            y_m: 0.0,
            theta_rad: 0.0,
        },
        KpPose {
            x_m: 0.5,
            y_m: 0.0,
            theta_rad: 0.0,
        },
        KpPose {
            x_m: 1.0,
            y_m: 0.0,
            theta_rad: 0.0,
        },
    ];
    let mut plan: *mut KpPlan = ptr::null_mut();
    // SAFETY: valid arguments.
    let s = unsafe { kp_profile_poses(r, poses.as_ptr(), poses.len(), &mut plan) };
    assert_eq!(s, KpStatus::KP_OK, "{}", last_kind());
    let mut len = 0usize;
    // SAFETY: a live plan; length query.
    let s = unsafe { kp_plan_trajectory(plan, ptr::null_mut(), 0, &mut len) };
    assert_eq!(s, KpStatus::KP_OK);
    assert!(len >= 2, "{len}");
    let mut buf = vec![
        KpTrajectorySample {
            t_s: 0.0,
            pose: poses[0],
            s_m: 0.0,
            v_mps: 0.0,
            omega_radps: 0.0,
            wheel_left_radps: 0.0,
            wheel_right_radps: 0.0,
            steer_rad: 0.0,
            motion: KpMotionKind::KP_MOTION_ROTATE,
        };
        len
    ];
    let mut got = 0usize;
    // SAFETY: a buffer of len - 1 elements.
    let s = unsafe { kp_plan_trajectory(plan, buf.as_mut_ptr(), len - 1, &mut got) };
    assert_eq!(s, KpStatus::KP_ERR_BUFFER_TOO_SMALL);
    assert_eq!(got, len);
    // SAFETY: a buffer of len elements.
    let s = unsafe { kp_plan_trajectory(plan, buf.as_mut_ptr(), len, &mut got) };
    assert_eq!(s, KpStatus::KP_OK);
    let last = buf[len - 1];
    assert!((last.pose.x_m - 1.0).abs() < 1e-9, "{last:?}");
    assert!(last.t_s > 0.0 && last.steer_rad.is_nan());
    assert_eq!(buf[0].motion, KpMotionKind::KP_MOTION_FORWARD);
    // SAFETY: live handles, freed once.
    unsafe {
        kp_plan_free(plan);
        kp_robot_free(r);
    }
}

/// Issue 14, hole 5: `kp_plan` runs the independent check (the pipeline `kinoplan plan`
/// runs) and reports it; the plan it hands out passes that check, including the tiny
/// start rotation of hole 4 that the check used to reject.
#[test]
fn kp_plan_reports_the_independent_check_of_its_plan() {
    let planner = disk_planner();
    for start in [
        pose(0.5, 2.0, 0.0),
        pose(0.5, 2.0, 3e-5),
        pose(0.5, 2.0, 1.0),
    ] {
        let mut plan: *mut KpPlan = ptr::null_mut();
        // SAFETY: a live planner, a valid out slot.
        let s = unsafe {
            kp_plan(
                planner,
                start,
                pose(3.5, 2.0, 0.0),
                ptr::null(),
                0.0,
                ptr::null(),
                &mut plan,
            )
        };
        assert_eq!(s, KpStatus::KP_OK, "{start:?}: {}", last_kind());
        let c = plan_check(plan);
        assert_eq!((c.checked, c.feasible), (1, 1), "{start:?}");
        assert_eq!((c.path_violations, c.trajectory_violations), (0, 0));
        assert!(c.min_clearance_m > 0.0 && c.check_ms >= 0.0, "{c:?}");
        // The plan handed out passes the checker run afresh on it.
        // SAFETY: a live plan.
        let p = unsafe { &*plan };
        let kp = unsafe { &*planner };
        let again = crate::check::check_plan(
            kp.planner.robot(),
            kp.planner.checker(),
            &p.source_path,
            Some(&p.source_trajectory),
            None,
            &CheckOptions::default(),
        )
        .expect("the check runs");
        assert!(
            again.feasible,
            "{start:?}: {:?}",
            again.trajectory.map(|t| t.violations)
        );
        // SAFETY: a live plan, freed once.
        unsafe { kp_plan_free(plan) };
    }
    // A profiled path was never checked, and says so.
    let robot = {
        let text = CString::new(DISK).expect("no NUL");
        let mut r: *mut KpRobot = ptr::null_mut();
        // SAFETY: valid arguments.
        assert_eq!(
            unsafe { kp_robot_from_toml(text.as_ptr(), &mut r) },
            KpStatus::KP_OK
        );
        r
    };
    let poses = [pose(0.5, 2.0, 0.0), pose(1.5, 2.0, 0.0)];
    let mut profiled: *mut KpPlan = ptr::null_mut();
    // SAFETY: live robot, two poses.
    assert_eq!(
        unsafe { kp_profile_poses(robot, poses.as_ptr(), 2, &mut profiled) },
        KpStatus::KP_OK
    );
    let c = plan_check(profiled);
    assert_eq!((c.checked, c.feasible), (0, 0));
    // SAFETY: NULL check argument; then live handles freed once.
    unsafe {
        let null_check = kp_plan_check(profiled, ptr::null_mut());
        assert_eq!(null_check, KpStatus::KP_ERR_NULL_POINTER);
        kp_plan_free(profiled);
        kp_robot_free(robot);
        kp_planner_free(planner);
    }
}

/// Issue 14, hole 5: a plan whose independent check fails is never handed out as
/// `KP_OK`: the C ABI's verdict on the pipeline's outcome is
/// `KP_ERR_SELF_CHECK_FAILED` with the failure in the last-error getters. The failing
/// check is the checker's honest verdict on a plan with one sample 5 cm sideways.
#[test]
fn a_plan_failing_its_check_is_never_ok() {
    let planner = disk_planner();
    // SAFETY: a live planner.
    let p = &unsafe { &*planner }.planner;
    let problem = PlanningProblem::new(
        Pose2::new(0.5, 2.0, 0.0),
        Pose2::new(3.5, 2.0, 0.0),
        GoalTolerance::default(),
    );
    let good = p.solve(&problem, &Budget::default());
    assert_eq!(good.status, PlanStatus::Planned, "{:?}", good.failure);
    let mut plan = good.plan.expect("a plan");
    let k = plan.path.samples.len() / 2;
    plan.path.samples[k].pose.y += 0.05;
    let trajectory = profile_path(p.robot(), &plan.path, &ProfileOptions::default());
    let check = crate::check::check_plan(
        p.robot(),
        p.checker(),
        &plan.path,
        trajectory.as_ref().ok(),
        None,
        &CheckOptions::default(),
    );
    let outcome = p.outcome_of_stages(
        &problem,
        plan,
        trajectory,
        check,
        crate::planner::StageTimings::default(),
    );
    assert_eq!(outcome.status, PlanStatus::SelfCheckFailed);
    let mut handed_out = false;
    let status = boundary(|| {
        let plan = kp_plan_of_outcome(outcome)?;
        handed_out = true;
        drop(plan);
        Ok(())
    });
    assert_eq!(status, KpStatus::KP_ERR_SELF_CHECK_FAILED);
    assert!(!handed_out);
    assert_eq!(last_label(), "evaluation_error");
    assert_eq!(last_kind(), "self_check_failed");
    // SAFETY: never NULL, NUL-terminated.
    let msg = unsafe { CStr::from_ptr(kp_last_error_message()) }.to_string_lossy();
    assert!(msg.contains("lateral_motion"), "{msg}");
    // SAFETY: a live planner, freed once.
    unsafe { kp_planner_free(planner) };
}

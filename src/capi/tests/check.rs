//! Checking paths and trajectories from elsewhere, and their reports.

use super::*;
use crate::capi::check::check_options;
use crate::check::CheckOptions;

fn report_kinds(report: *const KpReport) -> Vec<(KpViolationKind, String)> {
    let mut sum = KpReportSummary {
        feasible: 0,
        violation_count: 0,
        poses: 0,
        timed: 0,
        length_m: 0.0,
        duration_s: 0.0,
        cusps: 0,
        min_clearance_m: 0.0,
    };
    // SAFETY: a live report; writable outputs.
    unsafe {
        assert_eq!(kp_report_summary(report, &mut sum), KpStatus::KP_OK);
        (0..sum.violation_count)
            .map(|i| {
                let mut v = std::mem::MaybeUninit::<KpViolation>::uninit();
                assert_eq!(
                    kp_report_violation(report, i, v.as_mut_ptr()),
                    KpStatus::KP_OK
                );
                let v = v.assume_init();
                (
                    v.kind,
                    CStr::from_ptr(v.label).to_string_lossy().into_owned(),
                )
            })
            .collect()
    }
}

#[test]
fn check_options_mirror_the_checker_and_are_used() {
    let d = CheckOptions::default();
    let o = kp_check_options_default();
    assert_eq!(check_options(Some(&o)), d);
    assert_eq!(o.max_step_m, d.max_step_m);
    assert_eq!(o.rest_at_ends, 1);
    let planner = disk_planner();
    // A 1 cm sideways jog in the middle of a straight: lateral motion by default.
    let jog = [
        pose(1.0, 2.0, 0.0),
        pose(1.2, 2.0, 0.0),
        pose(1.4, 2.01, 0.0),
        pose(1.6, 2.01, 0.0),
    ];
    let mut report: *mut KpReport = ptr::null_mut();
    // SAFETY: valid arrays; live handles freed once.
    unsafe {
        let s = kp_check_path_with_options(
            planner,
            jog.as_ptr(),
            ptr::null(),
            4,
            ptr::null(),
            &o,
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_OK);
        let kinds = report_kinds(report);
        assert!(
            kinds
                .iter()
                .any(|(k, l)| *k == KpViolationKind::KP_VIOLATION_LATERAL_MOTION
                    && l == "planning_error"),
            "{kinds:?}"
        );
        kp_report_free(report);
        let loose = KpCheckOptions {
            lateral_tolerance_m: 0.05,
            ..o
        };
        let s = kp_check_path_with_options(
            planner,
            jog.as_ptr(),
            ptr::null(),
            4,
            ptr::null(),
            &loose,
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_OK);
        assert_eq!(report_kinds(report), vec![]);
        kp_report_free(report);
        let bad = KpCheckOptions {
            max_step_m: 0.0,
            ..o
        };
        let s = kp_check_path_with_options(
            planner,
            jog.as_ptr(),
            ptr::null(),
            4,
            ptr::null(),
            &bad,
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_ERR_CHECK);
        assert_eq!(last_kind(), "invalid_check_options");
        assert!(report.is_null());
        kp_planner_free(planner);
    }
}

/// Issue 14 hole 1 through the C ABI: an axis-aligned straight whose end overlaps the one
/// occupied cell by 2 cm was reported feasible by `kp_check_path`.
#[test]
fn regression_kp_check_path_catches_a_straight_ending_in_a_cell() {
    let toml = CString::new(
        r#"name = "hole-1"
model = "diff-drive"
footprint_m = [[-0.3, -0.2], [0.5, -0.2], [0.5, 0.2], [-0.3, 0.2]]
[diff_drive]
wheel_radius_m = 0.1
track_width_m = 0.4
max_wheel_speed_radps = 10.0
max_wheel_accel_radps2 = 10.0
reverse = true
"#,
    )
    .expect("no NUL");
    let mut robot: *mut KpRobot = ptr::null_mut();
    let mut world: *mut KpWorld = ptr::null_mut();
    let mut planner: *mut KpPlanner = ptr::null_mut();
    // Row-major, row 0 at the bottom: column 120, row 120 (image row 79 of 200).
    let mut data = vec![0u8; 200 * 200];
    data[120 * 200 + 120] = 100;
    let spec = kp_grid_spec_default(200, 200, 0.05, 0.0, 0.0);
    let path = [pose(5.119, 5.82, 0.0), pose(5.557, 5.82, 0.0)];
    let mut report: *mut KpReport = ptr::null_mut();
    // SAFETY: valid buffers and strings; live handles freed once.
    unsafe {
        assert_eq!(
            kp_robot_from_toml(toml.as_ptr(), &mut robot),
            KpStatus::KP_OK
        );
        let s = kp_world_from_occupancy(data.as_ptr(), data.len(), &spec, &mut world);
        assert_eq!(s, KpStatus::KP_OK);
        assert_eq!(
            kp_planner_new(robot, world, ptr::null(), &mut planner),
            KpStatus::KP_OK,
            "{}",
            last_kind()
        );
        let s = kp_check_path(
            planner,
            path.as_ptr(),
            ptr::null(),
            2,
            ptr::null(),
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_OK);
        let kinds = report_kinds(report);
        assert_eq!(
            kinds,
            vec![(
                KpViolationKind::KP_VIOLATION_COLLISION,
                "planning_error".to_string()
            )]
        );
        kp_report_free(report);
        kp_planner_free(planner);
        kp_robot_free(robot);
        kp_world_free(world);
    }
}

#[test]
fn trajectories_are_checked_against_actuator_limits() {
    let planner = disk_planner();
    // The kinoplan profile of a 2 m straight: feasible; four times as fast: too fast.
    let poses: Vec<KpPose> = (0..=8)
        .map(|i| pose(1.0 + 0.25 * f64::from(i), 2.0, 0.0))
        .collect();
    let mut plan: *mut KpPlan = ptr::null_mut();
    // SAFETY: valid arrays; live handles freed once.
    unsafe {
        // SAFETY: a live planner.
        let robot = KpRobot {
            robot: (*planner).planner.robot().clone(),
        };
        assert_eq!(
            kp_profile_poses(&robot, poses.as_ptr(), poses.len(), &mut plan),
            KpStatus::KP_OK
        );
        let mut m = 0usize;
        assert_eq!(
            kp_plan_trajectory(plan, ptr::null_mut(), 0, &mut m),
            KpStatus::KP_OK
        );
        let mut traj = vec![std::mem::zeroed::<KpTrajectorySample>(); m];
        assert_eq!(
            kp_plan_trajectory(plan, traj.as_mut_ptr(), m, &mut m),
            KpStatus::KP_OK
        );
        kp_plan_free(plan);
        let timed: Vec<KpTimedPose> = traj
            .iter()
            .map(|s| KpTimedPose {
                t_s: s.t_s,
                pose: s.pose,
            })
            .collect();
        let mut report: *mut KpReport = ptr::null_mut();
        let s = kp_check_trajectory(
            planner,
            timed.as_ptr(),
            m,
            ptr::null(),
            ptr::null(),
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_OK);
        assert_eq!(report_kinds(report), vec![]);
        kp_report_free(report);
        let fast: Vec<KpTimedPose> = timed
            .iter()
            .map(|s| KpTimedPose {
                t_s: s.t_s / 4.0,
                ..*s
            })
            .collect();
        let s = kp_check_trajectory(
            planner,
            fast.as_ptr(),
            m,
            ptr::null(),
            ptr::null(),
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_OK);
        let kinds = report_kinds(report);
        assert!(
            kinds
                .iter()
                .any(|(k, l)| *k == KpViolationKind::KP_VIOLATION_SPEED_EXCEEDED
                    && l == "control_error"),
            "{kinds:?}"
        );
        kp_report_free(report);
        // NaN time, NULL samples, no samples: the check cannot run.
        let mut nan = timed.clone();
        nan[2].t_s = f64::NAN;
        let s = kp_check_trajectory(
            planner,
            nan.as_ptr(),
            m,
            ptr::null(),
            ptr::null(),
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_ERR_CHECK);
        assert_eq!(last_kind(), "invalid_check_input");
        assert!(report.is_null());
        let s = kp_check_trajectory(
            planner,
            ptr::null(),
            m,
            ptr::null(),
            ptr::null(),
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_ERR_NULL_POINTER);
        let s = kp_check_trajectory(
            planner,
            timed.as_ptr(),
            0,
            ptr::null(),
            ptr::null(),
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_ERR_CHECK);
        let s = kp_check_trajectory(
            ptr::null(),
            timed.as_ptr(),
            m,
            ptr::null(),
            ptr::null(),
            &mut report,
        );
        assert_eq!(s, KpStatus::KP_ERR_NULL_POINTER);
        kp_planner_free(planner);
    }
}

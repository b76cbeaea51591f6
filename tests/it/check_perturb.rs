//! Perturbation tests on feasible planned paths: each perturbation is caught with the right
//! kind, and the unperturbed plan and its velocity profile pass.

use crate::common::check::{box_world, checker, robot};
use kinoplan::Pose2;
use kinoplan::check::{
    CheckOptions, FeasibilityReport, Label, ViolationKind, check_path, check_plan, check_trajectory,
};
use kinoplan::map::World;
use kinoplan::path::{Motion, Path, TimedPose};
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::profile::{ProfileOptions, Trajectory, profile_path};
use kinoplan::robot::kinematics::integrate_exact;
use kinoplan::robot::{Platform, Robot};

/// A 14 m x 8 m room with a wall from the bottom, leaving a passage at the top.
fn room() -> World {
    box_world(
        [0.0, 0.0, 14.0, 8.0],
        &[[6.5, 0.0, 7.5, 4.5], [10.5, 5.5, 11.5, 8.0]],
    )
}

fn plan(robot: &Robot, world: &World, start: Pose2, goal: Pose2) -> Path {
    let planner =
        Planner::new(robot.clone(), world.clone(), PlannerConfig::default()).expect("planner");
    let plan = planner
        .plan(start, goal, GoalTolerance::default(), &Budget::default())
        .expect("a plan in the room");
    plan.path
}

fn untimed(path: &Path) -> Vec<TimedPose> {
    path.samples
        .iter()
        .map(|s| TimedPose {
            pose: s.pose,
            t_s: None,
        })
        .collect()
}

fn check(robot: &Robot, world: &World, poses: &[TimedPose]) -> FeasibilityReport {
    check_path(
        robot,
        &checker(robot, world),
        poses,
        None,
        &CheckOptions::default(),
    )
    .unwrap()
}

fn first_kind(r: &FeasibilityReport) -> ViolationKind {
    assert!(!r.feasible, "expected a violation");
    r.first().unwrap().kind
}

/// The path rebuilt with every heading change scaled by `factor` (same lengths).
fn scale_curvature(path: &Path, factor: f64) -> Vec<TimedPose> {
    let mut p = path.samples[0].pose;
    let mut out = vec![TimedPose { pose: p, t_s: None }];
    for w in path.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        p = match (a.motion, a.kappa_per_m) {
            (Motion::Rotate, _) | (_, None) => {
                let d = kinoplan::geom::angle_diff(b.pose.theta, a.pose.theta);
                Pose2::new(p.x, p.y, p.theta + factor * d).normalized()
            }
            (m, Some(k)) => {
                let len = b.s_m - a.s_m;
                let v = m.sign();
                integrate_exact(p, v, v * k * factor, len)
            }
        };
        out.push(TimedPose { pose: p, t_s: None });
    }
    out
}

fn car_case() -> (Robot, World, Path) {
    let car = robot("small-ackermann");
    let world = room();
    let path = plan(
        &car,
        &world,
        Pose2::new(2.0, 2.0, 0.0),
        Pose2::new(12.5, 2.0, std::f64::consts::PI),
    );
    (car, world, path)
}

fn diff_case() -> (Robot, World, Path) {
    let dd = robot("warehouse-amr");
    let world = room();
    let path = plan(
        &dd,
        &world,
        Pose2::new(2.0, 2.0, 0.0),
        Pose2::new(12.5, 2.0, -std::f64::consts::FRAC_PI_2),
    );
    (dd, world, path)
}

fn assert_plan_and_profile_pass(robot: &Robot, world: &World, path: &Path) -> Trajectory {
    let c = checker(robot, world);
    let own = CheckOptions {
        own_plan: true,
        ..CheckOptions::default()
    };
    let r = check_path(robot, &c, &untimed(path), None, &own).unwrap();
    assert!(r.feasible, "planned path: {}", r.summary());
    assert!((r.length_m - path.length_m()).abs() < 1e-6 * path.length_m());
    assert_eq!(r.cusps, path.cusps());
    let traj = profile_path(robot, path, &ProfileOptions::default()).expect("a profile");
    let r = check_trajectory(robot, &c, &traj, None, &own).unwrap();
    assert!(r.feasible, "profiled trajectory: {}", r.summary());
    assert!(r.margins.max_speed_fraction.unwrap() > 0.5);
    let both = check_plan(robot, &c, path, Some(&traj), None, &CheckOptions::default()).unwrap();
    assert!(both.feasible && both.path.feasible);
    assert_eq!(
        both.trajectory.as_ref().map(|t| t.poses),
        Some(traj.samples.len())
    );
    traj
}

#[test]
fn planned_car_path_and_profile_pass_and_perturbations_are_caught() {
    let (car, world, path) = car_case();
    assert!(
        path.max_abs_kappa_per_m() > 0.9 * car.platform.max_curvature_per_m(),
        "the plan turns tightly"
    );
    assert_plan_and_profile_pass(&car, &world, &path);

    // Curvature scaled by 1.1.
    let r = check(&car, &world, &scale_curvature(&path, 1.1));
    assert_eq!(
        first_kind(&r),
        ViolationKind::CurvatureExceeded,
        "{}",
        r.summary()
    );
    // Scaled by 0.98 it is still drivable kinematically (it may end elsewhere).
    let r = check(&car, &world, &scale_curvature(&path, 0.98));
    assert!(!r.has(ViolationKind::CurvatureExceeded), "{}", r.summary());

    // A 10 % longer wheelbase.
    let mut longer = car.clone();
    if let Platform::Car(c) = &mut longer.platform {
        c.wheelbase_m *= 1.1;
    }
    let r = check(&longer, &world, &untimed(&path));
    assert_eq!(
        first_kind(&r),
        ViolationKind::CurvatureExceeded,
        "{}",
        r.summary()
    );
    assert_eq!(r.first().unwrap().label, Label::PlanningError);
    // As the plan's own final check: an evaluation error.
    let c_longer = checker(&longer, &world);
    let own = check_plan(
        &longer,
        &c_longer,
        &path,
        None,
        None,
        &CheckOptions::default(),
    )
    .unwrap();
    assert!(!own.feasible && own.trajectory.is_none());
    assert_eq!(own.path.first().unwrap().label, Label::EvaluationError);

    // One pose 5 cm sideways.
    let mut shifted = untimed(&path);
    let k = shifted.len() / 2;
    let th = shifted[k].pose.theta;
    shifted[k].pose.x -= 0.05 * th.sin();
    shifted[k].pose.y += 0.05 * th.cos();
    let r = check(&car, &world, &shifted);
    assert_eq!(
        first_kind(&r),
        ViolationKind::LateralMotion,
        "{}",
        r.summary()
    );
    assert_eq!(r.first().unwrap().index, k - 1);
}

#[test]
fn planned_diff_drive_path_and_profile_pass_and_perturbations_are_caught() {
    let (dd, world, path) = diff_case();
    assert!(path.rotation_rad() > 0.5, "the plan rotates in place");
    let traj = assert_plan_and_profile_pass(&dd, &world, &path);

    // One pose 5 cm sideways.
    let mut shifted = untimed(&path);
    let k = shifted.len() / 3;
    let th = shifted[k].pose.theta;
    shifted[k].pose.x += 0.05 * th.sin();
    shifted[k].pose.y -= 0.05 * th.cos();
    let r = check(&dd, &world, &shifted);
    assert_eq!(
        first_kind(&r),
        ViolationKind::LateralMotion,
        "{}",
        r.summary()
    );
    assert_eq!(r.first().unwrap().index, k - 1);

    // Left and right wheel commands swapped.
    let mut swapped = traj.clone();
    for s in &mut swapped.samples {
        std::mem::swap(&mut s.wheel_left_radps, &mut s.wheel_right_radps);
    }
    let c = checker(&dd, &world);
    let r = check_trajectory(&dd, &c, &swapped, None, &CheckOptions::default()).unwrap();
    assert_eq!(
        first_kind(&r),
        ViolationKind::CommandMismatch,
        "{}",
        r.summary()
    );
    assert_eq!(r.first().unwrap().label, Label::ControlError);
    assert!(
        r.violations
            .iter()
            .all(|v| v.kind == ViolationKind::CommandMismatch)
    );

    // A wheel radius 10 % too small in the robot file: the same commands drive slower, so the
    // profile's wheel speeds no longer match its speeds.
    let mut small = dd.clone();
    if let Platform::DiffDrive(d) = &mut small.platform {
        d.wheel_radius_m *= 0.9;
    }
    let r = check_trajectory(&small, &c, &traj, None, &CheckOptions::default()).unwrap();
    assert!(
        r.has(ViolationKind::CommandMismatch) || r.has(ViolationKind::WheelSpeedExceeded),
        "{}",
        r.summary()
    );
}

/// Velocity profiles of hand-made paths with arcs, S-bends, rotations, cusps and steering
/// dwells pass the independent check (no false alarms on the project's own trajectories).
#[test]
fn profiles_of_hand_made_paths_pass() {
    use crate::common::check::{Piece, open_world, poses};
    let world = open_world([-40.0, -40.0, 40.0, 40.0]);
    let diff = vec![
        Piece::Arc(5.0, 0.0),
        Piece::Arc(std::f64::consts::PI, 0.5),
        Piece::Arc(2.0, 0.0),
        Piece::Arc(2.0, -0.8),
        Piece::Arc(2.0, 0.8),
        Piece::Turn(1.2),
        Piece::Arc(4.0, 0.0),
        Piece::Arc(-2.2, 0.3),
    ];
    for name in ["warehouse-amr", "turtlebot3-burger"] {
        let r = robot(name);
        let path = Path::from_poses(&poses(Pose2::new(0.0, 0.0, 0.0), &diff, 0.05)).unwrap();
        let traj = assert_plan_and_profile_pass(&r, &world, &path);
        assert!(
            traj.samples
                .iter()
                .any(|s| s.kappa_per_m.is_some_and(|k| k.abs() > 0.7))
        );
    }
    for name in ["compact-car", "small-ackermann", "tpcap-car"] {
        let r = robot(name);
        let k = 0.95 * r.platform.max_curvature_per_m();
        let scale = 1.0 / k;
        let car = vec![
            Piece::Arc(1.5 * scale, 0.0),
            Piece::Arc(1.0 * scale, k),
            Piece::Arc(-0.8 * scale, -k),
            Piece::Arc(-0.8 * scale, 0.0),
            Piece::Arc(1.0 * scale, 0.0),
        ];
        let path = Path::from_poses(&poses(Pose2::new(0.0, 0.0, 0.3), &car, 0.05)).unwrap();
        assert_eq!(path.cusps(), 2);
        assert_plan_and_profile_pass(&r, &world, &path);
    }
}

/// The profile of one robot checked against the same robot with one limit 10 % tighter:
/// each tightened limit is caught with its kind.
#[test]
fn tightened_limits_are_caught() {
    use crate::common::check::{Piece, open_world, poses};
    let world = open_world([-40.0, -40.0, 40.0, 40.0]);
    let c = |r: &Robot| checker(r, &world);
    let kinds_of = |r: &Robot, t: &Trajectory| {
        let rep = check_trajectory(r, &c(r), t, None, &CheckOptions::default()).unwrap();
        rep.violations.iter().map(|v| v.kind).collect::<Vec<_>>()
    };
    // Car with a steering-rate limit.
    let car = robot("compact-car");
    let k = 0.9 * car.platform.max_curvature_per_m();
    let path = Path::from_poses(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[
            Piece::Arc(8.0, 0.0),
            Piece::Arc(12.0, k),
            Piece::Arc(8.0, 0.0),
        ],
        0.05,
    ))
    .unwrap();
    let traj = profile_path(&car, &path, &ProfileOptions::default()).unwrap();
    assert!(kinds_of(&car, &traj).is_empty());
    let tighter = |f: &dyn Fn(&mut kinoplan::robot::Car)| {
        let mut r = car.clone();
        if let Platform::Car(c) = &mut r.platform {
            f(c);
        }
        r
    };
    let cases: Vec<(Robot, ViolationKind)> = vec![
        (
            tighter(&|c| c.max_speed_mps *= 0.9),
            ViolationKind::SpeedExceeded,
        ),
        (
            tighter(&|c| c.max_accel_mps2 *= 0.9),
            ViolationKind::AccelExceeded,
        ),
        (
            tighter(&|c| c.max_decel_mps2 *= 0.9),
            ViolationKind::AccelExceeded,
        ),
        (
            tighter(&|c| c.max_steer_rate_radps = c.max_steer_rate_radps.map(|r| 0.9 * r)),
            ViolationKind::SteerRateExceeded,
        ),
        (
            tighter(&|c| c.max_lateral_accel_mps2 *= 0.9),
            ViolationKind::LateralAccelExceeded,
        ),
    ];
    for (r, kind) in &cases {
        let kinds = kinds_of(r, &traj);
        assert!(kinds.contains(kind), "{kind}: {kinds:?}");
    }
    // Differential drive with arcs.
    let dd = robot("turtlebot3-burger");
    let path = Path::from_poses(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[
            Piece::Arc(1.0, 0.0),
            Piece::Arc(1.0, 4.0),
            Piece::Arc(1.0, 0.0),
            Piece::Turn(1.0),
        ],
        0.02,
    ))
    .unwrap();
    let traj = profile_path(&dd, &path, &ProfileOptions::default()).unwrap();
    assert!(kinds_of(&dd, &traj).is_empty());
    let tighter = |f: &dyn Fn(&mut kinoplan::robot::DiffDrive)| {
        let mut r = dd.clone();
        if let Platform::DiffDrive(d) = &mut r.platform {
            f(d);
        }
        r
    };
    let cases: Vec<(Robot, ViolationKind)> = vec![
        (
            tighter(&|d| d.max_wheel_speed_radps *= 0.9),
            ViolationKind::WheelSpeedExceeded,
        ),
        (
            tighter(&|d| d.max_wheel_accel_radps2 *= 0.9),
            ViolationKind::WheelAccelExceeded,
        ),
        (
            tighter(&|d| {
                d.limits.max_yaw_rate_radps = d.limits.max_yaw_rate_radps.map(|y| 0.5 * y)
            }),
            ViolationKind::YawRateExceeded,
        ),
    ];
    for (r, kind) in &cases {
        let kinds = kinds_of(r, &traj);
        assert!(kinds.contains(kind), "{kind}: {kinds:?}");
    }
}

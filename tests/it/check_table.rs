//! Hand-made infeasible paths, each with exactly the expected first violation kind and index,
//! next to the same path without its defect (which must pass).

use std::f64::consts::FRAC_PI_2;

use crate::common::check::{
    Piece, box_world, checker, grid_world, open_world, poses, robot, timed, untimed,
};
use kinoplan::Pose2;
use kinoplan::check::{
    CheckOptions, FeasibilityReport, Label, ViolationKind, check_path, check_trajectory,
};
use kinoplan::map::World;
use kinoplan::path::{Motion, TimedPose};
use kinoplan::profile::{SolverReport, Trajectory, TrajectorySample};
use kinoplan::robot::{Platform, Robot};

fn run(robot: &Robot, world: &World, path: &[TimedPose], o: &CheckOptions) -> FeasibilityReport {
    check_path(robot, &checker(robot, world), path, None, o).expect("well-formed input")
}

fn expect_first(r: &FeasibilityReport, kind: ViolationKind, index: usize) {
    assert!(
        !r.feasible,
        "expected {kind} at {index}, got a feasible report"
    );
    let v = r.first().expect("a violation");
    assert_eq!(
        (v.kind, v.index),
        (kind, index),
        "first violation: {}",
        r.summary()
    );
}

fn expect_feasible(r: &FeasibilityReport) {
    assert!(r.feasible, "expected feasible: {}", r.summary());
}

/// Times of a trapezoidal speed profile (accel `a` up to `v`, decel `a`) at distances `s`.
fn trapezoid_times(s: &[f64], v: f64, a: f64) -> Vec<f64> {
    let total = *s.last().unwrap();
    let s_acc = (v * v / (2.0 * a)).min(0.5 * total);
    let v_top = (2.0 * a * s_acc).sqrt();
    let cruise = total - 2.0 * s_acc;
    let t_end = 2.0 * v_top / a + cruise / v_top;
    s.iter()
        .map(|&x| {
            if x <= s_acc {
                (2.0 * x / a).sqrt()
            } else if x <= total - s_acc {
                v_top / a + (x - s_acc) / v_top
            } else {
                t_end - (2.0 * (total - x).max(0.0) / a).sqrt()
            }
        })
        .collect()
}

fn straight(from: Pose2, len: f64, step: f64) -> Vec<Pose2> {
    poses(from, &[Piece::Arc(len, 0.0)], step)
}

#[test]
fn car_rotation_in_place() {
    let car = robot("small-ackermann");
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let start = Pose2::new(3.0, 5.0, 0.0);
    let clean = poses(start, &[Piece::Arc(1.0, 0.0), Piece::Arc(1.0, 0.0)], 0.05);
    expect_feasible(&run(
        &car,
        &world,
        &untimed(&clean),
        &CheckOptions::default(),
    ));
    let bad = poses(
        start,
        &[Piece::Arc(1.0, 0.0), Piece::Turn(0.5), Piece::Arc(1.0, 0.0)],
        0.05,
    );
    let r = run(&car, &world, &untimed(&bad), &CheckOptions::default());
    expect_first(&r, ViolationKind::RotationInPlaceForbidden, 20);
    let v = r.first().unwrap();
    assert_eq!(v.label, Label::PlanningError);
    assert_eq!(
        v.count, 5,
        "0.5 rad in 0.1 rad steps: 5 rotation steps grouped"
    );
    assert!((v.value - 0.1).abs() < 1e-9);
    // The same path is fine for a differential drive.
    let dd = robot("warehouse-amr");
    expect_feasible(&run(&dd, &world, &untimed(&bad), &CheckOptions::default()));
}

#[test]
fn car_arc_of_radius_090_r_min() {
    let car = robot("small-ackermann");
    let r_min = car.min_turn_radius_m();
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let start = Pose2::new(3.0, 3.0, 0.0);
    let at = |radius: f64| {
        poses(
            start,
            &[Piece::Arc(1.0, 0.0), Piece::Arc(1.5, 1.0 / radius)],
            0.05,
        )
    };
    expect_feasible(&run(
        &car,
        &world,
        &untimed(&at(r_min)),
        &CheckOptions::default(),
    ));
    let r = run(
        &car,
        &world,
        &untimed(&at(0.9 * r_min)),
        &CheckOptions::default(),
    );
    expect_first(&r, ViolationKind::CurvatureExceeded, 20);
    let v = r.first().unwrap();
    assert!((v.value - 1.0 / (0.9 * r_min)).abs() < 1e-6, "{}", v.value);
    assert!((v.limit - 1.0 / r_min).abs() < 1e-12);
    assert_eq!(v.count, 30);
    // 5 % too tight fails too; the margin of the exact R_min arc is ~0.
    let r = run(
        &car,
        &world,
        &untimed(&at(r_min / 1.05)),
        &CheckOptions::default(),
    );
    expect_first(&r, ViolationKind::CurvatureExceeded, 20);
}

#[test]
fn sideways_shift() {
    let dd = robot("warehouse-amr");
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let mut p = straight(Pose2::new(2.0, 5.0, 0.3), 2.0, 0.05);
    expect_feasible(&run(&dd, &world, &untimed(&p), &CheckOptions::default()));
    // Everything from pose 21 on is 1 cm to the left.
    for q in &mut p[21..] {
        q.x -= 0.01 * 0.3f64.sin();
        q.y += 0.01 * 0.3f64.cos();
    }
    let r = run(&dd, &world, &untimed(&p), &CheckOptions::default());
    expect_first(&r, ViolationKind::LateralMotion, 20);
    let v = r.first().unwrap();
    assert!((v.value - 0.01).abs() < 1e-4, "{}", v.value);
    assert_eq!(r.violations.len(), 1, "{}", r.summary());
}

#[test]
fn reverse_for_a_forward_only_robot() {
    let mut car = robot("small-ackermann");
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let p = poses(
        Pose2::new(3.0, 3.0, 0.0),
        &[
            Piece::Arc(1.0, 0.0),
            Piece::Arc(-0.5, 0.0),
            Piece::Arc(1.0, 1.0),
        ],
        0.05,
    );
    expect_feasible(&run(&car, &world, &untimed(&p), &CheckOptions::default()));
    if let Platform::Car(c) = &mut car.platform {
        c.reverse = false;
    }
    let r = run(&car, &world, &untimed(&p), &CheckOptions::default());
    expect_first(&r, ViolationKind::ReverseForbidden, 20);
    assert_eq!(r.first().unwrap().count, 10);
}

#[test]
fn one_cell_wall_crossed_between_two_poses() {
    let tb = robot("turtlebot3-burger");
    // 10 m x 5 m at 5 cm; a wall one cell thick at x in [5.0, 5.05].
    let wall: Vec<(usize, usize)> = (0..100).map(|r| (100, r)).collect();
    let world = grid_world(200, 100, 0.05, &wall);
    let p: Vec<Pose2> = (0..10)
        .map(|i| Pose2::new(3.2 + 0.4 * i as f64, 2.5, 0.0))
        .collect();
    let c = checker(&tb, &world);
    assert!(p.iter().all(|q| c.is_pose_free(q)), "every pose is free");
    let r = run(&tb, &world, &untimed(&p), &CheckOptions::default());
    expect_first(&r, ViolationKind::Collision, 4);
    let v = r.first().unwrap();
    assert_eq!(v.count, 1);
    assert!(v.value < -0.05, "deepest penetration {}", v.value);
    let hit = v.pose.unwrap();
    assert!(hit.x > 4.8 && hit.x < 5.0, "first contact at {hit:?}");
    assert!((v.s_m - (1.6 + hit.x - 4.8)).abs() < 1e-9);
    // Without the wall the same path passes.
    expect_feasible(&run(
        &tb,
        &grid_world(200, 100, 0.05, &[]),
        &untimed(&p),
        &CheckOptions::default(),
    ));
}

#[test]
fn rotation_sweeps_a_corner() {
    let dd = robot("warehouse-amr");
    let world = box_world([0.0, 0.0, 10.0, 10.0], &[[5.33, 5.33, 5.38, 5.38]]);
    let mut p = straight(Pose2::new(4.0, 5.0, 0.0), 1.0, 0.05);
    p.push(Pose2::new(5.0, 5.0, FRAC_PI_2));
    let c = checker(&dd, &world);
    assert!(p.iter().all(|q| c.is_pose_free(q)), "every pose is free");
    let r = run(&dd, &world, &untimed(&p), &CheckOptions::default());
    expect_first(&r, ViolationKind::Collision, 20);
    assert!(r.first().unwrap().value < 0.0);
    // Rotating the other way (clockwise) sweeps clear of the box.
    let n = p.len();
    p[n - 1].theta = -FRAC_PI_2;
    expect_feasible(&run(&dd, &world, &untimed(&p), &CheckOptions::default()));
}

#[test]
fn pose_jump() {
    let dd = robot("warehouse-amr");
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let mut p = straight(Pose2::new(2.0, 4.0, 0.0), 2.0, 0.05);
    for q in &mut p[21..] {
        q.y += 1.0;
    }
    let r = run(&dd, &world, &untimed(&p), &CheckOptions::default());
    expect_first(&r, ViolationKind::PoseJump, 20);
    assert!((r.first().unwrap().value - (1.0f64 + 0.05 * 0.05).sqrt()).abs() < 1e-9);
    // A coarse but consistent step is no jump: 2 m straight in one step.
    let coarse = vec![
        Pose2::new(2.0, 4.0, 0.0),
        Pose2::new(4.0, 4.0, 0.0),
        Pose2::new(4.0 + 2.0f64.sqrt(), 4.0 + 2.0f64.sqrt(), 0.0),
    ];
    let r = run(&dd, &world, &untimed(&coarse), &CheckOptions::default());
    // The second step moves at 45 degrees while the heading stays 0: a jump.
    expect_first(&r, ViolationKind::PoseJump, 1);
    expect_feasible(&run(
        &dd,
        &world,
        &untimed(&coarse[..2]),
        &CheckOptions::default(),
    ));
}

#[test]
fn timestamps_going_backwards() {
    let dd = robot("warehouse-amr");
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let p = straight(Pose2::new(2.0, 4.0, 0.0), 3.0, 0.05);
    let s: Vec<f64> = (0..p.len()).map(|i| 0.05 * i as f64).collect();
    let mut t = trapezoid_times(&s, 1.2, 0.8);
    expect_feasible(&run(&dd, &world, &timed(&p, &t), &CheckOptions::default()));
    t[25] = t[24] - 0.01;
    let r = run(&dd, &world, &timed(&p, &t), &CheckOptions::default());
    expect_first(&r, ViolationKind::TimeNotIncreasing, 24);
    let v = r.first().unwrap();
    assert!((v.value + 0.01).abs() < 1e-12);
    assert_eq!(v.label, Label::ControlError);
}

#[test]
fn outer_wheel_over_its_limit_in_a_tight_turn() {
    let tb = robot("turtlebot3-burger");
    let d = *tb.as_diff_drive().unwrap();
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let kappa = 5.0;
    let v = 0.2; // below max_speed_mps 0.22
    assert!(v < d.max_speed_mps());
    let p = poses(
        Pose2::new(3.0, 3.0, 0.0),
        &[Piece::Arc(1.0, 0.0), Piece::Arc(0.5, kappa)],
        0.05,
    );
    let samples: Vec<TrajectorySample> = p
        .iter()
        .enumerate()
        .map(|(i, &pose)| {
            let k = if i < 20 { 0.0 } else { kappa };
            let (wl, wr) = d.wheels_of_twist(v, k * v);
            TrajectorySample {
                t_s: 0.05 * i as f64 / v,
                pose,
                s_m: 0.05 * i as f64,
                motion: Motion::Forward,
                kappa_per_m: Some(k),
                v_mps: v,
                omega_radps: k * v,
                wheel_left_radps: Some(wl),
                wheel_right_radps: Some(wr),
                steer_rad: None,
                steer_rate_radps: None,
            }
        })
        .collect();
    let duration_s = samples.last().unwrap().t_s;
    let traj = Trajectory {
        model: "diff-drive",
        samples,
        duration_s,
        solver: SolverReport {
            solver: "none",
            program: "none",
            status: "solved",
            iterations: 0,
            objective: 0.0,
            segments: 1,
            variables: 0,
            constraints: 0,
        },
    };
    // A snippet at cruise speed: the ends are not rest points.
    let o = CheckOptions {
        rest_at_ends: false,
        ..CheckOptions::default()
    };
    let r = check_trajectory(&tb, &checker(&tb, &world), &traj, None, &o).unwrap();
    expect_first(&r, ViolationKind::WheelSpeedExceeded, 20);
    let outer = v * (1.0 + kappa * 0.5 * d.track_width_m) / d.wheel_radius_m;
    assert!((r.first().unwrap().value - outer).abs() < 1e-6);
    assert!(!r.has(ViolationKind::SpeedExceeded), "{}", r.summary());
    // The straight part alone passes.
    let mut straight_only = traj.clone();
    straight_only.samples.truncate(20);
    let r = check_trajectory(&tb, &checker(&tb, &world), &straight_only, None, &o).unwrap();
    expect_feasible(&r);
}

#[test]
fn leaving_the_map_and_entering_unknown_space() {
    let tb = robot("turtlebot3-burger");
    // 5 m x 2 m at 5 cm; cells x in [3.0, 3.5] unknown.
    let mut g =
        kinoplan::map::OccupancyGrid::new(100, 40, 0.05, [0.0, 0.0], kinoplan::map::Cell::Free)
            .unwrap();
    g.fill_rect_m(3.0, 0.0, 3.5, 2.0, kinoplan::map::Cell::Unknown);
    let world = World::from_grid(g);
    let p = straight(Pose2::new(1.0, 1.0, 0.0), 3.0, 0.05);
    let r = run(&tb, &world, &untimed(&p), &CheckOptions::default());
    // The footprint (radius 0.105 m) first reaches x = 3.0 on the step from pose 37.
    expect_first(&r, ViolationKind::UnknownSpace, 37);
    let allowed = World::from_grid(world.grid().unwrap().clone()).with_allow_unknown(true);
    expect_feasible(&run(&tb, &allowed, &untimed(&p), &CheckOptions::default()));
    // Driving off the top edge (y = 2.0).
    let up = straight(Pose2::new(1.0, 1.0, FRAC_PI_2), 1.0, 0.05);
    let r = run(&tb, &allowed, &untimed(&up), &CheckOptions::default());
    expect_first(&r, ViolationKind::OutOfMap, 17);
}

#[test]
fn coarse_steps_still_catch_a_1_cm_jump() {
    let dd = robot("warehouse-amr");
    let world = open_world([0.0, 0.0, 20.0, 20.0]);
    let mut p = straight(Pose2::new(2.0, 5.0, 0.0), 10.0, 2.0);
    expect_feasible(&run(&dd, &world, &untimed(&p), &CheckOptions::default()));
    for q in &mut p[3..] {
        q.y += 0.01;
    }
    let r = run(&dd, &world, &untimed(&p), &CheckOptions::default());
    // A 2 m step is longer than max_step_m, so the unexplained offset is a pose jump.
    expect_first(&r, ViolationKind::PoseJump, 2);
}

#[test]
fn own_plan_violations_are_evaluation_errors() {
    let car = robot("small-ackermann");
    let world = open_world([0.0, 0.0, 10.0, 10.0]);
    let bad = poses(
        Pose2::new(3.0, 5.0, 0.0),
        &[Piece::Arc(1.0, 0.0), Piece::Turn(0.5)],
        0.05,
    );
    let o = CheckOptions {
        own_plan: true,
        ..CheckOptions::default()
    };
    let r = run(&car, &world, &untimed(&bad), &o);
    expect_first(&r, ViolationKind::RotationInPlaceForbidden, 20);
    assert_eq!(r.first().unwrap().label, Label::EvaluationError);
}

//! Kinematics laws: the worked control-loop example, exactness of the closed form, Euler's
//! first-order error, sign conventions, and odometry drift from mis-measured robots.

use std::f64::consts::{FRAC_PI_2, PI};

use kinoplan::Pose2;
use kinoplan::geom::angle_diff;
use kinoplan::robot::kinematics::{
    Command, Integration, RolloutOptions, TimedCommand, integrate_euler, integrate_exact, rollout,
};
use kinoplan::robot::{BodyLimits, Car, DiffDrive, Footprint, Platform, Robot};

fn diff_robot(r: f64, track: f64) -> Robot {
    Robot::new(
        "test-diff",
        Footprint::circle(0.2).unwrap(),
        Platform::DiffDrive(DiffDrive {
            wheel_radius_m: r,
            track_width_m: track,
            max_wheel_speed_radps: 100.0,
            max_wheel_accel_radps2: 100.0,
            reverse: true,
            limits: BodyLimits::default(),
        }),
    )
    .unwrap()
}

fn car_robot(wheelbase: f64, max_steer: f64) -> Robot {
    Robot::new(
        "test-car",
        Footprint::rectangle(0.1, 0.4, 0.15, 0.15).unwrap(),
        Platform::Car(Car {
            wheelbase_m: wheelbase,
            max_steer_rad: max_steer,
            max_steer_rate_radps: None,
            reverse: true,
            max_speed_mps: 2.0,
            max_reverse_speed_mps: Some(1.0),
            max_accel_mps2: 1.0,
            max_decel_mps2: 1.0,
            max_lateral_accel_mps2: 10.0,
        }),
    )
    .unwrap()
}

fn wheels(t_s: f64, wl: f64, wr: f64) -> TimedCommand {
    TimedCommand {
        t_s,
        command: Command::Wheels {
            wheel_left_radps: wl,
            wheel_right_radps: wr,
        },
    }
}

fn steer(t_s: f64, v: f64, delta: f64) -> TimedCommand {
    TimedCommand {
        t_s,
        command: Command::Steer {
            v_mps: v,
            steer_rad: delta,
        },
    }
}

#[test]
fn worked_example_diff_drive_spins_in_place() {
    // r = 0.05 m, L = 0.30 m, wL = -4, wR = +4 rad/s for 1 s at dt = 0.01 s.
    let robot = diff_robot(0.05, 0.30);
    let cmds = [wheels(0.0, -4.0, 4.0), wheels(1.0, 0.0, 0.0)];
    for integration in [Integration::Exact, Integration::Euler] {
        let out = rollout(
            &robot,
            Pose2::default(),
            &cmds,
            &RolloutOptions {
                dt_s: 0.01,
                integration,
            },
        )
        .unwrap();
        assert_eq!(out.samples.len(), 101); // t = 0, 0.01, ..., 1.0
        for s in &out.samples {
            assert!(s.pose.x.hypot(s.pose.y) < 1e-9, "moved: {:?}", s.pose);
        }
        let end = out.samples.last().unwrap().pose;
        assert!(
            (end.theta - 4.0 / 3.0).abs() < 1e-12,
            "theta = {}",
            end.theta
        );
        assert!(out.exceedances.is_empty());
    }
}

#[test]
fn worked_example_bicycle_sweeps_an_arc_of_r_min() {
    // L = 0.30 m, v = 1 m/s, delta = 30 deg for 1 s.
    let delta = 30f64.to_radians();
    let robot = car_robot(0.30, delta);
    let r_min = 0.30 / delta.tan();
    assert!((r_min - 0.5196).abs() < 1e-4);
    assert!((robot.min_turn_radius_m() - r_min).abs() < 1e-15);
    let out = rollout(
        &robot,
        Pose2::default(),
        &[steer(0.0, 1.0, delta), steer(1.0, 0.0, 0.0)],
        &RolloutOptions::default(),
    )
    .unwrap();
    // Turning centre is to the left of the start pose.
    let (cx, cy) = (0.0, r_min);
    for s in &out.samples {
        let d = (s.pose.x - cx).hypot(s.pose.y - cy);
        assert!((d - r_min).abs() < 1e-12, "distance {d} from the centre");
    }
    let end = out.samples.last().unwrap().pose;
    // It moved: 1 m of arc, chord 2 R sin(1/(2R)).
    let chord = 2.0 * r_min * (1.0 / (2.0 * r_min)).sin();
    assert!((end.distance_m(&Pose2::default()) - chord).abs() < 1e-12);
    assert!(end.distance_m(&Pose2::default()) > 0.5);
    assert!((angle_diff(end.theta, 1.0 / r_min)).abs() < 1e-12);
    // A car can never rotate in place: zero speed means zero yaw rate whatever the steering.
    let car = robot.as_car().unwrap();
    assert_eq!(car.yaw_rate_radps(0.0, delta), 0.0);
    assert_eq!(car.steer_of_twist(0.0, 1.0), None);
}

#[test]
fn exact_integration_is_step_independent_to_1e12() {
    let start = Pose2::new(3.0, -2.0, 2.5);
    for &(v, w) in &[
        (1.2, 0.9),
        (-0.7, 2.3),
        (0.0, -1.7),
        (2.0, 0.0),
        (1.0, 1e-7),
    ] {
        let whole = integrate_exact(start, v, w, 2.0);
        for &n in &[1usize, 7, 100, 1000] {
            let dt = 2.0 / n as f64;
            let mut p = start;
            for _ in 0..n {
                p = integrate_exact(p, v, w, dt);
            }
            assert!(
                p.distance_m(&whole) < 1e-12,
                "v={v} w={w} n={n}: {}",
                p.distance_m(&whole)
            );
            assert!(angle_diff(p.theta, whole.theta).abs() < 1e-12);
        }
        // And against the textbook arc formula where it is well conditioned.
        if w.abs() > 0.1 {
            let r = v / w;
            let th1 = start.theta + w * 2.0;
            let x = start.x + r * (th1.sin() - start.theta.sin());
            let y = start.y - r * (th1.cos() - start.theta.cos());
            assert!((whole.x - x).abs() < 1e-12 && (whole.y - y).abs() < 1e-12);
        }
    }
}

#[test]
fn euler_error_shrinks_linearly_with_dt() {
    let start = Pose2::default();
    let (v, w, t) = (1.0, 1.0, 2.0);
    let exact = integrate_exact(start, v, w, t);
    let err = |n: usize| {
        let dt = t / n as f64;
        let mut p = start;
        for _ in 0..n {
            p = integrate_euler(p, v, w, dt);
        }
        p.distance_m(&exact)
    };
    let errors: Vec<f64> = [100, 200, 400, 800].iter().map(|&n| err(n)).collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (ratio - 2.0).abs() < 0.05,
            "halving dt changed the error by {ratio}"
        );
    }
    assert!(
        errors[0] > 1e-3,
        "Euler error should be visible: {}",
        errors[0]
    );
}

#[test]
fn right_wheel_faster_turns_left_and_positive_steer_turns_left() {
    // This test fails if the wheels were exchanged anywhere in the chain.
    let robot = diff_robot(0.05, 0.30);
    let out = rollout(
        &robot,
        Pose2::default(),
        &[wheels(0.0, 2.0, 4.0), wheels(1.0, 0.0, 0.0)],
        &RolloutOptions::default(),
    )
    .unwrap();
    let end = out.samples.last().unwrap().pose;
    assert!(end.theta > 0.0, "wR > wL must turn counter-clockwise");
    assert!(end.y > 0.0 && end.x > 0.0);
    let d = robot.as_diff_drive().unwrap();
    let (v, omega) = d.twist_of_wheels(2.0, 4.0);
    assert!((v - 0.15).abs() < 1e-15 && (omega - 1.0 / 3.0).abs() < 1e-15);
    let (wl, wr) = d.wheels_of_twist(0.0, 1.0);
    assert!(wl < 0.0 && wr > 0.0);

    let car = car_robot(0.3, 0.5);
    let out = rollout(
        &car,
        Pose2::default(),
        &[steer(0.0, 1.0, 0.3), steer(1.0, 0.0, 0.0)],
        &RolloutOptions::default(),
    )
    .unwrap();
    let end = out.samples.last().unwrap().pose;
    assert!(
        end.theta > 0.0 && end.y > 0.0,
        "positive steering must turn left"
    );
    // Reversing with positive steer: heading decreases (the car backs to its left-rear).
    let out = rollout(
        &car,
        Pose2::default(),
        &[steer(0.0, -1.0, 0.3), steer(1.0, 0.0, 0.0)],
        &RolloutOptions::default(),
    )
    .unwrap();
    let end = out.samples.last().unwrap().pose;
    assert!(end.theta < 0.0 && end.x < 0.0 && end.y > 0.0);
}

/// Commands for a 10 m drive: 5 m straight, 90 degrees left in place, 5 m straight, computed
/// for `nominal` and run at 0.2 m/s, 0.5 rad/s.
fn square_leg_commands(nominal: &DiffDrive) -> Vec<TimedCommand> {
    let (wl_s, wr_s) = nominal.wheels_of_twist(0.2, 0.0);
    let (wl_r, wr_r) = nominal.wheels_of_twist(0.0, 0.5);
    let t1 = 5.0 / 0.2;
    let t2 = t1 + FRAC_PI_2 / 0.5;
    let t3 = t2 + 5.0 / 0.2;
    vec![
        wheels(0.0, wl_s, wr_s),
        wheels(t1, wl_r, wr_r),
        wheels(t2, wl_s, wr_s),
        wheels(t3, 0.0, 0.0),
    ]
}

fn end_of(robot: &Robot, cmds: &[TimedCommand]) -> Pose2 {
    rollout(robot, Pose2::default(), cmds, &RolloutOptions::default())
        .unwrap()
        .samples
        .last()
        .unwrap()
        .pose
}

#[test]
fn odometry_drift_from_mismeasured_wheel_radius_and_track_width() {
    let (r, track, tyre_width) = (0.033, 0.160, 0.018);
    let truth = diff_robot(r, track);
    let nominal_end = end_of(&truth, &square_leg_commands(truth.as_diff_drive().unwrap()));
    assert!(nominal_end.distance_m(&Pose2::new(5.0, 5.0, FRAC_PI_2)) < 1e-9);

    // Wheel radius configured 2 % too large: the real robot travels and turns 1/1.02 as far.
    let big_wheel = diff_robot(r * 1.02, track);
    let end = end_of(
        &truth,
        &square_leg_commands(big_wheel.as_diff_drive().unwrap()),
    );
    let k = 1.0 / 1.02;
    let phi = FRAC_PI_2 * k;
    let predicted = Pose2::new(5.0 * k + 5.0 * k * phi.cos(), 5.0 * k * phi.sin(), phi);
    let drift_r = end.distance_m(&nominal_end);
    assert!(
        end.distance_m(&predicted) < 1e-9,
        "{end:?} vs {predicted:?}"
    );
    assert!(
        (drift_r - predicted.distance_m(&nominal_end)).abs() < 1e-9 && drift_r > 0.1,
        "drift {drift_r}"
    );
    println!("wheel radius +2 %: odometry drift after 10 m = {drift_r:.4} m");

    // Track width measured between the tyres' outer edges: rotations overshoot by
    // (L + w) / L; straights are unaffected.
    let wide = diff_robot(r, track + tyre_width);
    let end = end_of(&truth, &square_leg_commands(wide.as_diff_drive().unwrap()));
    let phi = FRAC_PI_2 * (track + tyre_width) / track;
    let predicted = Pose2::new(5.0 + 5.0 * phi.cos(), 5.0 * phi.sin(), phi);
    let drift_l = end.distance_m(&nominal_end);
    assert!(
        end.distance_m(&predicted) < 1e-9,
        "{end:?} vs {predicted:?}"
    );
    assert!(
        (drift_l - predicted.distance_m(&nominal_end)).abs() < 1e-9 && drift_l > 0.5,
        "drift {drift_l}"
    );
    assert!(angle_diff(end.theta, FRAC_PI_2).abs() > 10f64.to_radians() - 0.2);
    println!(
        "track width at tyre edges (+{tyre_width} m): odometry drift after 10 m = {drift_l:.4} m, heading error {:.2} deg",
        angle_diff(end.theta, FRAC_PI_2).to_degrees()
    );
}

#[test]
fn limits_are_reported_not_clamped() {
    let robot = Robot::from_toml_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/maps/robots/turtlebot3-burger.toml"
        ))
        .unwrap(),
        "turtlebot3-burger.toml",
    )
    .unwrap();
    let out = rollout(
        &robot,
        Pose2::default(),
        &[wheels(0.0, 10.0, 10.0), wheels(1.0, 0.0, 0.0)],
        &RolloutOptions::default(),
    )
    .unwrap();
    // Not clamped: 10 rad/s * 0.033 m for 1 s.
    let end = out.samples.last().unwrap().pose;
    assert!((end.x - 0.33).abs() < 1e-12);
    let kinds: Vec<&str> = out.exceedances.iter().map(|e| e.kind).collect();
    assert_eq!(
        kinds,
        [
            "wheel_speed_exceeded",
            "wheel_speed_exceeded",
            "speed_exceeded"
        ]
    );
    // Half a turn in place of a car is impossible: zero speed, full steering, no motion.
    let car = car_robot(0.3, 0.5);
    let out = rollout(
        &car,
        Pose2::default(),
        &[steer(0.0, 0.0, 0.5), steer(PI, 0.0, 0.0)],
        &RolloutOptions::default(),
    )
    .unwrap();
    assert_eq!(out.samples.last().unwrap().pose, Pose2::default());
}

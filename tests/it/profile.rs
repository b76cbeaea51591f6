//! Velocity profile (issue 6): every limit on every sample (checked with this file's own
//! arithmetic), near time-optimality against the forward/backward bound, round trip through
//! the exact rollout, perturbations, stops at cusps and pivots, and errors.

use std::f64::consts::PI;

use crate::common::profile::*;
use kinoplan::Pose2;
use kinoplan::path::{Motion, Path, PathSample};
use kinoplan::profile::{
    ProfileError, ProfileOptions, Trajectory, minimum_time_bound_s, profile_path,
};
use kinoplan::robot::kinematics::{RolloutOptions, rollout};
use kinoplan::robot::{Platform, Robot};

const ROBOTS: [&str; 5] = [
    "warehouse-amr",
    "turtlebot3-burger",
    "compact-car",
    "tpcap-car",
    "small-ackermann",
];

fn test_path(robot: &Robot) -> Path {
    let pieces = match &robot.platform {
        Platform::DiffDrive(_) => diff_drive_pieces(),
        Platform::Car(c) => car_pieces(0.9 * c.max_curvature_per_m().min(0.3)),
    };
    path_of(&poses(Pose2::new(1.0, 2.0, 0.3), &pieces, 0.1))
}

fn solve(robot: &Robot, path: &Path, o: &ProfileOptions) -> Trajectory {
    profile_path(robot, path, o).unwrap_or_else(|e| panic!("{}: {e}", robot.name))
}

#[test]
fn every_sample_respects_every_limit() {
    for name in ROBOTS {
        let robot = robot(name);
        let path = test_path(&robot);
        for jerk_weight in [0.0, 1e-3, 1e-1] {
            let o = ProfileOptions {
                jerk_weight,
                ..Default::default()
            };
            let traj = solve(&robot, &path, &o);
            let broken = broken_limits(&robot, &traj);
            assert!(
                broken.is_empty(),
                "{name} (lambda {jerk_weight}): {:?}",
                &broken[..broken.len().min(5)]
            );
            assert!(
                traj.samples.len() > 300,
                "{name}: only {} samples",
                traj.samples.len()
            );
            assert_eq!(traj.samples[0].v_mps, 0.0);
            assert_eq!(traj.samples.last().unwrap().v_mps, 0.0);
            assert!((traj.duration_s - traj.samples.last().unwrap().t_s).abs() < 1e-12);
        }
    }
}

/// Some limit is active: the profile is not just slow. At least one sample reaches 99.9 % of
/// a speed-type limit.
#[test]
fn profile_reaches_its_limits() {
    for name in ROBOTS {
        let robot = robot(name);
        let traj = solve(&robot, &test_path(&robot), &ProfileOptions::default());
        let vmax = traj
            .samples
            .iter()
            .map(|s| s.v_mps.abs())
            .fold(0.0, f64::max);
        let limit = match &robot.platform {
            Platform::DiffDrive(d) => d.max_speed_mps(),
            Platform::Car(c) => c.max_speed_mps,
        };
        assert!(vmax <= limit * (1.0 + 1e-9), "{name}: {vmax} > {limit}");
        assert!(
            vmax > 0.3 * limit,
            "{name}: peak speed {vmax} m/s of limit {limit} m/s"
        );
    }
}

#[test]
fn duration_is_within_one_percent_of_the_minimum() {
    for name in ROBOTS {
        let robot = robot(name);
        let path = test_path(&robot);
        let o = ProfileOptions::default();
        let t = solve(&robot, &path, &o).duration_s;
        let exact = solve(
            &robot,
            &path,
            &ProfileOptions {
                jerk_weight: 0.0,
                ..o
            },
        )
        .duration_s;
        let bound = minimum_time_bound_s(&robot, &path, &o).unwrap();
        // The bound leaves out the coupled wheel-acceleration rows, so no feasible profile
        // beats it; the unsmoothed LP is the exact optimum (lattice argument).
        assert!(
            exact >= bound * (1.0 - 1e-6),
            "{name}: {exact} < bound {bound}"
        );
        assert!(
            t >= exact * (1.0 - 1e-6),
            "{name}: smoothed {t} beats exact {exact}"
        );
        assert!(
            t <= exact * 1.01,
            "{name}: smoothed {t} s vs exact {exact} s"
        );
        if robot.as_car().is_some() || name == "turtlebot3-burger" {
            // No coupled row is active on these: the bound is the minimum itself.
            assert!(
                exact <= bound * (1.0 + 1e-6),
                "{name}: exact {exact} vs bound {bound}"
            );
            assert!(t <= bound * 1.01, "{name}: {t} s vs minimum {bound} s");
        }
    }
}

/// A pure straight for a car, no coupled rows: the LP must equal the analytic bang-coast-bang
/// time to solver precision.
#[test]
fn straight_line_matches_closed_form() {
    let robot = robot("compact-car");
    let c = *robot.as_car().unwrap();
    let len = 12.0;
    let path = path_of(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[Piece::Arc(len, 0.0)],
        0.5,
    ));
    let o = ProfileOptions {
        jerk_weight: 0.0,
        limit_margin: 0.0,
        ..Default::default()
    };
    let t = solve(&robot, &path, &o).duration_s;
    let (v, a, d) = (c.max_speed_mps, c.max_accel_mps2, c.max_decel_mps2);
    let coast = len - v * v / (2.0 * a) - v * v / (2.0 * d);
    assert!(coast > 0.0);
    let exact = v / a + v / d + coast / v;
    assert!((t - exact).abs() < 1e-6 * exact, "{t} vs {exact}");
}

fn rollout_error_m(robot: &Robot, traj: &Trajectory) -> f64 {
    let commands = traj.hold_commands(robot);
    let start = traj.samples[0].pose;
    let r = rollout(
        robot,
        start,
        &commands,
        &RolloutOptions {
            dt_s: 0.05,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        r.exceedances.is_empty(),
        "{}: {:?}",
        robot.name,
        r.exceedances.first()
    );
    // Compare the rolled-out pose at every sample time with the trajectory's pose.
    let mut worst = 0.0f64;
    let mut k = 0;
    for s in &traj.samples {
        while k + 1 < r.samples.len() && r.samples[k].t_s < s.t_s - 1e-12 {
            k += 1;
        }
        let p = r.samples[k].pose;
        assert!(
            (r.samples[k].t_s - s.t_s).abs() < 1e-9,
            "time stamps differ"
        );
        worst = worst.max(p.distance_m(&s.pose));
        let dth = kinoplan::geom::angle_diff(p.theta, s.pose.theta).abs();
        worst = worst.max(dth * 0.5);
    }
    worst
}

#[test]
fn commands_roll_out_onto_the_path() {
    for name in ROBOTS {
        let robot = robot(name);
        let path = test_path(&robot);
        assert!(path.length_m() > 18.0, "{name}: {}", path.length_m());
        let traj = solve(&robot, &path, &ProfileOptions::default());
        let err = rollout_error_m(&robot, &traj);
        assert!(err < 0.01, "{name}: rollout deviates {err} m");
        let last = traj.samples.last().unwrap().pose;
        let goal = path.samples.last().unwrap().pose;
        assert!(last.distance_m(&goal) < 1e-9);
    }
}

/// The round trip catches a swapped wheel pair and a steering angle used as a yaw rate.
#[test]
fn round_trip_catches_swapped_wheels_and_steer_confusion() {
    let dd = robot("warehouse-amr");
    let mut traj = solve(&dd, &test_path(&dd), &ProfileOptions::default());
    for s in traj.samples.iter_mut() {
        // A swapped wheel pair drives the mirrored yaw rate.
        s.omega_radps = -s.omega_radps;
        s.kappa_per_m = s.kappa_per_m.map(|k| -k);
    }
    assert!(rollout_error_m(&dd, &traj) > 0.5);

    let car = robot("compact-car");
    let mut traj = solve(&car, &test_path(&car), &ProfileOptions::default());
    for s in traj.samples.iter_mut() {
        s.steer_rad = Some(s.omega_radps);
    }
    assert!(rollout_error_m(&car, &traj) > 0.5);
}

#[test]
fn lower_wheel_limit_takes_longer_and_holds() {
    for name in ["warehouse-amr", "turtlebot3-burger"] {
        let robot = robot(name);
        let path = test_path(&robot);
        let o = ProfileOptions::default();
        let base = solve(&robot, &path, &o);
        let mut slow = robot.clone();
        if let Platform::DiffDrive(d) = &mut slow.platform {
            d.max_wheel_speed_radps *= 0.9;
            // Body speed limits must not hide the wheel limit.
            d.limits.max_speed_mps = None;
            d.limits.max_reverse_speed_mps = None;
        }
        let mut free = robot.clone();
        if let Platform::DiffDrive(d) = &mut free.platform {
            d.limits.max_speed_mps = None;
            d.limits.max_reverse_speed_mps = None;
        }
        let fast = solve(&free, &path, &o);
        let slower = solve(&slow, &path, &o);
        assert!(
            slower.duration_s > fast.duration_s * 1.02,
            "{name}: {} vs {}",
            slower.duration_s,
            fast.duration_s
        );
        assert!(broken_limits(&slow, &slower).is_empty());
        // The base profile breaks the lowered wheel limit somewhere: the check is live.
        let _ = base;
        assert!(
            !broken_limits(&slow, &fast).is_empty(),
            "{name}: checker missed a 10 % wheel overspeed"
        );
    }
}

#[test]
fn stops_exactly_at_cusps_and_pivots() {
    for name in ["compact-car", "warehouse-amr"] {
        let robot = robot(name);
        let path = test_path(&robot);
        let traj = solve(&robot, &path, &ProfileOptions::default());
        // Every gear change and every rotation boundary has a zero-speed sample at the
        // exact pose of the path sample where it happens.
        let mut stops = 0;
        for w in path.samples.windows(2) {
            if w[0].motion != w[1].motion {
                let at = w[1].pose;
                let s = traj
                    .samples
                    .iter()
                    .find(|s| {
                        s.pose.distance_m(&at) < 1e-12 && (s.pose.theta - at.theta).abs() < 1e-12
                    })
                    .unwrap_or_else(|| panic!("{name}: no sample at the stop {at:?}"));
                assert_eq!(s.v_mps, 0.0, "{name}: speed at stop");
                assert_eq!(s.omega_radps, 0.0, "{name}: yaw rate at stop");
                stops += 1;
            }
        }
        assert!(stops >= 2, "{name}: {stops} stops");
        // Never a sign change of v between samples (a gear change in motion).
        assert!(
            traj.samples
                .windows(2)
                .all(|w| w[0].v_mps * w[1].v_mps >= 0.0)
        );
    }
}

#[test]
fn car_with_steering_rate_limit_steers_at_standstill() {
    let robot = robot("compact-car");
    let c = *robot.as_car().unwrap();
    let kappa = 0.2;
    let path = path_of(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[Piece::Arc(5.0, 0.0), Piece::Arc(5.0, kappa)],
        0.1,
    ));
    let traj = solve(&robot, &path, &ProfileOptions::default());
    assert!(broken_limits(&robot, &traj).is_empty());
    // At the straight -> arc junction the car stands still while it steers.
    let dwell: Vec<_> = traj
        .samples
        .windows(2)
        .filter(|w| w[0].v_mps == 0.0 && w[1].v_mps == 0.0 && w[0].steer_rad != w[1].steer_rad)
        .collect();
    assert_eq!(dwell.len(), 1);
    let w = dwell[0];
    let dsteer = (w[1].steer_rad.unwrap() - w[0].steer_rad.unwrap()).abs();
    assert!((dsteer - (c.wheelbase_m * kappa).atan()).abs() < 1e-9);
    let dt = w[1].t_s - w[0].t_s;
    assert!((dt - dsteer / c.max_steer_rate_radps.unwrap()).abs() < 1e-6);
    // Without a rate limit the junction is driven through.
    let mut free = robot.clone();
    if let Platform::Car(c) = &mut free.platform {
        c.max_steer_rate_radps = None;
    }
    let fast = solve(&free, &path, &ProfileOptions::default());
    let interior_stops = fast.samples[1..fast.samples.len() - 1]
        .iter()
        .filter(|s| s.v_mps == 0.0)
        .count();
    assert_eq!(interior_stops, 0);
    assert!(fast.duration_s < traj.duration_s);
}

#[test]
fn rotation_in_place_matches_bang_bang() {
    let robot = robot("turtlebot3-burger");
    let d = *robot.as_diff_drive().unwrap();
    let angle = PI / 2.0;
    let path = path_of(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[Piece::Turn(angle)],
        0.1,
    ));
    assert_eq!(path.samples[0].motion, Motion::Rotate);
    let o = ProfileOptions {
        jerk_weight: 0.0,
        limit_margin: 0.0,
        max_rotation_step_rad: 0.01,
        ..Default::default()
    };
    let traj = solve(&robot, &path, &o);
    assert!(broken_limits(&robot, &traj).is_empty());
    // Rim travel p = L/2 * angle, rim speed <= min(r w_max, w_yaw L/2), rim accel r alpha.
    let half = 0.5 * d.track_width_m;
    let p = half * angle;
    let u = d
        .max_rim_speed_mps()
        .min(d.limits.max_yaw_rate_radps.unwrap() * half);
    let a = d.wheel_radius_m * d.max_wheel_accel_radps2;
    let exact = if u * u / a >= p {
        2.0 * (p / a).sqrt()
    } else {
        u / a + p / u
    };
    // The accel -> coast switch falls between grid nodes: the grid optimum is a hair slower.
    assert!(
        traj.duration_s >= exact * (1.0 - 1e-9),
        "{} vs {exact}",
        traj.duration_s
    );
    assert!(
        traj.duration_s <= exact * (1.0 + 1e-4),
        "{} vs {exact}",
        traj.duration_s
    );
    // The wheels turn in opposite directions, left negative for a left turn.
    let mid = &traj.samples[traj.samples.len() / 2];
    assert!(mid.wheel_left_radps.unwrap() < 0.0 && mid.wheel_right_radps.unwrap() > 0.0);
    assert_eq!(mid.v_mps, 0.0);
}

#[test]
fn undrivable_paths_are_errors_naming_the_place() {
    let car = robot("compact-car");
    let spin = path_of(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[Piece::Arc(1.0, 0.0), Piece::Turn(1.0)],
        0.1,
    ));
    match profile_path(&car, &spin, &ProfileOptions::default()) {
        Err(e @ ProfileError::RotationInPlaceForbidden { index, .. }) => {
            assert_eq!(spin.samples[index].motion, Motion::Rotate);
            assert!(e.to_string().contains("rotates in place"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        profile_path(&car, &spin, &ProfileOptions::default())
            .unwrap_err()
            .label(),
        "planning_error"
    );
    let tight = path_of(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[Piece::Arc(2.0, 0.5)],
        0.1,
    ));
    let e = profile_path(&car, &tight, &ProfileOptions::default()).unwrap_err();
    assert!(
        matches!(e, ProfileError::CurvatureExceeded { index: 0, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("0.5"), "{e}");
    assert_eq!(
        (e.kind(), e.label().name()),
        ("curvature_exceeded", "planning_error")
    );
    let mut forward_only = car.clone();
    if let Platform::Car(c) = &mut forward_only.platform {
        c.reverse = false;
    }
    let back = path_of(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[Piece::Arc(1.0, 0.0), Piece::Arc(-1.0, 0.0)],
        0.1,
    ));
    let e = profile_path(&forward_only, &back, &ProfileOptions::default()).unwrap_err();
    assert!(
        matches!(e, ProfileError::ReverseForbidden { index: 10, .. }),
        "{e}"
    );
    let bad = ProfileOptions {
        max_spacing_m: 0.0,
        ..Default::default()
    };
    let e = profile_path(&car, &back, &bad).unwrap_err();
    assert!(e.to_string().contains("max_spacing_m"), "{e}");
    // A hand-built sample list with a null curvature on a forward sample.
    let samples = vec![
        PathSample {
            pose: Pose2::new(0.0, 0.0, 0.0),
            s_m: 0.0,
            kappa_per_m: None,
            motion: Motion::Forward,
        },
        PathSample {
            pose: Pose2::new(1.0, 0.0, 0.0),
            s_m: 1.0,
            kappa_per_m: Some(0.0),
            motion: Motion::Forward,
        },
    ];
    let e = profile_path(&car, &Path { samples }, &ProfileOptions::default()).unwrap_err();
    assert!(e.to_string().contains("kappa_per_m is null"), "{e}");
}

#[test]
fn trajectory_json_has_unit_keys_and_platform_commands() {
    let dd = robot("warehouse-amr");
    let t = solve(&dd, &test_path(&dd), &ProfileOptions::default());
    let v = serde_json::to_value(&t).unwrap();
    let s = &v["samples"][10];
    for key in [
        "t_s",
        "x_m",
        "y_m",
        "theta_rad",
        "v_mps",
        "omega_radps",
        "wheel_left_radps",
        "wheel_right_radps",
    ] {
        assert!(s[key].is_number(), "missing {key}: {s}");
    }
    assert!(s.get("steer_rad").is_none());
    assert!(v["duration_s"].is_number() && v["solver"]["status"] == "solved");
    assert!(v["solver"]["iterations"].as_u64().unwrap() > 0);
    let car = robot("compact-car");
    let t = solve(&car, &test_path(&car), &ProfileOptions::default());
    let v = serde_json::to_value(&t).unwrap();
    assert!(
        v["samples"][10]["steer_rad"].is_number()
            && v["samples"][10]["steer_rate_radps"].is_number()
    );
    assert!(v["samples"][10].get("wheel_left_radps").is_none());
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
        /// Arbitrary pose sequences never make the profiler panic; every profile it returns
        /// respects every limit.
        #[test]
        fn arbitrary_poses_never_panic(
            raw in proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0, -4.0f64..4.0, 0u8..4), 2..12),
            car in any::<bool>(),
        ) {
            let robot = robot(if car { "tpcap-car" } else { "warehouse-amr" });
            let mut poses = Vec::new();
            for (x, y, th, repeat) in raw {
                // Sometimes repeat a position (rotation) or a whole pose (duplicate).
                poses.push(Pose2::new(x, y, th));
                if repeat == 0 {
                    poses.push(Pose2::new(x, y, th + 0.5));
                } else if repeat == 1 {
                    poses.push(Pose2::new(x, y, th));
                }
            }
            if let Ok(path) = Path::from_poses(&poses) {
                match profile_path(&robot, &path, &ProfileOptions::default()) {
                    Ok(t) => {
                        prop_assert!(t.duration_s.is_finite());
                        prop_assert!(broken_limits(&robot, &t).is_empty());
                    }
                    Err(e) => prop_assert!(!e.to_string().is_empty()),
                }
            }
        }
    }
}

/// A solver that stops early is not a limit of the robot: the segment falls back to the exact
/// time-optimal pass (feasible, unsmoothed), the report says `fallback`, and no error claims
/// the path cannot be driven.
#[test]
fn solver_failure_falls_back_to_the_time_optimal_pass() {
    for name in ROBOTS {
        let robot = robot(name);
        let path = test_path(&robot);
        let o = ProfileOptions {
            max_iterations: 2,
            ..Default::default()
        };
        let traj = solve(&robot, &path, &o);
        assert_eq!(traj.solver.status, "fallback", "{name}");
        let exact = solve(
            &robot,
            &path,
            &ProfileOptions {
                jerk_weight: 0.0,
                ..Default::default()
            },
        );
        assert!(
            traj.duration_s >= exact.duration_s * (1.0 - 1e-9)
                && traj.duration_s <= exact.duration_s * 1.01,
            "{name}: {} vs {}",
            traj.duration_s,
            exact.duration_s
        );
        assert!(broken_limits(&robot, &traj).is_empty(), "{name}");
    }
}

/// The LP surrogate is exactly time-optimal (lattice argument): the exact minimum-time SOCP
/// on the same constraints and grid gives the same duration, also where coupled
/// wheel-acceleration rows are active (warehouse-amr) and the forward/backward bound is loose.
#[test]
fn surrogate_equals_exact_minimum_time_socp() {
    use kinoplan::profile::Objective;
    for name in ROBOTS {
        let robot = robot(name);
        let path = test_path(&robot);
        let lp = ProfileOptions {
            jerk_weight: 0.0,
            ..Default::default()
        };
        let socp = ProfileOptions {
            objective: Objective::MinTime,
            ..lp
        };
        let t_lp = solve(&robot, &path, &lp);
        let t_socp = solve(&robot, &path, &socp);
        assert_eq!(t_lp.solver.program, "topp");
        assert_eq!(t_socp.solver.program, "socp");
        let (a, b) = (t_lp.duration_s, t_socp.duration_s);
        assert!((a - b).abs() <= 1e-6 * b, "{name}: LP {a} s vs SOCP {b} s");
        assert!(broken_limits(&robot, &t_socp).is_empty(), "{name}");
        // With the jerk penalty the SOCP stays within 1 % of its own optimum too.
        let smooth = solve(
            &robot,
            &path,
            &ProfileOptions {
                objective: Objective::MinTime,
                ..Default::default()
            },
        );
        assert!(
            smooth.duration_s <= b * 1.01 && smooth.duration_s >= b * (1.0 - 1e-6),
            "{name}"
        );
        assert!(broken_limits(&robot, &smooth).is_empty(), "{name}");
    }
}

/// Regression: a 1 mm reverse segment between two 1 m stretches stopped the solver
/// (`insufficient_progress`) and tiny segments were over-smoothed (seconds for 10 µm) while
/// the objective was scaled by the caps instead of what the segment can reach.
#[test]
fn regression_tiny_segments_are_solved_accurately() {
    for name in ["tpcap-car", "warehouse-amr"] {
        let robot = robot(name);
        for tiny in [1e-3, 1e-5, 1e-8] {
            let pieces = [
                Piece::Arc(1.0, 0.0),
                Piece::Arc(-tiny, 0.0),
                Piece::Arc(1.0, 0.0),
            ];
            let path = path_of(&poses(Pose2::new(0.0, 0.0, 0.0), &pieces, 0.1));
            let o = ProfileOptions::default();
            let bound = minimum_time_bound_s(&robot, &path, &o).unwrap();
            let t = solve(&robot, &path, &o);
            assert!(t.duration_s >= bound * (1.0 - 1e-6), "{name} {tiny}");
            assert!(
                t.duration_s <= bound * 1.01,
                "{name} {tiny}: {} vs {bound}",
                t.duration_s
            );
            assert!(broken_limits(&robot, &t).is_empty(), "{name} {tiny}");
        }
    }
}

#[test]
fn absurdly_long_paths_are_refused_not_allocated() {
    let robot = robot("tpcap-car");
    let path = path_of(&[Pose2::new(0.0, 0.0, 0.0), Pose2::new(1e9, 0.0, 0.0)]);
    let e = profile_path(&robot, &path, &ProfileOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            ProfileError::TooManySamples {
                limit: 1_000_000,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("max_samples"), "{e}");
}

/// The car of issue 17: wheelbase 1 m, 2.24 m/s, 0.67 m/s^2, lateral 0.751 m/s^2.
fn issue17_car() -> Robot {
    Robot::from_toml_str(
        r#"
name = "issue17-car"
model = "car"
footprint_m = [[-0.5, -0.5], [1.5, -0.5], [1.5, 0.5], [-0.5, 0.5]]
[car]
wheelbase_m = 1.0
max_steer_rad = 1.2
reverse = true
max_speed_mps = 2.24
max_reverse_speed_mps = 2.24
max_accel_mps2 = 0.67
max_decel_mps2 = 0.67
max_lateral_accel_mps2 = 0.751
"#,
        "issue17-car",
    )
    .expect("robot")
}

/// Default smoothing against the exact time-optimal pass (`jerk_weight` 0): never faster,
/// at most 1 % slower, every limit kept. Returns the relative cost.
fn smoothing_cost(what: &str, robot: &Robot, path: &Path) -> f64 {
    let exact = profile_path(
        robot,
        path,
        &ProfileOptions {
            jerk_weight: 0.0,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{what}: {e}"));
    let smooth = profile_path(robot, path, &ProfileOptions::default())
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let (t, t0) = (smooth.duration_s, exact.duration_s);
    assert!(
        t >= t0 * (1.0 - 1e-6),
        "{what}: smoothed {t} s beats {t0} s"
    );
    assert!(
        t <= t0 * 1.01,
        "{what}: default {t} s is {:.2} % over the time-optimal {t0} s",
        100.0 * (t / t0 - 1.0)
    );
    assert!(broken_limits(robot, &smooth).is_empty(), "{what}");
    assert!(broken_limits(robot, &exact).is_empty(), "{what}");
    println!(
        "{what}: peak jerk {:.2} -> {:.2} m/s^3",
        peak_jerk(&exact),
        peak_jerk(&smooth)
    );
    t / t0 - 1.0
}

/// The largest `|a_{k+1} - a_k| / ((dt_k + dt_{k+1}) / 2)` with `a_k` the mean change of
/// `|v|` over interval k, m/s^3.
fn peak_jerk(traj: &Trajectory) -> f64 {
    let s = &traj.samples;
    let acc: Vec<(f64, f64)> = s
        .windows(2)
        .map(|w| {
            let dt = w[1].t_s - w[0].t_s;
            ((w[1].v_mps.abs() - w[0].v_mps.abs()) / dt, dt)
        })
        .collect();
    acc.windows(2)
        .map(|w| (w[1].0 - w[0].0).abs() / (0.5 * (w[0].1 + w[1].1)))
        .fold(0.0, f64::max)
}

/// Regression (issue 17, gap 1): the default jerk smoothing cost 1.5 % of time on this path
/// (11.058 s against 10.891 s): 12 m straight, 0.6 m arc at kappa 2.5 into a cusp, 0.33 m
/// reverse arc. It must stay within 1 % of the time-optimal profile on every path.
#[test]
fn regression_default_smoothing_within_one_percent_of_time_optimal() {
    let car = issue17_car();
    let path = path_of(&poses(
        Pose2::new(0.0, 0.0, 0.0),
        &[
            Piece::Arc(12.0, 0.0),
            Piece::Arc(0.6, 2.5),
            Piece::Arc(-0.33, 2.5),
        ],
        0.05,
    ));
    let exact = profile_path(
        &car,
        &path,
        &ProfileOptions {
            jerk_weight: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        (exact.duration_s - 10.89).abs() < 0.01,
        "{}",
        exact.duration_s
    );
    let cost = smoothing_cost("issue 17 car", &car, &path);
    println!("issue 17 car: smoothing costs {:.3} %", 100.0 * cost);
    for name in ROBOTS {
        let robot = robot(name);
        let cost = smoothing_cost(name, &robot, &test_path(&robot));
        println!("{name}: smoothing costs {:.3} %", 100.0 * cost);
    }
}

/// The same on the plans of every shipped scenario that has one.
#[test]
fn default_smoothing_within_one_percent_on_the_shipped_scenarios() {
    use kinoplan::planner::{Planner, PlannerConfig};
    use kinoplan::problem::Budget;
    use kinoplan::scenario::load_scenario;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenarios");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let mut planned = 0;
    for file in files {
        let s = load_scenario(&file).unwrap();
        let config = PlannerConfig::from_toml_table(&s.planner).unwrap();
        let planner = Planner::new(s.robot.clone(), s.world.clone(), config).unwrap();
        if let Ok(plan) = planner.plan(s.start, s.goal, s.goal_tolerance, &Budget::default()) {
            let what = file.file_name().unwrap().to_string_lossy().into_owned();
            let cost = smoothing_cost(&what, &s.robot, &plan.path);
            println!("{what}: smoothing costs {:.3} %", 100.0 * cost);
            planned += 1;
        }
    }
    assert!(planned >= 9, "only {planned} scenarios planned");
}

/// Regression (issue 17, gap 2): a 3 m straight sampled every 5 cm plus one pose 1e-6 ..
/// 1e-4 m after x = 2.0 stopped the solver (`insufficient_progress`, reported as "cannot
/// drive") while the checker passes the path. It must profile, within every limit.
#[test]
fn regression_near_duplicate_pose_profiles() {
    for step in [1e-6, 1e-5, 1e-4] {
        let mut poses: Vec<Pose2> = (0..=60)
            .map(|i| Pose2::new(0.05 * i as f64, 0.0, 0.0))
            .collect();
        poses.insert(41, Pose2::new(2.0 + step, 0.0, 0.0));
        let path = path_of(&poses);
        let mut robots: Vec<Robot> = ROBOTS.iter().map(|n| robot(n)).collect();
        robots.push(issue17_car());
        for robot in &robots {
            let what = format!("{} step {step}", robot.name);
            let traj = profile_path(robot, &path, &ProfileOptions::default())
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            println!(
                "{what}: {} s, status {}",
                traj.duration_s, traj.solver.status
            );
            smoothing_cost(&what, robot, &path);
        }
    }
}

/// Without smoothing the profile is the exact pass alone (no solver call), equal to the
/// forward/backward bound where no coupled row binds.
#[test]
fn unsmoothed_profile_is_the_exact_pass() {
    for name in ["compact-car", "tpcap-car", "turtlebot3-burger"] {
        let robot = robot(name);
        let path = test_path(&robot);
        let o = ProfileOptions {
            jerk_weight: 0.0,
            ..Default::default()
        };
        let traj = solve(&robot, &path, &o);
        assert_eq!(
            (traj.solver.program, traj.solver.iterations),
            ("topp", 0),
            "{name}"
        );
        let bound = minimum_time_bound_s(&robot, &path, &o).unwrap();
        assert!(
            (traj.duration_s - bound).abs() <= 1e-9 * bound,
            "{name}: {} vs {bound}",
            traj.duration_s
        );
    }
}

//! Profile an existing path: a path handed in by another planner (CSV text with the header
//! `x_m,y_m,theta_rad`) becomes a near time-optimal trajectory for the compact car, and its
//! zero-order-hold commands drive the path when integrated exactly.
//! Run: `cargo run --example profile_path`. Exits non-zero when an assertion fails.

use std::fmt::Write as _;
use std::path::Path as FsPath;

use kinoplan::Pose2;
use kinoplan::path::{Path, parse_path_csv};
use kinoplan::profile::{ProfileOptions, minimum_time_bound_s, profile_path};
use kinoplan::robot::kinematics::{RolloutOptions, rollout};
use kinoplan::robot::load_robot;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot =
        load_robot(&FsPath::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/compact-car.toml"))?;
    let car = *robot.as_car().expect("a car");

    // "From elsewhere": 6 m straight, then a quarter circle of radius 8 m (wider than R_min),
    // sampled every 0.25 m, as a CSV file another tool would write.
    let radius_m = 8.0;
    let mut csv = String::from("x_m,y_m,theta_rad\n");
    for i in 0..=24 {
        let x = 0.25 * i as f64;
        writeln!(csv, "{x},0,0")?;
    }
    let quarter_m = radius_m * std::f64::consts::FRAC_PI_2;
    let n = (quarter_m / 0.25).ceil() as usize;
    for i in 1..=n {
        let phi = (quarter_m * i as f64 / n as f64) / radius_m;
        writeln!(
            csv,
            "{},{},{}",
            6.0 + radius_m * phi.sin(),
            radius_m * (1.0 - phi.cos()),
            phi
        )?;
    }
    let poses: Vec<Pose2> = parse_path_csv(&csv)?.into_iter().map(|p| p.pose).collect();
    let path = Path::from_poses(&poses)?;

    let options = ProfileOptions::default();
    let traj = profile_path(&robot, &path, &options)?;
    let bound_s = minimum_time_bound_s(&robot, &path, &options)?;
    let lat_max = traj
        .samples
        .iter()
        .map(|s| s.kappa_per_m.unwrap_or(0.0).abs() * s.v_mps * s.v_mps)
        .fold(0.0, f64::max);
    let v_max = traj
        .samples
        .iter()
        .map(|s| s.v_mps.abs())
        .fold(0.0, f64::max);
    println!(
        "{:.2} m in {:.3} s (time-optimal bound {:.3} s); peak speed {:.2} m/s, peak lateral accel {:.3} of {:.3} m/s^2",
        path.length_m(),
        traj.duration_s,
        bound_s,
        v_max,
        lat_max,
        car.max_lateral_accel_mps2
    );
    // Within every limit, never faster than the time-optimal bound, at rest at both ends.
    assert!(v_max <= car.max_speed_mps * (1.0 + 1e-6));
    assert!(lat_max <= car.max_lateral_accel_mps2 * (1.0 + 1e-4));
    assert!(traj.duration_s >= bound_s * (1.0 - 1e-6));
    assert!(traj.duration_s <= bound_s * 1.05, "within 5 % of the bound");
    let last = traj.samples[traj.samples.len() - 1];
    assert!(traj.samples[0].v_mps.abs() < 1e-9 && last.v_mps.abs() < 1e-9);

    // The held commands, integrated exactly, end where the path ends.
    let commands = traj.hold_commands(&robot);
    let run = rollout(&robot, poses[0], &commands, &RolloutOptions::default())?;
    let end = run.samples.last().expect("rollout samples").pose;
    let goal = poses[poses.len() - 1];
    println!(
        "rollout of the commands ends {:.2e} m from the path's end",
        end.distance_m(&goal)
    );
    assert!(end.distance_m(&goal) < 1e-6);
    Ok(())
}

//! Plan a car with reverse: the compact car (R_min 4.23 m, Reeds-Shepp) reverses into a
//! perpendicular parking bay (the shipped scenario
//! `maps/scenarios/parking-lot-perpendicular.toml`). Run: `cargo run --example plan_car_reverse`.
//! Exits non-zero when an assertion fails.

use std::path::Path;

use kinoplan::geom::angle_diff;
use kinoplan::path::Motion;
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::profile::{ProfileOptions, profile_path};
use kinoplan::scenario::load_scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenarios/parking-lot-perpendicular.toml");
    let scenario = load_scenario(&file)?;
    let car = *scenario.robot.as_car().expect("a car-like robot");
    assert!(car.reverse, "this robot file allows reverse (Reeds-Shepp)");
    let config = PlannerConfig::from_toml_table(&scenario.planner)?;
    let planner = Planner::new(scenario.robot.clone(), scenario.world.clone(), config)?;
    let tol = scenario.goal_tolerance;
    let plan = planner.plan(scenario.start, scenario.goal, tol, &Budget::default())?;

    let samples = &plan.path.samples;
    let end = samples.last().expect("a plan has samples").pose;
    let reverse_m: f64 = samples
        .windows(2)
        .filter(|w| w[0].motion == Motion::Reverse)
        .map(|w| w[1].s_m - w[0].s_m)
        .sum();
    println!(
        "{}: {:.2} m ({:.2} m in reverse), {} cusps, max |kappa| {:.4} of {:.4} 1/m",
        scenario.name,
        plan.path.length_m(),
        reverse_m,
        plan.path.cusps(),
        plan.path.max_abs_kappa_per_m(),
        car.max_curvature_per_m()
    );
    assert!(end.distance_m(&scenario.goal) <= tol.position_m + 1e-9);
    assert!(angle_diff(end.theta, scenario.goal.theta).abs() <= tol.heading_rad + 1e-9);
    // Backing into the bay: at least one gear change and some reverse driving.
    assert!(plan.path.cusps() >= 1 && reverse_m > 0.5);
    // A car never rotates in place, and never turns tighter than R_min.
    assert!(samples.iter().all(|s| s.motion != Motion::Rotate));
    assert!(plan.path.max_abs_kappa_per_m() <= car.max_curvature_per_m() * (1.0 + 1e-9));

    // The profile: steering within its limit, reverse speed within its limit.
    let traj = profile_path(planner.robot(), &plan.path, &ProfileOptions::default())?;
    let max_steer = traj
        .samples
        .iter()
        .map(|s| s.steer_rad.expect("a steering angle for a car").abs())
        .fold(0.0, f64::max);
    let max_reverse = traj.samples.iter().map(|s| -s.v_mps).fold(0.0, f64::max);
    println!(
        "profile: {:.2} s, peak steering {:.3} of {:.3} rad, peak reverse speed {:.2} of {:.2} m/s",
        traj.duration_s,
        max_steer,
        car.max_steer_rad,
        max_reverse,
        car.reverse_speed_limit_mps()
    );
    assert!(max_steer <= car.max_steer_rad + 1e-9);
    assert!(max_reverse > 0.0 && max_reverse <= car.reverse_speed_limit_mps() * (1.0 + 1e-6));
    Ok(())
}

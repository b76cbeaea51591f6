//! Plan for a differential-drive base: the TurtleBot3 Burger through a 0.9 m door into an
//! office (the shipped scenario `maps/scenarios/office-turtlebot-room.toml`), then profile the
//! path into wheel-speed commands. Run: `cargo run --example plan_diff_drive`.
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
        Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenarios/office-turtlebot-room.toml");
    let scenario = load_scenario(&file)?;
    let config = PlannerConfig::from_toml_table(&scenario.planner)?;
    let planner = Planner::new(scenario.robot.clone(), scenario.world.clone(), config)?;
    let tol = scenario.goal_tolerance;
    let plan = planner.plan(scenario.start, scenario.goal, tol, &Budget::default())?;

    let end = plan.path.samples.last().expect("a plan has samples").pose;
    println!(
        "{}: {:.2} m, {} samples, {:.2} rad rotated in place, {} expansions",
        scenario.name,
        plan.path.length_m(),
        plan.path.samples.len(),
        plan.path.rotation_rad(),
        plan.stats.expansions
    );
    assert!(
        end.distance_m(&scenario.goal) <= tol.position_m + 1e-9,
        "goal position missed"
    );
    assert!(angle_diff(end.theta, scenario.goal.theta).abs() <= tol.heading_rad + 1e-9);
    // A differential drive may turn on the spot, and it never needs to reverse here.
    assert!(plan.path.samples.iter().any(|s| s.motion == Motion::Rotate));
    assert!(plan.path.length_m() >= scenario.start.distance_m(&scenario.goal));
    // Every path pose is collision-free under the planner's own checker.
    assert!(
        plan.path
            .samples
            .iter()
            .all(|s| planner.checker().is_pose_free(&s.pose))
    );

    // The velocity profile: wheel speeds within the wheel limit, at rest at both ends.
    let robot = planner.robot();
    let dd = robot.as_diff_drive().expect("a differential drive");
    let traj = profile_path(robot, &plan.path, &ProfileOptions::default())?;
    let max_wheel = traj
        .samples
        .iter()
        .map(|s| {
            let l = s.wheel_left_radps.expect("wheel speeds for a diff-drive");
            let r = s.wheel_right_radps.expect("wheel speeds for a diff-drive");
            l.abs().max(r.abs())
        })
        .fold(0.0, f64::max);
    println!(
        "profile: {:.2} s, peak wheel speed {:.3} of {:.3} rad/s",
        traj.duration_s, max_wheel, dd.max_wheel_speed_radps
    );
    assert!(max_wheel <= dd.max_wheel_speed_radps * (1.0 + 1e-6));
    let (first, last) = (traj.samples[0], traj.samples[traj.samples.len() - 1]);
    assert!(first.v_mps.abs() < 1e-9 && last.v_mps.abs() < 1e-9);
    assert!(traj.duration_s >= plan.path.length_m() / dd.max_speed_mps());
    Ok(())
}

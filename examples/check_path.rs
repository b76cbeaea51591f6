//! Check a path from elsewhere: another planner hands in `nav_msgs/Path` JSON (written here
//! with [`kinoplan::ros`]); the independent feasibility checker says whether the compact car
//! can drive it in the parking lot, and if not, exactly what breaks. The classic mistake, a
//! car path that turns on the spot (the model silently became a differential drive), is
//! caught and labelled. Run: `cargo run --example check_path`. Exits non-zero when an
//! assertion fails.

use std::path::Path as FsPath;

use kinoplan::Pose2;
use kinoplan::check::input::parse_path_any_json;
use kinoplan::check::{CheckOptions, ViolationKind, check_path_in_world};
use kinoplan::path::Path;
use kinoplan::ros::{Stamp, nav_path_of_path};
use kinoplan::scenario::load_scenario;

/// The `nav_msgs/Path` JSON another tool would publish for these poses (untimed).
fn nav_json(poses: &[Pose2]) -> Result<String, Box<dyn std::error::Error>> {
    let path = Path::from_poses(poses)?;
    Ok(serde_json::to_string(&nav_path_of_path(
        &path,
        "map",
        Stamp::default(),
    ))?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = FsPath::new(env!("CARGO_MANIFEST_DIR"))
        .join("maps/scenarios/parking-lot-perpendicular.toml");
    let scenario = load_scenario(&file)?;
    let (robot, world) = (&scenario.robot, &scenario.world);
    let options = CheckOptions::default();

    // 1. Down the aisle, 6 m straight: feasible.
    let aisle: Vec<Pose2> = (0..=24)
        .map(|i| Pose2::new(4.0 + 0.25 * i as f64, 8.75, 0.0))
        .collect();
    let poses = parse_path_any_json(&nav_json(&aisle)?)?;
    let report = check_path_in_world(robot, world, &poses, None, &options)?;
    println!("aisle: {}", report.summary().trim_end());
    assert!(
        report.feasible,
        "a straight drive down the empty aisle is feasible"
    );
    assert!(report.margins.min_clearance_m.is_some_and(|c| c > 0.0));

    // 2. The same, then the heading swings by 0.5 rad on the spot: a car cannot do that.
    let mut spin = aisle.clone();
    let end = *spin.last().expect("poses");
    spin.push(Pose2::new(end.x, end.y, 0.5));
    let poses = parse_path_any_json(&nav_json(&spin)?)?;
    let report = check_path_in_world(robot, world, &poses, None, &options)?;
    println!("spin: {}", report.summary().trim_end());
    let v = report.first().expect("a violation");
    assert_eq!(v.kind, ViolationKind::RotationInPlaceForbidden);
    assert_eq!(
        (v.index, v.label.name()),
        (aisle.len() - 1, "planning_error")
    );

    // 3. The aisle path, time-stamped at 6 m/s (the car's limit is 3 m/s): a control error.
    let timed: Vec<_> = poses
        .iter()
        .take(aisle.len())
        .enumerate()
        .map(|(i, p)| kinoplan::path::TimedPose {
            pose: p.pose,
            t_s: Some(0.25 * i as f64 / 6.0),
        })
        .collect();
    let report = check_path_in_world(robot, world, &timed, None, &options)?;
    println!("too fast: {}", report.summary().trim_end());
    assert!(report.has(ViolationKind::SpeedExceeded));
    let v = report
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::SpeedExceeded)
        .expect("speed violation");
    assert_eq!(v.label.name(), "control_error");
    assert!(v.value > robot.as_car().expect("a car").max_speed_mps);

    // 4. Straight south into the parked car at x = 8.8: a collision with its depth.
    let crash: Vec<Pose2> = (0..12)
        .map(|i| Pose2::new(8.8, 8.75 - 0.5 * i as f64, -std::f64::consts::FRAC_PI_2))
        .collect();
    let poses = parse_path_any_json(&nav_json(&crash)?)?;
    let report = check_path_in_world(robot, world, &poses, None, &options)?;
    println!("crash: {}", report.summary().trim_end());
    let v = report
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::Collision)
        .expect("a collision");
    assert!(v.value < 0.0, "a penetration depth");
    Ok(())
}

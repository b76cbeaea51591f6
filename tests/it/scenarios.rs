//! Golden scenario tests over this project's own maps (maps/scenarios): outcome, failure label,
//! length within a tolerance, cusps; every returned path is re-checked sample by sample.

use std::path::Path;

use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::scenario::load_scenario;

/// (scenario file, expected outcome: Ok((length_m, cusps)) or Err((label, kind)))
type Expect = Result<(f64, usize), (&'static str, &'static str)>;

fn goldens() -> Vec<(&'static str, Expect)> {
    vec![
        ("garage-corner-bay.toml", Ok((19.48, 1))),
        ("narrow-street-three-point-turn.toml", Ok((13.32, 5))),
        ("office-closet-rotation.toml", Ok((4.70, 0))),
        ("office-turtlebot-room.toml", Ok((12.93, 0))),
        ("office-warehouse-aisle.toml", Ok((21.55, 0))),
        ("parking-lot-parallel.toml", Ok((14.99, 2))),
        ("parking-lot-perpendicular.toml", Ok((20.48, 1))),
        ("parking-lot-perpendicular-forward.toml", Ok((17.59, 2))),
        ("wide-street-u-turn-dubins.toml", Ok((17.37, 0))),
        (
            "narrow-street-forward-only-turn.toml",
            Err(("planning_error", "no_path")),
        ),
        (
            "office-turtlebot-goal-in-wall.toml",
            Err(("state_error", "goal_in_collision")),
        ),
        (
            "parking-lot-goal-in-car.toml",
            Err(("state_error", "goal_in_collision")),
        ),
        (
            "parking-lot-gap-too-short.toml",
            Err(("planning_error", "no_path")),
        ),
        (
            "office-amr-door-too-narrow.toml",
            Err(("planning_error", "no_path")),
        ),
    ]
}

fn scenario_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenarios")
}

#[test]
fn every_scenario_file_has_a_golden() {
    let mut files: Vec<String> = std::fs::read_dir(scenario_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    files.sort();
    let mut known: Vec<String> = goldens().iter().map(|g| g.0.to_string()).collect();
    known.sort();
    assert_eq!(
        files, known,
        "add a golden for every scenario in maps/scenarios"
    );
}

#[test]
fn scenarios_match_their_goldens() {
    for (file, expect) in goldens() {
        let s = load_scenario(&scenario_dir().join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let mut config = PlannerConfig::from_toml_table(&s.planner).unwrap();
        // The goldens are verdicts of the expansion budget, not of the machine's load: under
        // a loaded machine the 10 s wall clock ran out first (issue 18).
        config.time_budget_ms = 3_600_000.0;
        let planner = Planner::new(s.robot.clone(), s.world.clone(), config).unwrap();
        let result = planner.plan(s.start, s.goal, s.goal_tolerance, &Budget::default());
        match (result, expect) {
            (Ok(plan), Ok((length, cusps))) => {
                let got = plan.path.length_m();
                assert!(
                    (got - length).abs() <= 0.10 * length,
                    "{file}: length {got:.2} m, golden {length} m"
                );
                assert!(
                    plan.path.cusps() <= cusps + 1,
                    "{file}: {} cusps, golden {cusps}",
                    plan.path.cusps()
                );
                for (i, p) in plan.path.samples.iter().enumerate() {
                    assert!(
                        planner.checker().is_pose_free(&p.pose),
                        "{file}: sample {i} collides"
                    );
                }
                if !s.robot.platform.can_rotate_in_place() {
                    assert!(
                        plan.path.rotation_rad() == 0.0,
                        "{file}: a car rotated in place"
                    );
                }
            }
            (Err(e), Err((label, kind))) => {
                assert_eq!(
                    (e.label().name(), e.kind().as_str()),
                    (label, kind),
                    "{file}: {e}"
                );
            }
            (Ok(plan), Err(want)) => panic!(
                "{file}: expected {want:?}, got a {:.2} m path",
                plan.path.length_m()
            ),
            (Err(e), Ok(_)) => panic!("{file}: expected a path, got {e}"),
        }
    }
}

//! `kinoplan plan` as a user runs it: exit codes, the record, failure labels, flags,
//! determinism across runs and thread counts.

use crate::common::cli::{code, kinoplan, root, stderr};

fn plan_record(args: &[&str], threads: Option<&str>) -> (i32, serde_json::Value, String) {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_kinoplan"));
    cmd.args(args).current_dir(root());
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t);
    }
    let out = cmd.output().expect("runs");
    let c = code(&out);
    let v = serde_json::from_slice(&out.stdout).unwrap_or(serde_json::Value::Null);
    (c, v, stderr(&out))
}

/// The record with every wall-clock field (`*_ms`) removed.
fn masked(mut v: serde_json::Value) -> serde_json::Value {
    fn walk(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !k.ends_with("_ms"));
                m.values_mut().for_each(walk);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(walk),
            _ => {}
        }
    }
    walk(&mut v);
    v
}

#[test]
fn plans_a_parking_scenario_into_a_complete_record() {
    let (c, r, err) = plan_record(&["plan", "maps/scenarios/parking-lot-parallel.toml"], None);
    assert_eq!(c, 0, "{err}");
    assert_eq!(r["schema"], "kinoplan/evidence/v1");
    assert_eq!(r["status"], "planned");
    assert!(r["failure"].is_null());
    let path = r["path"].as_array().unwrap();
    assert!(path.len() > 10);
    for s in path {
        for k in ["x_m", "y_m", "theta_rad", "s_m", "kappa_per_m", "motion"] {
            assert!(s.get(k).is_some(), "path sample lacks {k}");
        }
        assert_ne!(s["motion"], "rotate", "a car never rotates in place");
    }
    let traj = r["trajectory"]["samples"].as_array().unwrap();
    assert!(
        traj.iter()
            .all(|s| s.get("steer_rad").is_some() && s.get("v_mps").is_some())
    );
    let m = &r["metrics"];
    assert!(m["length_m"].as_f64().unwrap() > 5.0);
    assert!(m["duration_s"].as_f64().unwrap() > 0.0);
    assert!(m["goal_position_error_m"].as_f64().unwrap() <= 0.05);
    assert_eq!(r["inputs"]["robot"]["name"], "compact-car");
    assert!(r["inputs"]["robot"]["min_turn_radius_m"].as_f64().unwrap() > 4.2);
    assert_eq!(r["inputs"]["map"]["width_cells"], 800);
    for k in ["expansions", "search_ms", "profile_ms", "total_ms"] {
        assert!(r["stats"].get(k).is_some(), "stats lack {k}");
    }
    assert!(r["units"]["_mps"].is_string());
    // The record carries the independent check of this very path and trajectory.
    assert_eq!(r["check"]["feasible"], true);
    assert_eq!(
        r["check"]["path"]["violations"].as_array().unwrap().len(),
        0
    );
    assert_eq!(r["check"]["trajectory"]["feasible"], true);
    assert!(r["check"]["trajectory"]["timed"].as_bool().unwrap());
}

#[test]
fn same_record_on_any_run_and_thread_count() {
    let args = ["plan", "maps/scenarios/narrow-street-three-point-turn.toml"];
    let (_, a, _) = plan_record(&args, Some("1"));
    let (_, b, _) = plan_record(&args, Some("2"));
    let (_, c, _) = plan_record(&args, None);
    let (a, b, c) = (masked(a), masked(b), masked(c));
    assert_eq!(a["status"], "planned");
    assert_eq!(
        serde_json::to_string(&a["path"]).unwrap(),
        serde_json::to_string(&b["path"]).unwrap()
    );
    assert_eq!(a, b, "1 vs 2 threads");
    assert_eq!(a, c, "two runs");
}

#[test]
fn failures_exit_1_with_label_and_reason() {
    let (c, r, err) = plan_record(
        &["plan", "maps/scenarios/parking-lot-goal-in-car.toml"],
        None,
    );
    assert_eq!(c, 1);
    // A state_error: the request cannot be served as posed (DESIGN §6).
    assert_eq!(r["status"], "rejected");
    assert_eq!(r["failure"]["label"], "state_error");
    assert_eq!(r["failure"]["kind"], "goal_in_collision");
    assert!(err.contains("goal pose"), "{err}");
    let (c, r, err) = plan_record(
        &[
            "plan",
            "maps/scenarios/narrow-street-forward-only-turn.toml",
        ],
        None,
    );
    assert_eq!(c, 1);
    assert_eq!(r["status"], "no_path");
    assert_eq!(r["failure"]["label"], "planning_error");
    assert!(
        err.contains("allowing reverse would have found a path"),
        "{err}"
    );
}

#[test]
fn flags_override_and_stand_alone() {
    // Override the goal of a scenario.
    let (c, r, err) = plan_record(
        &[
            "plan",
            "maps/scenarios/office-turtlebot-room.toml",
            "--goal",
            "3,10,0",
        ],
        None,
    );
    assert_eq!(c, 0, "{err}");
    assert_eq!(r["inputs"]["goal"]["x_m"], 3.0);
    // The same problem from flags alone.
    let (c, r, err) = plan_record(
        &[
            "plan",
            "--map",
            "maps/office-warehouse.yaml",
            "--robot",
            "maps/robots/turtlebot3-burger.toml",
            "--start",
            "1,10,0",
            "--goal",
            "3,10,0",
        ],
        None,
    );
    assert_eq!(c, 0, "{err}");
    assert_eq!(r["status"], "planned");
}

/// Regression (issue 15, item 1): flags given with a scenario were applied by writing the
/// scenario out again as TOML text and reading that back, so an error in the file named a
/// line of the rewritten text (here line 8, section `[goal_tolerance]`, of a five-line file).
/// The file's own line and key are named; the robot the flag replaces is still never read.
#[test]
fn an_error_in_an_overridden_scenario_names_its_own_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let scen = dir.path().join("scen.toml");
    let map = root().join("maps/office-warehouse.yaml");
    std::fs::write(
        &scen,
        format!(
            "map = {:?}\ngoal_tolerance = {{ position_m = \"x\", heading_rad = 0.1 }}\n\
             robot = \"missing.toml\"\nstart = [1, 10, 0]\ngoal = [3, 10, 0]\n",
            map.display().to_string()
        ),
    )
    .unwrap();
    let robot = root().join("maps/robots/turtlebot3-burger.toml");
    let scen_s = scen.to_str().unwrap();
    let out = kinoplan(&["plan", scen_s, "--robot", robot.to_str().unwrap()], None);
    assert_eq!(code(&out), 2, "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("scen.toml: line 2, key `goal_tolerance`") && err.contains("\"x\""),
        "{err}"
    );
    assert!(!err.contains("missing.toml"), "{err}");
}

#[test]
fn bad_inputs_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "map = \"../maps/office-warehouse.yaml\"\nrobot = \"x.toml\"\nstart = [0, 0]\ngoal = [1, 1, 0]\n",
    )
    .unwrap();
    let planner_bad = dir.path().join("planner.toml");
    let text = std::fs::read_to_string(root().join("maps/scenarios/office-turtlebot-room.toml"))
        .unwrap()
        .replace(
            "../office-warehouse.yaml",
            &root()
                .join("maps/office-warehouse.yaml")
                .display()
                .to_string(),
        )
        .replace(
            "../robots/",
            &format!("{}/", root().join("maps/robots").display()),
        );
    std::fs::write(
        &planner_bad,
        format!("{text}\n[planner]\nheading_bins = 0\n"),
    )
    .unwrap();
    for args in [
        vec!["plan"],
        vec!["plan", "no-such.toml"],
        vec!["plan", bad.to_str().unwrap()],
        vec!["plan", planner_bad.to_str().unwrap()],
        vec![
            "plan",
            "maps/scenarios/office-turtlebot-room.toml",
            "--start",
            "1,nan,0",
        ],
        vec![
            "plan",
            "maps/scenarios/office-turtlebot-room.toml",
            "--max-expansions",
            "0",
        ],
        vec![
            "plan",
            "maps/scenarios/office-turtlebot-room.toml",
            "--out",
            "maps/scenarios/office-turtlebot-room.toml",
        ],
    ] {
        let out = kinoplan(&args, None);
        assert_eq!(code(&out), 2, "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).trim().is_empty());
    }
}

/// Regression (issue 14, hole 7): a goal inside an obstacle was recorded, and drawn in the SVG
/// title, as `no_path`; it is `rejected` (a `state_error`) in the record, the SVG title and on
/// stderr, and still exits 1.
#[test]
fn a_goal_in_a_wall_is_rejected_in_record_and_svg_title() {
    let dir = tempfile::tempdir().unwrap();
    let (rec, svg) = (dir.path().join("plan.json"), dir.path().join("plan.svg"));
    let out = kinoplan(
        &[
            "plan",
            "maps/scenarios/office-turtlebot-goal-in-wall.toml",
            "--out",
            rec.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ],
        Some(&root()),
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("rejected: state_error"),
        "{}",
        stderr(&out)
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&rec).unwrap()).unwrap();
    assert_eq!(r["status"], "rejected");
    assert_eq!(r["failure"]["label"], "state_error");
    assert_eq!(r["failure"]["kind"], "goal_in_collision");
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(
        picture.contains(
            "office-turtlebot-goal-in-wall.toml · office-warehouse.yaml · turtlebot3-burger · rejected"
        ),
        "the SVG title does not show the record's status"
    );
    assert!(!picture.contains("no_path"));
}

/// Regression (issue 14, hole 4): a start heading 3e-5 rad (and 3e-6 rad) off the goal's made
/// the self-check reject a good plan (`command_mismatch ... needs no motion or no motion`):
/// the profile samples the tiny rotation finer than the checker's heading noise. It plans,
/// for the Burger and the warehouse AMR, at the start and at the goal.
#[test]
fn a_tiny_rotation_at_start_or_goal_plans_and_passes_its_check() {
    for robot in [
        "maps/robots/turtlebot3-burger.toml",
        "maps/robots/warehouse-amr.toml",
    ] {
        for (start, goal) in [
            ("1,10,0.00003", "3,10,0"),
            ("1,10,0.000003", "3,10,0"),
            ("1,10,-0.00003", "3,10,0"),
            ("1,10,0", "3,10,0.00003"),
        ] {
            let (c, r, err) = plan_record(
                &[
                    "plan",
                    "--map",
                    "maps/office-warehouse.yaml",
                    "--robot",
                    robot,
                    "--start",
                    start,
                    "--goal",
                    goal,
                ],
                None,
            );
            assert_eq!(c, 0, "{robot} {start} -> {goal}: {err}");
            assert_eq!(r["status"], "planned");
            assert_eq!(r["check"]["feasible"], true);
        }
    }
}

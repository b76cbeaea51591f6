//! `kinoplan plan` and `render` around files (issue 20): a record names its map so that it
//! renders from any directory and notices a changed map; the `[planner]` settings, the
//! unknown-space policy and the goal tolerance as flags; messages that name the flag.

use std::path::Path;

use crate::common::cli::{code, kinoplan, root, stderr};

/// A quick request that writes a full record with a map (the goal lies in a parked car:
/// `state_error`, exit 1).
const GOAL_IN_CAR: &str = "maps/scenarios/parking-lot-goal-in-car.toml";

fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A copy of the parking lot map and a goal-in-car scenario over it in `dir`.
fn scenario_in(dir: &Path) -> std::path::PathBuf {
    for f in ["parking-lot.yaml", "parking-lot.pgm"] {
        std::fs::copy(root().join("maps").join(f), dir.join(f)).unwrap();
    }
    let robot = root().join("maps/robots/compact-car.toml");
    let text = format!(
        "map = \"parking-lot.yaml\"\nrobot = {:?}\nstart = [4, 8.75, 0]\ngoal = [8.8, 1.5, 1.5707963267948966]\n",
        robot.display().to_string()
    );
    let s = dir.join("lot.toml");
    std::fs::write(&s, text).unwrap();
    s
}

/// Issue 20: the record stored `maps/scenarios/../parking-lot.yaml`, relative to where
/// `plan` ran, so `render plan.json` from another directory failed.
#[test]
fn a_record_renders_from_any_directory() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("records");
    std::fs::create_dir(&sub).unwrap();
    let record = sub.join("plan.json");
    let out = kinoplan(
        &["plan", GOAL_IN_CAR, "--out", record.to_str().unwrap()],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let r = read_json(&record);
    let map = &r["inputs"]["map"];
    assert_eq!(map["path"], "maps/scenarios/../parking-lot.yaml");
    let abs = std::fs::canonicalize(root().join("maps/parking-lot.yaml")).unwrap();
    assert_eq!(map["absolute_path"], abs.display().to_string());
    let from_record = map["path_from_record"].as_str().unwrap();
    assert!(from_record.ends_with("parking-lot.yaml"), "{from_record}");
    assert!(
        std::fs::canonicalize(sub.join(from_record)).unwrap() == abs,
        "{from_record}"
    );
    assert!(map["digest"].as_str().unwrap().starts_with("fnv1a64:"));
    // From the record's own directory, from its parent, and from the root.
    for (cwd, arg) in [
        (sub.as_path(), "plan.json"),
        (dir.path(), "records/plan.json"),
        (Path::new("/"), record.to_str().unwrap()),
    ] {
        let out = kinoplan(&["render", arg], Some(cwd));
        assert_eq!(code(&out), 0, "{}: {}", cwd.display(), stderr(&out));
        assert!(String::from_utf8_lossy(&out.stdout).contains("<svg"));
    }
}

#[test]
fn a_record_and_its_map_move_together_and_a_changed_map_is_noticed() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a");
    std::fs::create_dir_all(a.join("out")).unwrap();
    let scenario = scenario_in(&a);
    let out = kinoplan(
        &[
            "plan",
            scenario.to_str().unwrap(),
            "--out",
            a.join("out/plan.json").to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert_eq!(
        read_json(&a.join("out/plan.json"))["inputs"]["map"]["path_from_record"],
        "../parking-lot.yaml"
    );
    // Move the whole folder: the map is found beside the record again.
    let b = dir.path().join("b");
    std::fs::rename(&a, &b).unwrap();
    let svg = b.join("out/plan.svg");
    let render = |extra: &[&str]| {
        let mut args = vec!["render", "out/plan.json", "-o", "out/plan.svg"];
        args.extend_from_slice(extra);
        kinoplan(&args, Some(&b))
    };
    let out = render(&[]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(svg.is_file());
    // Change one pixel of the map: render refuses, naming the map and the way out.
    let pgm = b.join("parking-lot.pgm");
    let mut bytes = std::fs::read(&pgm).unwrap();
    let last = bytes.len() - 1;
    bytes[last] = if bytes[last] == 0 { 254 } else { 0 };
    std::fs::write(&pgm, &bytes).unwrap();
    std::fs::remove_file(&svg).unwrap();
    let out = render(&[]);
    let err = stderr(&out);
    assert_eq!(code(&out), 2, "{err}");
    assert!(
        err.contains("out/plan.json")
            && err.contains("has changed since the plan was made")
            && err.contains("--map"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!svg.exists(), "nothing written");
    // Given explicitly, the map is drawn as asked.
    let out = render(&["--map", "parking-lot.yaml"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
}

#[test]
fn records_without_the_new_map_fields_still_render() {
    let dir = tempfile::tempdir().unwrap();
    let record = dir.path().join("plan.json");
    let out = kinoplan(
        &["plan", GOAL_IN_CAR, "--out", record.to_str().unwrap()],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let mut r = read_json(&record);
    let map = r["inputs"]["map"].as_object_mut().unwrap();
    for k in ["absolute_path", "path_from_record", "digest"] {
        assert!(map.remove(k).is_some(), "{k}");
    }
    std::fs::write(&record, serde_json::to_string(&r).unwrap()).unwrap();
    // From the root, as before: `path` is relative to it.
    let out = kinoplan(&["render", record.to_str().unwrap()], None);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
}

fn plan_json(args: &[&str]) -> (i32, serde_json::Value, String) {
    let out = kinoplan(args, None);
    let v = serde_json::from_slice(&out.stdout).unwrap_or(serde_json::Value::Null);
    (code(&out), v, stderr(&out))
}

/// Issue 20: `allow_unknown`, the goal tolerance and the `[planner]` keys had no flags.
#[test]
fn planner_settings_goal_tolerance_and_unknown_space_have_flags() {
    let (c, r, err) = plan_json(&[
        "plan",
        GOAL_IN_CAR,
        "--heading-bins",
        "36",
        "--lattice-cell-m",
        "0.3",
        "--reverse-penalty",
        "2",
        "--turn-penalty",
        "1.2",
        "--gear-change-penalty-m",
        "3.5",
        "--rotation-penalty",
        "0.5",
        "--heuristic-weight",
        "1.5",
        "--max-gear-changes",
        "4",
        "--analytic-expansion",
        "false",
        "--accept-first-solution",
        "false",
        "--sample-step-m",
        "0.02",
        "--goal-tolerance-position-m",
        "0.1",
        "--goal-tolerance-heading-rad",
        "0.05",
        "--allow-unknown",
    ]);
    assert_eq!(c, 1, "{err}");
    let cfg = &r["config"];
    for (k, v) in [
        ("heading_bins", serde_json::json!(36)),
        ("lattice_cell_m", serde_json::json!(0.3)),
        ("reverse_penalty", serde_json::json!(2.0)),
        ("turn_penalty", serde_json::json!(1.2)),
        ("gear_change_penalty_m", serde_json::json!(3.5)),
        ("rotation_penalty", serde_json::json!(0.5)),
        ("heuristic_weight", serde_json::json!(1.5)),
        ("max_gear_changes", serde_json::json!(4)),
        ("analytic_expansion", serde_json::json!(false)),
        ("accept_first_solution", serde_json::json!(false)),
        ("sample_step_m", serde_json::json!(0.02)),
    ] {
        assert_eq!(cfg[k], v, "{k}");
    }
    assert_eq!(r["inputs"]["goal_tolerance"]["position_m"], 0.1);
    assert_eq!(r["inputs"]["goal_tolerance"]["heading_rad"], 0.05);
    assert_eq!(r["inputs"]["map"]["allow_unknown"], true);
    let (_, r, _) = plan_json(&["plan", GOAL_IN_CAR, "--allow-unknown=false"]);
    assert_eq!(r["inputs"]["map"]["allow_unknown"], false);
    // Without flags: the defaults.
    let (_, r, _) = plan_json(&["plan", GOAL_IN_CAR]);
    assert_eq!(r["config"]["heading_bins"], 72);
    assert_eq!(r["inputs"]["goal_tolerance"]["position_m"], 0.05);
}

#[test]
fn bad_planner_flags_name_the_flag_and_value() {
    for (args, expected) in [
        (
            vec!["--heading-bins", "2"],
            "--heading-bins 2 (planner setting `heading_bins`): must be between 4 and 720",
        ),
        (
            vec!["--heuristic-weight", "0.5"],
            "--heuristic-weight 0.5 (planner setting `heuristic_weight`): must be a finite number >= 1",
        ),
        (
            vec!["--lattice-cell-m", "-1"],
            "--lattice-cell-m -1 (planner setting `lattice_cell_m`): must be a positive number of metres",
        ),
        (
            vec!["--goal-tolerance-position-m", "-0.1"],
            "--goal-tolerance-position-m -0.1: must be a finite number >= 0",
        ),
        (
            vec!["--goal-tolerance-heading-rad", "nan"],
            "--goal-tolerance-heading-rad NaN: must be a finite number >= 0",
        ),
    ] {
        let mut all = vec!["plan", GOAL_IN_CAR];
        all.extend(args.iter());
        let out = kinoplan(&all, None);
        let err = stderr(&out);
        assert_eq!(code(&out), 2, "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    }
}

/// Issue 20: a MovingAI map from `--map` without a resolution said
/// `` `map_resolution_m` = (missing) `` without naming the flag.
#[test]
fn a_movingai_map_without_resolution_names_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let grid = dir.path().join("g.map");
    std::fs::write(
        &grid,
        "type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n",
    )
    .unwrap();
    let robot = root().join("maps/robots/turtlebot3-burger.toml");
    let out = kinoplan(
        &[
            "plan",
            "--map",
            grid.to_str().unwrap(),
            "--robot",
            robot.to_str().unwrap(),
            "--start",
            "1,1,0",
            "--goal",
            "3,3,0",
        ],
        None,
    );
    let err = stderr(&out);
    assert_eq!(code(&out), 2, "{err}");
    assert!(err.contains("--map-resolution-m"), "{err}");
}

/// Issue 20: a state error said "puts the footprint into occupied map cells by 0.180 m"
/// without saying where.
#[test]
fn a_state_error_names_the_cell_or_the_obstacle() {
    let (c, r, err) = plan_json(&["plan", GOAL_IN_CAR]);
    assert_eq!(c, 1);
    let m = r["failure"]["message"].as_str().unwrap();
    // The parked car's cells: the deepest is the one under the footprint's middle.
    assert!(
        m.contains("into occupied map cells by 1.450 m, deepest into cell (col 176, row 48) centred at (8.825, 2.425) m"),
        "{m}"
    );
    assert!(err.contains("deepest into cell (col 176, row 48)"), "{err}");
    // A polygon obstacle is named with where it is.
    let dir = tempfile::tempdir().unwrap();
    let robot = root().join("maps/robots/turtlebot3-burger.toml");
    let s = dir.path().join("poly.toml");
    std::fs::write(
        &s,
        format!(
            "bounds_m = [0, 0, 10, 10]\nrobot = {:?}\nstart = [1, 1, 0]\ngoal = [6, 5, 0]\n\
             [[obstacles]]\npolygon_m = [[5, 4], [8, 4], [8, 6], [5, 6]]\n",
            robot.display().to_string()
        ),
    )
    .unwrap();
    let (c, r, _) = plan_json(&["plan", s.to_str().unwrap()]);
    assert_eq!(c, 1);
    let m = r["failure"]["message"].as_str().unwrap();
    assert!(
        m.contains("into obstacle 0") && m.contains("centred at (6.500, 5.000) m"),
        "{m}"
    );
}

/// Issue 20: a car's plan (no rotation in place) had `"rotation_rad": -0.0` in its metrics.
#[test]
fn metrics_have_no_negative_zero() {
    let out = kinoplan(&["plan", "maps/scenarios/parking-lot-parallel.toml"], None);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let metrics = serde_json::to_string(&r["metrics"]).unwrap();
    assert!(metrics.contains("\"rotation_rad\":0.0"), "{metrics}");
    assert!(
        !metrics.contains("-0.0,") && !metrics.contains("-0.0}"),
        "{metrics}"
    );
}

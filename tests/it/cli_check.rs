//! `kinoplan check` as a user runs it: exit codes, the report, the summary, bad inputs.

use std::path::{Path, PathBuf};

use crate::common::cli::{self, code, kinoplan, stderr, stdout};
use kinoplan::map::{Cell, OccupancyGrid, write_ros_map};

struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    /// A 10 m x 5 m map at 5 cm with a one-cell wall at x = 5.0 .. 5.05 for y < 4 m, and
    /// path files: along y = 4.5 (free), along y = 2.5 (through the wall).
    fn new() -> Fixture {
        let dir = tempfile::tempdir().unwrap();
        let mut g = OccupancyGrid::new(200, 100, 0.05, [0.0, 0.0], Cell::Free).unwrap();
        for r in 0..80 {
            g.set_cell(100, r, Cell::Occupied);
        }
        write_ros_map(&g, &dir.path().join("map.yaml"), "map.pgm").unwrap();
        let line = |y: f64| {
            let mut s = String::from("x_m,y_m,theta_rad\n");
            for i in 0..=100 {
                s.push_str(&format!("{},{y},0\n", 2.0 + 0.05 * i as f64));
            }
            s
        };
        std::fs::write(dir.path().join("free.csv"), line(4.5)).unwrap();
        std::fs::write(dir.path().join("wall.csv"), line(2.5)).unwrap();
        let f = Fixture { dir };
        f.write(
            "scenario.toml",
            &format!(
                "map = \"map.yaml\"\nrobot = \"{}\"\nstart = [2.0, 4.5, 0.0]\ngoal = [7.0, 4.5, 0.0]\n",
                robot_file().display()
            ),
        );
        f
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn p(&self, name: &str) -> String {
        self.path(name).display().to_string()
    }

    fn write(&self, name: &str, text: &str) -> String {
        std::fs::write(self.path(name), text).unwrap();
        self.p(name)
    }
}

fn robot_file() -> PathBuf {
    cli::root().join("maps/robots/turtlebot3-burger.toml")
}

fn robot() -> String {
    robot_file().display().to_string()
}

fn report(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("a JSON report on stdout")
}

#[test]
fn feasible_path_exits_0_with_a_json_report() {
    let f = Fixture::new();
    let out = kinoplan(
        &[
            "check",
            "--robot",
            &robot(),
            "--map",
            &f.p("map.yaml"),
            "--path",
            &f.p("free.csv"),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let r = report(&out);
    assert_eq!(r["schema"], "kinoplan/check/v1");
    assert_eq!(r["feasible"], true);
    assert_eq!(r["poses"], 101);
    assert!((r["length_m"].as_f64().unwrap() - 5.0).abs() < 1e-9);
    assert!(r["violations"].as_array().unwrap().is_empty());
    assert!(r["margins"]["min_clearance_m"].as_f64().unwrap() > 0.3);
    assert!(stderr(&out).is_empty(), "{}", stderr(&out));
}

#[test]
fn wall_crossing_exits_1_with_the_violation_and_a_text_summary() {
    let f = Fixture::new();
    let out = kinoplan(
        &[
            "check",
            "--robot",
            &robot(),
            "--map",
            &f.p("map.yaml"),
            "--path",
            &f.p("wall.csv"),
            "--format",
            "text",
        ],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let r = report(&out);
    assert_eq!(r["feasible"], false);
    let v = &r["violations"][0];
    assert_eq!(v["kind"], "collision");
    assert_eq!(v["label"], "planning_error");
    // The footprint (radius 0.105 m) first touches the wall at x = 5.0 - 0.105.
    let first_touch = ((5.0 - 0.105 - 2.0) / 0.05f64).floor() as u64;
    assert_eq!(v["index"].as_u64().unwrap(), first_touch);
    assert!(v["count"].as_u64().unwrap() >= 4);
    let err = stderr(&out);
    assert!(err.contains("INFEASIBLE"), "{err}");
    assert!(
        err.contains(&format!("planning_error collision at pose {first_touch}")),
        "{err}"
    );
}

/// Issue 20: the message of a run gave the first motion's "deepest penetration found 0.0050
/// m" next to the run's clearance -0.13 m, and a long motion through a thin wall reported a
/// depth its coarse samples had nearly missed.
#[test]
fn a_collision_gives_one_depth_explained() {
    let f = Fixture::new();
    let run = |path: &str| {
        kinoplan(
            &[
                "check",
                "--robot",
                &robot(),
                "--map",
                &f.p("map.yaml"),
                "--path",
                path,
                "--format",
                "text",
            ],
            None,
        )
    };
    // The footprint (radius 0.105 m) is deepest, 0.105 + 0.025 m, with its centre on the
    // middle of the 5 cm wall.
    let out = run(&f.p("wall.csv"));
    assert_eq!(code(&out), 1);
    let err = stderr(&out);
    assert!(
        err.contains("up to 0.0050 m deep (clearance -0.0050 m); the run's deepest, 0.1300 m (clearance -0.1300 m), from pose 60"),
        "{err}"
    );
    assert!(err.contains("margins: clearance -0.1300 m"), "{err}");
    let r = report(&out);
    assert!((r["violations"][0]["value"].as_f64().unwrap() + 0.13).abs() < 1e-3);
    // One 6 m motion straight through the wall.
    let jump = f.write("jump.csv", "x_m,y_m,theta_rad\n2.0,2.5,0\n8.0,2.5,0\n");
    let out = run(&jump);
    let err = stderr(&out);
    let v = report(&out)["violations"][0].clone();
    assert!(
        (v["value"].as_f64().unwrap() + 0.13).abs() <= 1e-3,
        "{}",
        v["message"]
    );
    assert!(
        v["message"]
            .as_str()
            .unwrap()
            .contains("from (4.895, 2.500, 0.0000) on"),
        "{err}"
    );
}

#[test]
fn scenario_gives_robot_map_and_start_goal() {
    let f = Fixture::new();
    let out = kinoplan(
        &[
            "check",
            "--scenario",
            &f.p("scenario.toml"),
            "--path",
            &f.p("free.csv"),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    // The path ends at x = 7.0: a goal 1 m further is not reached.
    let out = kinoplan(
        &[
            "check",
            "--scenario",
            &f.p("scenario.toml"),
            "--path",
            &f.p("free.csv"),
            "--goal",
            "8,4.5,0",
        ],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let r = report(&out);
    assert_eq!(r["violations"][0]["kind"], "goal_mismatch");
    assert_eq!(r["violations"][0]["index"], 100);
    assert!((r["violations"][0]["value"].as_f64().unwrap() - 1.0).abs() < 1e-9);
}

#[test]
fn nav_msgs_path_json_and_out_file() {
    let f = Fixture::new();
    let mut poses = Vec::new();
    for i in 0..=40 {
        let yaw = 0.0f64;
        poses.push(format!(
            r#"{{"header": {{"stamp": {{"sec": {}, "nanosec": 0}}}}, "pose": {{"position": {{"x": {}, "y": 4.5, "z": 0}}, "orientation": {{"x": 0, "y": 0, "z": {}, "w": {}}}}}}}"#,
            100 + i,
            2.0 + 0.05 * i as f64,
            (0.5 * yaw).sin(),
            (0.5 * yaw).cos()
        ));
    }
    // One pose a second apart at 0.05 m: slow, but timed; the accelerations are tiny.
    let path = f.write(
        "nav.json",
        &format!(
            r#"{{"header": {{"frame_id": "map"}}, "poses": [{}]}}"#,
            poses.join(",")
        ),
    );
    let out_file = f.p("report.json");
    let out = kinoplan(
        &[
            "check",
            "--robot",
            &robot(),
            "--map",
            &f.p("map.yaml"),
            "--path",
            &path,
            "--out",
            &out_file,
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(stdout(&out).is_empty());
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    assert_eq!(r["timed"], true);
    assert!((r["duration_s"].as_f64().unwrap() - 40.0).abs() < 1e-9);
    assert!((r["margins"]["max_speed_fraction"].as_f64().unwrap() - 0.05 / 0.22).abs() < 1e-6);
}

#[test]
fn movingai_map_needs_its_resolution() {
    let f = Fixture::new();
    let mut text = String::from("type octile\nheight 20\nwidth 40\nmap\n");
    for _ in 0..20 {
        text.push_str(&".".repeat(40));
        text.push('\n');
    }
    let map = f.write("grid.map", &text);
    let path = f.write("short.csv", "x_m,y_m,theta_rad\n0.5,0.5,0\n1.0,0.5,0\n");
    let out = kinoplan(
        &["check", "--robot", &robot(), "--map", &map, "--path", &path],
        None,
    );
    assert_eq!(code(&out), 2);
    assert!(
        stderr(&out).contains("--map-resolution-m"),
        "{}",
        stderr(&out)
    );
    let out = kinoplan(
        &[
            "check",
            "--robot",
            &robot(),
            "--map",
            &map,
            "--map-resolution-m",
            "0.1",
            "--path",
            &path,
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
}

/// Runs `check` with `args`: exit 2, no report, and `needle` in the error.
fn bad(args: &[&str], needle: &str) {
    let mut all = vec!["check"];
    all.extend_from_slice(args);
    let out = kinoplan(&all, None);
    assert_eq!(code(&out), 2, "{args:?}: {}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains(needle),
        "{args:?}: expected `{needle}` in: {err}"
    );
    assert!(stdout(&out).is_empty(), "{args:?}: no report on bad input");
}

#[test]
fn a_bad_input_per_flag_exits_2_naming_it() {
    let f = Fixture::new();
    let (r, m, p) = (robot(), f.p("map.yaml"), f.p("free.csv"));
    let nan = f.write(
        "nan.json",
        r#"[{"x_m": 1, "y_m": 1, "theta_rad": 0}, {"x_m": "x", "y_m": 1, "theta_rad": 0}]"#,
    );
    let partial = f.write(
        "partial.json",
        r#"[{"x_m": 2, "y_m": 4.5, "theta_rad": 0, "t_s": 0}, {"x_m": 2.1, "y_m": 4.5, "theta_rad": 0}]"#,
    );
    let txt = f.write("path.txt", "x_m,y_m,theta_rad\n");
    let bad_robot = f.write("robot.toml", "name = \"x\"\nmodel = \"boat\"\n");
    bad(&["--robot", &r, "--map", &m], "--path");
    bad(
        &["--robot", &r, "--map", &m, "--path", &f.p("missing.csv")],
        "missing.csv",
    );
    bad(
        &["--robot", &r, "--map", &m, "--path", &txt],
        "unknown path format",
    );
    bad(&["--robot", &r, "--map", &m, "--path", &nan], "x_m");
    bad(
        &["--robot", &r, "--map", &m, "--path", &partial],
        "time stamp",
    );
    bad(&["--map", &m, "--path", &p], "--robot is required");
    bad(
        &["--robot", &bad_robot, "--map", &m, "--path", &p],
        "robot.toml",
    );
    bad(&["--robot", &r, "--path", &p], "--map is required");
    bad(
        &["--robot", &r, "--map", &f.p("nope.yaml"), "--path", &p],
        "nope.yaml",
    );
    bad(
        &["--robot", &r, "--map", &p, "--path", &p],
        "expected a ROS map YAML",
    );
    bad(
        &[
            "--robot",
            &r,
            "--map",
            &m,
            "--map-resolution-m",
            "0.1",
            "--path",
            &p,
        ],
        "--map-resolution-m",
    );
    bad(
        &[
            "--robot", &r, "--map", &m, "--path", &p, "--start", "1,2", "--goal", "1,2,3",
        ],
        "--start",
    );
    bad(
        &["--robot", &r, "--map", &m, "--path", &p, "--start", "1,2,0"],
        "--start and --goal",
    );
    bad(
        &[
            "--robot",
            &r,
            "--map",
            &m,
            "--path",
            &p,
            "--max-step-m",
            "-1",
        ],
        "max_step_m",
    );
    bad(
        &[
            "--robot",
            &r,
            "--map",
            &m,
            "--path",
            &p,
            "--heading-noise-rad",
            "nan",
        ],
        "heading_noise_rad",
    );
    bad(
        &[
            "--robot",
            &r,
            "--map",
            &m,
            "--path",
            &p,
            "--lateral-tolerance-m",
            "-0.1",
        ],
        "lateral_tolerance_m",
    );
    bad(
        &["--robot", &r, "--map", &m, "--path", &p, "--out", &p],
        "refusing to overwrite",
    );
    bad(
        &["--robot", &r, "--map", &m, "--path", &p, "--format", "xml"],
        "xml",
    );
    bad(
        &["--scenario", &f.p("none.toml"), "--path", &p],
        "none.toml",
    );
    // The input was not touched by the refused --out.
    assert!(
        std::fs::read_to_string(Path::new(&p))
            .unwrap()
            .starts_with("x_m,y_m,theta_rad\n2,4.5,0")
    );
}

#[test]
fn tpcap_case_as_scenario() {
    let f = Fixture::new();
    // Start (0, 0, 0), goal (10, 0, 0), one box obstacle at x in [4, 6], y in [3, 5].
    let case = f.write("Case9.csv", "0,0,0,10,0,0,1,4,4,3,6,3,6,5,4,5\n");
    let car = cli::root()
        .join("maps/robots/tpcap-car.toml")
        .display()
        .to_string();
    let mut line = String::from("x_m,y_m,theta_rad\n");
    for i in 0..=100 {
        line.push_str(&format!("{},0,0\n", 0.1 * i as f64));
    }
    let path = f.write("straight.csv", &line);
    let out = kinoplan(
        &[
            "check",
            "--scenario",
            &case,
            "--robot",
            &car,
            "--path",
            &path,
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert_eq!(report(&out)["robot"], "tpcap-car");
    // The same straight 4 m higher runs into the box.
    let high = f.write("high.csv", &line.replace(",0,0\n", ",4,0\n"));
    let out = kinoplan(
        &[
            "check",
            "--scenario",
            &case,
            "--robot",
            &car,
            "--path",
            &high,
        ],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let r = report(&out);
    let kinds: Vec<&str> = r["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["start_mismatch", "collision", "goal_mismatch"]);
    bad(&["--scenario", &case, "--path", &path], "needs --robot");
}

#[test]
fn a_plan_record_from_kinoplan_plan_passes_check() {
    let f = Fixture::new();
    let scenario = f.write(
        "room.toml",
        &format!(
            "bounds_m = [0, 0, 12, 8]\nrobot = \"{}\"\nstart = [2.0, 2.0, 0.0]\ngoal = [10.0, 2.0, 3.1416]\n\
             [[obstacles]]\npolygon_m = [[5.5, 0], [6.5, 0], [6.5, 4.5], [5.5, 4.5]]\n",
            cli::root().join("maps/robots/warehouse-amr.toml").display()
        ),
    );
    let record = f.p("plan.json");
    let out = kinoplan(&["plan", &scenario, "--out", &record], None);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let out = kinoplan(
        &[
            "check",
            "--scenario",
            &scenario,
            "--path",
            &record,
            "--format",
            "text",
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let r = report(&out);
    assert_eq!(r["feasible"], true);
    assert!(r["poses"].as_u64().unwrap() > 100);
    assert!(stderr(&out).contains(": feasible"), "{}", stderr(&out));
    // The same record checked for a car: it rotates in place.
    let car = cli::root()
        .join("maps/robots/small-ackermann.toml")
        .display()
        .to_string();
    let out = kinoplan(
        &[
            "check",
            "--scenario",
            &scenario,
            "--robot",
            &car,
            "--path",
            &record,
        ],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let r = report(&out);
    let kinds: Vec<&str> = r["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["kind"].as_str().unwrap())
        .collect();
    assert!(kinds.contains(&"rotation_in_place_forbidden"), "{kinds:?}");
}

#[test]
fn moving_ends_for_a_trajectory_snippet() {
    let f = Fixture::new();
    // 1 m/s from the first pose on: no rest at the start.
    let mut line = String::from("x_m,y_m,theta_rad,t_s\n");
    for i in 0..=40 {
        line.push_str(&format!(
            "{},4.5,0,{}\n",
            2.0 + 0.005 * i as f64,
            0.05 * i as f64
        ));
    }
    let path = f.write("snippet.csv", &line);
    let args = [
        "check",
        "--robot",
        &robot(),
        "--map",
        &f.p("map.yaml"),
        "--path",
        &path,
    ];
    let out = kinoplan(&args, None);
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let r = report(&out);
    assert_eq!(r["violations"][0]["kind"], "wheel_accel_exceeded");
    assert_eq!(r["violations"][0]["index"], 0);
    let mut moving = args.to_vec();
    moving.push("--moving-ends");
    let out = kinoplan(&moving, None);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
}

//! `kinoplan rollout` as a user runs it.

use crate::common::cli::{self, code, kinoplan, stderr, stdout};

#[test]
fn car_arc_csv_matches_the_worked_example() {
    let out = kinoplan(
        &[
            "rollout",
            "--robot",
            "maps/robots/small-ackermann.toml",
            "--commands",
            "examples/data/car-arc.csv",
            "--dt-s",
            "0.5",
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = stdout(&out);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,x_m,y_m,theta_rad,v_mps,omega_radps")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    // t = 0, 0.5, 1.0 (boundary), 1.5, 2.0.
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 0.5, 1.0, 1.5, 2.0]);
    let r_min = 0.30 / (30f64.to_radians()).tan();
    let at1 = &rows[2];
    assert!((at1[3] - 1.0 / r_min).abs() < 1e-12);
    assert!((at1[1] - r_min * (1.0 / r_min).sin()).abs() < 1e-12);
    // Then 1 m straight along the new heading.
    let end = &rows[4];
    assert!((end[1] - at1[1] - at1[3].cos()).abs() < 1e-12);
    assert!((end[2] - at1[2] - at1[3].sin()).abs() < 1e-12);
}

#[test]
fn json_output_and_limit_exceedance_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let cmds = dir.path().join("fast.csv");
    std::fs::write(&cmds, "t_s,v_mps,steer_rad\n0,2.0,0.6\n1,0,0\n").unwrap();
    let robot = cli::root().join("maps/robots/small-ackermann.toml");
    let out = kinoplan(
        &[
            "rollout",
            "--robot",
            robot.to_str().unwrap(),
            "--commands",
            cmds.to_str().unwrap(),
            "--format",
            "json",
        ],
        None,
    );
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let kinds: Vec<&str> = v["exceedances"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["kind"].as_str().unwrap())
        .collect();
    assert_eq!(
        kinds,
        [
            "speed_exceeded",
            "curvature_exceeded",
            "lateral_accel_exceeded"
        ]
    );
    assert!(stderr(&out).contains("exceeds max_speed_mps 1.5"));
    assert_eq!(v["samples"].as_array().unwrap().len(), 101);
}

#[test]
fn bad_commands_give_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let robot = cli::root().join("maps/robots/turtlebot3-burger.toml");
    let cases: &[(&str, &str, &str)] = &[
        ("empty.csv", "", "empty"),
        ("header.csv", "t,wl,wr\n0,1,1\n1,0,0\n", "header"),
        (
            "nan.csv",
            "t_s,wheel_left_radps,wheel_right_radps\n0,NaN,1\n1,0,0\n",
            "not a finite",
        ),
        (
            "text.csv",
            "t_s,wheel_left_radps,wheel_right_radps\n0,fast,1\n1,0,0\n",
            "not a number",
        ),
        (
            "one.csv",
            "t_s,wheel_left_radps,wheel_right_radps\n0,1,1\n",
            "at least two",
        ),
        (
            "back.csv",
            "t_s,wheel_left_radps,wheel_right_radps\n0,1,1\n2,1,1\n1,0,0\n",
            "does not increase",
        ),
        (
            "short.csv",
            "t_s,wheel_left_radps,wheel_right_radps\n0,1\n1,0,0\n",
            "expected 3 values",
        ),
        (
            "car.csv",
            "t_s,v_mps,steer_rad\n0,1,0\n1,0,0\n",
            "do not drive a diff-drive",
        ),
    ];
    for (name, text, needle) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let out = kinoplan(
            &[
                "rollout",
                "--robot",
                robot.to_str().unwrap(),
                "--commands",
                p.to_str().unwrap(),
            ],
            None,
        );
        let err = stderr(&out);
        assert_eq!(code(&out), 2, "{name}: {err}");
        assert!(
            err.contains(name),
            "{name}: the message must name the file: {err}"
        );
        assert!(
            err.contains(needle),
            "{name}: expected `{needle}` in: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{name}: one sentence: {err}");
    }
    // Non-UTF-8, a directory, a missing file.
    let p = dir.path().join("binary.csv");
    std::fs::write(&p, [0xff, 0xfe, 0x00, 0x41]).unwrap();
    for (arg, needle) in [
        (p.to_str().unwrap().to_string(), "UTF-8"),
        (dir.path().to_str().unwrap().to_string(), "directory"),
        (
            dir.path().join("nope.csv").to_str().unwrap().to_string(),
            "cannot read",
        ),
    ] {
        let out = kinoplan(
            &[
                "rollout",
                "--robot",
                robot.to_str().unwrap(),
                "--commands",
                &arg,
            ],
            None,
        );
        assert_eq!(code(&out), 2);
        assert!(stderr(&out).contains(needle), "{}", stderr(&out));
    }
}

#[test]
fn out_is_atomic_and_never_overwrites_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let cmds = dir.path().join("c.csv");
    let text = "t_s,v_mps,steer_rad\n0,1,0\n1,0,0\n";
    std::fs::write(&cmds, text).unwrap();
    let robot = cli::root().join("maps/robots/small-ackermann.toml");
    let out = kinoplan(
        &[
            "rollout",
            "--robot",
            robot.to_str().unwrap(),
            "--commands",
            cmds.to_str().unwrap(),
            "--out",
            cmds.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 2);
    assert!(
        stderr(&out).contains("names an input file"),
        "{}",
        stderr(&out)
    );
    assert_eq!(std::fs::read_to_string(&cmds).unwrap(), text);

    let target = dir.path().join("poses.csv");
    let out = kinoplan(
        &[
            "rollout",
            "--robot",
            robot.to_str().unwrap(),
            "--commands",
            cmds.to_str().unwrap(),
            "--out",
            target.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    let written = std::fs::read_to_string(&target).unwrap();
    assert_eq!(written.lines().count(), 1 + 101);
    // No temporary file is left beside it.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        vec!["rollout"],
        vec!["frobnicate"],
        vec![
            "rollout",
            "--robot",
            "maps/robots/compact-car.toml",
            "--commands",
            "examples/data/car-arc.csv",
            "--dt-s",
            "-1",
        ],
        vec![
            "rollout",
            "--robot",
            "maps/robots/compact-car.toml",
            "--commands",
            "examples/data/car-arc.csv",
            "--start",
            "1,2",
        ],
    ] {
        let out = kinoplan(&args, None);
        assert_eq!(code(&out), 2, "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).is_empty());
    }
    let out = kinoplan(&["--help"], None);
    assert_eq!(code(&out), 0);
}

#[test]
fn readme_main_command_closes_the_square() {
    let out = kinoplan(
        &[
            "rollout",
            "--robot",
            "maps/robots/turtlebot3-burger.toml",
            "--commands",
            "examples/data/burger-square.csv",
            "--dt-s",
            "1",
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = stdout(&out);
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let end = rows.last().unwrap();
    assert!(
        end[1].hypot(end[2]) < 1e-9,
        "ends at ({}, {})",
        end[1],
        end[2]
    );
    assert!(end[3].abs() < 1e-9);
    // It went around: the far corner (1, 1) was visited.
    assert!(
        rows.iter()
            .any(|r| (r[1] - 1.0).abs() < 1e-9 && (r[2] - 1.0).abs() < 1e-9)
    );
}

/// Issue 20: the CSV printed `-0.00000000000026567636979279996`; each value is now the
/// shortest text that reads back to the same number (an exponent for tiny ones).
#[test]
fn csv_values_are_shortest_round_trip_forms() {
    let out = kinoplan(
        &[
            "rollout",
            "--robot",
            "maps/robots/turtlebot3-burger.toml",
            "--commands",
            "examples/data/burger-square.csv",
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = stdout(&out);
    let mut tiny = 0;
    for field in text.lines().skip(1).flat_map(|l| l.split(',')) {
        let v: f64 = field.parse().unwrap();
        assert_eq!(format!("{v:?}"), field, "round trip");
        assert!(field.len() <= 24, "{field}");
        tiny += usize::from(v != 0.0 && v.abs() < 1e-9);
    }
    assert!(
        tiny > 0,
        "the square's rounding residues are there, written short"
    );
}

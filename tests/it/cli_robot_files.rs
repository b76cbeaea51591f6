//! Every invalid robot file gives exit code 2 and a message naming the file and the key.

use crate::common::cli::{self, code, kinoplan, stderr};

const CAR: &str = include_str!("../../maps/robots/compact-car.toml");
const DIFF: &str = include_str!("../../maps/robots/warehouse-amr.toml");

/// (case name, robot text, text that must appear in the message: the key at fault)
fn cases() -> Vec<(&'static str, String, &'static str)> {
    vec![
        (
            "missing-key",
            CAR.replace("wheelbase_m = 2.6\n", ""),
            "wheelbase_m",
        ),
        (
            "unknown-key",
            CAR.replace("reverse = true", "reverse = true\nturbo = 1"),
            "turbo",
        ),
        (
            "unknown-top-key",
            format!("colour = \"red\"\n{CAR}"),
            "colour",
        ),
        (
            "nan",
            CAR.replace("max_speed_mps = 3.0", "max_speed_mps = nan"),
            "car.max_speed_mps",
        ),
        (
            "inf",
            CAR.replace("max_accel_mps2 = 1.0", "max_accel_mps2 = inf"),
            "car.max_accel_mps2",
        ),
        (
            "negative",
            CAR.replace("wheelbase_m = 2.6", "wheelbase_m = -2.6"),
            "car.wheelbase_m",
        ),
        (
            "zero",
            CAR.replace("max_decel_mps2 = 2.0", "max_decel_mps2 = 0.0"),
            "car.max_decel_mps2",
        ),
        (
            "steer-too-big",
            CAR.replace("max_steer_rad = 0.55", "max_steer_rad = 1.6"),
            "car.max_steer_rad",
        ),
        (
            "steer-zero",
            CAR.replace("max_steer_rad = 0.55", "max_steer_rad = 0.0"),
            "car.max_steer_rad",
        ),
        (
            "steer-rate",
            CAR.replace("max_steer_rate_radps = 0.6", "max_steer_rate_radps = -1"),
            "car.max_steer_rate_radps",
        ),
        (
            "wrong-type",
            CAR.replace("wheelbase_m = 2.6", "wheelbase_m = \"2.6\""),
            "wheelbase_m",
        ),
        (
            "bool-type",
            CAR.replace("reverse = true", "reverse = 1"),
            "reverse",
        ),
        (
            "bad-model",
            CAR.replace("model = \"car\"", "model = \"tank\""),
            "model",
        ),
        (
            "diff-section-on-car",
            format!("{CAR}\n[diff_drive]\nwheel_radius_m = 0.1\n"),
            "diff_drive",
        ),
        (
            "car-section-on-diff",
            format!("{DIFF}\n[car]\nwheelbase_m = 1.0\n"),
            "car",
        ),
        (
            "no-section",
            CAR.split("[car]").next().unwrap().to_string(),
            "car",
        ),
        (
            "self-intersecting",
            CAR.replace(
                "footprint_m = [[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]]",
                "footprint_m = [[-0.9, -0.85], [3.6, 0.85], [3.6, -0.85], [-0.9, 0.85]]",
            ),
            "footprint_m",
        ),
        (
            "two-vertices",
            CAR.replace(
                "footprint_m = [[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]]",
                "footprint_m = [[-0.9, -0.85], [3.6, -0.85]]",
            ),
            "footprint_m",
        ),
        (
            "no-footprint",
            CAR.replace(
                "footprint_m = [[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]]",
                "",
            ),
            "footprint_m",
        ),
        (
            "both-footprints",
            CAR.replace(
                "model = \"car\"",
                "model = \"car\"\nfootprint_radius_m = 1.0",
            ),
            "footprint_radius_m",
        ),
        (
            "reverse-without-speed",
            CAR.replace("max_reverse_speed_mps = 1.5\n", ""),
            "car.max_reverse_speed_mps",
        ),
        (
            "wheel-radius",
            DIFF.replace("wheel_radius_m = 0.10", "wheel_radius_m = 0"),
            "diff_drive.wheel_radius_m",
        ),
        (
            "track-nan",
            DIFF.replace("track_width_m = 0.46", "track_width_m = nan"),
            "diff_drive.track_width_m",
        ),
        (
            "body-limit",
            DIFF.replace("max_yaw_rate_radps = 1.0", "max_yaw_rate_radps = -1.0"),
            "diff_drive.max_yaw_rate_radps",
        ),
        (
            "empty-name",
            CAR.replace("name = \"compact-car\"", "name = \"\""),
            "name",
        ),
        ("empty-file", String::new(), "name"),
        ("not-toml", "this is [not toml".to_string(), "line 1"),
    ]
}

#[test]
fn invalid_robot_files_exit_2_naming_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let commands = cli::root().join("examples/data/car-arc.csv");
    for (name, text, key) in cases() {
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, &text).unwrap();
        let out = kinoplan(
            &[
                "rollout",
                "--robot",
                file.to_str().unwrap(),
                "--commands",
                commands.to_str().unwrap(),
            ],
            None,
        );
        let err = stderr(&out);
        assert_eq!(code(&out), 2, "{name}: {err}");
        assert!(
            err.contains(&format!("{name}.toml")),
            "{name}: file not named: {err}"
        );
        assert!(err.contains(key), "{name}: key `{key}` not named: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{name}: one line: {err}");
        assert!(out.stdout.is_empty(), "{name}: no output on error");
    }
}

#[test]
fn invalid_values_name_the_value_too() {
    let text = CAR.replace("max_steer_rad = 0.55", "max_steer_rad = 1.6");
    let e = kinoplan::Robot::from_toml_str(&text, "car.toml")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "car.toml: `car.max_steer_rad` = 1.6: must lie in the open interval (0, pi/2)"
    );
}

#[test]
fn every_shipped_robot_loads() {
    for entry in std::fs::read_dir(cli::root().join("maps/robots")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let robot = kinoplan::robot::load_robot(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(!robot.name.is_empty());
        }
    }
    let tpcap =
        kinoplan::robot::load_robot(&cli::root().join("maps/robots/tpcap-car.toml")).unwrap();
    assert!((tpcap.min_turn_radius_m() - 3.006).abs() < 5e-4);
    assert_eq!(tpcap.footprint.bounds_m(), [-0.929, -0.971, 3.76, 0.971]);
}

const CAR_POLYGON: &str = "footprint_m = [[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]]";

/// Issue 20: Nav2's own footprint parameters (`footprint = "[[x, y], ...]"`, `robot_radius`)
/// in a robot file gave `unknown field 'footprint'`.
#[test]
fn nav2_footprint_parameters_are_accepted_in_robot_files() {
    let reference = kinoplan::Robot::from_toml_str(CAR, "car.toml").unwrap();
    for string in [
        "[[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]]",
        "[[-.9, -.85], [+3.6, -0.85], [3.6, .85], [-0.9, 0.85],]",
        "[[-0.9 -0.85] [3.6 -0.85] [3.6 0.85] [-0.9 0.85]]",
    ] {
        let text = CAR.replace(CAR_POLYGON, &format!("footprint = \"{string}\""));
        let r = kinoplan::Robot::from_toml_str(&text, "nav2.toml")
            .unwrap_or_else(|e| panic!("{string}: {e}"));
        assert_eq!(r.footprint, reference.footprint, "{string}");
    }
    let circle = CAR.replace(CAR_POLYGON, "robot_radius = 0.9");
    let r = kinoplan::Robot::from_toml_str(&circle, "nav2.toml").unwrap();
    assert_eq!(r.footprint, kinoplan::Footprint::circle(0.9).unwrap());
    // As in Nav2, an empty footprint next to robot_radius means the circle.
    let both = CAR.replace(CAR_POLYGON, "footprint = \"[]\"\nrobot_radius = 0.9");
    let r = kinoplan::Robot::from_toml_str(&both, "nav2.toml").unwrap();
    assert_eq!(r.footprint, kinoplan::Footprint::circle(0.9).unwrap());
}

#[test]
fn bad_nav2_footprint_parameters_name_file_key_and_value() {
    let err = |line: &str| {
        let text = CAR.replace(CAR_POLYGON, line);
        kinoplan::Robot::from_toml_str(&text, "nav2.toml")
            .unwrap_err()
            .to_string()
    };
    let e = err("footprint = \"[[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2]\"");
    assert!(
        e.starts_with("nav2.toml: `footprint` = \"[[0.3") && e.contains("unterminated"),
        "{e}"
    );
    let e = err("footprint = \"[[0.3, 0.2], [0.3, x], [-0.3, -0.2]]\"");
    assert!(
        e.contains("`footprint`") && e.contains("character 20 ('x')"),
        "{e}"
    );
    let e = err("footprint = \"[[0.3, 0.2], [0.3, -0.2]]\"");
    assert!(e.contains("2 points") && e.contains("robot_radius"), "{e}");
    let e = err("footprint = \"[[0, 0], [1, 1], [1, 0], [0, 1]]\"");
    assert!(
        e.contains("`footprint`") && e.contains("intersects itself"),
        "{e}"
    );
    let e = err("robot_radius = -1.0");
    assert!(e.contains("`robot_radius` = -1"), "{e}");
    let e = err(&format!("{CAR_POLYGON}\nrobot_radius = 0.9"));
    assert!(
        e.contains("`robot_radius` = (given with footprint_m)"),
        "{e}"
    );
    let e = err("footprint = \"[[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2]]\"\nrobot_radius = 0.9");
    assert!(e.contains("`robot_radius` = (given with footprint)"), "{e}");
}

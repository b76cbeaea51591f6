//! `kinoplan robot import` and `ros::import`: robots from ros2_control parameters and URDF
//! (maps/robots/ros2/), compared with the hand-written robot files; the failure cases the
//! source material warns about; commands out in the controllers' units (`ros::commands`).

use std::path::Path;

use kinoplan::geom::Pose2;
use kinoplan::profile::{ProfileOptions, profile_path};
use kinoplan::robot::kinematics::{Command, RolloutOptions, TimedCommand, rollout};
use kinoplan::robot::{Footprint, Platform, Robot, load_robot};
use kinoplan::ros::commands::{CommandForm, ackermann_angles, command_table};
use kinoplan::ros::import::{
    FootprintSource, ImportError, ImportRequest, ImportedRobot, Prefer, import_ros2_control,
};

use crate::common::cli::{code, kinoplan, root, stderr, stdout};

fn text(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

fn request(params: &str, urdf: Option<&str>, footprint: FootprintSource) -> ImportRequest {
    ImportRequest {
        params_text: text(params),
        params_origin: params.to_string(),
        controller: None,
        urdf: urdf.map(|u| (text(u), u.to_string())),
        footprint,
        name: None,
        base_frame: None,
        set: Vec::new(),
        prefer: None,
    }
}

fn tb3() -> ImportRequest {
    request(
        "maps/robots/ros2/turtlebot3-burger.yaml",
        Some("maps/robots/ros2/turtlebot3-burger.urdf"),
        FootprintSource::Radius(0.105),
    )
}

fn ackermann() -> ImportRequest {
    let mut r = request(
        "maps/robots/ros2/small-ackermann.yaml",
        Some("maps/robots/ros2/small-ackermann.urdf"),
        FootprintSource::UrdfLink("base_link".to_string()),
    );
    r.set = [
        ("car.max_accel_mps2", "2.0"),
        ("car.max_decel_mps2", "3.0"),
        ("car.max_lateral_accel_mps2", "3.0"),
        ("car.max_reverse_speed_mps", "1.0"),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), v.to_string()))
    .collect();
    r
}

fn hand(name: &str) -> Robot {
    load_robot(&root().join(format!("maps/robots/{name}.toml"))).expect("the robot file loads")
}

/// The imported TurtleBot3 carries one limit the hand-written file leaves out: the
/// controller's linear acceleration limit (0.66 m/s^2). Without it, the two are equal.
fn without_accel_limit(mut r: Robot) -> Robot {
    if let Platform::DiffDrive(d) = &mut r.platform {
        assert_eq!(d.limits.max_accel_mps2, Some(0.66));
        d.limits.max_accel_mps2 = None;
    }
    r
}

fn import(r: &ImportRequest) -> ImportedRobot {
    import_ros2_control(r).unwrap_or_else(|e| panic!("import failed: {e}"))
}

fn import_err(r: &ImportRequest) -> ImportError {
    match import_ros2_control(r) {
        Ok(i) => panic!("import should fail, wrote:\n{}", i.toml),
        Err(e) => e,
    }
}

/// Footprints equal to 1e-12 m (the URDF's box centre plus half its size is not exact).
fn same_footprint(a: &Footprint, b: &Footprint) {
    match (a, b) {
        (Footprint::Circle { radius_m: x }, Footprint::Circle { radius_m: y }) => assert_eq!(x, y),
        (Footprint::Polygon { vertices_m: x }, Footprint::Polygon { vertices_m: y }) => {
            assert_eq!(x.len(), y.len(), "{x:?} vs {y:?}");
            for (p, q) in x.iter().zip(y) {
                assert!(
                    (p[0] - q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12,
                    "{x:?} vs {y:?}"
                );
            }
        }
        _ => panic!("footprint kinds differ: {a:?} vs {b:?}"),
    }
}

#[test]
fn turtlebot3_from_params_and_urdf_is_the_hand_written_robot() {
    let imported = import(&tb3());
    assert_eq!(
        without_accel_limit(imported.robot.clone()),
        hand("turtlebot3-burger"),
        "{}",
        imported.toml
    );
    // Every value names its source; the one derived value is marked.
    let assumed: Vec<&str> = imported
        .values
        .iter()
        .filter(|v| v.assumed)
        .map(|v| v.key.as_str())
        .collect();
    assert_eq!(assumed, ["diff_drive.max_wheel_accel_radps2"]);
    assert!(imported.toml.contains(
        "# maps/robots/ros2/turtlebot3-burger.urdf: joint `wheel_left_joint` <limit velocity>"
    ));
    assert!(
        imported.toml.contains("the URDF agrees: 0.16"),
        "{}",
        imported.toml
    );
    assert_eq!(imported.joints.left_or_traction, ["wheel_left_joint"]);
}

#[test]
fn warehouse_amr_from_the_flat_layout_without_urdf() {
    let mut r = request(
        "maps/robots/ros2/warehouse-amr.yaml",
        None,
        FootprintSource::Nav2(
            "[[-0.445, -0.29], [0.445, -0.29], [0.445, 0.29], [-0.445, 0.29]]".into(),
        ),
    );
    r.name = Some("warehouse-amr".into());
    r.set = vec![("diff_drive.max_lateral_accel_mps2".into(), "1.0".into())];
    let imported = import(&r);
    assert_eq!(imported.robot, hand("warehouse-amr"), "{}", imported.toml);
    assert!(
        imported.notes.iter().any(|n| n.contains("no URDF")),
        "{:?}",
        imported.notes
    );
    let assumed: Vec<&str> = imported
        .values
        .iter()
        .filter(|v| v.assumed)
        .map(|v| v.key.as_str())
        .collect();
    assert_eq!(
        assumed,
        [
            "diff_drive.max_wheel_speed_radps",
            "diff_drive.max_wheel_accel_radps2"
        ]
    );
}

#[test]
fn ackermann_car_steering_limit_combines_the_two_wheels() {
    let imported = import(&ackermann());
    let mine = hand("small-ackermann");
    let (Platform::Car(a), Platform::Car(b)) = (&imported.robot.platform, &mine.platform) else {
        panic!("not cars");
    };
    assert!(
        (a.max_steer_rad - b.max_steer_rad).abs() < 1e-12,
        "{} vs {}",
        a.max_steer_rad,
        b.max_steer_rad
    );
    let mut a2 = *a;
    a2.max_steer_rad = b.max_steer_rad;
    assert_eq!(&a2, b);
    same_footprint(&imported.robot.footprint, &mine.footprint);
    // Round trip: the same path profiles to the same trajectory with either robot.
    let poses: Vec<Pose2> = (0..=40)
        .map(|i| {
            let s = i as f64 * 0.05;
            let k = 1.0 / 0.8;
            Pose2::new((k * s).sin() / k, (1.0 - (k * s).cos()) / k, k * s)
        })
        .collect();
    let path = kinoplan::path::Path::from_poses(&poses).expect("an arc");
    let t1 = profile_path(&imported.robot, &path, &ProfileOptions::default()).expect("profiles");
    let t2 = profile_path(&mine, &path, &ProfileOptions::default()).expect("profiles");
    assert_eq!(t1.samples.len(), t2.samples.len());
    assert!(
        (t1.duration_s - t2.duration_s).abs() < 1e-9,
        "{} vs {}",
        t1.duration_s,
        t2.duration_s
    );
    // Joint commands: two traction velocities v / r, two steering angles pointing at one centre.
    let table = command_table(
        &t1,
        &imported.robot,
        CommandForm::WheelJoints,
        Some(&imported.joints),
    )
    .expect("a table");
    assert_eq!(
        table.columns,
        [
            "t_s",
            "rear_left_wheel_joint_radps",
            "rear_right_wheel_joint_radps",
            "front_left_steering_joint_rad",
            "front_right_steering_joint_rad"
        ]
    );
    let held = t1.hold_commands(&imported.robot);
    for (row, c) in table.rows.iter().zip(&held) {
        let Command::Steer { v_mps, steer_rad } = c.command else {
            panic!("a car command")
        };
        assert!((row[1] - v_mps / 0.05).abs() < 1e-12 && row[1] == row[2]);
        // Both wheels' normals meet the bicycle's turning centre at x = 0, y = L / tan(delta).
        let r = 0.3 / steer_rad.tan();
        assert!(
            ((r - 0.1) * row[3].tan() - 0.3).abs() < 1e-9,
            "left {row:?}"
        );
        assert!(
            ((r + 0.1) * row[4].tan() - 0.3).abs() < 1e-9,
            "right {row:?}"
        );
    }
    assert_eq!(ackermann_angles(0.0, 0.3, 0.2), (0.0, 0.0));
}

#[test]
fn wheel_joint_commands_roll_out_to_the_trajectory() {
    let imported = import(&tb3());
    let robot = &imported.robot;
    let (c, sn) = (1.2f64.cos(), 1.2f64.sin());
    let poses = [
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(0.5, 0.0, 0.0),
        Pose2::new(0.5, 0.0, 1.2),
        Pose2::new(0.5 + 0.3 * c, 0.3 * sn, 1.2),
    ];
    let path = kinoplan::path::Path::from_poses(&poses).expect("straight, rotation, straight");
    let traj = profile_path(robot, &path, &ProfileOptions::default()).expect("profiles");
    let table = command_table(
        &traj,
        robot,
        CommandForm::WheelJoints,
        Some(&imported.joints),
    )
    .expect("a table");
    assert_eq!(
        table.columns,
        ["t_s", "wheel_left_joint_radps", "wheel_right_joint_radps"]
    );
    let commands: Vec<TimedCommand> = table
        .rows
        .iter()
        .map(|r| TimedCommand {
            t_s: r[0],
            command: Command::Wheels {
                wheel_left_radps: r[1],
                wheel_right_radps: r[2],
            },
        })
        .collect();
    let out = rollout(
        robot,
        traj.samples[0].pose,
        &commands,
        &RolloutOptions::default(),
    )
    .expect("rolls out");
    let end = out.samples.last().expect("samples").pose;
    let goal = traj.samples.last().expect("samples").pose;
    assert!(
        end.distance_m(&goal) < 1e-9 && (end.theta - goal.theta).abs() < 1e-9,
        "{end:?} vs {goal:?}"
    );
    assert!(out.exceedances.is_empty(), "{:?}", out.exceedances);
    // The last row commands zero; twist rows are the same motion as body rates.
    assert_eq!(&table.rows.last().expect("rows")[1..], &[0.0, 0.0]);
    let twist = command_table(&traj, robot, CommandForm::Twist, None).expect("twist");
    assert_eq!(twist.columns, ["t_s", "linear_x_mps", "angular_z_radps"]);
    assert!(command_table(&traj, robot, CommandForm::Steering, None).is_err());
}

#[test]
fn separation_measured_at_the_tyre_edges_turns_less_by_the_ratio() {
    // The importer cannot know that 0.178 m (0.160 + the 0.018 m tyre) is wrong: rolling the
    // same wheel commands out with the imported robot shows the drift a user would see.
    let mut r = request(
        "maps/robots/ros2/turtlebot3-burger.yaml",
        None,
        FootprintSource::Radius(0.105),
    );
    r.params_text = r
        .params_text
        .replace("wheel_separation: 0.160", "wheel_separation: 0.178");
    let wrong = import(&r).robot;
    let right = hand("turtlebot3-burger");
    let commands = [
        TimedCommand {
            t_s: 0.0,
            command: Command::Wheels {
                wheel_left_radps: 2.0,
                wheel_right_radps: 4.0,
            },
        },
        TimedCommand {
            t_s: 1.0,
            command: Command::Wheels {
                wheel_left_radps: 0.0,
                wheel_right_radps: 0.0,
            },
        },
    ];
    let end = |robot: &Robot| {
        rollout(
            robot,
            Pose2::new(0.0, 0.0, 0.0),
            &commands,
            &RolloutOptions::default(),
        )
        .expect("rolls out")
        .samples
        .last()
        .expect("samples")
        .pose
    };
    let (a, b) = (end(&wrong), end(&right));
    assert!(
        (a.theta / b.theta - 0.160 / 0.178).abs() < 1e-12,
        "{} vs {}",
        a.theta,
        b.theta
    );
    // With the URDF beside it the contradiction is caught, naming both sources.
    let mut r2 = tb3();
    r2.params_text = r.params_text.clone();
    let e = import_err(&r2);
    assert_eq!(e.field, "diff_drive.track_width_m");
    assert!(
        e.message.contains("0.178") && e.message.contains("0.16") && e.message.contains("--prefer"),
        "{e}"
    );
    r2.prefer = Some(Prefer::Urdf);
    let chosen = import(&r2);
    assert_eq!(without_accel_limit(chosen.robot.clone()), right);
    assert!(
        chosen.notes.iter().any(|n| n.contains("--prefer urdf")),
        "{:?}",
        chosen.notes
    );
}

#[test]
fn failures_name_the_file_the_field_and_the_value() {
    // Mismatched radii.
    let mut r = tb3();
    r.params_text = r
        .params_text
        .replace("wheel_radius: 0.033", "wheel_radius: 0.035");
    let e = import_err(&r);
    assert_eq!(
        (e.file.as_str(), e.field.as_str()),
        (
            "maps/robots/ros2/turtlebot3-burger.yaml",
            "diff_drive.wheel_radius_m"
        )
    );
    // Swapped wheels in the URDF.
    let mut r = tb3();
    r.params_text = r
        .params_text
        .replace("[\"wheel_left_joint\"]", "[\"TMP\"]")
        .replace("[\"wheel_right_joint\"]", "[\"wheel_left_joint\"]")
        .replace("[\"TMP\"]", "[\"wheel_right_joint\"]");
    let e = import_err(&r);
    assert!(e.message.contains("swapped"), "{e}");
    // Different left and right multipliers; equal ones are applied and noted.
    let mut r = tb3();
    r.params_text = r.params_text.replace(
        "left_wheel_radius_multiplier: 1.0",
        "left_wheel_radius_multiplier: 1.02",
    );
    let e = import_err(&r);
    assert!(
        e.field.ends_with("left_wheel_radius_multiplier") && e.value == "1.02",
        "{e}"
    );
    let mut r = tb3();
    r.params_text = r.params_text.replace(
        "wheel_separation_multiplier: 1.0",
        "wheel_separation_multiplier: 1.05",
    );
    let i = import(&r);
    let Platform::DiffDrive(d) = &i.robot.platform else {
        panic!()
    };
    assert!(
        (d.track_width_m - 0.168).abs() < 1e-12,
        "{}",
        d.track_width_m
    );
    assert!(
        i.notes
            .iter()
            .any(|n| n.contains("wheel_separation_multiplier 1.05 applied")),
        "{:?}",
        i.notes
    );
    // A steering joint without limits.
    let mut r = ackermann();
    let urdf = r.urdf.take().expect("urdf");
    let stripped = urdf.0.replacen("<limit lower=", "<nolimit lower=", 1);
    r.urdf = Some((stripped, urdf.1));
    let e = import_err(&r);
    assert_eq!(e.field, "joint `front_left_steering_joint`");
    assert!(e.message.contains("<limit lower=... upper=...>"), "{e}");
    // Missing values: listed together with the flag that gives them.
    let mut r = ackermann();
    r.set.clear();
    let e = import_err(&r);
    assert!(e.message.contains("--set car.max_accel_mps2=VALUE --set car.max_decel_mps2=VALUE --set car.max_lateral_accel_mps2=VALUE"), "{e}");
    // Several controllers, an unknown one, a bad --set key, xacro.
    let mut r = tb3();
    r.params_text.push_str(
        "\nother_base:\n  ros__parameters:\n    wheel_separation: 0.3\n    wheel_radius: 0.05\n",
    );
    assert!(
        import_err(&r)
            .message
            .contains("several controllers (diff_drive_controller, other_base)")
    );
    r.controller = Some("nope".into());
    assert!(import_err(&r).message.contains("no such node"));
    let mut r = tb3();
    r.set = vec![("diff_drive.wheel_count".into(), "2".into())];
    assert_eq!(import_err(&r).field, "diff_drive.wheel_count");
    let mut r = tb3();
    r.urdf = Some(("<robot name=\"x\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:property name=\"a\" value=\"1\"/></robot>".into(), "x.urdf.xacro".into()));
    assert!(import_err(&r).message.contains("xacro"));
}

#[test]
fn cli_robot_import_writes_a_robot_file_that_loads() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let out = dir.path().join("tb3.toml");
    let o = kinoplan(
        &[
            "robot",
            "import",
            "--ros2-control",
            "maps/robots/ros2/turtlebot3-burger.yaml",
            "--urdf",
            "maps/robots/ros2/turtlebot3-burger.urdf",
            "--footprint-radius-m",
            "0.105",
            "-o",
            out.to_str().expect("utf-8"),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        without_accel_limit(load_robot(&out).expect("loads")),
        hand("turtlebot3-burger")
    );
    // Bad input: exit 2, one line naming the file, the field and the value; nothing written.
    let bad = dir.path().join("bad.toml");
    let o = kinoplan(
        &[
            "robot",
            "import",
            "--ros2-control",
            "maps/robots/ros2/small-ackermann.yaml",
            "--footprint-radius-m",
            "0.2",
            "-o",
            bad.to_str().expect("utf-8"),
        ],
        None,
    );
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    assert!(
        err.contains("maps/robots/ros2/small-ackermann.yaml") && err.contains("car.max_steer_rad"),
        "{err}"
    );
    assert!(!Path::new(&bad).exists());
    let o = kinoplan(&["robot", "import", "--footprint-radius-m", "0.2"], None);
    assert_eq!(code(&o), 2);
    assert!(stdout(&o).is_empty());
}

#[test]
fn cli_profile_writes_joint_commands_named_by_the_controller() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = dir.path().join("path.csv");
    std::fs::write(&path, "x_m,y_m,theta_rad\n0,0,0\n0.3,0,0\n0.3,0,1.0\n").expect("writes");
    let csv = dir.path().join("cmd.csv");
    let traj = dir.path().join("traj.json");
    let o = kinoplan(
        &[
            "profile",
            "--robot",
            "maps/robots/turtlebot3-burger.toml",
            "--path",
            path.to_str().expect("utf-8"),
            "--out",
            traj.to_str().expect("utf-8"),
            "--commands",
            csv.to_str().expect("utf-8"),
            "--command-form",
            "wheel-joints",
            "--ros2-control",
            "maps/robots/ros2/turtlebot3-burger.yaml",
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).expect("commands written");
    assert!(
        text.starts_with("t_s,wheel_left_joint_radps,wheel_right_joint_radps\n"),
        "{text}"
    );
    assert!(text.lines().count() > 3);
    // A controller for another robot is refused.
    let o = kinoplan(
        &[
            "profile",
            "--robot",
            "maps/robots/warehouse-amr.toml",
            "--path",
            path.to_str().expect("utf-8"),
            "--commands",
            csv.to_str().expect("utf-8"),
            "--command-form",
            "wheel-joints",
            "--ros2-control",
            "maps/robots/ros2/turtlebot3-burger.yaml",
        ],
        None,
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("commands for another robot"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn cli_plan_writes_twist_commands_with_the_record() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let rec = dir.path().join("plan.json");
    let csv = dir.path().join("cmd.csv");
    let o = kinoplan(
        &[
            "plan",
            "maps/scenarios/office-closet-rotation.toml",
            "--out",
            rec.to_str().expect("utf-8"),
            "--commands",
            csv.to_str().expect("utf-8"),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).expect("commands written");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,linear_x_mps,angular_z_radps"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().expect("a number")).collect())
        .collect();
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&rec).expect("record")).expect("json");
    let duration = record["trajectory"]["duration_s"]
        .as_f64()
        .expect("a duration");
    let last = rows.last().expect("rows");
    assert_eq!(last[0], duration);
    assert_eq!(&last[1..], &[0.0, 0.0]);
    assert!(rows.windows(2).all(|w| w[0][0] < w[1][0]), "times increase");
}

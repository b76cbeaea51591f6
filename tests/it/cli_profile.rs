//! `kinoplan profile` as a real process: output shape, exit codes, error sentences.

use std::process::Command;

fn kinoplan(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_kinoplan"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn robot(name: &str) -> String {
    format!("{}/maps/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("kinoplan-profile-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn csv_and_json_paths_give_a_trajectory() {
    let mut csv = String::from("x_m,y_m,theta_rad\n");
    let mut json = Vec::new();
    for i in 0..=40 {
        let x = 0.1 * i as f64;
        csv.push_str(&format!("{x},0,0\n"));
        json.push(serde_json::json!({"x_m": x, "y_m": 0.0, "theta_rad": 0.0, "t_s": i as f64}));
    }
    let csv = temp("line.csv", &csv);
    let json = temp("line.json", &serde_json::to_string(&json).unwrap());
    let mut durations = Vec::new();
    for p in [&csv, &json] {
        let out = kinoplan(&[
            "profile",
            "--robot",
            &robot("warehouse-amr"),
            "--path",
            p.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let samples = v["samples"].as_array().unwrap();
        assert!(samples.len() >= 80);
        let last = &samples[samples.len() - 1];
        assert!((last["x_m"].as_f64().unwrap() - 4.0).abs() < 1e-9);
        assert_eq!(last["v_mps"].as_f64().unwrap(), 0.0);
        assert!(last["wheel_left_radps"].is_number());
        assert!(v["profile_ms"].as_f64().unwrap() > 0.0);
        durations.push(v["duration_s"].as_f64().unwrap());
    }
    assert_eq!(durations[0], durations[1]);
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("warehouse-amr"),
        "--path",
        csv.to_str().unwrap(),
        "--objective",
        "min-time",
        "--jerk-weight",
        "0",
    ]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solver"]["program"], "socp");
    let t = v["duration_s"].as_f64().unwrap();
    assert!(
        t <= durations[0] && t >= durations[0] * 0.99,
        "{t} vs {}",
        durations[0]
    );
    // The same straight at 1.5 m/s max with 1 / 1.5 m/s^2: at least 4 / 1.5 s.
    assert!(durations[0] > 4.0 / 1.5);
}

#[test]
fn out_file_is_written_and_inputs_are_protected() {
    let csv = temp("short.csv", "x_m,y_m,theta_rad\n0,0,0\n1,0,0\n");
    let out_file = csv.with_file_name("traj.json");
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("compact-car"),
        "--path",
        csv.to_str().unwrap(),
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    assert!(v["samples"][1]["steer_rad"].is_number());
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("compact-car"),
        "--path",
        csv.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn bad_input_exits_2_naming_file_field_and_value() {
    let bad = temp("bad.csv", "x_m,y_m,theta_rad\n0,0,0\n1,zz,0\n");
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("compact-car"),
        "--path",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.csv")
            && err.contains("line 3")
            && err.contains("y_m")
            && err.contains("zz"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1);

    let bad = temp(
        "bad.json",
        r#"[{"x_m": 0, "y_m": 0, "theta_rad": 0}, {"x_m": 1, "y_m": 0, "heading": 0}]"#,
    );
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("compact-car"),
        "--path",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.json") && err.contains("sample 1") && err.contains("heading"),
        "{err}"
    );

    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("compact-car"),
        "--path",
        "/nonexistent/p.csv",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("compact-car"),
        "--path",
        bad.to_str().unwrap(),
        "--jerk-weight",
        "-1",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn undrivable_path_exits_1() {
    let spin = temp("spin.csv", "x_m,y_m,theta_rad\n0,0,0\n0,0,1\n");
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("compact-car"),
        "--path",
        spin.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("rotates in place"));
    // The same path is fine for a differential drive.
    let out = kinoplan(&[
        "profile",
        "--robot",
        &robot("turtlebot3-burger"),
        "--path",
        spin.to_str().unwrap(),
    ]);
    assert!(out.status.success());
}

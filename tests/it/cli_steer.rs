//! `kinoplan steer` as a real process: answers, batch order, error lines, exit codes.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn kinoplan(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kinoplan"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("kinoplan runs");
    if let Some(text) = stdin {
        child
            .stdin
            .take()
            .expect("stdin")
            .write_all(text.as_bytes())
            .expect("write stdin");
    } else {
        drop(child.stdin.take());
    }
    child.wait_with_output().expect("kinoplan finishes")
}

fn json_lines(out: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object a line"))
        .collect()
}

#[test]
fn single_query_answers_the_contract_keys() {
    let out = kinoplan(
        &[
            "steer",
            "--model",
            "reeds-shepp",
            "--radius-m",
            "1.5",
            "--from",
            "0,0,0",
            "--to",
            "-3,1,2",
        ],
        None,
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = &json_lines(&out)[0];
    assert_eq!(v["model"], "reeds-shepp");
    assert_eq!(v["radius_m"], 1.5);
    let segs = v["segments"].as_array().expect("segments");
    let sum: f64 = segs
        .iter()
        .map(|s| s["length_m"].as_f64().expect("length"))
        .sum();
    let len = v["length_m"].as_f64().expect("length_m");
    assert!((sum - len).abs() < 1e-12);
    let lib = kinoplan::curves::reeds_shepp_length(
        &kinoplan::Pose2::new(0.0, 0.0, 0.0),
        &kinoplan::Pose2::new(-3.0, 1.0, 2.0),
        1.5,
    );
    assert!((len - lib).abs() <= 1e-12 * (1.0 + lib), "{len} vs {lib}");
    for s in segs {
        assert!(["left", "straight", "right"].contains(&s["steer"].as_str().expect("steer")));
        assert!(["forward", "reverse"].contains(&s["gear"].as_str().expect("gear")));
    }
    // The answer of this query reverses at least once (a curve with a cusp).
    assert!(segs.iter().any(|s| s["gear"] == "reverse"));
}

#[test]
fn sampled_end_equals_the_goal() {
    let out = kinoplan(
        &[
            "steer",
            "--model",
            "dubins",
            "--radius-m",
            "2",
            "--from",
            "1e9,-1e9,0.3",
            "--to",
            "1000000005,-999999990,-2.9",
            "--sample-step-m",
            "0.25",
        ],
        None,
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = &json_lines(&out)[0];
    let samples = v["samples"].as_array().expect("samples");
    let last = samples.last().expect("a sample");
    let len = v["length_m"].as_f64().expect("length");
    // One ulp of 1e9 m is 1.2e-7 m: the world coordinates cannot be closer than that.
    assert!((last["x_m"].as_f64().expect("x") - 1_000_000_005.0).abs() < 1e-9 * (1.0 + len) + 5e-7);
    assert!((last["y_m"].as_f64().expect("y") + 999_999_990.0).abs() < 1e-9 * (1.0 + len) + 5e-7);
    let dth = kinoplan::geom::angle_diff(last["theta_rad"].as_f64().expect("theta"), -2.9);
    assert!(dth.abs() < 1e-9);
    assert!((last["s_m"].as_f64().expect("s") - len).abs() < 1e-9);
    for w in samples.windows(2) {
        let ds = w[1]["s_m"].as_f64().expect("s") - w[0]["s_m"].as_f64().expect("s");
        assert!((0.0..=0.25 + 1e-12).contains(&ds), "{ds}");
        assert_eq!(w[0]["gear"], "forward");
    }
}

#[test]
fn batch_answers_in_order_with_error_lines_and_exit_2() {
    let input = concat!(
        r#"{"model":"dubins","radius_m":1,"from":[0,0,0],"to":[5,0,0]}"#,
        "\n",
        r#"{"model":"reeds-shepp","radius_m":1,"from":[0,0,0],"to":[-5,0,0]}"#,
        "\n",
        r#"{"model":"bicycle","radius_m":1,"from":[0,0,0],"to":[1,0,0]}"#,
        "\n",
        r#"{"model":"dubins","radius_m":-2,"from":[0,0,0],"to":[1,0,0]}"#,
        "\n",
        "not json\n",
        r#"{"model":"dubins","radius_m":1,"from":[0,0],"to":[1,0,0]}"#,
        "\n",
        r#"{"model":"dubins","radius_m":1,"from":[0,0,0],"to":[0,0,3.141592653589793]}"#,
        "\n",
    );
    let out = kinoplan(&["steer", "--batch", "-"], Some(input));
    assert_eq!(out.status.code(), Some(2));
    let v = json_lines(&out);
    assert_eq!(v.len(), 7);
    assert_eq!(v[0]["length_m"], 5.0);
    assert_eq!(v[1]["length_m"], 5.0);
    // Straight lines: the words' empty arcs are left out (issue 20).
    assert_eq!(v[0]["word"], "LSL");
    assert_eq!(
        v[0]["segments"],
        serde_json::json!([{"steer": "straight", "gear": "forward", "length_m": 5.0}])
    );
    assert_eq!(v[1]["word"], "LpSmLp");
    assert_eq!(
        v[1]["segments"],
        serde_json::json!([{"steer": "straight", "gear": "reverse", "length_m": 5.0}])
    );
    for (i, needle) in [
        (2, "bicycle"),
        (3, "radius_m -2"),
        (4, "line 5"),
        (5, "line 6"),
    ] {
        let e = v[i]["error"].as_str().expect("error line");
        assert!(e.contains(needle), "{e}");
    }
    assert!(v[6]["length_m"].as_f64().expect("length") > 3.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("4 of 7"), "{err}");
}

#[test]
fn batch_file_of_good_lines_exits_0() {
    let dir = std::env::temp_dir().join(format!("kinoplan-steer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("q.jsonl");
    let mut text = String::new();
    for k in 0..50 {
        let t = k as f64 * 0.13 - 3.0;
        text.push_str(&format!(
            "{{\"model\":\"reeds-shepp\",\"radius_m\":1.5,\"from\":[0,0,0],\"to\":[{},{},{t}]}}\n",
            k as f64 * 0.3 - 7.0,
            3.0 - k as f64 * 0.11
        ));
    }
    std::fs::write(&path, &text).expect("write batch");
    let out = kinoplan(
        &["steer", "--batch", path.to_str().expect("utf-8 path")],
        None,
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_lines(&out);
    assert_eq!(v.len(), 50);
    for (k, a) in v.iter().enumerate() {
        let t = k as f64 * 0.13 - 3.0;
        let goal = kinoplan::Pose2::new(k as f64 * 0.3 - 7.0, 3.0 - k as f64 * 0.11, t);
        let l = kinoplan::curves::reeds_shepp_length(&kinoplan::Pose2::default(), &goal, 1.5);
        let got = a["length_m"].as_f64().expect("length_m");
        assert!(
            (got - l).abs() <= 1e-12 * (1.0 + l),
            "line {}: {got} vs {l}",
            k + 1
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_flags_exit_2_with_one_sentence() {
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "steer",
                "--model",
                "dubins",
                "--radius-m",
                "0",
                "--from",
                "0,0,0",
                "--to",
                "1,1,1",
            ],
            "--radius-m",
        ),
        (
            &[
                "steer",
                "--model",
                "dubins",
                "--radius-m",
                "nan",
                "--from",
                "0,0,0",
                "--to",
                "1,1,1",
            ],
            "--radius-m",
        ),
        (
            &[
                "steer",
                "--model",
                "dubins",
                "--radius-m",
                "1",
                "--from",
                "0,0",
                "--to",
                "1,1,1",
            ],
            "--from",
        ),
        (
            &[
                "steer",
                "--model",
                "dubins",
                "--radius-m",
                "1",
                "--from",
                "0,0,0",
                "--to",
                "1,x,1",
            ],
            "--to",
        ),
        (
            &[
                "steer",
                "--model",
                "dubins",
                "--radius-m",
                "1",
                "--from",
                "0,0,0",
            ],
            "--to",
        ),
        (
            &[
                "steer",
                "--radius-m",
                "1",
                "--from",
                "0,0,0",
                "--to",
                "1,1,1",
            ],
            "--model",
        ),
        (
            &[
                "steer",
                "--model",
                "car",
                "--radius-m",
                "1",
                "--from",
                "0,0,0",
                "--to",
                "1,1,1",
            ],
            "car",
        ),
        (
            &[
                "steer",
                "--model",
                "dubins",
                "--radius-m",
                "1",
                "--from",
                "0,0,0",
                "--to",
                "1,1,1",
                "--sample-step-m",
                "-1",
            ],
            "--sample-step-m",
        ),
        (
            &["steer", "--batch", "/nonexistent/q.jsonl"],
            "/nonexistent/q.jsonl",
        ),
        (&["steer", "--batch", "-", "--model", "dubins"], "--model"),
    ];
    for (args, needle) in cases {
        let out = kinoplan(args, Some(""));
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn too_many_samples_is_refused() {
    let out = kinoplan(
        &[
            "steer",
            "--model",
            "dubins",
            "--radius-m",
            "1",
            "--from",
            "0,0,0",
            "--to",
            "1e6,0,0",
            "--sample-step-m",
            "1e-3",
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("sample_step_m"));
}

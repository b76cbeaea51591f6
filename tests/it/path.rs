//! Paths: reconstruction from poses, metrics, serde shape, and the path files of DESIGN §4.

use std::f64::consts::{FRAC_PI_2, PI};

use kinoplan::Pose2;
use kinoplan::path::{Motion, Path, PathError, load_path, parse_path_csv, parse_path_json};
use kinoplan::robot::kinematics::integrate_exact;
use proptest::prelude::*;

#[test]
fn from_poses_reconstructs_arcs_gears_and_rotations() {
    let poses = [
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(1.0, 0.0, 0.0),        // forward straight 1 m
        Pose2::new(1.0, 0.0, 0.0),        // duplicate: dropped
        Pose2::new(1.0, 0.0, FRAC_PI_2),  // rotate left 90 deg
        Pose2::new(1.0, -2.0, FRAC_PI_2), // reverse straight 2 m
        Pose2::new(3.0, 0.0, PI),         // forward quarter circle, radius 2, to the left
    ];
    let path = Path::from_poses(&poses).unwrap();
    let m: Vec<Motion> = path.samples.iter().map(|s| s.motion).collect();
    assert_eq!(
        m,
        [
            Motion::Forward,
            Motion::Rotate,
            Motion::Reverse,
            Motion::Forward,
            Motion::Forward
        ]
    );
    let s: Vec<f64> = path.samples.iter().map(|s| s.s_m).collect();
    assert!((s[1] - 1.0).abs() < 1e-12 && (s[2] - 1.0).abs() < 1e-12 && (s[3] - 3.0).abs() < 1e-12);
    assert!((s[4] - (3.0 + PI)).abs() < 1e-12, "{}", s[4]);
    assert_eq!(path.samples[1].kappa_per_m, None);
    assert_eq!(path.samples[2].kappa_per_m, Some(0.0));
    assert!((path.samples[3].kappa_per_m.unwrap() - 0.5).abs() < 1e-12);
    // The last sample repeats the arriving motion.
    assert_eq!(path.samples[4].kappa_per_m, path.samples[3].kappa_per_m);
    assert!((path.length_m() - (3.0 + PI)).abs() < 1e-12);
    assert_eq!(path.cusps(), 2);
    assert!((path.rotation_rad() - FRAC_PI_2).abs() < 1e-12);
    assert!((path.max_abs_kappa_per_m() - 0.5).abs() < 1e-12);
}

#[test]
fn reverse_arc_curvature_is_the_steering_curvature() {
    // Backing up while steering right (kappa < 0): the heading increases.
    let start = Pose2::new(0.0, 0.0, 0.0);
    let end = integrate_exact(start, -1.0, 0.4, 1.5); // v = -1, omega = +0.4 => kappa = -0.4
    let path = Path::from_poses(&[start, end]).unwrap();
    assert_eq!(path.samples[0].motion, Motion::Reverse);
    assert!((path.samples[0].kappa_per_m.unwrap() + 0.4).abs() < 1e-12);
    assert!((path.length_m() - 1.5).abs() < 1e-12);
}

#[test]
fn from_poses_rejects_short_and_non_finite_input() {
    assert_eq!(
        Path::from_poses(&[Pose2::new(0.0, 0.0, 0.0)]),
        Err(PathError::TooShort(1))
    );
    let same = [Pose2::new(1.0, 1.0, 0.5); 3];
    assert_eq!(Path::from_poses(&same), Err(PathError::TooShort(1)));
    let e =
        Path::from_poses(&[Pose2::new(0.0, 0.0, 0.0), Pose2::new(f64::NAN, 0.0, 0.0)]).unwrap_err();
    assert!(
        e.to_string().contains("sample 1") && e.to_string().contains("x_m"),
        "{e}"
    );
}

#[test]
fn from_samples_validates() {
    let good = Path::from_poses(&[Pose2::new(0.0, 0.0, 0.0), Pose2::new(1.0, 0.0, 0.0)]).unwrap();
    assert!(Path::from_samples(good.samples.clone()).is_ok());
    let mut bad = good.samples.clone();
    bad[1].s_m = -1.0;
    let e = Path::from_samples(bad).unwrap_err();
    assert!(e.to_string().contains("s_m decreases"), "{e}");
    let mut bad = good.samples.clone();
    bad[0].motion = Motion::Rotate;
    let e = Path::from_samples(bad).unwrap_err();
    assert!(e.to_string().contains("rotate sample"), "{e}");
}

#[test]
fn samples_serialise_as_the_plan_record_path() {
    let path = Path::from_poses(&[
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(0.0, 0.0, 1.0),
        Pose2::new(-0.5 * 1f64.cos(), -0.5 * 1f64.sin(), 1.0),
    ])
    .unwrap();
    let v = serde_json::to_value(&path.samples).unwrap();
    assert_eq!(v[0]["motion"], "rotate");
    assert!(v[0]["kappa_per_m"].is_null());
    assert_eq!(v[1]["motion"], "reverse");
    for key in ["x_m", "y_m", "theta_rad", "s_m", "kappa_per_m", "motion"] {
        assert!(v[1].get(key).is_some(), "{key}");
    }
    // ... and the plan-record form parses back to the same poses.
    let record = serde_json::json!({ "schema": "kinoplan/evidence/v1", "path": v });
    let back = parse_path_json(&record.to_string()).unwrap();
    assert_eq!(back.len(), 3);
    assert_eq!(back[2].pose, path.samples[2].pose);
    assert_eq!(back[2].t_s, None);
}

#[test]
fn json_arrays_with_and_without_time() {
    let poses = parse_path_json(r#"[{"x_m": 1, "y_m": 2.5, "theta_rad": 0.1, "t_s": 0}, {"x_m": 2, "y_m": 2.5, "theta_rad": 0.1, "t_s": 1.5}]"#).unwrap();
    assert_eq!(poses[1].pose, Pose2::new(2.0, 2.5, 0.1));
    assert_eq!(poses[1].t_s, Some(1.5));
    for (text, needle) in [
        ("[1, 2]", "sample 0"),
        (r#"[{"x_m": 1, "y_m": 2}]"#, "theta_rad"),
        (r#"[{"x_m": 1, "y_m": "a", "theta_rad": 0}]"#, "\"a\""),
        (
            r#"[{"x_m": 1, "y_m": 0, "theta_rad": 0, "speed": 3}]"#,
            "speed",
        ),
        (r#"{"poses": []}"#, "path"),
        ("[{", "invalid JSON"),
    ] {
        let e = parse_path_json(text).unwrap_err().to_string();
        assert!(e.contains(needle), "{text}: {e}");
    }
}

#[test]
fn csv_with_and_without_time() {
    let p = parse_path_csv("# comment\nx_m,y_m,theta_rad\n0,0,0\n\n1,0.5,4.0\n").unwrap();
    assert_eq!(p.len(), 2);
    assert!(
        (p[1].pose.theta - (4.0 - 2.0 * PI)).abs() < 1e-12,
        "heading normalised"
    );
    let p = parse_path_csv("x_m,y_m,theta_rad,t_s\n0,0,0,0\n1,0,0,2\n").unwrap();
    assert_eq!(p[1].t_s, Some(2.0));
    for (text, needle) in [
        ("", "empty"),
        ("x,y,theta\n0,0,0\n", "header `x,y,theta`"),
        (
            "x_m,y_m,theta_rad\n0,0\n",
            "line 2: expected 3 values, found 2",
        ),
        (
            "x_m,y_m,theta_rad\n0,0,0\n0,nan,0\n",
            "line 3: column `y_m`: `nan`",
        ),
    ] {
        let e = parse_path_csv(text).unwrap_err().to_string();
        assert!(e.contains(needle), "{text:?}: {e}");
    }
}

#[test]
fn load_path_picks_the_format_by_extension() {
    let dir = std::env::temp_dir().join(format!("kinoplan-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("p.CSV");
    std::fs::write(&csv, "x_m,y_m,theta_rad\n0,0,0\n1,0,0\n").unwrap();
    assert_eq!(load_path(&csv).unwrap().len(), 2);
    let json = dir.join("p.json");
    std::fs::write(&json, "[{\"x_m\": 0, \"y_m\": 0, \"theta_rad\": 0}]").unwrap();
    assert_eq!(load_path(&json).unwrap().len(), 1);
    let e = load_path(&dir.join("p.txt")).unwrap_err();
    assert!(matches!(e, PathError::UnknownFormat { .. }));
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "x_m,y_m,theta_rad\n0,0,q\n").unwrap();
    let e = load_path(&bad).unwrap_err().to_string();
    assert!(
        e.contains("bad.csv") && e.contains("line 2") && e.contains("theta_rad"),
        "{e}"
    );
    assert!(matches!(
        load_path(&dir.join("missing.csv")),
        Err(PathError::Io { .. })
    ));
}

proptest! {
    /// Poses sampled along an exact arc give back its curvature, gear and length.
    #[test]
    fn arc_round_trip(kappa in -2.0f64..2.0, len in 0.05f64..3.0, reverse in any::<bool>(), theta in -3.1f64..3.1, n in 1usize..20) {
        let sigma = if reverse { -1.0 } else { 1.0 };
        prop_assume!((kappa * len).abs() < 3.0);
        let start = Pose2::new(0.3, -0.7, theta);
        let poses: Vec<Pose2> = (0..=n).map(|k| integrate_exact(start, sigma, sigma * kappa, len * k as f64 / n as f64)).collect();
        let path = Path::from_poses(&poses).unwrap();
        prop_assert_eq!(path.samples.len(), n + 1);
        prop_assert!((path.length_m() - len).abs() < 1e-9 * (1.0 + len));
        for s in &path.samples {
            prop_assert_eq!(s.motion, if reverse { Motion::Reverse } else { Motion::Forward });
            prop_assert!((s.kappa_per_m.unwrap() - kappa).abs() < 1e-6, "{:?} vs {}", s.kappa_per_m, kappa);
        }
        prop_assert_eq!(path.cusps(), 0);
    }
}

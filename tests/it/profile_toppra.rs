//! The velocity profile against TOPP-RA golden durations (tests/data/toppra_golden.json,
//! produced by tools/toppra/golden.py with toppra 0.6.10; no Python needed here).

use crate::common::profile::*;
use kinoplan::Pose2;
use kinoplan::profile::{Objective, ProfileOptions, minimum_time_bound_s, profile_path};

fn cases() -> Vec<(String, String, Vec<Piece>, f64)> {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/toppra_golden.json");
    let text = std::fs::read_to_string(file).expect("golden file");
    let v: serde_json::Value = serde_json::from_str(&text).expect("golden JSON");
    let mut out = Vec::new();
    for (name, case) in v["cases"].as_object().expect("cases") {
        let pieces = case["pieces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| match p[0].as_str().unwrap() {
                "arc" => Piece::Arc(p[1].as_f64().unwrap(), p[2].as_f64().unwrap()),
                "turn" => Piece::Turn(p[1].as_f64().unwrap()),
                other => panic!("unknown piece {other}"),
            })
            .collect();
        out.push((
            name.clone(),
            case["robot"].as_str().unwrap().to_string(),
            pieces,
            case["duration_s"].as_f64().unwrap(),
        ));
    }
    assert_eq!(out.len(), 4);
    out
}

#[test]
fn unsmoothed_profile_matches_toppra() {
    for (name, robot_name, pieces, golden) in cases() {
        let robot = robot(&robot_name);
        let path = path_of(&poses(Pose2::new(0.5, -1.0, 0.7), &pieces, 0.1));
        let o = ProfileOptions {
            jerk_weight: 0.0,
            limit_margin: 0.0,
            ..Default::default()
        };
        let t = profile_path(&robot, &path, &o).unwrap().duration_s;
        let exact = ProfileOptions {
            objective: Objective::MinTime,
            ..o
        };
        let t_socp = profile_path(&robot, &path, &exact).unwrap().duration_s;
        assert!(
            (t_socp - golden).abs() <= 5e-7 * golden,
            "{name}: SOCP {t_socp} s vs toppra {golden} s"
        );
        let bound = minimum_time_bound_s(&robot, &path, &o).unwrap();
        println!("{name}: clarabel LP {t} SOCP {t_socp} toppra {golden} bound {bound}");
        assert!(
            (t - golden).abs() <= 5e-7 * golden,
            "{name}: {t} s vs toppra {golden} s"
        );
        assert!(
            (bound - golden).abs() <= 5e-7 * golden,
            "{name}: bound {bound} s vs toppra {golden} s"
        );
    }
}

#[test]
fn default_profile_is_within_one_percent_of_toppra() {
    for (name, robot_name, pieces, golden) in cases() {
        let robot = robot(&robot_name);
        let path = path_of(&poses(Pose2::new(0.5, -1.0, 0.7), &pieces, 0.1));
        let traj = profile_path(&robot, &path, &ProfileOptions::default()).unwrap();
        assert!(
            traj.duration_s >= golden * (1.0 - 2e-6),
            "{name}: {} beats {golden}",
            traj.duration_s
        );
        assert!(
            traj.duration_s <= golden * 1.01,
            "{name}: {} vs {golden}",
            traj.duration_s
        );
        assert!(broken_limits(&robot, &traj).is_empty(), "{name}");
    }
}

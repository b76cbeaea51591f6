//! Paths from elsewhere: the same poses as CSV, a JSON array, a plan record's `path` and
//! nav_msgs/Path-like JSON give the same report.

use crate::common::check::{Piece, checker, open_world, poses, robot};
use kinoplan::Pose2;
use kinoplan::check::{CheckOptions, ViolationKind, check_path, parse_path_any_json};
use kinoplan::path::{Path, TimedPose, parse_path_csv};

#[test]
fn every_format_gives_the_same_report() {
    let dd = robot("warehouse-amr");
    let world = open_world([0.0, 0.0, 20.0, 20.0]);
    let c = checker(&dd, &world);
    let p = poses(
        Pose2::new(3.0, 3.0, 0.2),
        &[
            Piece::Arc(2.0, 0.0),
            Piece::Arc(1.5, 0.6),
            Piece::Turn(-0.7),
            Piece::Arc(-1.0, 0.0),
        ],
        0.1,
    );
    let t: Vec<f64> = (0..p.len()).map(|i| 0.5 * i as f64).collect();
    let csv: String = std::iter::once("x_m,y_m,theta_rad,t_s".to_string())
        .chain(
            p.iter()
                .zip(&t)
                .map(|(q, t)| format!("{:?},{:?},{:?},{t:?}", q.x, q.y, q.theta)),
        )
        .collect::<Vec<_>>()
        .join("\n");
    let array = serde_json::to_string(
        &p.iter()
            .zip(&t)
            .map(|(q, t)| TimedPose {
                pose: *q,
                t_s: Some(*t),
            })
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let record = serde_json::json!({
        "schema": "kinoplan/evidence/v1",
        "path": Path::from_poses(&p).unwrap().samples,
    })
    .to_string();
    let nav = serde_json::json!({
        "header": {"frame_id": "map", "stamp": {"sec": 0, "nanosec": 0}},
        "poses": p.iter().zip(&t).map(|(q, t)| serde_json::json!({
            "header": {"stamp": {"sec": 1000 + (*t as i64), "nanosec": ((t.fract()) * 1e9).round() as i64}},
            "pose": {"position": {"x": q.x, "y": q.y, "z": 0.0},
                     "orientation": {"x": 0.0, "y": 0.0, "z": (0.5 * q.theta).sin(), "w": (0.5 * q.theta).cos()}}
        })).collect::<Vec<_>>()
    })
    .to_string();
    let from_csv = parse_path_csv(&csv).unwrap();
    let from_array = parse_path_any_json(&array).unwrap();
    let from_record = parse_path_any_json(&record).unwrap();
    let from_nav = parse_path_any_json(&nav).unwrap();
    assert!(
        from_record.iter().all(|q| q.t_s.is_none()),
        "a plan record's path is untimed"
    );
    for (name, got) in [
        ("csv", &from_csv),
        ("array", &from_array),
        ("nav", &from_nav),
    ] {
        assert_eq!(got.len(), p.len(), "{name}");
        for (a, b) in got.iter().zip(&p) {
            assert!(a.pose.distance_m(b) < 1e-12, "{name}");
            assert!(
                kinoplan::geom::angle_diff(a.pose.theta, b.theta).abs() < 1e-9,
                "{name}"
            );
        }
        let r = check_path(&dd, &c, got, None, &CheckOptions::default()).unwrap();
        assert!(r.timed && r.feasible, "{name}: {}", r.summary());
        assert!(
            (r.duration_s.unwrap() - t[t.len() - 1]).abs() < 1e-9,
            "{name}"
        );
    }
    let r = check_path(&dd, &c, &from_record, None, &CheckOptions::default()).unwrap();
    assert!(!r.timed && r.feasible, "{}", r.summary());
    // Too fast: the same poses at 0.05 s per step exceed the wheel limit.
    let fast: Vec<TimedPose> = from_csv
        .iter()
        .map(|q| TimedPose {
            pose: q.pose,
            t_s: q.t_s.map(|t| 0.1 * t),
        })
        .collect();
    let r = check_path(&dd, &c, &fast, None, &CheckOptions::default()).unwrap();
    assert!(
        r.has(ViolationKind::SpeedExceeded) && r.has(ViolationKind::WheelSpeedExceeded),
        "{}",
        r.summary()
    );
}

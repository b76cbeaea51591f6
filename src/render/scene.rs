//! What a picture shows: the [`Scene`] and its parts (footprint shape, trajectory samples,
//! platform limits, check report), and the path facts the drawing needs ([`cusp_indices`]).

use serde::Deserialize;

use super::Raster;
use crate::geom::Pose2;
use crate::path::{Motion, PathSample};

/// A footprint to draw: a polygon in the base frame, or a disk about the reference point.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Vertices `[x_m, y_m]` in the base frame.
    Polygon(Vec<[f64; 2]>),
    /// Radius, metres.
    Circle(f64),
}

/// One trajectory sample as drawn in the plots.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct TimePoint {
    /// Time, seconds.
    pub t_s: f64,
    /// Signed speed, m/s.
    pub v_mps: f64,
    /// Left wheel speed, rad/s (differential drive).
    #[serde(default)]
    pub wheel_left_radps: Option<f64>,
    /// Right wheel speed, rad/s (differential drive).
    #[serde(default)]
    pub wheel_right_radps: Option<f64>,
    /// Steering angle, radians (car).
    #[serde(default)]
    pub steer_rad: Option<f64>,
}

/// The platform limits drawn in the plots (each `None` when unknown).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Limits {
    /// Forward speed limit, m/s.
    pub max_speed_mps: Option<f64>,
    /// Reverse speed limit (positive), m/s.
    pub max_reverse_speed_mps: Option<f64>,
    /// Steering limit, radians (car).
    pub max_steer_rad: Option<f64>,
    /// Wheel speed limit, rad/s (differential drive).
    pub max_wheel_speed_radps: Option<f64>,
}

/// One violation of a check report, as in DESIGN §7.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Violation {
    /// The violation kind (`collision`, `curvature_exceeded`, ...).
    pub kind: String,
    /// The failure label.
    #[serde(default)]
    pub label: Option<String>,
    /// Index into the path, when the violation is at a sample.
    #[serde(default)]
    pub index: Option<usize>,
    /// Distance along the path, metres.
    #[serde(default)]
    pub s_m: Option<f64>,
    /// The offending value.
    #[serde(default)]
    pub value: Option<f64>,
    /// The limit it breaks.
    #[serde(default)]
    pub limit: Option<f64>,
    /// One sentence.
    #[serde(default)]
    pub message: Option<String>,
    /// The robot pose where it happens, when the report gives it.
    #[serde(default)]
    pub pose: Option<Pose2>,
}

/// A check report (a `kinoplan check` answer, or the `check` of a plan record): only the
/// fields drawn are read. A plan record's check holds a report on the path and one on the
/// trajectory; read, their violations are one list, the path's first. A trajectory
/// violation's `index` counts trajectory samples, not path samples: it is dropped, and the
/// violation is placed by its `pose` or `s_m`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(from = "CheckWire")]
pub struct CheckReport {
    /// Whether the path passed.
    pub feasible: Option<bool>,
    /// The violations found, first first.
    pub violations: Vec<Violation>,
}

/// A check report as written: a report's own `violations`, or a plan record's `path` and
/// `trajectory` reports.
#[derive(Deserialize)]
struct CheckWire {
    #[serde(default)]
    feasible: Option<bool>,
    #[serde(default)]
    violations: Vec<Violation>,
    #[serde(default)]
    path: Option<SubReport>,
    #[serde(default)]
    trajectory: Option<SubReport>,
}

/// The `path` or `trajectory` report of a plan record's check.
#[derive(Deserialize)]
struct SubReport {
    #[serde(default)]
    violations: Vec<Violation>,
}

impl From<CheckWire> for CheckReport {
    fn from(w: CheckWire) -> CheckReport {
        let mut violations = w.violations;
        violations.extend(w.path.into_iter().flat_map(|r| r.violations));
        violations.extend(
            w.trajectory
                .into_iter()
                .flat_map(|r| r.violations)
                .map(|v| Violation { index: None, ..v }),
        );
        CheckReport {
            feasible: w.feasible,
            violations,
        }
    }
}

/// Everything a picture shows. Build one with [`Scene::from_record`] or by hand.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    /// Title line.
    pub title: String,
    /// Lines under the title (metrics, failure).
    pub notes: Vec<String>,
    /// World bounds `[min_x, min_y, max_x, max_y]`, metres.
    pub bounds_m: [f64; 4],
    /// The map raster, if any.
    pub raster: Option<Raster>,
    /// Polygon obstacles, vertices in metres.
    pub obstacles_m: Vec<Vec<[f64; 2]>>,
    /// The robot footprint.
    pub footprint: Option<Shape>,
    /// The path samples.
    pub path: Vec<PathSample>,
    /// Start pose.
    pub start: Option<Pose2>,
    /// Goal pose.
    pub goal: Option<Pose2>,
    /// Goal position tolerance, metres.
    pub goal_tolerance_m: Option<f64>,
    /// Trajectory samples, time order.
    pub trajectory: Vec<TimePoint>,
    /// Platform limits.
    pub limits: Limits,
    /// The check report, when there is one.
    pub check: Option<CheckReport>,
}

impl Scene {
    /// The first violation and the pose where it happens (its own `pose`, else the path
    /// sample at its index, else the one nearest its `s_m`).
    pub fn first_violation(&self) -> Option<(&Violation, Option<Pose2>)> {
        let v = self.check.as_ref()?.violations.first()?;
        let pose = v
            .pose
            .filter(|p| p.is_finite())
            .or_else(|| v.index.and_then(|i| self.path.get(i).map(|s| s.pose)))
            .or_else(|| {
                let s = v.s_m?;
                self.path
                    .iter()
                    .min_by(|a, b| (a.s_m - s).abs().total_cmp(&(b.s_m - s).abs()))
                    .map(|p| p.pose)
            });
        Some((v, pose))
    }
}

/// Indices of the path samples where the gear changes (forward <-> reverse, through any
/// rotation), i.e. the cusps.
pub fn cusp_indices(path: &[PathSample]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut last: Option<Motion> = None;
    for (i, s) in path.iter().enumerate() {
        if s.motion == Motion::Rotate {
            continue;
        }
        if let Some(m) = last
            && m != s.motion
        {
            out.push(i);
        }
        last = Some(s.motion);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_records_check_reads_as_one_list_path_first() {
        let v = serde_json::json!({"feasible": false,
            "path": {"feasible": false, "violations": [{"kind": "lateral_motion", "index": 7}]},
            "trajectory": {"feasible": false, "violations": [{"kind": "speed_exceeded",
                "index": 3, "pose": {"x_m": 1.0, "y_m": 2.0, "theta_rad": 0.0}}]}});
        let c: CheckReport = serde_json::from_value(v).unwrap();
        assert_eq!(c.feasible, Some(false));
        let kinds: Vec<&str> = c.violations.iter().map(|v| v.kind.as_str()).collect();
        assert_eq!(kinds, ["lateral_motion", "speed_exceeded"]);
        assert_eq!(c.violations[0].index, Some(7));
        // a trajectory index counts trajectory samples: dropped, the pose places it
        assert_eq!(c.violations[1].index, None);
        assert_eq!(c.violations[1].pose.map(|p| (p.x, p.y)), Some((1.0, 2.0)));
        // a `kinoplan check` answer reads as before
        let v = serde_json::json!({"feasible": true, "violations": []});
        let c: CheckReport = serde_json::from_value(v).unwrap();
        assert_eq!((c.feasible, c.violations.len()), (Some(true), 0));
    }
}

//! Reading a plan record (DESIGN §6) back into a [`Scene`]: [`Scene::from_record`],
//! [`record_map_source`], and [`robot_view`] (the footprint and limits of a [`Robot`]).
//!
//! Each part is read into the record's own type ([`MapInputs`], [`RobotInputs`], [`Pose2`],
//! [`GoalTolerance`], [`PathSample`]); an error names the field (`inputs.robot: ...`). The
//! other parts are read through small typed views of just the fields drawn: the status and
//! the failure (shown as written), the metrics (the written `Metrics` has plain numbers, and a
//! non-finite one, such as the clearance of a path in an empty world, is written as `null`),
//! the trajectory samples ([`TimePoint`]) and the check report
//! ([`CheckReport`], which also reads a `kinoplan check` answer).

use std::fmt::Write as _;

use serde::Deserialize;
use serde::de::DeserializeOwned;

use super::{CheckReport, Limits, RenderError, Scene, Shape, TimePoint};
use crate::evidence::{MapInputs, RobotInputs};
use crate::geom::Pose2;
use crate::path::PathSample;
use crate::problem::GoalTolerance;
use crate::robot::{Footprint, Platform, Robot};

/// `failure` of a record.
#[derive(Deserialize)]
struct FailureView {
    label: String,
    kind: String,
    message: String,
}

/// The metrics shown in the header (each `null` or absent when unknown).
#[derive(Deserialize)]
struct MetricsView {
    length_m: Option<f64>,
    cusps: Option<u64>,
    duration_s: Option<f64>,
    rotation_rad: Option<f64>,
    min_clearance_m: Option<f64>,
}

/// `trajectory` of a record: only its samples are drawn.
#[derive(Deserialize)]
struct TrajectoryView {
    samples: Vec<TimePoint>,
}

/// The field at the dotted `path` of `record`, read as a `T`; `None` when it is absent or
/// `null`.
fn field<T: DeserializeOwned>(
    record: &serde_json::Value,
    path: &str,
) -> Result<Option<T>, RenderError> {
    let pointer = format!("/{}", path.replace('.', "/"));
    match record.pointer(&pointer) {
        None | Some(serde_json::Value::Null) => Ok(None),
        Some(v) => T::deserialize(v)
            .map(Some)
            .map_err(|e| RenderError::Record(format!("{path}: {e}"))),
    }
}

/// The map file a plan record names: `(path, resolution_m)` from `inputs.map`, when it names
/// one.
pub fn record_map_source(record: &serde_json::Value) -> (Option<String>, Option<f64>) {
    match field::<MapInputs>(record, "inputs.map") {
        Ok(Some(map)) => (map.path, map.resolution_m),
        _ => (None, None),
    }
}

/// The footprint and limits of a robot, as drawn: the outline, and the forward and reverse
/// speed limits with the steering (car) or wheel speed (differential drive) limit.
pub fn robot_view(robot: &Robot) -> (Option<Shape>, Limits) {
    let shape = match &robot.footprint {
        Footprint::Polygon { vertices_m } => {
            (vertices_m.len() >= 3).then(|| Shape::Polygon(vertices_m.clone()))
        }
        Footprint::Circle { radius_m } => Some(Shape::Circle(*radius_m)),
    };
    let mut limits = Limits::default();
    match &robot.platform {
        Platform::Car(c) => {
            limits.max_speed_mps = Some(c.max_speed_mps);
            limits.max_reverse_speed_mps = if c.reverse {
                c.max_reverse_speed_mps.or(limits.max_speed_mps)
            } else {
                Some(0.0)
            };
            limits.max_steer_rad = Some(c.max_steer_rad);
        }
        Platform::DiffDrive(d) => {
            let rim = d.max_wheel_speed_radps * d.wheel_radius_m;
            let fwd = d.limits.max_speed_mps.map_or(rim, |b| rim.min(b));
            limits.max_speed_mps = Some(fwd);
            limits.max_reverse_speed_mps = Some(if d.reverse {
                d.limits.max_reverse_speed_mps.map_or(rim, |b| rim.min(b))
            } else {
                0.0
            });
            limits.max_wheel_speed_radps = Some(d.max_wheel_speed_radps);
        }
    }
    (shape, limits)
}

/// The file name of a path as written in a record.
fn file_name(s: &str) -> String {
    std::path::Path::new(s)
        .file_name()
        .map_or(s.to_string(), |f| f.to_string_lossy().into_owned())
}

/// The title of a record: the scenario file name and the map file name (`plan` when it names
/// neither), the robot and the status.
fn title(
    scenario: Option<&str>,
    map: Option<&str>,
    robot: Option<&Robot>,
    status: Option<String>,
) -> String {
    let mut what: Vec<String> = scenario.into_iter().chain(map).map(file_name).collect();
    what.dedup();
    if what.is_empty() {
        what.push("plan".to_string());
    }
    let robot_name = robot.map_or("robot", |r| r.name.as_str());
    let status = status.unwrap_or_else(|| "unknown".to_string());
    format!("{} · {robot_name} · {status}", what.join(" · "))
}

/// The metrics line of the header (`None` when no metric is known).
fn metrics_line(m: &MetricsView) -> Option<String> {
    let mut line = String::new();
    if let Some(v) = m.length_m {
        let _ = write!(line, "length {v:.2} m");
    }
    if let Some(v) = m.cusps {
        let _ = write!(line, " · {v} cusps");
    }
    if let Some(v) = m.duration_s {
        let _ = write!(line, " · duration {v:.2} s");
    }
    if let Some(v) = m.rotation_rad.filter(|v| v.abs() > 1e-9) {
        let _ = write!(line, " · rotation {:.1} rad", v.abs());
    }
    if let Some(v) = m.min_clearance_m {
        let _ = write!(line, " · min clearance {v:.3} m");
    }
    (!line.is_empty()).then_some(line)
}

impl Scene {
    /// The scene of a plan record (its JSON). Only `inputs.map` is required; an error names
    /// the field that cannot be read. The map raster is not in the record: set
    /// [`Scene::raster`] from the map file the record names ([`record_map_source`]).
    pub fn from_record(record: &serde_json::Value) -> Result<Scene, RenderError> {
        if !record.is_object() {
            return Err(RenderError::Record("expected a JSON object".into()));
        }
        let map: Option<MapInputs> = field(record, "inputs.map")?;
        let robot: Option<RobotInputs> = field(record, "inputs.robot")?;
        let robot = robot.map(|r| r.robot);
        let scenario: Option<String> = field(record, "inputs.scenario")?;
        let start: Option<Pose2> = field(record, "inputs.start")?;
        let goal: Option<Pose2> = field(record, "inputs.goal")?;
        let tolerance: Option<GoalTolerance> = field(record, "inputs.goal_tolerance")?;
        let status: Option<String> = field(record, "status")?;
        let metrics: Option<MetricsView> = field(record, "metrics")?;
        let failure: Option<FailureView> = field(record, "failure")?;
        let path: Option<Vec<PathSample>> = field(record, "path")?;
        let trajectory: Option<TrajectoryView> = field(record, "trajectory")?;
        let check: Option<CheckReport> = field(record, "check")?;
        // a field that is there but wrong is named before a missing map
        let map = map.ok_or_else(|| RenderError::Record("inputs.map is missing".into()))?;
        let (footprint, limits) = robot.as_ref().map(robot_view).unwrap_or_default();
        let notes = metrics
            .as_ref()
            .and_then(metrics_line)
            .into_iter()
            .chain(failure.map(|f| format!("{} ({}): {}", f.label, f.kind, f.message)))
            .collect();
        Ok(Scene {
            title: title(
                scenario.as_deref(),
                map.path.as_deref(),
                robot.as_ref(),
                status,
            ),
            notes,
            bounds_m: map.bounds_m,
            raster: None,
            obstacles_m: map.obstacles_m,
            footprint,
            path: path.unwrap_or_default(),
            start,
            goal,
            goal_tolerance_m: tolerance.map(|t| t.position_m),
            trajectory: trajectory.map(|t| t.samples).unwrap_or_default(),
            limits,
            check,
        })
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::evidence::{Sources, plan_and_record};
    use crate::planner::{Planner, PlannerConfig};
    use crate::problem::Budget;
    use crate::scenario::load_scenario;

    fn root() -> &'static Path {
        Path::new(env!("CARGO_MANIFEST_DIR"))
    }

    fn robot(name: &str) -> Robot {
        crate::robot::load_robot(&root().join("maps/robots").join(name)).unwrap()
    }

    #[test]
    fn robot_views_hold_the_outline_and_the_limits() {
        let (shape, l) = robot_view(&robot("warehouse-amr.toml"));
        assert_eq!(
            shape,
            Some(Shape::Polygon(vec![
                [-0.445, -0.29],
                [0.445, -0.29],
                [0.445, 0.29],
                [-0.445, 0.29]
            ]))
        );
        // rim speed 15 rad/s x 0.10 m = 1.5 m/s; the body limits 1.5 and 0.5 m/s
        assert_eq!(l.max_speed_mps, Some(1.5));
        assert_eq!(l.max_reverse_speed_mps, Some(0.5));
        assert_eq!(l.max_wheel_speed_radps, Some(15.0));
        assert_eq!(l.max_steer_rad, None);
        let (_, l) = robot_view(&robot("compact-car-forward.toml"));
        assert_eq!(l.max_speed_mps, Some(3.0));
        assert_eq!(l.max_reverse_speed_mps, Some(0.0)); // reverse = false
        assert_eq!(l.max_steer_rad, Some(0.55));
        assert_eq!(l.max_wheel_speed_radps, None);
    }

    #[test]
    fn a_written_record_reads_back_into_the_same_scene_parts() {
        let s = load_scenario(&root().join("maps/scenarios/parking-lot-parallel.toml")).unwrap();
        let planner =
            Planner::new(s.robot.clone(), s.world.clone(), PlannerConfig::default()).unwrap();
        let sources = Sources {
            scenario: Some("maps/scenarios/parking-lot-parallel.toml".into()),
            map: Some("maps/parking-lot.yaml".into()),
            ..Sources::default()
        };
        let record = plan_and_record(
            &planner,
            &sources,
            s.start,
            s.goal,
            s.goal_tolerance,
            &Budget::default(),
        );
        let json = serde_json::to_value(&record).unwrap();
        let back: RobotInputs = serde_json::from_value(json["inputs"]["robot"].clone()).unwrap();
        assert_eq!(back, record.inputs.robot);
        let back: MapInputs = serde_json::from_value(json["inputs"]["map"].clone()).unwrap();
        assert_eq!(back, record.inputs.map);
        let scene = Scene::from_record(&json).unwrap();
        assert_eq!(
            scene.title,
            "parking-lot-parallel.toml · parking-lot.yaml · compact-car · planned"
        );
        assert_eq!(scene.path, record.path);
        assert_eq!(
            (scene.start, scene.goal),
            (Some(record.inputs.start), Some(record.inputs.goal))
        );
        assert_eq!(scene.bounds_m, record.inputs.map.bounds_m);
        assert_eq!(
            (scene.footprint, scene.limits),
            robot_view(&record.inputs.robot.robot)
        );
        let trajectory = record.trajectory.as_ref().unwrap();
        assert_eq!(scene.trajectory.len(), trajectory.samples.len());
        assert!(scene.notes[0].starts_with("length "), "{:?}", scene.notes);
    }

    #[test]
    fn a_bad_record_names_the_field() {
        let err = |v: serde_json::Value| Scene::from_record(&v).unwrap_err().to_string();
        assert_eq!(
            err(serde_json::json!([])),
            "not a plan record: expected a JSON object"
        );
        let e = err(serde_json::json!({"path": "x"}));
        assert!(
            e.starts_with("not a plan record: path: invalid type"),
            "{e}"
        );
        assert_eq!(
            err(serde_json::json!({"path": []})),
            "not a plan record: inputs.map is missing"
        );
        let map = serde_json::json!({"bounds_m": [0.0, 0.0, 1.0, 1.0], "obstacles_m": [],
            "polygon_vertices_dropped": 0, "allow_unknown": false});
        let e = err(serde_json::json!({"inputs": {"map": map, "robot": {"name": "r"}}}));
        assert!(e.starts_with("not a plan record: inputs.robot: "), "{e}");
        let e = err(serde_json::json!({"inputs": {"map": map}, "metrics": {"cusps": "two"}}));
        assert!(e.starts_with("not a plan record: metrics: "), "{e}");
        let ok = Scene::from_record(&serde_json::json!({"inputs": {"map": map}})).unwrap();
        assert_eq!(ok.title, "plan · robot · unknown");
    }
}

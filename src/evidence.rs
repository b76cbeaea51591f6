//! The plan record (EvidenceRecord, DESIGN §6): one JSON object that lets a teammate point at
//! the line that proves what happened.
//!
//! Entry points: [`EvidenceRecord`], [`SCHEMA`], [`record_plan`], [`record_failure`],
//! [`units`].
//!
//! Every field with a unit carries it as a suffix; [`units`] lists the unit of every suffix.
//! Apart from the fields ending in `_ms` (wall-clock timings), a record is a deterministic
//! function of its inputs.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::geom::{Pose2, angle_diff};
use crate::map::World;
use crate::path::PathSample;
use crate::planner::{Plan, PlanError, PlanStats, Planner, PlannerConfig};
use crate::profile::{ProfileError, Trajectory};
use crate::robot::Robot;
use crate::scenario::GoalTolerance;

/// The schema name of this record's format.
pub const SCHEMA: &str = "kinoplan/evidence/v1";

/// The outcome of a planning request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// A path was found and passed its checks.
    Planned,
    /// A well-formed request with no answer (no path, start or goal invalid, budget).
    NoPath,
    /// The request itself is invalid (a setting out of range).
    InvalidInput,
}

/// Why a request failed: a label of DESIGN §7, a finer kind, and one sentence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// `perception_error`, `state_error`, `planning_error`, `control_error`,
    /// `evaluation_error` or `invalid_input`.
    pub label: String,
    /// A stable finer kind (`start_in_collision`, `no_path`, ...).
    pub kind: String,
    /// One sentence for a person.
    pub message: String,
}

/// The map as used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapInputs {
    /// The map file, as given.
    pub path: Option<String>,
    /// Width in cells (grid maps).
    pub width_cells: Option<usize>,
    /// Height in cells (grid maps).
    pub height_cells: Option<usize>,
    /// Cell size, metres (grid maps).
    pub resolution_m: Option<f64>,
    /// Pose of the lower-left corner `[x_m, y_m, yaw_rad]` (grid maps).
    pub origin: Option<[f64; 3]>,
    /// World bounds `[min_x, min_y, max_x, max_y]`, metres.
    pub bounds_m: [f64; 4],
    /// Extra polygon obstacles (vertices in metres).
    pub obstacles_m: Vec<Vec<[f64; 2]>>,
    /// Whether unknown cells count as free.
    pub allow_unknown: bool,
}

/// The robot as used, with derived quantities.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotInputs {
    /// The robot file, as given.
    pub path: Option<String>,
    /// Every parameter.
    #[serde(flatten)]
    pub robot: Robot,
    /// Tightest turning radius while moving, metres (0 for a differential drive).
    pub min_turn_radius_m: f64,
    /// Largest vertex distance from the reference point, metres.
    pub max_radius_m: f64,
    /// Largest disk about the reference point inside the footprint, metres.
    pub inscribed_radius_m: f64,
}

/// Every input of the request.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inputs {
    /// The scenario file, when one was given.
    pub scenario: Option<String>,
    /// The map.
    pub map: MapInputs,
    /// The robot.
    pub robot: RobotInputs,
    /// Start pose.
    pub start: Pose2,
    /// Goal pose.
    pub goal: Pose2,
    /// Goal tolerance.
    pub goal_tolerance: GoalTolerance,
}

/// Every planner setting as used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConfigRecord {
    /// The settings.
    #[serde(flatten)]
    pub planner: PlannerConfig,
    /// The lattice cell actually used, metres.
    pub lattice_cell_used_m: f64,
}

/// Quality of the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Distance travelled by the reference point, metres.
    pub length_m: f64,
    /// Duration of the trajectory, seconds (null until a velocity profile is attached).
    pub duration_s: Option<f64>,
    /// Gear changes.
    pub cusps: usize,
    /// Total in-place rotation, radians.
    pub rotation_rad: f64,
    /// Smallest footprint clearance over the path samples, metres.
    pub min_clearance_m: f64,
    /// Largest |curvature| while moving, 1/m.
    pub max_abs_kappa_per_m: f64,
    /// Distance from the last sample to the goal, metres.
    pub goal_position_error_m: f64,
    /// Heading error at the last sample, radians.
    pub goal_heading_error_rad: f64,
    /// Cost under the planner's cost model.
    pub cost: f64,
}

/// Counters and wall times of every stage.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Stats {
    /// Search counters and stage times.
    #[serde(flatten)]
    pub plan: PlanStats,
    /// Velocity profile, ms.
    pub profile_ms: f64,
    /// Independent check, ms.
    pub check_ms: f64,
    /// Everything, from loading inputs to writing the record, ms.
    pub total_ms: f64,
}

/// The plan record.
#[derive(Debug, Clone, Serialize)]
pub struct EvidenceRecord {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// The kinoplan version.
    pub version: &'static str,
    /// Outcome.
    pub status: PlanStatus,
    /// Why it failed (null on success).
    pub failure: Option<Failure>,
    /// Every input.
    pub inputs: Inputs,
    /// Every setting, and the seed.
    pub config: ConfigRecord,
    /// The unit of every field suffix.
    pub units: BTreeMap<&'static str, &'static str>,
    /// Path samples, at most half a map cell apart (empty on failure).
    pub path: Vec<PathSample>,
    /// The time-parameterised trajectory with the platform commands (null when no path, or
    /// when no velocity profile could be computed: see `failure`).
    pub trajectory: Option<Trajectory>,
    /// Path metrics (null on failure).
    pub metrics: Option<Metrics>,
    /// Counters and timings.
    pub stats: Stats,
    /// The independent feasibility report of this path (null until attached).
    pub check: Option<serde_json::Value>,
}

/// The unit of every field suffix used in records.
pub fn units() -> BTreeMap<&'static str, &'static str> {
    [
        ("_m", "metre"),
        ("_rad", "radian"),
        ("_s", "second"),
        ("_ms", "millisecond (wall clock; not deterministic)"),
        ("_mps", "metre per second"),
        ("_mps2", "metre per second squared"),
        ("_mps3", "metre per second cubed"),
        ("_radps", "radian per second"),
        ("_radps2", "radian per second squared"),
        ("_per_m", "1 / metre (curvature)"),
        ("_cells", "map cells"),
    ]
    .into_iter()
    .collect()
}

fn map_inputs(world: &World, map_path: Option<String>) -> MapInputs {
    let grid = world.grid();
    MapInputs {
        path: map_path,
        width_cells: grid.map(|g| g.width()),
        height_cells: grid.map(|g| g.height()),
        resolution_m: grid.map(|g| g.resolution_m()),
        origin: grid.map(|g| {
            let o = g.origin_m();
            [o[0], o[1], 0.0]
        }),
        bounds_m: world.bounds_m(),
        obstacles_m: world
            .polygons()
            .iter()
            .map(|p| p.vertices_m().to_vec())
            .collect(),
        allow_unknown: world.allow_unknown,
    }
}

/// What the record names as the request's inputs (file paths as given by the user).
#[derive(Debug, Clone, Default)]
pub struct Sources {
    /// The scenario file.
    pub scenario: Option<String>,
    /// The map file.
    pub map: Option<String>,
    /// The robot file.
    pub robot: Option<String>,
}

fn inputs(
    planner: &Planner,
    sources: &Sources,
    start: Pose2,
    goal: Pose2,
    tolerance: GoalTolerance,
) -> Inputs {
    let robot = planner.robot();
    Inputs {
        scenario: sources.scenario.clone(),
        map: map_inputs(planner.world(), sources.map.clone()),
        robot: RobotInputs {
            path: sources.robot.clone(),
            robot: robot.clone(),
            min_turn_radius_m: robot.min_turn_radius_m(),
            max_radius_m: robot.footprint.max_radius_m(),
            inscribed_radius_m: robot.footprint.inscribed_radius_m(),
        },
        start,
        goal,
        goal_tolerance: tolerance,
    }
}

fn config_record(planner: &Planner) -> ConfigRecord {
    ConfigRecord {
        planner: *planner.config(),
        lattice_cell_used_m: planner.lattice_cell_m(),
    }
}

/// The record of a plan and its velocity profile. A profile that failed makes the record a
/// `control_error`: the path exists but no speed along it respects every actuator limit.
pub fn record_plan(
    planner: &Planner,
    sources: &Sources,
    plan: &Plan,
    tolerance: GoalTolerance,
    trajectory: Result<Trajectory, ProfileError>,
) -> EvidenceRecord {
    let path = &plan.path;
    let last = path.samples.last().map_or(plan.start, |s| s.pose);
    let min_clearance_m = path
        .samples
        .iter()
        .map(|s| planner.checker().clearance_m(&s.pose))
        .fold(f64::INFINITY, f64::min);
    let metrics = Metrics {
        length_m: path.length_m(),
        duration_s: trajectory.as_ref().ok().map(|t| t.duration_s),
        cusps: path.cusps(),
        rotation_rad: path.rotation_rad(),
        min_clearance_m,
        max_abs_kappa_per_m: path.max_abs_kappa_per_m(),
        goal_position_error_m: last.distance_m(&plan.goal),
        goal_heading_error_rad: angle_diff(last.theta, plan.goal.theta).abs(),
        cost: plan.cost,
    };
    let (status, failure, trajectory) = match trajectory {
        Ok(t) => (PlanStatus::Planned, None, Some(t)),
        Err(e) => (
            PlanStatus::NoPath,
            Some(Failure {
                label: "control_error".to_string(),
                kind: "profile_failed".to_string(),
                message: format!("the path was found but its velocity profile failed: {e}"),
            }),
            None,
        ),
    };
    EvidenceRecord {
        schema: SCHEMA,
        version: env!("CARGO_PKG_VERSION"),
        status,
        failure,
        inputs: inputs(planner, sources, plan.start, plan.goal, tolerance),
        config: config_record(planner),
        units: units(),
        path: path.samples.clone(),
        trajectory,
        metrics: Some(metrics),
        stats: Stats {
            plan: plan.stats,
            ..Default::default()
        },
        check: None,
    }
}

/// The record of a failed request.
pub fn record_failure(
    planner: &Planner,
    sources: &Sources,
    start: Pose2,
    goal: Pose2,
    tolerance: GoalTolerance,
    error: &PlanError,
) -> EvidenceRecord {
    let status = if error.label() == "invalid_input" {
        PlanStatus::InvalidInput
    } else {
        PlanStatus::NoPath
    };
    EvidenceRecord {
        schema: SCHEMA,
        version: env!("CARGO_PKG_VERSION"),
        status,
        failure: Some(Failure {
            label: error.label().to_string(),
            kind: error.kind(),
            message: error.to_string(),
        }),
        inputs: inputs(planner, sources, start, goal, tolerance),
        config: config_record(planner),
        units: units(),
        path: Vec::new(),
        trajectory: None,
        metrics: None,
        stats: Stats {
            plan: error.stats().unwrap_or_default(),
            ..Default::default()
        },
        check: None,
    }
}

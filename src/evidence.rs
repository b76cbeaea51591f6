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

use crate::check::{CheckError, CheckOptions, PathRequest, PlanCheck, check_plan};
use crate::geom::{Pose2, angle_diff};
use crate::map::World;
use crate::path::PathSample;
use crate::planner::Budget;
use crate::planner::{Plan, PlanError, PlanStats, Planner, PlannerConfig};
use crate::profile::{ProfileError, ProfileOptions, Trajectory, profile_path};
use crate::robot::Robot;
use crate::scenario::GoalTolerance;

/// The schema name of this record's format.
pub const SCHEMA: &str = "kinoplan/evidence/v1";

/// The outcome of a planning request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
    /// Extra polygon obstacles (vertices in metres), as used: counter-clockwise, exact repeats
    /// of the previous vertex dropped.
    pub obstacles_m: Vec<Vec<[f64; 2]>>,
    /// How many repeated consecutive vertices (closing ones included) were dropped from the
    /// polygon obstacles as given, summed over all of them.
    pub polygon_vertices_dropped: usize,
    /// Whether unknown cells count as free.
    pub allow_unknown: bool,
}

/// The robot as used, with derived quantities.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ConfigRecord {
    /// The settings.
    #[serde(flatten)]
    pub planner: PlannerConfig,
    /// The lattice cell actually used, metres.
    pub lattice_cell_used_m: f64,
}

/// Quality of the path.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Default, schemars::JsonSchema)]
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
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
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
    /// The independent feasibility report of this very path and trajectory (null on failure
    /// before a path existed).
    pub check: Option<PlanCheck>,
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
        polygon_vertices_dropped: world
            .polygons()
            .iter()
            .map(|p| p.repeated_vertices_dropped())
            .sum(),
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

/// Plans, profiles the path, re-checks path and trajectory with the independent feasibility
/// checker, and writes it all into one record (with the time of every stage; `total_ms` is
/// left to the caller).
pub fn plan_and_record(
    planner: &Planner,
    sources: &Sources,
    start: Pose2,
    goal: Pose2,
    tolerance: GoalTolerance,
    budget: &Budget,
) -> EvidenceRecord {
    match planner.plan(start, goal, tolerance, budget) {
        Err(e) => record_failure(planner, sources, start, goal, tolerance, &e),
        Ok(plan) => {
            let t0 = std::time::Instant::now();
            let trajectory = profile_path(planner.robot(), &plan.path, &ProfileOptions::default());
            let profile_ms = t0.elapsed().as_secs_f64() * 1e3;
            let t1 = std::time::Instant::now();
            let request = PathRequest {
                start: plan.start,
                goal: plan.goal,
                tolerance,
            };
            let check = check_plan(
                planner.robot(),
                planner.checker(),
                &plan.path,
                trajectory.as_ref().ok(),
                Some(&request),
                &CheckOptions::default(),
            );
            let check_ms = t1.elapsed().as_secs_f64() * 1e3;
            let mut record = record_plan(planner, sources, &plan, tolerance, trajectory, check);
            record.stats.profile_ms = profile_ms;
            record.stats.check_ms = check_ms;
            record
        }
    }
}

/// The record of a plan, its velocity profile and its independent check. A check that
/// disagrees with the planner makes the record an `evaluation_error` (a bug, reported, never
/// hidden); a profile that failed makes it a `control_error`: the path exists but no speed
/// along it respects every actuator limit.
pub fn record_plan(
    planner: &Planner,
    sources: &Sources,
    plan: &Plan,
    tolerance: GoalTolerance,
    trajectory: Result<Trajectory, ProfileError>,
    check: Result<PlanCheck, CheckError>,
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
    let fail = |label: &str, kind: &str, message: String| {
        Some(Failure {
            label: label.to_string(),
            kind: kind.to_string(),
            message,
        })
    };
    let failure = match (&check, &trajectory) {
        (Err(e), _) => fail(
            "evaluation_error",
            "check_failed",
            format!("the independent check of the plan could not run: {e}"),
        ),
        (Ok(c), _) if !c.feasible => {
            let first = c
                .path
                .first()
                .or_else(|| c.trajectory.as_ref().and_then(|t| t.first()));
            fail(
                "evaluation_error",
                "self_check_failed",
                match first {
                    Some(v) => format!(
                        "the independent check rejects the planner's own plan: {} at sample {}: {}",
                        v.kind, v.index, v.message
                    ),
                    None => "the independent check rejects the planner's own plan".to_string(),
                },
            )
        }
        (_, Err(e)) => fail(
            "control_error",
            "profile_failed",
            format!("the path was found but its velocity profile failed: {e}"),
        ),
        _ => None,
    };
    let status = if failure.is_none() {
        PlanStatus::Planned
    } else {
        PlanStatus::NoPath
    };
    let trajectory = trajectory.ok();
    let check = check.ok();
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
        check,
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

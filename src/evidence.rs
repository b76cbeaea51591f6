//! The plan record (EvidenceRecord, DESIGN §6): one JSON object that lets a teammate point at
//! the line that proves what happened.
//!
//! Entry points: [`EvidenceRecord`], [`SCHEMA`], [`plan_and_record`] (the pipeline
//! [`Planner::solve`] written into a record), [`record_outcome`], [`record_plan`],
//! [`record_failure`], [`units`]. The record's `status` and `failure` are the [`Outcome`]'s
//! ([`PlanStatus`], DESIGN §6).
//!
//! Every field with a unit carries it as a suffix; [`units`] lists the unit of every suffix.
//! Apart from the fields ending in `_ms` (wall-clock timings), a record is a deterministic
//! function of its inputs.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::check::{CheckError, PlanCheck};
use crate::geom::Pose2;
use crate::map::World;
use crate::path::PathSample;
use crate::planner::{Outcome, Plan, PlanError, PlanStats, Planner, PlannerConfig, StageTimings};
use crate::problem::GoalTolerance;
use crate::problem::{Budget, PlanningProblem};
use crate::profile::{ProfileError, Trajectory};
use crate::robot::Robot;

pub use crate::planner::{Failure, Metrics, PlanStatus};

/// The schema name of this record's format.
pub const SCHEMA: &str = "kinoplan/evidence/v1";

/// The map as used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MapInputs {
    /// The map file, as given (relative to the directory `kinoplan plan` ran in, or
    /// absolute).
    pub path: Option<String>,
    /// The map file as an absolute path, resolved when `kinoplan plan` wrote the record (null
    /// in older records and in those of the library, which does not look at files:
    /// [`MapInputs::locate`] fills it).
    #[serde(default)]
    pub absolute_path: Option<String>,
    /// The map file relative to the directory of the record file, so that the record and its
    /// map can move together (null when the record went to stdout, and in older records).
    #[serde(default)]
    pub path_from_record: Option<String>,
    /// The digest of the grid as loaded ([`crate::map::OccupancyGrid::digest`]), written by
    /// `kinoplan plan`: `render` refuses to draw the plan over a map that has changed since
    /// (null for polygon-only worlds, in older records and in the library's, where
    /// [`MapInputs::locate`] fills it; a bench does not spend its time on it).
    #[serde(default)]
    pub digest: Option<String>,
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

impl MapInputs {
    /// Fills the fields that tie a record to its map file: `digest` from `grid`,
    /// `absolute_path` from `map_file` and `path_from_record` from `map_file` relative to
    /// `record_dir`, the directory the record is written to (when there is one). Both paths
    /// are absolute and canonical (the caller resolves them: the library touches no files).
    pub fn locate(
        &mut self,
        map_file: &std::path::Path,
        record_dir: Option<&std::path::Path>,
        grid: &crate::map::OccupancyGrid,
    ) {
        self.digest = Some(grid.digest());
        self.absolute_path = Some(map_file.display().to_string());
        self.path_from_record = record_dir
            .and_then(|d| relative_path(map_file, d))
            .map(|p| p.display().to_string());
    }
}

/// `path` relative to the directory `dir` (both absolute and canonical): `..` for each
/// component of `dir` past their common prefix, then the rest of `path`. `None` when they
/// share no root (another drive).
fn relative_path(path: &std::path::Path, dir: &std::path::Path) -> Option<std::path::PathBuf> {
    let (p, d): (Vec<_>, Vec<_>) = (path.components().collect(), dir.components().collect());
    let common = p.iter().zip(&d).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return None;
    }
    let mut out = std::path::PathBuf::new();
    for _ in common..d.len() {
        out.push("..");
    }
    for c in &p[common..] {
        out.push(c);
    }
    Some(out)
}

/// The robot as used, with derived quantities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
        absolute_path: None,
        path_from_record: None,
        digest: None,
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
/// checker ([`Planner::solve`]), and writes it all into one record (with the time of every
/// stage; `total_ms` is left to the caller).
pub fn plan_and_record(
    planner: &Planner,
    sources: &Sources,
    start: Pose2,
    goal: Pose2,
    tolerance: GoalTolerance,
    budget: &Budget,
) -> EvidenceRecord {
    let outcome = planner.solve(&PlanningProblem::new(start, goal, tolerance), budget);
    record_outcome(planner, sources, &outcome)
}

/// The record of an [`Outcome`]: status, failure, plan, trajectory, check, metrics and stage
/// times as the pipeline found them.
pub fn record_outcome(planner: &Planner, sources: &Sources, outcome: &Outcome) -> EvidenceRecord {
    let p = &outcome.problem;
    // A plan's start and goal are the normalised poses the search used.
    let (start, goal) = outcome
        .plan
        .as_ref()
        .map_or((p.start, p.goal), |plan| (plan.start, plan.goal));
    EvidenceRecord {
        schema: SCHEMA,
        version: env!("CARGO_PKG_VERSION"),
        status: outcome.status,
        failure: outcome.failure.clone(),
        inputs: inputs(planner, sources, start, goal, p.tolerance),
        config: config_record(planner),
        units: units(),
        path: outcome
            .plan
            .as_ref()
            .map_or_else(Vec::new, |plan| plan.path.samples.clone()),
        trajectory: outcome.trajectory().cloned(),
        metrics: outcome.metrics.clone(),
        stats: Stats {
            plan: outcome.stats(),
            profile_ms: outcome.timings.profile_ms,
            check_ms: outcome.timings.check_ms,
            total_ms: 0.0,
        },
        check: outcome.check().cloned(),
    }
}

/// The record of a plan, its velocity profile and its independent check, classified as
/// [`Planner::solve`] does ([`Planner::outcome_of_stages`]): a check that disagrees with the
/// planner makes the record an `evaluation_error` with status `self_check_failed` (a bug,
/// reported, never hidden); a profile that failed makes it a `control_error` with status
/// `no_path`: the path exists but no speed along it respects every actuator limit.
pub fn record_plan(
    planner: &Planner,
    sources: &Sources,
    plan: &Plan,
    tolerance: GoalTolerance,
    trajectory: Result<Trajectory, ProfileError>,
    check: Result<PlanCheck, CheckError>,
) -> EvidenceRecord {
    let problem = PlanningProblem::new(plan.start, plan.goal, tolerance);
    let outcome = planner.outcome_of_stages(
        &problem,
        plan.clone(),
        trajectory,
        check,
        StageTimings::default(),
    );
    record_outcome(planner, sources, &outcome)
}

/// The record of a failed request (status from the error's label, [`PlanStatus::of_label`]).
pub fn record_failure(
    planner: &Planner,
    sources: &Sources,
    start: Pose2,
    goal: Pose2,
    tolerance: GoalTolerance,
    error: &PlanError,
) -> EvidenceRecord {
    EvidenceRecord {
        schema: SCHEMA,
        version: env!("CARGO_PKG_VERSION"),
        status: PlanStatus::of_label(error.label()),
        failure: Some(Failure::of_plan_error(error)),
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

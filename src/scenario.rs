//! Scenario files (DESIGN §4): one planning problem — map, robot, start, goal, tolerance,
//! extra polygon obstacles and opaque planner overrides — and TPCAP parking cases read as
//! scenarios.
//!
//! Entry points: [`Scenario::load`] (TOML file), [`Scenario::from_toml_str`],
//! [`Scenario::from_tpcap`] (a `CaseN.csv` plus a robot file).
//!
//! ```toml
//! map = "office.yaml"             # ROS map YAML (.yaml/.yml) or MovingAI grid (.map)
//! map_resolution_m = 1.0          # required for .map grids, rejected for ROS maps
//! robot = "../robots/warehouse-amr.toml"
//! start = [2.0, 3.5, 0.0]         # [x_m, y_m, theta_rad]
//! goal = [14.0, 3.2, 3.1416]
//! goal_tolerance = { position_m = 0.05, heading_rad = 0.02 }   # optional, these defaults
//! allow_unknown = false           # optional: unknown cells are obstacles unless true
//! # bounds_m = [0, 0, 30, 20]     # instead of `map`: a polygon-only world
//! [[obstacles]]                   # optional polygons on top of the map
//! polygon_m = [[5, 1], [9, 1], [9, 2.8], [5, 2.8]]
//! [planner]                       # optional; kept as a TOML table for the planner
//! ```
//!
//! Paths are relative to the scenario file. Unknown keys are errors (except inside
//! `[planner]`, which the planner validates).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::geom::Pose2;
use crate::map::{
    MapError, MapLimits, PolygonObstacle, World, load_movingai_with, load_ros_map_with,
    load_tpcap_case,
};
use crate::robot::{Robot, RobotError, load_robot};

/// Re-exported from [`crate::problem`], their home (kept here for one release).
pub use crate::problem::{
    DEFAULT_GOAL_HEADING_TOLERANCE_RAD, DEFAULT_GOAL_POSITION_TOLERANCE_M, GoalTolerance,
};

/// Errors of scenario loading.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The scenario file cannot be read.
    #[error("cannot read scenario {file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// The TOML is malformed, has an unknown key or a wrongly typed value.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's message (names the key and line).
        message: String,
    },
    /// A value is out of range or inconsistent.
    #[error("{file}: `{field}` = {value}: {reason}")]
    Invalid {
        /// The file.
        file: String,
        /// The key.
        field: String,
        /// The value as given.
        value: String,
        /// Why.
        reason: String,
    },
    /// The map could not be loaded.
    #[error(transparent)]
    Map(#[from] MapError),
    /// The robot could not be loaded.
    #[error(transparent)]
    Robot(#[from] RobotError),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleFile {
    polygon_m: Vec<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: Option<String>,
    description: Option<String>,
    map: Option<String>,
    map_resolution_m: Option<f64>,
    bounds_m: Option<[f64; 4]>,
    robot: String,
    start: [f64; 3],
    goal: [f64; 3],
    goal_tolerance: Option<GoalTolerance>,
    allow_unknown: Option<bool>,
    #[serde(default)]
    obstacles: Vec<ObstacleFile>,
    #[serde(default)]
    planner: toml::Table,
}

/// One planning problem with its world loaded.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub source: PathBuf,
    /// Optional name (defaults to the file stem).
    pub name: String,
    /// Optional free-text description.
    pub description: Option<String>,
    /// The map file, resolved (None for polygon-only worlds).
    pub map_path: Option<PathBuf>,
    /// The resolution given for a grid without one (MovingAI), metres per cell.
    pub map_resolution_m: Option<f64>,
    /// The robot file, resolved.
    pub robot_path: PathBuf,
    /// The robot.
    pub robot: Robot,
    /// Start pose (heading normalised).
    pub start: Pose2,
    /// Goal pose (heading normalised).
    pub goal: Pose2,
    /// Goal tolerance.
    pub goal_tolerance: GoalTolerance,
    /// The polygon obstacles given in the scenario (also inside [`Scenario::world`]).
    pub obstacles: Vec<PolygonObstacle>,
    /// The `[planner]` table, unvalidated (empty when absent).
    pub planner: toml::Table,
    /// The world: map + polygons + bounds + unknown policy.
    pub world: World,
}

fn invalid(file: &str, field: &str, value: impl std::fmt::Display, reason: &str) -> ScenarioError {
    ScenarioError::Invalid {
        file: crate::text::one_line(file),
        field: field.to_string(),
        value: crate::text::one_line(&value.to_string()),
        reason: reason.to_string(),
    }
}

/// A map or robot file the scenario names could not be read: the error names the scenario
/// and its key too (other errors name the map or robot file, where the fix is).
fn unreadable_map(file: &str, value: &str, e: MapError) -> ScenarioError {
    match e {
        MapError::Io { .. } => invalid(file, "map", format!("{value:?}"), &e.to_string()),
        other => other.into(),
    }
}

fn unreadable_robot(file: &str, value: &str, e: RobotError) -> ScenarioError {
    match e {
        RobotError::Io { .. } => invalid(file, "robot", format!("{value:?}"), &e.to_string()),
        other => other.into(),
    }
}

fn pose(file: &str, field: &str, v: [f64; 3]) -> Result<Pose2, ScenarioError> {
    if !v.iter().all(|x| x.is_finite()) {
        return Err(invalid(
            file,
            field,
            format!("{v:?}"),
            "pose values must be finite",
        ));
    }
    Ok(Pose2::new(v[0], v[1], v[2]).normalized())
}

impl Scenario {
    /// Loads a scenario TOML file, its robot and its map.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        Self::load_with(path, &MapLimits::default())
    }

    /// [`Scenario::load`] with other map size limits.
    pub fn load_with(path: &Path, limits: &MapLimits) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let base = path.parent().unwrap_or_else(|| Path::new("."));
        Self::from_toml_str_with(&text, path, base, limits)
    }

    /// Parses scenario text; `source` names it in errors and `base_dir` resolves its paths.
    pub fn from_toml_str(
        text: &str,
        source: &Path,
        base_dir: &Path,
    ) -> Result<Scenario, ScenarioError> {
        Self::from_toml_str_with(text, source, base_dir, &MapLimits::default())
    }

    /// [`Scenario::from_toml_str`] with other map size limits.
    pub fn from_toml_str_with(
        text: &str,
        source: &Path,
        base_dir: &Path,
        limits: &MapLimits,
    ) -> Result<Scenario, ScenarioError> {
        let file = source.display().to_string();
        let raw: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            file: file.clone(),
            message: crate::robot::toml_error_sentence(text, &e),
        })?;
        let start = pose(&file, "start", raw.start)?;
        let goal = pose(&file, "goal", raw.goal)?;
        let goal_tolerance = raw.goal_tolerance.unwrap_or_default();
        for (k, v) in [
            ("goal_tolerance.position_m", goal_tolerance.position_m),
            ("goal_tolerance.heading_rad", goal_tolerance.heading_rad),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(&file, k, v, "must be a finite non-negative number"));
            }
        }
        let robot_path = base_dir.join(&raw.robot);
        let robot = load_robot(&robot_path).map_err(|e| unreadable_robot(&file, &raw.robot, e))?;
        let mut obstacles = Vec::with_capacity(raw.obstacles.len());
        for (i, o) in raw.obstacles.into_iter().enumerate() {
            obstacles.push(PolygonObstacle::new(
                o.polygon_m,
                &file,
                &format!("obstacles[{i}].polygon_m"),
            )?);
        }
        let (map_path, world) = match (&raw.map, raw.bounds_m) {
            (Some(_), Some(b)) => {
                return Err(invalid(
                    &file,
                    "bounds_m",
                    format!("{b:?}"),
                    "give either `map` or `bounds_m`, not both",
                ));
            }
            (None, None) => {
                return Err(invalid(
                    &file,
                    "map",
                    "(missing)",
                    "a scenario needs `map` (or `bounds_m` for a polygon-only world)",
                ));
            }
            (None, Some(b)) => {
                if raw.map_resolution_m.is_some() {
                    return Err(invalid(
                        &file,
                        "map_resolution_m",
                        raw.map_resolution_m.unwrap_or_default(),
                        "only meaningful with a MovingAI `map`",
                    ));
                }
                let world = World::from_polygons(b, Vec::new()).map_err(|_| {
                    invalid(
                        &file,
                        "bounds_m",
                        format!("{b:?}"),
                        "bounds must be finite with min < max",
                    )
                })?;
                (None, world)
            }
            (Some(m), None) => {
                let p = base_dir.join(m);
                let ext = p
                    .extension()
                    .and_then(|e| e.to_str())
                    .unwrap_or("")
                    .to_ascii_lowercase();
                let grid = match ext.as_str() {
                    "yaml" | "yml" => {
                        if let Some(r) = raw.map_resolution_m {
                            return Err(invalid(
                                &file,
                                "map_resolution_m",
                                r,
                                "a ROS map carries its own resolution; remove this key",
                            ));
                        }
                        load_ros_map_with(&p, limits)
                            .map_err(|e| unreadable_map(&file, m, e))?
                            .0
                    }
                    "map" => {
                        let r = raw.map_resolution_m.ok_or_else(|| {
                            invalid(
                                &file,
                                "map_resolution_m",
                                "(missing)",
                                "a MovingAI map needs its resolution in metres per cell",
                            )
                        })?;
                        if !(r.is_finite() && r > 0.0) {
                            return Err(invalid(
                                &file,
                                "map_resolution_m",
                                r,
                                "must be a finite positive number of metres per cell",
                            ));
                        }
                        load_movingai_with(&p, r, limits)
                            .map_err(|e| unreadable_map(&file, m, e))?
                    }
                    _ => {
                        return Err(invalid(
                            &file,
                            "map",
                            m,
                            "expected a ROS map YAML (.yaml/.yml) or a MovingAI grid (.map)",
                        ));
                    }
                };
                (Some(p), World::from_grid(grid))
            }
        };
        let mut world = world.with_allow_unknown(raw.allow_unknown.unwrap_or(false));
        for o in &obstacles {
            world = world.with_polygon(o.clone());
        }
        let name = raw.name.unwrap_or_else(|| {
            source
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        Ok(Scenario {
            source: source.to_path_buf(),
            name,
            description: raw.description,
            map_path,
            map_resolution_m: raw.map_resolution_m,
            robot_path,
            robot,
            start,
            goal,
            goal_tolerance,
            obstacles,
            planner: raw.planner,
            world,
        })
    }

    /// A TPCAP parking case as a scenario: polygon-only world (bounds: see
    /// [`crate::map::TpcapCase::bounds_m`]), default goal tolerance, empty planner table.
    pub fn from_tpcap(case_path: &Path, robot_path: &Path) -> Result<Scenario, ScenarioError> {
        let case = load_tpcap_case(case_path)?;
        let robot = load_robot(robot_path)?;
        let world = case.world()?;
        Ok(Scenario {
            source: case_path.to_path_buf(),
            name: case_path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            description: Some("TPCAP parking case".to_string()),
            map_path: None,
            map_resolution_m: None,
            robot_path: robot_path.to_path_buf(),
            robot,
            start: case.start,
            goal: case.goal,
            goal_tolerance: GoalTolerance::default(),
            obstacles: case.obstacles,
            planner: toml::Table::new(),
            world,
        })
    }
}

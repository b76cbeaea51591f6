//! Scenario files (DESIGN §4): one planning problem — map, robot, start, goal, tolerance,
//! extra polygon obstacles and opaque planner overrides — and TPCAP parking cases read as
//! scenarios.
//!
//! Entry points: [`load_scenario`] (TOML file), [`Scenario::from_toml_str`],
//! [`Scenario::with_overrides`] (a file's values replaced, as by the CLI's flags),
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
use crate::map::{MapError, MapLimits, PolygonObstacle, World, load_map_file, load_tpcap_case};
use crate::robot::{Robot, RobotError, load_robot};

use crate::problem::GoalTolerance;

/// Errors of scenario loading.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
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

/// Values that replace a scenario file's own (the CLI's flags given with a scenario). They
/// are applied to the file's table before it is read, so that an overridden robot or map is
/// never loaded and the file may leave out what they give.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScenarioOverrides {
    /// The map file; replaces `map` and drops `bounds_m` and `map_resolution_m`.
    pub map: Option<PathBuf>,
    /// `map_resolution_m` (applied after `map`).
    pub map_resolution_m: Option<f64>,
    /// The robot file; replaces `robot`.
    pub robot: Option<PathBuf>,
    /// Replaces `start`.
    pub start: Option<Pose2>,
    /// Replaces `goal`.
    pub goal: Option<Pose2>,
}

impl ScenarioOverrides {
    /// True when nothing is overridden.
    pub fn is_empty(&self) -> bool {
        *self == ScenarioOverrides::default()
    }

    fn apply(&self, table: &mut toml::Table) {
        let path = |p: &Path| toml::Value::String(p.display().to_string());
        let pose = |p: &Pose2| toml::Value::Array(vec![p.x.into(), p.y.into(), p.theta.into()]);
        if let Some(m) = &self.map {
            table.insert("map".into(), path(m));
            table.remove("bounds_m");
            table.remove("map_resolution_m");
        }
        if let Some(r) = self.map_resolution_m {
            table.insert("map_resolution_m".into(), r.into());
        }
        if let Some(r) = &self.robot {
            table.insert("robot".into(), path(r));
        }
        if let Some(p) = &self.start {
            table.insert("start".into(), pose(p));
        }
        if let Some(p) = &self.goal {
            table.insert("goal".into(), pose(p));
        }
    }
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

/// Loads a scenario TOML file, its robot and its map (the crate's loaders are all
/// `load_<what>(path)`, with `load_<what>_with` taking size limits).
pub fn load_scenario(path: &Path) -> Result<Scenario, ScenarioError> {
    load_scenario_with(path, &MapLimits::default())
}

/// [`load_scenario`] with other map size limits.
pub fn load_scenario_with(path: &Path, limits: &MapLimits) -> Result<Scenario, ScenarioError> {
    let file = path.display().to_string();
    let bytes =
        crate::text::read_input_file(path, crate::text::MAX_INPUT_FILE_BYTES).map_err(|e| {
            ScenarioError::Io {
                file: file.clone(),
                message: e.to_string(),
            }
        })?;
    let text = String::from_utf8(bytes).map_err(|e| ScenarioError::Io {
        file: file.clone(),
        message: format!(
            "not valid UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ),
    })?;
    let base = path.parent().unwrap_or_else(|| Path::new("."));
    Scenario::from_toml_str_with(&text, path, base, limits)
}

impl Scenario {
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
        Self::with_overrides(
            text,
            source,
            base_dir,
            limits,
            &ScenarioOverrides::default(),
        )
    }

    /// [`Scenario::from_toml_str_with`] with some of the text's values replaced by
    /// `overrides` (paths in them are taken as they are, not against `base_dir`). Empty text
    /// with overrides for `map`, `robot`, `start` and `goal` is a whole problem.
    pub fn with_overrides(
        text: &str,
        source: &Path,
        base_dir: &Path,
        limits: &MapLimits,
        overrides: &ScenarioOverrides,
    ) -> Result<Scenario, ScenarioError> {
        let file = source.display().to_string();
        let parse_error = |e: toml::de::Error| ScenarioError::Parse {
            file: file.clone(),
            message: crate::robot::toml_error_sentence(text, &e),
        };
        let raw: ScenarioFile = if overrides.is_empty() {
            toml::from_str(text).map_err(parse_error)?
        } else {
            let mut table: toml::Table = toml::from_str(text).map_err(parse_error)?;
            overrides.apply(&mut table);
            toml::Value::Table(table)
                .try_into()
                .map_err(|e: toml::de::Error| {
                    // The table has no places in the text: when the text itself fails the same
                    // way (a value the overrides left alone), its error names the line and key.
                    match toml::from_str::<ScenarioFile>(text) {
                        Err(located) if located.message() == e.message() => parse_error(located),
                        _ => parse_error(e),
                    }
                })?
        };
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
                let grid = load_map_file(&p, raw.map_resolution_m, limits).map_err(|e| {
                    let bad_resolution = |r, reason| invalid(&file, "map_resolution_m", r, reason);
                    match e {
                        MapError::UnknownFormat { .. } => invalid(
                            &file,
                            "map",
                            m,
                            "expected a ROS map YAML (.yaml/.yml) or a MovingAI grid (.map)",
                        ),
                        MapError::ResolutionGiven { resolution_m, .. } => bad_resolution(
                            resolution_m.to_string(),
                            "a ROS map carries its own resolution; remove this key",
                        ),
                        MapError::ResolutionMissing { .. } => bad_resolution(
                            "(missing)".to_string(),
                            "a MovingAI map needs its resolution in metres per cell (`map_resolution_m` in a scenario, --map-resolution-m on the command line)",
                        ),
                        MapError::BadResolution { resolution_m, .. } => bad_resolution(
                            resolution_m.to_string(),
                            "must be a finite positive number of metres per cell",
                        ),
                        other => unreadable_map(&file, m, other),
                    }
                })?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn robot_file(dir: &Path) -> PathBuf {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/turtlebot3-burger.toml");
        let p = dir.join("robot.toml");
        std::fs::copy(src, &p).expect("copy robot");
        p
    }

    #[test]
    fn overrides_replace_values_before_their_files_are_read() {
        let dir = tempfile::tempdir().expect("dir");
        let robot = robot_file(dir.path());
        // The file's robot and map do not exist: overridden, they are never loaded.
        let text = "robot = \"missing.toml\"\nmap = \"missing.yaml\"\nstart = [1, 1, 0]\n\
                    goal = [2, 1, 0]\n";
        let source = dir.path().join("scen.toml");
        let limits = MapLimits::default();
        assert!(
            Scenario::with_overrides(
                text,
                &source,
                dir.path(),
                &limits,
                &ScenarioOverrides::default()
            )
            .is_err()
        );
        let grid = dir.path().join("g.map");
        std::fs::write(
            &grid,
            "type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n",
        )
        .expect("write");
        let overrides = ScenarioOverrides {
            map: Some(grid.clone()),
            map_resolution_m: Some(1.0),
            robot: Some(robot.clone()),
            start: Some(Pose2::new(1.5, 1.5, 7.0)),
            goal: None,
        };
        let s = Scenario::with_overrides(text, &source, dir.path(), &limits, &overrides)
            .expect("overridden scenario");
        assert_eq!(s.map_path.as_deref(), Some(grid.as_path()));
        assert_eq!(s.robot_path, robot);
        assert_eq!(s.world.grid().map(|g| g.width()), Some(4));
        assert_eq!((s.start.x, s.start.y), (1.5, 1.5));
        assert!((s.start.theta - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
        assert_eq!((s.goal.x, s.goal.y), (2.0, 1.0));
        // Empty text with the four values is a whole problem; the resolution still belongs
        // to a MovingAI map only, and the error names the key.
        let all = ScenarioOverrides {
            goal: Some(Pose2::new(2.5, 2.5, 0.0)),
            ..overrides.clone()
        };
        let cmd = Path::new("<command line>");
        let s = Scenario::with_overrides("", cmd, Path::new("."), &limits, &all).expect("flags");
        assert_eq!(s.source, cmd);
        let bad = ScenarioOverrides {
            map_resolution_m: Some(f64::INFINITY),
            ..all
        };
        let e = Scenario::with_overrides("", cmd, Path::new("."), &limits, &bad).unwrap_err();
        assert!(e.to_string().contains("`map_resolution_m` = inf"), "{e}");
    }
}

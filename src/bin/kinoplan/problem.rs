//! The problem flags that plan, check, render and bench share (one clap block, flattened
//! into each), and their resolution into library values: a scenario file or TPCAP case, a
//! map file, poses, the planner settings.

use std::path::{Path, PathBuf};

use kinoplan::Pose2;
use kinoplan::evidence::Sources;
use kinoplan::map::{MAX_MAP_CELLS, MapError, MapFormat, MapLimits, OccupancyGrid, load_map_file};
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::scenario::{Scenario, load_scenario_with};

use crate::cli_err;
use crate::common::{CliError, check_search_cells, parse_max_cells, parse_pose};

/// `--map`, `--map-resolution-m`, `--max-map-cells`.
#[derive(clap::Args)]
pub struct MapArgs {
    /// Map: ROS map_server YAML or MovingAI .map (replaces a scenario's or a plan record's).
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Cell size of a MovingAI map, metres.
    #[arg(long, allow_hyphen_values = true)]
    pub map_resolution_m: Option<f64>,
    /// Largest map accepted, in cells (width x height; `2e8` works too): a bigger map, or a
    /// bigger search grid, is refused before it is allocated.
    #[arg(long, value_parser = parse_max_cells, default_value_t = MAX_MAP_CELLS, allow_hyphen_values = true)]
    pub max_map_cells: usize,
}

impl MapArgs {
    /// The map size limits of `--max-map-cells`.
    pub fn limits(&self) -> MapLimits {
        MapLimits::with_max_cells(self.max_map_cells)
    }

    /// `planner` held to `--max-map-cells`: refused when its search grid would be larger
    /// (`source` names the problem then), and its queries too.
    pub fn bounded(&self, planner: Planner, source: &Path) -> Result<Planner, CliError> {
        let planner = planner.with_max_table_cells(self.max_map_cells);
        check_search_cells(&planner, self.max_map_cells, source)?;
        Ok(planner)
    }
}

/// `--robot`, `--start`, `--goal` and the map flags: a problem given by flags, or the values
/// that override a scenario's.
#[derive(clap::Args)]
pub struct ProblemArgs {
    /// Robot file (overrides the scenario's).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    #[command(flatten)]
    pub map: MapArgs,
    /// Start pose `x_m,y_m,theta_rad` (overrides the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Goal pose `x_m,y_m,theta_rad` (overrides the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    pub goal: Option<String>,
}

impl ProblemArgs {
    /// `--start`, parsed (heading normalised).
    pub fn start(&self) -> Result<Option<Pose2>, CliError> {
        pose_flag("--start", self.start.as_deref())
    }

    /// `--goal`, parsed (heading normalised).
    pub fn goal(&self) -> Result<Option<Pose2>, CliError> {
        pose_flag("--goal", self.goal.as_deref())
    }

    /// The TPCAP case `case` (a scenario file named `CaseN.csv`) with `--robot`; `label` names
    /// it in errors. `--map` cannot be combined with it.
    pub fn tpcap(&self, case: &Path, label: &str) -> Result<Scenario, CliError> {
        if self.robot.is_none() {
            return Err(tpcap_needs_robot(label, "--robot"));
        }
        if self.map.map.is_some() {
            return Err(cli_err!(
                "--map: a TPCAP case carries its own obstacles; --map cannot be combined with {}",
                case.display()
            ));
        }
        load_scenario(case, self.robot.as_deref(), &self.map.limits(), label)
    }
}

fn pose_flag(flag: &str, text: Option<&str>) -> Result<Option<Pose2>, CliError> {
    text.map(|t| Ok(parse_pose(flag, t)?.normalized()))
        .transpose()
}

fn tpcap_needs_robot(label: &str, robot: &str) -> CliError {
    let example = if robot == "--robot" {
        " (for example maps/robots/tpcap-car.toml)"
    } else {
        ""
    };
    cli_err!("{label}: a TPCAP case needs {robot}{example}")
}

/// True when `path` names a TPCAP case (`.csv`) rather than a scenario TOML.
pub fn is_tpcap(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
}

/// A scenario file by its extension: a TPCAP case (`.csv`, with the robot file `robot`) or a
/// scenario TOML. `label` names the file in the error of a case without a robot.
pub fn load_scenario(
    path: &Path,
    robot: Option<&Path>,
    limits: &MapLimits,
    label: &str,
) -> Result<Scenario, CliError> {
    if is_tpcap(path) {
        let robot = robot.ok_or_else(|| tpcap_needs_robot(label, "a robot"))?;
        Ok(Scenario::from_tpcap(path, robot)?)
    } else {
        Ok(load_scenario_with(path, limits)?)
    }
}

/// The files a scenario's plan record names (`scenario`: the scenario file, when there is one).
pub fn sources(scenario: &Scenario, file: Option<&Path>) -> Sources {
    Sources {
        scenario: file.map(|p| p.display().to_string()),
        map: scenario.map_path.as_ref().map(|p| p.display().to_string()),
        robot: Some(scenario.robot_path.display().to_string()),
    }
}

/// Loads the grid map `path` by its extension (at `--map-resolution-m` for a MovingAI grid);
/// the errors name the flags.
pub fn load_map(
    path: &Path,
    resolution_m: Option<f64>,
    limits: &MapLimits,
) -> Result<OccupancyGrid, CliError> {
    load_map_file(path, resolution_m, limits).map_err(|e| flag_error(path, e))
}

/// [`load_map_file`], but a resolution given for a ROS map (which carries its own) is not
/// asked for: a plan record names the resolution of every map, and so may a bench panel.
pub fn load_grid(
    path: &Path,
    resolution_m: Option<f64>,
    limits: &MapLimits,
) -> Result<OccupancyGrid, MapError> {
    let resolution_m = resolution_m.filter(|_| MapFormat::of(path) != Some(MapFormat::Ros));
    load_map_file(path, resolution_m, limits)
}

/// A map error of `--map path` in the terms of the flags.
pub fn flag_error(path: &Path, e: MapError) -> CliError {
    match e {
        MapError::UnknownFormat { .. } => cli_err!(
            "--map {}: expected a ROS map YAML (.yaml/.yml) or a MovingAI grid (.map)",
            path.display()
        ),
        MapError::ResolutionGiven { resolution_m, .. } => cli_err!(
            "--map-resolution-m {resolution_m}: the ROS map {} carries its own resolution",
            path.display()
        ),
        MapError::ResolutionMissing { .. } => cli_err!(
            "--map {}: a MovingAI map needs --map-resolution-m (metres per cell)",
            path.display()
        ),
        MapError::BadResolution { resolution_m, .. } => {
            cli_err!("--map-resolution-m {resolution_m}: must be a positive number of metres")
        }
        other => other.into(),
    }
}

/// `--max-expansions`, `--time-budget-ms`: the search budget over the planner settings.
#[derive(clap::Args)]
pub struct BudgetArgs {
    /// Expansion budget of a search (overrides the planner settings).
    #[arg(long, allow_hyphen_values = true)]
    pub max_expansions: Option<usize>,
    /// Wall-time budget of a search, milliseconds (overrides the planner settings).
    #[arg(long, allow_hyphen_values = true)]
    pub time_budget_ms: Option<f64>,
    /// CPU-time budget of a search, milliseconds of the planning thread's CPU time (overrides
    /// the planner settings; not slowed down by a loaded machine).
    #[arg(long, allow_hyphen_values = true)]
    pub cpu_budget_ms: Option<f64>,
}

impl BudgetArgs {
    /// The planner settings of `table` (a scenario's `[planner]`; `source` names it in
    /// errors) with the budget flags over them, validated.
    pub fn config(&self, table: &toml::Table, source: &Path) -> Result<PlannerConfig, CliError> {
        let mut c = PlannerConfig::from_toml_table(table)
            .map_err(|e| cli_err!("{}: {e}", source.display()))?;
        if let Some(n) = self.max_expansions {
            c.max_expansions = n;
        }
        if let Some(t) = self.time_budget_ms {
            c.time_budget_ms = t;
        }
        if let Some(t) = self.cpu_budget_ms {
            c.cpu_budget_ms = Some(t);
        }
        c.validate()?;
        Ok(c)
    }
}

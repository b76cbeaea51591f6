//! The problem flags that plan, check, render and bench share (one clap block, flattened
//! into each), and their resolution into library values: a scenario file or TPCAP case, a
//! map file, poses, the planner settings.

use std::path::{Path, PathBuf};

use kinoplan::Pose2;
use kinoplan::evidence::{EvidenceRecord, MapInputs, Sources};
use kinoplan::map::{MAX_MAP_CELLS, MapError, MapFormat, MapLimits, OccupancyGrid, load_map_file};
use kinoplan::planner::{PlanError, Planner, PlannerConfig};
use kinoplan::problem::GoalTolerance;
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

/// Ties `record` to its map file (DESIGN §6 `inputs.map`): the map's absolute path, its path
/// relative to the directory of `out` (the record file; none for stdout) and the grid's
/// digest, so that `render` finds the map from anywhere and notices when it has changed.
pub fn locate_map(record: &mut EvidenceRecord, scenario: &Scenario, out: Option<&Path>) {
    let (Some(map), Some(grid)) = (&scenario.map_path, scenario.world.grid()) else {
        return;
    };
    let Ok(map) = std::fs::canonicalize(map) else {
        return;
    };
    let dir = out
        .map(|o| {
            o.parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."))
        })
        .and_then(|d| std::fs::canonicalize(d).ok());
    record.inputs.map.locate(&map, dir.as_deref(), grid);
}

/// The map file a plan record names, as `render` looks it up: the record's
/// `inputs.map.path_from_record` beside the record, its `absolute_path`, then `path` from
/// the working directory and beside the record (older records). `None` when the record names
/// no map file or none of them exists.
pub fn record_map_file(record_file: &Path, map: &MapInputs) -> Option<PathBuf> {
    let dir = record_file
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let given = map.path.as_ref().map(PathBuf::from);
    [
        map.path_from_record.as_ref().map(|p| dir.join(p)),
        map.absolute_path.as_ref().map(PathBuf::from),
        given.clone(),
        given.map(|p| dir.join(p)),
    ]
    .into_iter()
    .flatten()
    .find(|p| p.is_file())
}

/// An error when the record's map digest (when it has one) is not that of `grid`, the map
/// found at `file`: the map changed after the plan was made.
pub fn check_map_digest(
    record_file: &Path,
    map: &MapInputs,
    file: &Path,
    grid: &OccupancyGrid,
) -> Result<(), CliError> {
    match &map.digest {
        Some(d) if *d != grid.digest() => Err(cli_err!(
            "{}: the map {} has changed since the plan was made (digest {}, the record's {d}); give --map {} to draw the plan over it anyway",
            record_file.display(),
            file.display(),
            grid.digest(),
            file.display()
        )),
        _ => Ok(()),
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

/// `--max-expansions`, `--time-budget-ms` and the other planner settings a user tunes
/// ([`PlannerArgs`]), over a scenario's `[planner]` table.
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
    #[command(flatten)]
    pub tuning: PlannerArgs,
}

/// The `[planner]` keys a user tunes, the unknown-space policy and the goal tolerance, as
/// flags: each overrides the scenario's (or panel problem's) value of the same name. (`seed`
/// is not among them: the search uses no randomness, and `bench --seed` seeds its generator.)
#[derive(clap::Args)]
pub struct PlannerArgs {
    /// Treat unknown map cells as free (`allow_unknown`; `--allow-unknown=false` to refuse
    /// them again). Default: unknown cells are obstacles.
    #[arg(long, num_args = 0..=1, require_equals = true, default_missing_value = "true", value_name = "BOOL")]
    pub allow_unknown: Option<bool>,
    /// Goal position tolerance, metres (`goal_tolerance.position_m`, default 0.05).
    #[arg(long, allow_hyphen_values = true)]
    pub goal_tolerance_position_m: Option<f64>,
    /// Goal heading tolerance, radians (`goal_tolerance.heading_rad`, default 0.02).
    #[arg(long, allow_hyphen_values = true)]
    pub goal_tolerance_heading_rad: Option<f64>,
    /// Search lattice cell, metres (`lattice_cell_m`; default automatic).
    #[arg(long, allow_hyphen_values = true)]
    pub lattice_cell_m: Option<f64>,
    /// Heading bins of the car lattice, 4..720 (`heading_bins`, default 72).
    #[arg(long, allow_hyphen_values = true)]
    pub heading_bins: Option<u32>,
    /// Multiplier on reverse length, >= 1 (`reverse_penalty`, default 1.5).
    #[arg(long, allow_hyphen_values = true)]
    pub reverse_penalty: Option<f64>,
    /// Multiplier on arc length, >= 1 (`turn_penalty`, default 1.05).
    #[arg(long, allow_hyphen_values = true)]
    pub turn_penalty: Option<f64>,
    /// Cost of each gear change, metres (`gear_change_penalty_m`, default 2.0).
    #[arg(long, allow_hyphen_values = true)]
    pub gear_change_penalty_m: Option<f64>,
    /// Weight of the time cost of rotations in place, >= 0 (`rotation_penalty`, default 1.0).
    #[arg(long, allow_hyphen_values = true)]
    pub rotation_penalty: Option<f64>,
    /// Weight on the heuristic, >= 1 (`heuristic_weight`, default 1.1).
    #[arg(long, allow_hyphen_values = true)]
    pub heuristic_weight: Option<f64>,
    /// Most gear changes a path may have (`max_gear_changes`; default unlimited).
    #[arg(long, allow_hyphen_values = true)]
    pub max_gear_changes: Option<u32>,
    /// Try analytic shots to the exact goal, true or false (`analytic_expansion`, default true).
    #[arg(long, value_name = "BOOL")]
    pub analytic_expansion: Option<bool>,
    /// Take the first collision-free analytic shot, true or false (`accept_first_solution`,
    /// default true).
    #[arg(long, value_name = "BOOL")]
    pub accept_first_solution: Option<bool>,
    /// Spacing of the output path samples, metres (`sample_step_m`; default half a map cell,
    /// at most 0.05).
    #[arg(long, allow_hyphen_values = true)]
    pub sample_step_m: Option<f64>,
}

impl PlannerArgs {
    /// The settings of `c` with the given flags over them (not yet validated).
    pub fn apply(&self, c: &mut PlannerConfig) {
        if let Some(v) = self.lattice_cell_m {
            c.lattice_cell_m = Some(v);
        }
        if let Some(v) = self.heading_bins {
            c.heading_bins = v;
        }
        if let Some(v) = self.reverse_penalty {
            c.reverse_penalty = v;
        }
        if let Some(v) = self.turn_penalty {
            c.turn_penalty = v;
        }
        if let Some(v) = self.gear_change_penalty_m {
            c.gear_change_penalty_m = v;
        }
        if let Some(v) = self.rotation_penalty {
            c.rotation_penalty = v;
        }
        if let Some(v) = self.heuristic_weight {
            c.heuristic_weight = v;
        }
        if let Some(v) = self.max_gear_changes {
            c.max_gear_changes = Some(v);
        }
        if let Some(v) = self.analytic_expansion {
            c.analytic_expansion = v;
        }
        if let Some(v) = self.accept_first_solution {
            c.accept_first_solution = v;
        }
        if let Some(v) = self.sample_step_m {
            c.sample_step_m = Some(v);
        }
    }

    /// `tolerance` with the goal tolerance flags over it; an error names the flag.
    pub fn goal_tolerance(&self, tolerance: GoalTolerance) -> Result<GoalTolerance, CliError> {
        let mut t = tolerance;
        for (flag, given, field) in [
            (
                "--goal-tolerance-position-m",
                self.goal_tolerance_position_m,
                &mut t.position_m,
            ),
            (
                "--goal-tolerance-heading-rad",
                self.goal_tolerance_heading_rad,
                &mut t.heading_rad,
            ),
        ] {
            if let Some(v) = given {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(cli_err!("{flag} {v}: must be a finite number >= 0"));
                }
                *field = v;
            }
        }
        Ok(t)
    }

    /// `scenario` with `--allow-unknown` and the goal tolerance flags applied.
    pub fn apply_to_scenario(&self, scenario: &mut Scenario) -> Result<(), CliError> {
        scenario.goal_tolerance = self.goal_tolerance(scenario.goal_tolerance)?;
        if let Some(allow) = self.allow_unknown {
            scenario.world = scenario.world.clone().with_allow_unknown(allow);
        }
        Ok(())
    }
}

impl BudgetArgs {
    /// The planner settings of `table` (a scenario's `[planner]`; `source` names it in
    /// errors) with the flags over them, validated (an error names the flag).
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
        self.tuning.apply(&mut c);
        c.validate().map_err(|e| match e {
            PlanError::InvalidConfig {
                field,
                value,
                reason,
            } => cli_err!(
                "--{} {value} (planner setting `{field}`): {reason}",
                field.replace('_', "-")
            ),
            other => other.into(),
        })?;
        Ok(c)
    }
}

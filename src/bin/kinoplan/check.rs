//! `kinoplan check`: the feasibility report of a path for a robot in a map.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kinoplan::check::{CheckOptions, PathRequest, check_path, load_path_any};
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::{MapLimits, World, load_movingai_with, load_ros_map_with};
use kinoplan::robot::load_robot;
use kinoplan::scenario::{GoalTolerance, Scenario};

use crate::cli_err;
use crate::common::{CliError, Output, parse_pose};

/// Output format of the summary.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// The JSON report only.
    Json,
    /// The JSON report, and a human-readable summary on stderr.
    Text,
}

/// Arguments of `kinoplan check`.
#[derive(clap::Args)]
pub struct Args {
    /// Path file: a plan record, a JSON array of {x_m, y_m, theta_rad[, t_s]}, nav_msgs/Path-like
    /// JSON, or CSV `x_m,y_m,theta_rad[,t_s]`.
    #[arg(long)]
    path: PathBuf,
    /// Scenario file (TOML): robot, map, obstacles, start and goal; or a TPCAP case
    /// (`CaseN.csv`, needs --robot).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Robot file (overrides the scenario's).
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Map: ROS map_server YAML or MovingAI .map (overrides the scenario's).
    #[arg(long)]
    map: Option<PathBuf>,
    /// Cell size of a MovingAI map, metres.
    #[arg(long, allow_hyphen_values = true)]
    map_resolution_m: Option<f64>,
    /// Treat unknown cells as free space.
    #[arg(long)]
    allow_unknown: bool,
    /// Requested start `x_m,y_m,theta_rad` (overrides the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// Requested goal `x_m,y_m,theta_rad` (overrides the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    goal: Option<String>,
    /// Steps longer than this that no straight or arc explains are pose jumps, metres.
    #[arg(long, allow_hyphen_values = true)]
    max_step_m: Option<f64>,
    /// Lateral offset allowed on every step, metres (default 0.002).
    #[arg(long, allow_hyphen_values = true)]
    lateral_tolerance_m: Option<f64>,
    /// Heading noise of the path file, radians (default 1e-5).
    #[arg(long, allow_hyphen_values = true)]
    heading_noise_rad: Option<f64>,
    /// A timed path may start and end in motion (a snippet of a longer trajectory): its ends
    /// are not rest points of the acceleration checks.
    #[arg(long)]
    moving_ends: bool,
    /// `text` adds a human-readable summary on stderr.
    #[arg(long, value_enum, default_value = "json")]
    format: Format,
    /// Largest map accepted, in cells (width x height; `2e8` works too): a bigger map is
    /// refused before it is allocated.
    #[arg(long, value_parser = crate::common::parse_max_cells, default_value_t = kinoplan::map::MAX_MAP_CELLS, allow_hyphen_values = true)]
    max_map_cells: usize,
    /// Write the report here (atomically) instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn load_map(path: &Path, resolution_m: Option<f64>, limits: &MapLimits) -> Result<World, CliError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let grid = match ext.as_str() {
        "yaml" | "yml" => {
            if let Some(r) = resolution_m {
                return Err(cli_err!(
                    "--map-resolution-m {r}: the ROS map {} carries its own resolution",
                    path.display()
                ));
            }
            load_ros_map_with(path, limits)?.0
        }
        "map" => {
            let r = resolution_m.ok_or_else(|| {
                cli_err!(
                    "--map {}: a MovingAI map needs --map-resolution-m (metres per cell)",
                    path.display()
                )
            })?;
            if !(r.is_finite() && r > 0.0) {
                return Err(cli_err!(
                    "--map-resolution-m {r}: must be a positive number of metres"
                ));
            }
            load_movingai_with(path, r, limits)?
        }
        _ => {
            return Err(cli_err!(
                "--map {}: expected a ROS map YAML (.yaml/.yml) or a MovingAI grid (.map)",
                path.display()
            ));
        }
    };
    Ok(World::from_grid(grid))
}

/// Runs the subcommand: exit 0 feasible, 1 infeasible, 2 bad input.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let limits = MapLimits::with_max_cells(args.max_map_cells);
    let scenario = match &args.scenario {
        Some(p) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")) => {
            let robot = args.robot.as_ref().ok_or_else(|| {
                cli_err!(
                    "--scenario {}: a TPCAP case needs --robot (for example maps/robots/tpcap-car.toml)",
                    p.display()
                )
            })?;
            if args.map.is_some() {
                return Err(cli_err!(
                    "--map: a TPCAP case carries its own obstacles; --map cannot be combined with {}",
                    p.display()
                ));
            }
            Some(Scenario::from_tpcap(p, robot)?)
        }
        Some(p) => Some(Scenario::load_with(p, &limits)?),
        None => None,
    };
    let robot = match (&args.robot, &scenario) {
        (Some(r), _) => load_robot(r)?,
        (None, Some(s)) => s.robot.clone(),
        (None, None) => {
            return Err(cli_err!("--robot is required when no --scenario is given"));
        }
    };
    let world = match (&args.map, &scenario) {
        (Some(m), s) => {
            let mut w = load_map(m, args.map_resolution_m, &limits)?;
            if let Some(s) = s {
                w = w.with_allow_unknown(s.world.allow_unknown);
                for o in &s.obstacles {
                    w = w.with_polygon(o.clone());
                }
            }
            w
        }
        (None, Some(s)) => {
            if let Some(r) = args.map_resolution_m {
                return Err(cli_err!(
                    "--map-resolution-m {r}: only meaningful with --map (the scenario gives its own map)"
                ));
            }
            s.world.clone()
        }
        (None, None) => {
            return Err(cli_err!("--map is required when no --scenario is given"));
        }
    };
    let world = if args.allow_unknown {
        world.with_allow_unknown(true)
    } else {
        world
    };
    let start = match (&args.start, &scenario) {
        (Some(t), _) => Some(parse_pose("--start", t)?.normalized()),
        (None, Some(s)) => Some(s.start),
        (None, None) => None,
    };
    let goal = match (&args.goal, &scenario) {
        (Some(t), _) => Some(parse_pose("--goal", t)?.normalized()),
        (None, Some(s)) => Some(s.goal),
        (None, None) => None,
    };
    let tolerance = scenario
        .as_ref()
        .map_or_else(GoalTolerance::default, |s| s.goal_tolerance);
    let request = match (start, goal) {
        (Some(start), Some(goal)) => Some(PathRequest {
            start,
            goal,
            tolerance,
        }),
        (None, None) => None,
        _ => {
            return Err(cli_err!(
                "--start and --goal go together: give both or neither"
            ));
        }
    };
    let mut options = CheckOptions::default();
    if let Some(m) = args.max_step_m {
        options.max_step_m = m;
    }
    if let Some(m) = args.lateral_tolerance_m {
        options.lateral_tolerance_m = m;
    }
    if let Some(h) = args.heading_noise_rad {
        options.heading_noise_rad = h;
    }
    options.rest_at_ends = !args.moving_ends;
    options.validate()?;
    let poses = load_path_any(&args.path)?;
    let mut inputs: Vec<&Path> = vec![&args.path];
    for p in [&args.scenario, &args.robot, &args.map]
        .into_iter()
        .flatten()
    {
        inputs.push(p);
    }
    if let Some(s) = &scenario {
        inputs.push(&s.robot_path);
        if let Some(m) = &s.map_path {
            inputs.push(m);
        }
    }
    let output = Output::new(args.out.clone(), &inputs)?;
    let checker = CollisionChecker::new(&world, &robot.footprint, CollisionOptions::default())?;
    let report = check_path(&robot, &checker, &poses, request.as_ref(), &options)
        .map_err(|e| cli_err!("{}: {e}", args.path.display()))?;
    let mut text = serde_json::to_string_pretty(&report)?;
    text.push('\n');
    output.write(text.as_bytes())?;
    if args.format == Format::Text {
        eprint!("{}: {}", args.path.display(), report.summary());
    }
    Ok(if report.feasible {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

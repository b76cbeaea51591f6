//! `kinoplan check`: the feasibility report of a path for a robot in a map.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kinoplan::check::{CheckOptions, PathRequest, check_path, load_path_any};
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::World;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::load_robot;
use kinoplan::scenario::load_scenario_with;

use crate::cli_err;
use crate::common::{CliError, Output};
use crate::problem::{ProblemArgs, is_tpcap, load_map};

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
    #[command(flatten)]
    problem: ProblemArgs,
    /// Treat unknown cells as free space.
    #[arg(long)]
    allow_unknown: bool,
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
    /// Write the report here (atomically) instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs the subcommand: exit 0 feasible, 1 infeasible, 2 bad input.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let flags = &args.problem;
    let limits = flags.map.limits();
    let scenario = match &args.scenario {
        Some(p) if is_tpcap(p) => Some(flags.tpcap(p, &format!("--scenario {}", p.display()))?),
        Some(p) => Some(load_scenario_with(p, &limits)?),
        None => None,
    };
    let robot = match (&flags.robot, &scenario) {
        (Some(r), _) => load_robot(r)?,
        (None, Some(s)) => s.robot.clone(),
        (None, None) => {
            return Err(cli_err!("--robot is required when no --scenario is given"));
        }
    };
    let world = match (&flags.map.map, &scenario) {
        (Some(m), s) => {
            let mut w = World::from_grid(load_map(m, flags.map.map_resolution_m, &limits)?);
            if let Some(s) = s {
                w = w.with_allow_unknown(s.world.allow_unknown);
                for o in &s.obstacles {
                    w = w.with_polygon(o.clone());
                }
            }
            w
        }
        (None, Some(s)) => {
            if let Some(r) = flags.map.map_resolution_m {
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
    let start = flags.start()?.or(scenario.as_ref().map(|s| s.start));
    let goal = flags.goal()?.or(scenario.as_ref().map(|s| s.goal));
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
    for p in [&args.scenario, &flags.robot, &flags.map.map]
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

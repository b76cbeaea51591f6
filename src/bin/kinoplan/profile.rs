//! `kinoplan profile`: the time-parameterised trajectory of a path for a robot.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use kinoplan::path::{Path, load_path};
use kinoplan::profile::{Objective, ProfileError, ProfileOptions, Trajectory, profile_path};
use kinoplan::robot::load_robot;

use crate::cli_err;
use crate::common::{CliError, Output};

/// The output: the trajectory and the wall time of the library call (measured here, since
/// the core reads no clock).
#[derive(serde::Serialize)]
struct Record<'a> {
    #[serde(flatten)]
    trajectory: &'a Trajectory,
    profile_ms: f64,
}

/// The `--objective` values.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ObjectiveArg {
    /// Maximise the speed profile (LP, or QP with the jerk penalty).
    MaxSpeed,
    /// Minimise the exact duration (SOCP).
    MinTime,
}

/// Arguments of `kinoplan profile`.
#[derive(clap::Args)]
pub struct Args {
    /// Robot file (TOML, DESIGN §4).
    #[arg(long)]
    robot: PathBuf,
    /// Path file: a plan record (`path` array), a JSON array of poses, or CSV
    /// `x_m,y_m,theta_rad[,t_s]`. The motion between poses is reconstructed (arcs, rotations
    /// in place); time stamps in the file are ignored.
    #[arg(long)]
    path: PathBuf,
    /// Weight of the jerk penalty (0 = exactly time-optimal).
    #[arg(long, allow_hyphen_values = true)]
    jerk_weight: Option<f64>,
    /// Objective: `max-speed` (LP/QP surrogate, exactly time-optimal) or `min-time` (SOCP).
    #[arg(long, value_enum, default_value = "max-speed")]
    objective: ObjectiveArg,
    /// Longest interval between samples along a translation, metres.
    #[arg(long, allow_hyphen_values = true)]
    max_spacing_m: Option<f64>,
    /// Write to this file (atomically) instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    commands: crate::robot::CommandsArgs,
}

/// Runs the subcommand: exit 0 with the trajectory JSON, 1 when the robot cannot drive the
/// path (the reason on stderr), 2 on bad input.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let robot = load_robot(&args.robot)?;
    let timed = load_path(&args.path)?;
    let poses: Vec<_> = timed.iter().map(|p| p.pose).collect();
    // The path as the feasibility checker reads it (a forward-only robot keeps its gear).
    let reading = kinoplan::check::reading_for(&robot, &kinoplan::check::CheckOptions::default());
    let path = Path::from_poses_with(&poses, &reading)
        .map_err(|e| cli_err!("{}: {e}", args.path.display()))?;
    let defaults = ProfileOptions::default();
    let options = ProfileOptions {
        jerk_weight: args.jerk_weight.unwrap_or(defaults.jerk_weight),
        max_spacing_m: args.max_spacing_m.unwrap_or(defaults.max_spacing_m),
        objective: match args.objective {
            ObjectiveArg::MaxSpeed => Objective::MaxSpeed,
            ObjectiveArg::MinTime => Objective::MinTime,
        },
        ..defaults
    };
    let output = Output::new(args.out.clone(), &[&args.robot, &args.path])?;
    let commands_out = args.commands.output(&[&args.robot, &args.path])?;
    let started = Instant::now();
    let result = profile_path(&robot, &path, &options);
    let profile_ms = started.elapsed().as_secs_f64() * 1e3;
    let trajectory = match result {
        Ok(t) => t,
        Err(e @ ProfileError::InvalidOption { .. }) => return Err(cli_err!("{e}")),
        Err(ProfileError::InvalidPath(e)) => {
            return Err(cli_err!("{}: {e}", args.path.display()));
        }
        // Too long a path for the spacing: an input to fix (or --max-spacing-m), not a
        // limit of the robot.
        Err(e @ ProfileError::TooManySamples { .. }) => {
            return Err(cli_err!(
                "{}: {e} (raise --max-spacing-m)",
                args.path.display()
            ));
        }
        Err(e) => {
            eprintln!(
                "kinoplan: profile: {} cannot drive {}: {e}",
                robot.name,
                args.path.display()
            );
            return Ok(ExitCode::from(1));
        }
    };
    let mut s = serde_json::to_string_pretty(&Record {
        trajectory: &trajectory,
        profile_ms,
    })?;
    s.push('\n');
    if let Some(out) = &commands_out {
        let csv = args.commands.csv(&trajectory, &robot)?;
        crate::common::write_together(&[(out, csv.as_bytes()), (&output, s.as_bytes())])?;
    } else {
        output.write(s.as_bytes())?;
    }
    Ok(ExitCode::SUCCESS)
}

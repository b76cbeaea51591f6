//! `kinoplan rollout`: integrate a command sequence into poses.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use kinoplan::Pose2;
use kinoplan::robot::kinematics::{self, Integration, RolloutOptions};
use kinoplan::robot::load_robot;

use crate::cli_err;
use crate::common::{CliError, Output, parse_pose, read_text};

/// Most samples one rollout may write (guards memory against a long command file or a tiny
/// `--dt-s`): the library's own limit, checked here first to name the flag.
const MAX_SAMPLES: usize = kinoplan::robot::kinematics::MAX_ROLLOUT_SAMPLES;

/// Output format.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// `t_s,x_m,y_m,theta_rad,v_mps,omega_radps`, one row per sample.
    Csv,
    /// One JSON object with `samples` and `exceedances`.
    Json,
}

/// Integration method.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Method {
    /// Closed form (exact arcs and rotations).
    Exact,
    /// Forward Euler at --dt-s.
    Euler,
}

/// Arguments of `kinoplan rollout`.
#[derive(clap::Args)]
pub struct Args {
    /// Robot file (TOML, DESIGN §4).
    #[arg(long)]
    robot: PathBuf,
    /// Commands CSV: `t_s,wheel_left_radps,wheel_right_radps` or `t_s,v_mps,steer_rad`.
    #[arg(long)]
    commands: PathBuf,
    /// Start pose `x_m,y_m,theta_rad`.
    #[arg(long, default_value = "0,0,0", allow_hyphen_values = true)]
    start: String,
    /// Output step in seconds (and the Euler step).
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    dt_s: f64,
    /// Integration method.
    #[arg(long, value_enum, default_value = "exact")]
    method: Method,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    format: Format,
    /// Write to this file (atomically) instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs the subcommand. Exit code 1 when a command breaks a platform limit (the poses are
/// still written, and each exceedance is reported on stderr).
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let robot = load_robot(&args.robot)?;
    let text = read_text(&args.commands, "commands file")?;
    let commands = kinematics::parse_commands_csv(&text)
        .map_err(|e| cli_err!("{}: {e}", args.commands.display()))?;
    let start: Pose2 = parse_pose("--start", &args.start)?;
    if !(args.dt_s.is_finite() && args.dt_s > 0.0) {
        return Err(cli_err!(
            "--dt-s {}: must be a positive number of seconds",
            args.dt_s
        ));
    }
    // The samples are held in memory and written at once: bound their number up front.
    let samples: f64 = commands
        .windows(2)
        .map(|w| {
            // bad times are the library's to report, row by row
            let n = (w[1].t_s - w[0].t_s) / args.dt_s;
            if n.is_finite() && n > 0.0 {
                n.ceil()
            } else {
                1.0
            }
        })
        .sum::<f64>()
        + 1.0;
    if samples > MAX_SAMPLES as f64 {
        return Err(cli_err!(
            "{}: the rollout from t_s = {} s to {} s at --dt-s {} gives {} samples, more than {MAX_SAMPLES}; raise --dt-s",
            args.commands.display(),
            commands.first().map_or(0.0, |c| c.t_s),
            commands.last().map_or(0.0, |c| c.t_s),
            args.dt_s,
            kinoplan::text::human_count(samples)
        ));
    }
    let output = Output::new(args.out.clone(), &[&args.robot, &args.commands])?;
    let options = RolloutOptions {
        dt_s: args.dt_s,
        integration: match args.method {
            Method::Exact => Integration::Exact,
            Method::Euler => Integration::Euler,
        },
    };
    let result = kinematics::rollout(&robot, start, &commands, &options)
        .map_err(|e| cli_err!("{}: {e}", args.commands.display()))?;
    let bytes = match args.format {
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&result)?;
            s.push('\n');
            s.into_bytes()
        }
        Format::Csv => {
            let mut s = String::from("t_s,x_m,y_m,theta_rad,v_mps,omega_radps\n");
            // `{:?}`: the shortest text that reads back to the same f64, with an exponent
            // for tiny and huge values (`{}` writes 5.3e-13 as 0.00000000000053...).
            for p in &result.samples {
                let _ = writeln!(
                    s,
                    "{:?},{:?},{:?},{:?},{:?},{:?}",
                    p.t_s, p.pose.x, p.pose.y, p.pose.theta, p.v_mps, p.omega_radps
                );
            }
            s.into_bytes()
        }
    };
    output.write(&bytes)?;
    for e in &result.exceedances {
        eprintln!(
            "kinoplan: limit: {}: row {} (t_s = {} s): {}",
            args.commands.display(),
            e.row,
            e.t_s,
            e.message
        );
    }
    Ok(if result.exceedances.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

//! The `kinoplan` command-line tool: a thin client of the library.
//!
//! Each subcommand validates its raw arguments into library values, makes one library call
//! and writes the answer. Exit codes (DESIGN §5): 0 success, 1 a well-formed request with a
//! negative answer, 2 bad input or usage. Errors are one sentence on stderr.

mod bench;
mod check;
mod common;
mod plan;
mod problem;
mod profile;
mod render;
mod robot;
mod rollout;
mod steer;

use std::process::ExitCode;

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser, Subcommand};

use common::CliError;

/// kinoplan: feasibility-checking path planning for planar mobile robots.
#[derive(Parser)]
#[command(name = "kinoplan", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check whether a robot can drive a path in a map: the feasibility report.
    Check(check::Args),
    /// Plan a path for a scenario (or a problem given by flags) and write the plan record.
    Plan(plan::Args),
    /// SVG picture of a plan record, a map, or a path with its check report.
    Render(render::Args),
    /// Many problems in parallel: summary table, CSV/JSON metrics; or generate a panel.
    Bench(bench::Args),
    /// Integrate wheel-speed or speed/steering commands into poses (exact arcs or Euler).
    Rollout(rollout::Args),
    /// The shortest Dubins or Reeds-Shepp curve between two poses (or a JSON Lines batch).
    Steer(steer::Args),
    /// Time-parameterise a path for a robot: a near time-optimal velocity profile.
    Profile(profile::Args),
    /// Robot files: import one from ros2_control controller parameters and a URDF.
    Robot(robot::Args),
}

fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Check(args) => check::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Render(args) => render::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Rollout(args) => rollout::run(args),
        Command::Steer(args) => steer::run(args),
        Command::Profile(args) => profile::run(args),
        Command::Robot(args) => robot::run(args),
    }
}

/// A usage error as one line: clap's message without its usage block and tips, and where
/// to read the help.
fn usage_line(e: &clap::Error) -> String {
    let sub = std::env::args().nth(1).filter(|a| {
        Cli::command()
            .get_subcommands()
            .any(|c| c.get_name() == a.as_str())
    });
    let help = match &sub {
        Some(s) => format!("kinoplan {s} --help"),
        None => "kinoplan --help".to_string(),
    };
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        return format!("kinoplan: error: a subcommand is required (see `{help}`)");
    }
    let text = e.render().to_string();
    let mut parts = Vec::new();
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with("Usage:") || t.starts_with("For more information") {
            break;
        }
        if t.is_empty() || t.starts_with("tip:") {
            continue;
        }
        parts.push(t.trim_start_matches("error:").trim().to_string());
    }
    format!("kinoplan: error: {} (see `{help}`)", parts.join(" "))
}

fn main() -> ExitCode {
    common::note_closed_stdout();
    if let Err(e) = common::install_signal_cleanup() {
        eprintln!("kinoplan: error: {e}");
        return ExitCode::from(2);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: their text on stdout, exit 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("{}", usage_line(&e));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("kinoplan: error: {e}");
            ExitCode::from(2)
        }
    }
}

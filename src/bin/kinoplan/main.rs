//! The `kinoplan` command-line tool: a thin client of the library.
//!
//! Each subcommand validates its raw arguments into library values, makes one library call
//! and writes the answer. Exit codes (DESIGN §5): 0 success, 1 a well-formed request with a
//! negative answer, 2 bad input or usage. Errors are one sentence on stderr.

mod common;
mod profile;
mod rollout;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    /// Integrate wheel-speed or speed/steering commands into poses (exact arcs or Euler).
    Rollout(rollout::Args),
    /// Time-parameterise a path for a robot: a near time-optimal velocity profile.
    Profile(profile::Args),
}

fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Rollout(args) => rollout::run(args),
        Command::Profile(args) => profile::run(args),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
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

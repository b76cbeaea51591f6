//! `kinoplan steer`: the shortest Dubins or Reeds-Shepp curve between two poses.
//!
//! One query from flags, or many from `--batch FILE.jsonl` (one
//! `{"model","radius_m","from":[x,y,theta],"to":[x,y,theta]}` object a line; `-` reads
//! stdin). Each answer is one JSON line
//! `{"model","radius_m","length_m","word","segments":[{"steer","gear","length_m"}]}`, plus
//! `"samples"` with `--sample-step-m`. `segments` lists the segments that move the robot:
//! those shorter than [`EMPTY_SEGMENT_M`] are left out (a 1 m reverse straight is the
//! Reeds-Shepp word `LpSmLp` with two empty arcs: its answer has `"word":"LpSmLp"`, the
//! family the solver chose, and one segment). In batch mode a bad line is answered by
//! `{"error":"line N: ..."}` in its place and the exit code is 2 once every line is answered.

use std::fmt::Write as _;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kinoplan::Pose2;
use kinoplan::curves::{self, Curve, CurveModel, Gear, Segment};
use serde::{Deserialize, Serialize};

use crate::cli_err;
use crate::common::{CliError, Output, parse_pose, read_text};

/// Segments shorter than this (metres) are left out of an answer's `segments`.
pub const EMPTY_SEGMENT_M: f64 = 1e-9;

/// Most samples one answer may carry (guards memory against a tiny `--sample-step-m`).
const MAX_SAMPLES: f64 = 1_000_000.0;

/// Steering model.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ModelArg {
    /// Forward only (Dubins 1957).
    Dubins,
    /// Forwards and reverse (Reeds & Shepp 1990).
    ReedsShepp,
}

/// Arguments of `kinoplan steer`.
#[derive(clap::Args)]
pub struct Args {
    /// Steering model.
    #[arg(long, value_enum)]
    model: Option<ModelArg>,
    /// Minimum turning radius, metres.
    #[arg(long, allow_hyphen_values = true)]
    radius_m: Option<f64>,
    /// Start pose `x_m,y_m,theta_rad`.
    #[arg(long, allow_hyphen_values = true)]
    from: Option<String>,
    /// Goal pose `x_m,y_m,theta_rad`.
    #[arg(long, allow_hyphen_values = true)]
    to: Option<String>,
    /// JSON Lines file of queries (`-` for stdin); answers one line each, in order.
    #[arg(long, conflicts_with_all = ["model", "radius_m", "from", "to"])]
    batch: Option<PathBuf>,
    /// Include poses sampled at most this many metres apart (junctions and end included).
    #[arg(long, allow_hyphen_values = true)]
    sample_step_m: Option<f64>,
    /// Write to this file (atomically) instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// One line of a batch file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Query {
    model: String,
    radius_m: f64,
    from: [f64; 3],
    to: [f64; 3],
}

#[derive(Serialize)]
struct SampleOut {
    x_m: f64,
    y_m: f64,
    theta_rad: f64,
    s_m: f64,
    kappa_per_m: f64,
    gear: Gear,
}

#[derive(Serialize)]
struct Answer<'a> {
    model: &'static str,
    radius_m: f64,
    length_m: f64,
    word: &'a str,
    segments: Vec<&'a Segment>,
    #[serde(skip_serializing_if = "Option::is_none")]
    samples: Option<Vec<SampleOut>>,
}

/// Solves one query and renders its answer line (without the newline).
fn answer(
    model: CurveModel,
    radius_m: f64,
    from: &Pose2,
    to: &Pose2,
    step_m: Option<f64>,
) -> Result<String, String> {
    let curve: Curve = curves::steer(model, from, to, radius_m).map_err(|e| e.to_string())?;
    let length_m = curve.length_m();
    let samples = match step_m {
        None => None,
        Some(step) => {
            if length_m / step > MAX_SAMPLES {
                return Err(format!(
                    "sample_step_m {step} would give more than {MAX_SAMPLES} samples for a curve of length {} m",
                    kinoplan::text::human_count(length_m)
                ));
            }
            Some(
                curve
                    .sample(from, step)
                    .into_iter()
                    .map(|s| SampleOut {
                        x_m: s.pose.x,
                        y_m: s.pose.y,
                        theta_rad: s.pose.theta,
                        s_m: s.s_m,
                        kappa_per_m: s.kappa_per_m,
                        gear: s.gear,
                    })
                    .collect(),
            )
        }
    };
    let a = Answer {
        model: model.name(),
        radius_m,
        length_m,
        word: &curve.word,
        segments: curve
            .segments
            .iter()
            .filter(|s| s.length_m >= EMPTY_SEGMENT_M)
            .collect(),
        samples,
    };
    serde_json::to_string(&a).map_err(|e| format!("cannot render the answer: {e}"))
}

fn error_line(message: &str) -> String {
    serde_json::json!({ "error": message }).to_string()
}

/// Runs the subcommand. Exit 0 when every query is answered, 2 on bad input (in batch mode,
/// after every good line is answered).
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let step_m = match args.sample_step_m {
        Some(s) if !(s.is_finite() && s > 0.0) => {
            return Err(cli_err!(
                "--sample-step-m {s}: must be a positive number of metres"
            ));
        }
        other => other,
    };
    let mut inputs: Vec<&Path> = Vec::new();
    if let Some(b) = &args.batch
        && b.as_os_str() != "-"
    {
        inputs.push(b);
    }
    let output = Output::new(args.out.clone(), &inputs)?;
    if let Some(batch) = &args.batch {
        let text = if batch.as_os_str() == "-" {
            let mut s = String::new();
            std::io::stdin()
                .read_to_string(&mut s)
                .map_err(|e| cli_err!("cannot read the batch from stdin: {e}"))?;
            s
        } else {
            read_text(batch, "batch file")?
        };
        let mut out = String::new();
        let mut bad = 0usize;
        for (i, line) in text.lines().enumerate() {
            match batch_line(line, step_m) {
                Ok(s) => out.push_str(&s),
                Err(e) => {
                    bad += 1;
                    out.push_str(&error_line(&format!("line {}: {e}", i + 1)));
                }
            }
            out.push('\n');
        }
        output.write(out.as_bytes())?;
        if bad > 0 {
            eprintln!(
                "kinoplan: error: {}: {bad} of {} lines are bad queries (answered with an \"error\" object)",
                batch.display(),
                text.lines().count()
            );
            return Ok(ExitCode::from(2));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let model = match args.model {
        Some(ModelArg::Dubins) => CurveModel::Dubins,
        Some(ModelArg::ReedsShepp) => CurveModel::ReedsShepp,
        None => return Err(cli_err!("--model is required (or give --batch FILE.jsonl)")),
    };
    let radius_m = args
        .radius_m
        .ok_or_else(|| cli_err!("--radius-m is required (or give --batch FILE.jsonl)"))?;
    if !(radius_m.is_finite() && radius_m > 0.0) {
        return Err(cli_err!(
            "--radius-m {radius_m}: must be a positive number of metres"
        ));
    }
    let from = parse_pose(
        "--from",
        args.from
            .as_deref()
            .ok_or_else(|| cli_err!("--from is required (or give --batch FILE.jsonl)"))?,
    )?;
    let to = parse_pose(
        "--to",
        args.to
            .as_deref()
            .ok_or_else(|| cli_err!("--to is required (or give --batch FILE.jsonl)"))?,
    )?;
    let mut line = answer(model, radius_m, &from, &to, step_m).map_err(CliError)?;
    let _ = writeln!(line);
    output.write(line.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

fn batch_line(line: &str, step_m: Option<f64>) -> Result<String, String> {
    if line.trim().is_empty() {
        return Err("blank line (expected one query object)".to_string());
    }
    let q: Query = serde_json::from_str(line).map_err(|e| format!("bad query: {e}"))?;
    let model = CurveModel::from_name(&q.model)
        .ok_or_else(|| format!("model `{}` is not one of `dubins`, `reeds-shepp`", q.model))?;
    let from = Pose2::new(q.from[0], q.from[1], q.from[2]);
    let to = Pose2::new(q.to[0], q.to[1], q.to[2]);
    answer(model, q.radius_m, &from, &to, step_m)
}

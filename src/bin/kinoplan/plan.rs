//! `kinoplan plan`: plan a scenario (or a problem given by flags) and write the plan record.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use kinoplan::evidence::{self, EvidenceRecord, PlanStatus, Sources};
use kinoplan::planner::Planner;
use kinoplan::problem::Budget;
use kinoplan::scenario::{Scenario, ScenarioOverrides};

use crate::cli_err;
use crate::common::{CliError, Output, parse_pose, read_text};
use crate::problem::{BudgetArgs, ProblemArgs, is_tpcap, sources};

/// Arguments of `kinoplan plan`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML, DESIGN §4) or a TPCAP case (CaseN.csv, needs --robot).
    scenario: Option<PathBuf>,
    #[command(flatten)]
    problem: ProblemArgs,
    #[command(flatten)]
    budget: BudgetArgs,
    /// Write the record here (atomically) instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write an SVG picture of the plan here (atomically).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// What the picture's map panel shows: the box around the manoeuvre (path, start and goal
    /// with their footprints, plus 2 m), or the whole map.
    #[arg(long, value_enum, default_value_t = crate::render::Frame::Manoeuvre)]
    svg_frame: crate::render::Frame,
    #[command(flatten)]
    commands: crate::robot::CommandsArgs,
}

fn absolute(p: &Path) -> Result<PathBuf, CliError> {
    std::path::absolute(p).map_err(|e| cli_err!("cannot resolve path {}: {e}", p.display()))
}

/// Loads the problem: a scenario file with flag overrides, a TPCAP case, or flags alone.
fn load_problem(args: &Args) -> Result<(Scenario, Sources), CliError> {
    let flags = &args.problem;
    if let Some(case) = args.scenario.as_ref().filter(|p| is_tpcap(p)) {
        let mut s = flags.tpcap(case, &case.display().to_string())?;
        if let Some(p) = flags.start()? {
            s.start = p;
        }
        if let Some(p) = flags.goal()? {
            s.goal = p;
        }
        let sources = sources(&s, Some(case));
        return Ok((s, sources));
    }
    let (text, source, base) = match &args.scenario {
        Some(path) => {
            let base = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            (
                read_text(path, "scenario file")?,
                path.clone(),
                base.to_path_buf(),
            )
        }
        None => {
            for (flag, given) in [
                ("--map", flags.map.map.is_some()),
                ("--robot", flags.robot.is_some()),
                ("--start", flags.start.is_some()),
                ("--goal", flags.goal.is_some()),
            ] {
                if !given {
                    return Err(cli_err!(
                        "{flag} is required when no scenario file is given"
                    ));
                }
            }
            (
                String::new(),
                PathBuf::from("<command line>"),
                PathBuf::from("."),
            )
        }
    };
    let overrides = ScenarioOverrides {
        map: flags.map.map.as_deref().map(absolute).transpose()?,
        map_resolution_m: flags.map.map_resolution_m,
        robot: flags.robot.as_deref().map(absolute).transpose()?,
        start: flags
            .start
            .as_deref()
            .map(|t| parse_pose("--start", t))
            .transpose()?,
        goal: flags
            .goal
            .as_deref()
            .map(|t| parse_pose("--goal", t))
            .transpose()?,
    };
    let scenario =
        Scenario::with_overrides(&text, &source, &base, &flags.map.limits(), &overrides)?;
    let sources = sources(&scenario, args.scenario.as_deref());
    Ok((scenario, sources))
}

/// Runs the subcommand (one library call, [`evidence::plan_and_record`]): exit 0 planned, 1
/// rejected, no path or self check failed (with the reason in the record and on stderr), 2
/// bad input.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let (mut scenario, sources) = load_problem(&args)?;
    args.budget.tuning.apply_to_scenario(&mut scenario)?;
    let mut inputs: Vec<&Path> = vec![&scenario.robot_path];
    if let Some(s) = &args.scenario {
        inputs.push(s);
    }
    if let Some(m) = &scenario.map_path {
        inputs.push(m);
    }
    let output = Output::new(args.out.clone(), &inputs)?;
    let mut svg_inputs = inputs.clone();
    if let Some(o) = &args.out {
        svg_inputs.push(o);
    }
    let svg_output = args
        .svg
        .as_ref()
        .map(|p| Output::new(Some(p.clone()), &svg_inputs))
        .transpose()?;
    let commands_output = args.commands.output(&svg_inputs)?;
    let config = args.budget.config(&scenario.planner, &scenario.source)?;
    let planner = args.problem.map.bounded(
        Planner::new(scenario.robot.clone(), scenario.world.clone(), config)?,
        &scenario.source,
    )?;
    let tolerance = scenario.goal_tolerance;
    let mut record: EvidenceRecord = evidence::plan_and_record(
        &planner,
        &sources,
        scenario.start,
        scenario.goal,
        tolerance,
        &Budget::default(),
    );
    crate::problem::locate_map(&mut record, &scenario, args.out.as_deref());
    record.stats.total_ms = t0.elapsed().as_secs_f64() * 1e3;
    let mut text = serde_json::to_string_pretty(&record)?;
    text.push('\n');
    // Both outputs are made before either is written, so that a failure leaves neither.
    let svg = match &svg_output {
        Some(_) => {
            let value = serde_json::to_value(&record)?;
            let options = kinoplan::render::RenderOptions {
                crop_margin_m: args.svg_frame.crop_margin_m(None, "--svg-frame")?,
                ..kinoplan::render::RenderOptions::default()
            };
            Some(crate::render::svg_of_record(
                &value,
                scenario.world.grid(),
                &options,
            )?)
        }
        None => None,
    };
    // The commands exist only for a planned trajectory (a failed plan writes none).
    let commands = match (&commands_output, &record.trajectory) {
        (Some(_), Some(t)) => Some(args.commands.csv(t, &scenario.robot)?),
        _ => None,
    };
    // The record is the commit point: its picture and commands are renamed into place first,
    // the record last, so a new record always has its new picture and commands beside it
    // (README, "Outputs").
    let mut outputs: Vec<(&Output, &[u8])> = Vec::new();
    if let (Some(o), Some(svg)) = (&svg_output, &svg) {
        outputs.push((o, svg.as_bytes()));
    }
    if let (Some(o), Some(c)) = (&commands_output, &commands) {
        outputs.push((o, c.as_bytes()));
    }
    outputs.push((&output, text.as_bytes()));
    crate::common::write_together(&outputs)?;
    if let Some(f) = &record.failure {
        eprintln!(
            "kinoplan: {}: {}: {} ({}): {}",
            scenario.source.display(),
            record.status,
            f.label,
            f.kind,
            f.message
        );
    }
    Ok(match record.status {
        PlanStatus::Planned => ExitCode::SUCCESS,
        PlanStatus::Rejected | PlanStatus::NoPath | PlanStatus::SelfCheckFailed => {
            ExitCode::from(1)
        }
        PlanStatus::InvalidInput => ExitCode::from(2),
    })
}

//! `kinoplan plan`: plan a scenario (or a problem given by flags) and write the plan record.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use kinoplan::evidence::{self, EvidenceRecord, PlanStatus, Sources};
use kinoplan::map::MapLimits;
use kinoplan::planner::{Budget, Planner, PlannerConfig};
use kinoplan::scenario::Scenario;

use crate::cli_err;
use crate::common::{CliError, Output, check_search_cells, parse_pose, read_text};

/// Arguments of `kinoplan plan`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML, DESIGN §4) or a TPCAP case (CaseN.csv, needs --robot).
    scenario: Option<PathBuf>,
    /// Map: ROS map_server YAML or MovingAI .map (overrides the scenario's).
    #[arg(long)]
    map: Option<PathBuf>,
    /// Cell size of a MovingAI map, metres.
    #[arg(long, allow_hyphen_values = true)]
    map_resolution_m: Option<f64>,
    /// Robot file (overrides the scenario's).
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Start pose `x_m,y_m,theta_rad` (overrides the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// Goal pose `x_m,y_m,theta_rad` (overrides the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    goal: Option<String>,
    /// Expansion budget (overrides the planner settings).
    #[arg(long, allow_hyphen_values = true)]
    max_expansions: Option<usize>,
    /// Wall-time budget of the search, milliseconds (overrides the planner settings).
    #[arg(long, allow_hyphen_values = true)]
    time_budget_ms: Option<f64>,
    /// Largest map accepted, in cells (width x height; `2e8` works too): a bigger map, or a
    /// bigger search grid, is refused before it is allocated.
    #[arg(long, value_parser = crate::common::parse_max_cells, default_value_t = kinoplan::map::MAX_MAP_CELLS, allow_hyphen_values = true)]
    max_map_cells: usize,
    /// Write the record here (atomically) instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write an SVG picture of the plan here (atomically).
    #[arg(long)]
    svg: Option<PathBuf>,
}

fn absolute(p: &Path) -> Result<String, CliError> {
    std::path::absolute(p)
        .map(|a| a.display().to_string())
        .map_err(|e| cli_err!("cannot resolve path {}: {e}", p.display()))
}

fn pose_value(flag: &str, text: &str) -> Result<toml::Value, CliError> {
    let p = parse_pose(flag, text)?;
    Ok(toml::Value::Array(vec![
        p.x.into(),
        p.y.into(),
        p.theta.into(),
    ]))
}

/// Loads the problem: a scenario file with flag overrides, a TPCAP case, or flags alone.
fn load_problem(args: &Args) -> Result<(Scenario, Sources), CliError> {
    let limits = MapLimits::with_max_cells(args.max_map_cells);
    let is_csv = args
        .scenario
        .as_ref()
        .and_then(|p| p.extension())
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    if is_csv {
        let case = args
            .scenario
            .as_ref()
            .ok_or_else(|| cli_err!("no scenario"))?;
        let robot = args.robot.as_ref().ok_or_else(|| {
            cli_err!(
                "{}: a TPCAP case needs --robot (for example maps/robots/tpcap-car.toml)",
                case.display()
            )
        })?;
        if args.map.is_some() {
            return Err(cli_err!(
                "--map: a TPCAP case carries its own obstacles; --map cannot be combined with {}",
                case.display()
            ));
        }
        let mut s = Scenario::from_tpcap(case, robot)?;
        if let Some(t) = &args.start {
            s.start = parse_pose("--start", t)?.normalized();
        }
        if let Some(t) = &args.goal {
            s.goal = parse_pose("--goal", t)?.normalized();
        }
        let sources = Sources {
            scenario: Some(case.display().to_string()),
            map: None,
            robot: Some(robot.display().to_string()),
        };
        return Ok((s, sources));
    }
    let (mut table, source, base, original) = match &args.scenario {
        Some(path) => {
            let text = read_text(path, "scenario file")?;
            let base = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."))
                .to_path_buf();
            // Parsed as a table only to apply flag overrides; without any, the scenario's own
            // text is read so that error messages point at its lines.
            let table: toml::Table = match text.parse() {
                Ok(t) => t,
                // Not TOML: the scenario loader's own error names the line.
                Err(_) => {
                    return Err(Scenario::from_toml_str_with(&text, path, &base, &limits)
                        .err()
                        .map_or_else(
                            || cli_err!("{}: not a valid TOML table", path.display()),
                            CliError::from,
                        ));
                }
            };
            (table, path.clone(), base, Some(text))
        }
        None => {
            for (flag, given) in [
                ("--map", args.map.is_some()),
                ("--robot", args.robot.is_some()),
                ("--start", args.start.is_some()),
                ("--goal", args.goal.is_some()),
            ] {
                if !given {
                    return Err(cli_err!(
                        "{flag} is required when no scenario file is given"
                    ));
                }
            }
            (
                toml::Table::new(),
                PathBuf::from("<command line>"),
                PathBuf::from("."),
                None,
            )
        }
    };
    if let Some(m) = &args.map {
        table.insert("map".into(), absolute(m)?.into());
        table.remove("bounds_m");
        table.remove("map_resolution_m");
    }
    if let Some(r) = args.map_resolution_m {
        table.insert("map_resolution_m".into(), r.into());
    }
    if let Some(r) = &args.robot {
        table.insert("robot".into(), absolute(r)?.into());
    }
    if let Some(t) = &args.start {
        table.insert("start".into(), pose_value("--start", t)?);
    }
    if let Some(t) = &args.goal {
        table.insert("goal".into(), pose_value("--goal", t)?);
    }
    let overridden = args.map.is_some()
        || args.map_resolution_m.is_some()
        || args.robot.is_some()
        || args.start.is_some()
        || args.goal.is_some();
    let text = match original {
        Some(text) if !overridden => text,
        _ => toml::to_string(&table).map_err(|e| cli_err!("internal: {e}"))?,
    };
    let scenario = Scenario::from_toml_str_with(&text, &source, &base, &limits)?;
    let sources = Sources {
        scenario: args.scenario.as_ref().map(|p| p.display().to_string()),
        map: scenario.map_path.as_ref().map(|p| p.display().to_string()),
        robot: Some(scenario.robot_path.display().to_string()),
    };
    Ok((scenario, sources))
}

/// Runs the subcommand (one library call, [`evidence::plan_and_record`]): exit 0 planned, 1
/// rejected, no path or self check failed (with the reason in the record and on stderr), 2
/// bad input.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let (scenario, sources) = load_problem(&args)?;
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
    let mut config = PlannerConfig::from_toml_table(&scenario.planner)
        .map_err(|e| cli_err!("{}: {e}", scenario.source.display()))?;
    if let Some(n) = args.max_expansions {
        config.max_expansions = n;
    }
    if let Some(t) = args.time_budget_ms {
        config.time_budget_ms = t;
    }
    config.validate()?;
    let planner = Planner::new(scenario.robot.clone(), scenario.world.clone(), config)?
        .with_max_table_cells(args.max_map_cells);
    check_search_cells(&planner, args.max_map_cells, &scenario.source)?;
    let tolerance = scenario.goal_tolerance;
    let mut record: EvidenceRecord = evidence::plan_and_record(
        &planner,
        &sources,
        scenario.start,
        scenario.goal,
        tolerance,
        &Budget::default(),
    );
    record.stats.total_ms = t0.elapsed().as_secs_f64() * 1e3;
    let mut text = serde_json::to_string_pretty(&record)?;
    text.push('\n');
    // Both outputs are made before either is written, so that a failure leaves neither.
    let svg = match &svg_output {
        Some(_) => {
            let value = serde_json::to_value(&record)?;
            let options = kinoplan::render::RenderOptions::default();
            Some(crate::render::svg_of_record(
                &value,
                scenario.world.grid(),
                &options,
            )?)
        }
        None => None,
    };
    // The record and its picture land together or not at all.
    let mut outputs: Vec<(&Output, &[u8])> = vec![(&output, text.as_bytes())];
    if let (Some(o), Some(svg)) = (&svg_output, &svg) {
        outputs.push((o, svg.as_bytes()));
    }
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

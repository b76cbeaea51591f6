//! `kinoplan bench`: many planning problems in parallel (rayon), a progress bar on a
//! terminal, a summary table, and the per-problem metrics as CSV and JSON; `--generate`
//! writes a seeded random panel for a map instead.
//!
//! Problem order: with scenario files, the files sorted by their absolute path (so the order
//! they are given in does not matter); with `--panel`, the panel's line order. Problem `k`
//! belongs to shard `(k mod n) + 1` of `--shard i/n`; its index stays `k` in every output, so
//! the union of the shards' rows, sorted by index, is the whole panel's result. Results are
//! in index order whatever the thread count.
//!
//! Each problem runs as `kinoplan plan` does: search, velocity profile, the record's
//! metrics. Its "planning time" (`total_ms`) is the wall time of all three; `search_ms` is the
//! search alone. The table gives the median, 95th percentile and maximum (nearest rank) over
//! all problems for times and expansions, and over planned problems for length, cusps and
//! duration. The progress bar draws on stderr only when stderr is a terminal. Problems on the
//! same map and robot (panel `map` form) share one planner, so its heuristic cache is reused.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use kinoplan::Pose2;
use kinoplan::evidence::{self, Sources};
use kinoplan::map::World;
use kinoplan::panel::{
    GenerateOptions, GeneratorRecord, MAX_GENERATED_PAIRS, PANEL_SCHEMA, Panel, PanelHeader,
    PanelProblem, generate_pairs,
};
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::load_robot;
use kinoplan::scenario::Scenario;

mod summary;

use summary::{Summary, summarize, table, to_csv};

use crate::cli_err;
use crate::common::{CliError, Output, read_text};
use crate::problem::{BudgetArgs, MapArgs, flag_error, load_grid, load_scenario, sources};

/// The schema name of the JSON results.
pub const BENCH_SCHEMA: &str = "kinoplan/bench/v1";

/// Arguments of `kinoplan bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario files (TOML) to run.
    scenarios: Vec<PathBuf>,
    /// A panel file (JSON Lines, `kinoplan/panel/v1`), or a MovingAI scenario file (`.scen`,
    /// with --robot and --map-resolution-m; --map replaces its map), instead of scenario files.
    #[arg(long)]
    panel: Option<PathBuf>,
    /// Run only slice `i` of `n` (1-based): the problems whose index k has k mod n = i - 1.
    #[arg(long)]
    shard: Option<String>,
    /// Write per-problem metrics as CSV here (atomically).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write per-problem metrics and the summary as JSON here (atomically).
    #[arg(long)]
    json: Option<PathBuf>,
    #[command(flatten)]
    budget: BudgetArgs,
    /// Write a seeded random panel for --map and --robot instead of running problems.
    #[arg(long)]
    generate: bool,
    #[command(flatten)]
    map: MapArgs,
    /// Robot of the generated panel, of a MovingAI scenario and of TPCAP cases.
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Start/goal pairs to generate.
    #[arg(long, default_value_t = 20, allow_hyphen_values = true)]
    pairs: usize,
    /// Seed of the generator.
    #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
    seed: u64,
    /// Minimum start-goal distance of generated pairs, metres.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    min_distance_m: f64,
    /// Generated panel output (atomically; stdout when absent).
    #[arg(short = 'o', long)]
    out: Option<PathBuf>,
}

/// One problem ready to plan.
struct Job {
    index: usize,
    id: String,
    planner: Arc<Planner>,
    start: Pose2,
    goal: Pose2,
    tolerance: GoalTolerance,
    sources: Sources,
}

/// The metrics of one problem (one CSV row).
#[derive(Debug, Clone, Serialize)]
struct Row {
    index: usize,
    id: String,
    status: &'static str,
    label: Option<String>,
    kind: Option<String>,
    expansions: usize,
    generated: usize,
    motion_checks: usize,
    search_ms: f64,
    profile_ms: f64,
    total_ms: f64,
    length_m: Option<f64>,
    cusps: Option<usize>,
    rotation_rad: Option<f64>,
    duration_s: Option<f64>,
    min_clearance_m: Option<f64>,
    goal_position_error_m: Option<f64>,
}

fn parse_shard(text: &str) -> Result<(usize, usize), CliError> {
    let err = || {
        cli_err!("--shard `{text}`: expected i/n with whole numbers 1 <= i <= n (for example 2/4)")
    };
    let (i, n) = text.split_once('/').ok_or_else(err)?;
    let i: usize = i.trim().parse().map_err(|_| err())?;
    let n: usize = n.trim().parse().map_err(|_| err())?;
    if n == 0 || i == 0 || i > n {
        return Err(err());
    }
    Ok((i, n))
}

fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// The wall-time budget of a bench problem when neither `--time-budget-ms` nor the
/// scenario's `[planner]` sets one: an hour, so that the expansion budget (reproducible on any
/// machine and under any load) is what stops a search.
const BENCH_TIME_BUDGET_MS: f64 = 3_600_000.0;

/// The planner settings of a bench problem: as `plan` has them, except that the expansion
/// budget, not the wall clock, stops a search unless a time budget is asked for.
fn bench_config(
    budget: &BudgetArgs,
    table: &toml::Table,
    source: &Path,
) -> Result<PlannerConfig, CliError> {
    let mut c = budget.config(table, source)?;
    if budget.time_budget_ms.is_none() && !table.contains_key("time_budget_ms") {
        c.time_budget_ms = BENCH_TIME_BUDGET_MS;
    }
    Ok(c)
}

fn job_of_scenario(
    args: &Args,
    index: usize,
    id: String,
    mut s: Scenario,
) -> Result<Job, CliError> {
    args.budget.tuning.apply_to_scenario(&mut s)?;
    let config = bench_config(&args.budget, &s.planner, &s.source)?;
    let sources = sources(&s, Some(&s.source));
    let planner = Planner::new(s.robot, s.world, config)
        .map_err(|e| cli_err!("{}: {e}", s.source.display()))?;
    let planner = args.map.bounded(planner, &s.source)?;
    Ok(Job {
        index,
        id,
        planner: Arc::new(planner),
        start: s.start,
        goal: s.goal,
        tolerance: s.goal_tolerance,
        sources,
    })
}

type PlannerKey = (PathBuf, Option<u64>, PathBuf, bool);

/// Builds the jobs of the selected problems; planners over the same map and robot are shared.
fn panel_jobs(
    args: &Args,
    panel_path: &Path,
    panel: &Panel,
    selected: &[usize],
) -> Result<Vec<Job>, CliError> {
    let base = panel_path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut planners: HashMap<PlannerKey, Arc<Planner>> = HashMap::new();
    let mut jobs = Vec::with_capacity(selected.len());
    for &k in selected {
        let p: &PanelProblem = &panel.problems[k];
        let id = p.id.clone().unwrap_or_else(|| k.to_string());
        let label = format!("{} problem {k} ({id})", panel_path.display());
        let at = |e: CliError| cli_err!("{label}: {e}");
        let pose = |v: [f64; 3]| Pose2::new(v[0], v[1], v[2]).normalized();
        if let Some(s) = &p.scenario {
            let robot = p.robot.as_ref().map(|r| base.join(r));
            let file = base.join(s);
            let mut sc = load_scenario(
                &file,
                robot.as_deref(),
                &args.map.limits(),
                &file.display().to_string(),
            )
            .map_err(at)?;
            if let Some(v) = p.start {
                sc.start = pose(v);
            }
            if let Some(v) = p.goal {
                sc.goal = pose(v);
            }
            if let Some(t) = p.goal_tolerance {
                sc.goal_tolerance = t;
            }
            jobs.push(job_of_scenario(args, k, id, sc).map_err(at)?);
            continue;
        }
        let (Some(map), Some(robot), Some(start), Some(goal)) = (&p.map, &p.robot, p.start, p.goal)
        else {
            return Err(at(cli_err!(
                "needs `scenario`, or `map` + `robot` + `start` + `goal`"
            )));
        };
        let (map_path, robot_path) = (absolute(&base.join(map)), absolute(&base.join(robot)));
        let tuning = &args.budget.tuning;
        let tolerance = tuning
            .goal_tolerance(p.goal_tolerance.unwrap_or_default())
            .map_err(at)?;
        let allow = tuning.allow_unknown.or(p.allow_unknown).unwrap_or(false);
        let key = (
            map_path.clone(),
            p.map_resolution_m.map(f64::to_bits),
            robot_path.clone(),
            allow,
        );
        let planner = match planners.get(&key) {
            Some(pl) => pl.clone(),
            None => {
                let grid = load_grid(&map_path, p.map_resolution_m, &args.map.limits())
                    .map_err(|e| at(e.into()))?;
                let robot = load_robot(&robot_path).map_err(|e| at(e.into()))?;
                let config = bench_config(&args.budget, &toml::Table::new(), panel_path)?;
                let world = World::from_grid(grid).with_allow_unknown(allow);
                let pl = Planner::new(robot, world, config).map_err(|e| at(e.into()))?;
                let pl = Arc::new(args.map.bounded(pl, &map_path).map_err(at)?);
                planners.insert(key, pl.clone());
                pl
            }
        };
        jobs.push(Job {
            index: k,
            id,
            planner,
            start: pose(start),
            goal: pose(goal),
            tolerance,
            sources: Sources {
                scenario: Some(panel_path.display().to_string()),
                map: Some(map_path.display().to_string()),
                robot: Some(robot_path.display().to_string()),
            },
        });
    }
    Ok(jobs)
}

/// True when `path` names a MovingAI scenario file (`.scen`).
fn is_scen(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("scen"))
}

/// A MovingAI scenario file as a panel ([`Panel::from_movingai_scen`]): `--robot` and
/// `--map-resolution-m` are required; `--map` replaces the map file of every line.
fn scen_panel(args: &Args, path: &Path) -> Result<Panel, CliError> {
    let Some(robot) = &args.robot else {
        return Err(cli_err!(
            "--panel {}: a MovingAI scenario needs --robot (the robot to plan for)",
            path.display()
        ));
    };
    let Some(resolution_m) = args.map.map_resolution_m else {
        return Err(cli_err!(
            "--panel {}: a MovingAI scenario needs --map-resolution-m (metres per cell of its maps)",
            path.display()
        ));
    };
    if !(resolution_m.is_finite() && resolution_m > 0.0) {
        return Err(cli_err!(
            "--map-resolution-m {resolution_m}: must be a positive number of metres per cell"
        ));
    }
    let text = read_text(path, "MovingAI scenario file")?;
    let robot = absolute(robot).display().to_string();
    let mut panel =
        Panel::from_movingai_scen(&text, &path.display().to_string(), &robot, resolution_m)?;
    if let Some(m) = &args.map.map {
        let m = absolute(m).display().to_string();
        for p in &mut panel.problems {
            p.map = Some(m.clone());
        }
    }
    Ok(panel)
}

fn run_job(job: &Job) -> Row {
    let t0 = Instant::now();
    let record = evidence::plan_and_record(
        &job.planner,
        &job.sources,
        job.start,
        job.goal,
        job.tolerance,
        &Budget::default(),
    );
    let profile_ms = record.stats.profile_ms;
    let total_ms = t0.elapsed().as_secs_f64() * 1e3;
    let m = record.metrics.as_ref();
    Row {
        index: job.index,
        id: job.id.clone(),
        status: record.status.name(),
        label: record.failure.as_ref().map(|f| f.label.name().to_string()),
        kind: record.failure.as_ref().map(|f| f.kind.clone()),
        expansions: record.stats.plan.expansions,
        generated: record.stats.plan.generated,
        motion_checks: record.stats.plan.motion_checks,
        search_ms: record.stats.plan.search_ms,
        profile_ms,
        total_ms,
        length_m: m.map(|m| m.length_m),
        cusps: m.map(|m| m.cusps),
        rotation_rad: m.map(|m| m.rotation_rad),
        duration_s: m.and_then(|m| m.duration_s),
        min_clearance_m: m.map(|m| m.min_clearance_m),
        goal_position_error_m: m.map(|m| m.goal_position_error_m),
    }
}

fn generate(args: &Args) -> Result<ExitCode, CliError> {
    let (Some(map), Some(robot_path)) = (&args.map.map, &args.robot) else {
        return Err(cli_err!("--generate needs --map and --robot"));
    };
    if !args.scenarios.is_empty() || args.panel.is_some() {
        return Err(cli_err!(
            "--generate writes a panel; it takes no scenario files and no --panel"
        ));
    }
    if args.pairs > MAX_GENERATED_PAIRS {
        return Err(cli_err!(
            "--pairs {}: at most {MAX_GENERATED_PAIRS} pairs per generated panel",
            args.pairs
        ));
    }
    if let Some(r) = args.map.map_resolution_m
        && !(r.is_finite() && r > 0.0)
    {
        return Err(cli_err!(
            "--map-resolution-m {r}: must be a positive number of metres per cell"
        ));
    }
    let out = Output::new(args.out.clone(), &[map, robot_path])?;
    let grid = load_grid(map, args.map.map_resolution_m, &args.map.limits())
        .map_err(|e| flag_error(map, e))?;
    let robot = load_robot(robot_path)?;
    let planner = Planner::new(robot, World::from_grid(grid), PlannerConfig::default())?;
    let planner = args.map.bounded(planner, map)?;
    let options = GenerateOptions::new(args.pairs, args.seed, args.min_distance_m);
    let (pairs, attempts) = generate_pairs(&planner, &options)?;
    // paths in the panel are relative to the panel file when it is written to a file
    let rel = |p: &Path| -> String {
        let abs = absolute(p);
        let dir = args
            .out
            .as_ref()
            .map(|o| absolute(o))
            .and_then(|o| o.parent().map(Path::to_path_buf));
        match dir.and_then(|d| abs.strip_prefix(&d).ok().map(Path::to_path_buf)) {
            Some(r) => r.display().to_string(),
            None => abs.display().to_string(),
        }
    };
    let round = |v: f64| (v * 1e6).round() / 1e6;
    let (map_s, robot_s) = (rel(map), rel(robot_path));
    let panel = Panel {
        header: PanelHeader {
            schema: PANEL_SCHEMA.to_string(),
            description: Some(format!(
                "{} random start/goal pairs in free space, seed {}",
                args.pairs, args.seed
            )),
            generator: Some(GeneratorRecord {
                map: map.display().to_string(),
                robot: robot_path.display().to_string(),
                pairs: args.pairs,
                seed: args.seed,
                min_distance_m: args.min_distance_m,
                attempts,
            }),
        },
        problems: pairs
            .iter()
            .enumerate()
            .map(|(k, (s, g))| PanelProblem {
                id: Some(format!("pair{k:04}")),
                map: Some(map_s.clone()),
                map_resolution_m: args.map.map_resolution_m,
                robot: Some(robot_s.clone()),
                start: Some([round(s.x), round(s.y), round(s.theta)]),
                goal: Some([round(g.x), round(g.y), round(g.theta)]),
                ..Default::default()
            })
            .collect(),
    };
    out.write(panel.to_jsonl().as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// Runs the subcommand: exit 0 when every selected problem planned, 1 when one or more did
/// not (the table and files still list them), 2 on bad input.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    if args.generate {
        return generate(&args);
    }
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let (n_shards, this) = shard.map_or((1, 0), |(i, n)| (n, i - 1));
    let select =
        |total: usize| -> Vec<usize> { (0..total).filter(|k| k % n_shards == this).collect() };
    if let (Some(c), Some(j)) = (&args.csv, &args.json)
        && std::path::absolute(c).ok() == std::path::absolute(j).ok()
    {
        return Err(cli_err!(
            "--csv and --json both name {}; give two files",
            c.display()
        ));
    }
    let jobs = match (&args.panel, args.scenarios.is_empty()) {
        (Some(_), false) => {
            return Err(cli_err!("give scenario files or --panel, not both"));
        }
        (None, true) => {
            return Err(cli_err!(
                "nothing to run: give scenario files or --panel FILE (or --generate)"
            ));
        }
        (Some(p), true) => {
            let panel = if is_scen(p) {
                scen_panel(&args, p)?
            } else {
                let text = read_text(p, "panel file")?;
                Panel::parse(&text, &p.display().to_string())?
            };
            panel_jobs(&args, p, &panel, &select(panel.problems.len()))?
        }
        (None, false) => {
            let mut files: Vec<(String, &PathBuf)> = args
                .scenarios
                .iter()
                .map(|p| (absolute(p).display().to_string(), p))
                .collect();
            files.sort();
            files.dedup_by(|a, b| a.0 == b.0);
            let mut jobs = Vec::new();
            for k in select(files.len()) {
                let p = files[k].1;
                let id = p
                    .file_stem()
                    .map_or_else(|| k.to_string(), |s| s.to_string_lossy().into_owned());
                let label = p.display().to_string();
                let sc = load_scenario(p, args.robot.as_deref(), &args.map.limits(), &label)?;
                jobs.push(job_of_scenario(&args, k, id, sc)?);
            }
            jobs
        }
    };
    // Outputs may name none of the files read: scenarios, panel, and the maps and robots
    // the problems use (checked once the problems are loaded, before any is run).
    let used: Vec<PathBuf> = jobs
        .iter()
        .flat_map(|j| [&j.sources.scenario, &j.sources.map, &j.sources.robot])
        .flatten()
        .map(PathBuf::from)
        .collect();
    let mut inputs: Vec<&Path> = args.scenarios.iter().map(PathBuf::as_path).collect();
    if let Some(p) = &args.panel {
        inputs.push(p);
    }
    inputs.extend(used.iter().map(PathBuf::as_path));
    let csv_out = args
        .csv
        .as_ref()
        .map(|p| Output::new(Some(p.clone()), &inputs))
        .transpose()?;
    let json_out = args
        .json
        .as_ref()
        .map(|p| Output::new(Some(p.clone()), &inputs))
        .transpose()?;
    let bar = ProgressBar::with_draw_target(
        Some(jobs.len() as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} problems  {elapsed_precise} (eta {eta})")
    {
        bar.set_style(style);
    }
    let mut rows: Vec<Row> = jobs
        .par_iter()
        .map(|j| {
            let r = run_job(j);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    rows.sort_by_key(|r| r.index);
    let summary = summarize(&rows);
    crate::common::write_stdout(table(&summary, shard).as_bytes())?;
    let csv_text = csv_out.as_ref().map(|_| to_csv(&rows)).transpose()?;
    let mut json_text = None;
    if json_out.is_some() {
        #[derive(Serialize)]
        struct Out<'a> {
            schema: &'static str,
            version: &'static str,
            shard: Option<String>,
            summary: &'a Summary,
            results: &'a [Row],
        }
        let mut text = serde_json::to_string_pretty(&Out {
            schema: BENCH_SCHEMA,
            version: env!("CARGO_PKG_VERSION"),
            shard: shard.map(|(i, n)| format!("{i}/{n}")),
            summary: &summary,
            results: &rows,
        })?;
        text.push('\n');
        json_text = Some(text);
    }
    // Both result files land together or not at all.
    let mut outputs: Vec<(&Output, &[u8])> = Vec::new();
    if let (Some(o), Some(t)) = (&csv_out, &csv_text) {
        outputs.push((o, t.as_bytes()));
    }
    if let (Some(o), Some(t)) = (&json_out, &json_text) {
        outputs.push((o, t.as_bytes()));
    }
    crate::common::write_together(&outputs)?;
    Ok(if summary.planned == summary.problems {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

//! How closely [`Planner::plan`] honours `time_budget_ms`: shipped scenarios whose search runs
//! long (a no-path proof, forward-only searches with their reverse probe) planned with budgets
//! from 1 ms to 300 ms; the wall time of each `plan` call is measured around the call and the
//! overshoot past the budget reported (median and max over the repetitions).
//!
//! Run: `cargo bench --bench time_budget` (REPS to change the 10 repetitions). Every call that
//! ran out of time must say so (`budget_exhausted`); one that finished early must have finished
//! within its budget; a violation aborts the run.
#![allow(missing_docs)]

use std::path::Path;
use std::time::Instant;

use kinoplan::Pose2;
use kinoplan::map::World;
use kinoplan::planner::{PlanError, Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::load_robot;
use kinoplan::scenario::load_scenario;

const SCENARIOS: [&str; 3] = [
    "parking-lot-gap-too-short",
    "parking-lot-perpendicular-forward",
    "office-warehouse-aisle",
];
const BUDGETS_MS: [f64; 5] = [1.0, 5.0, 20.0, 100.0, 300.0];

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenarios");
    println!(
        "{:<36} {:>9} {:>6} {:>14} {:>14}  outcome",
        "scenario", "budget_ms", "calls", "overshoot_med", "overshoot_max"
    );
    let mut worst: f64 = 0.0;
    for name in SCENARIOS {
        let scenario = load_scenario(&root.join(format!("{name}.toml"))).expect("shipped");
        let base = PlannerConfig::from_toml_table(&scenario.planner).expect("shipped");
        for budget_ms in BUDGETS_MS {
            let config = PlannerConfig {
                time_budget_ms: budget_ms,
                max_expansions: usize::MAX,
                ..base
            };
            let planner = Planner::new(scenario.robot.clone(), scenario.world.clone(), config)
                .expect("shipped");
            let mut over = Vec::new();
            let mut outcome = String::new();
            for _ in 0..reps {
                let t = Instant::now();
                let r = planner.plan(
                    scenario.start,
                    scenario.goal,
                    scenario.goal_tolerance,
                    &Budget::default(),
                );
                let ms = t.elapsed().as_secs_f64() * 1e3;
                outcome = match &r {
                    Ok(_) => "found".into(),
                    Err(e) => e.kind(),
                };
                match r {
                    Err(PlanError::BudgetExhausted { .. }) => over.push(ms - budget_ms),
                    _ => assert!(
                        ms <= budget_ms,
                        "{name}: finished ({outcome}) after {ms:.3} ms, past its {budget_ms} ms budget"
                    ),
                }
            }
            if over.is_empty() {
                println!(
                    "{name:<36} {budget_ms:>9} {reps:>6} {:>14} {:>14}  {outcome}",
                    "-", "-"
                );
                continue;
            }
            let max = over.iter().copied().fold(f64::MIN, f64::max);
            worst = worst.max(max);
            println!(
                "{name:<36} {budget_ms:>9} {reps:>6} {:>12.3}ms {:>12.3}ms  {outcome}",
                median(&mut over),
                max
            );
        }
    }
    println!("worst overshoot past the budget: {worst:.3} ms");

    // The part that is not interruptible: the heuristic table. A 200 m x 200 m open world with
    // a 0.1 m table (4 million cells) and a 1 ms budget: the query fails before searching, late
    // by about the table build.
    let robot = load_robot(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/turtlebot3-burger.toml"),
    )
    .expect("shipped");
    let world = World::from_polygons([0.0, 0.0, 200.0, 200.0], vec![]).expect("bounds");
    let config = PlannerConfig {
        time_budget_ms: 1.0,
        lattice_cell_m: Some(0.1),
        ..PlannerConfig::default()
    };
    let planner = Planner::new(robot, world, config).expect("planner");
    let t = Instant::now();
    let r = planner.plan(
        Pose2::new(5.0, 5.0, 0.0),
        Pose2::new(195.0, 195.0, 0.0),
        GoalTolerance::default(),
        &Budget::default(),
    );
    let ms = t.elapsed().as_secs_f64() * 1e3;
    match r {
        Err(PlanError::BudgetExhausted { stats, .. }) => println!(
            "heuristic table of {} cells: built in {:.1} ms; the 1 ms query returned after {ms:.1} ms ({} expansions)",
            stats.heuristic_cells, stats.heuristic_ms, stats.expansions
        ),
        other => panic!("a 1 ms budget over a 4 million cell table must run out: {other:?}"),
    }
}

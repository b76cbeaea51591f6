//! The planner on real public maps (../shared/maps): a seeded panel of random start/goal pairs
//! per map and robot, plus the TPCAP parking cases, one core, sequential. Prints a summary
//! table (success rate, median / p95 / max planning time, expansions, length, cusps).
//!
//! Run: `cargo bench --bench planner_panel` (set KINOPLAN_SHARED_DIR if ../shared is not beside
//! the repository; PANEL_PAIRS to change the 100 pairs per map). Every returned path is
//! re-checked outside the timed call: each sample must be collision-free and the path must end
//! at the goal; a violation aborts the run.
#![allow(missing_docs)]

use std::path::{Path, PathBuf};
use std::time::Instant;

use kinoplan::Pose2;
use kinoplan::map::synthetic::office_floor;
use kinoplan::map::{Cell, World, load_movingai, load_ros_map};
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::load_robot;
use kinoplan::scenario::Scenario;

/// splitmix64: a tiny seeded generator for reproducible panels.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

struct Row {
    name: String,
    times_ms: Vec<f64>,
    expansions: Vec<f64>,
    lengths: Vec<f64>,
    cusps: Vec<f64>,
    attempts: usize,
    failures: Vec<String>,
}

fn pct(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn print_row(r: &mut Row) {
    let ok = r.times_ms.len();
    let mut fails: std::collections::BTreeMap<String, usize> = Default::default();
    for f in &r.failures {
        *fails.entry(f.clone()).or_default() += 1;
    }
    println!(
        "| {} | {} | {:.0} % | {:.1} | {:.1} | {:.1} | {:.0} | {:.1} | {:.0} | {:?} |",
        r.name,
        r.attempts,
        100.0 * ok as f64 / r.attempts.max(1) as f64,
        pct(&mut r.times_ms, 0.5),
        pct(&mut r.times_ms, 0.95),
        pct(&mut r.times_ms, 1.0),
        pct(&mut r.expansions, 0.5),
        pct(&mut r.lengths, 0.5),
        pct(&mut r.cusps, 0.5),
        fails
    );
}

fn run_query(planner: &Planner, start: Pose2, goal: Pose2, row: &mut Row) {
    row.attempts += 1;
    let t = Instant::now();
    let result = planner.plan(start, goal, GoalTolerance::default(), &Budget::default());
    let ms = t.elapsed().as_secs_f64() * 1e3;
    match result {
        Ok(plan) => {
            for s in &plan.path.samples {
                assert!(
                    planner.checker().is_pose_free(&s.pose),
                    "{}: a sample collides",
                    row.name
                );
            }
            let end = plan.path.samples.last().expect("samples").pose;
            assert!(
                end.distance_m(&goal) <= 0.05 + 1e-9,
                "{}: path misses the goal",
                row.name
            );
            row.times_ms.push(ms);
            row.expansions.push(plan.stats.expansions as f64);
            row.lengths.push(plan.path.length_m());
            row.cusps.push(plan.path.cusps() as f64);
        }
        Err(e) => row.failures.push(e.kind()),
    }
}

fn random_free_pose(planner: &Planner, rng: &mut Rng) -> Option<Pose2> {
    let b = planner.world().bounds_m();
    for _ in 0..10_000 {
        let p = Pose2::new(
            rng.uniform(b[0], b[2]),
            rng.uniform(b[1], b[3]),
            rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
        );
        if planner.pose_problem(&p).is_none() {
            return Some(p);
        }
    }
    None
}

fn panel(name: &str, world: World, robot: &str, pairs: usize, min_dist_m: f64, seed: u64) {
    let robot = load_robot(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("maps/robots")
            .join(robot),
    )
    .expect("robot loads");
    let config = PlannerConfig {
        time_budget_ms: 2_000.0,
        max_expansions: 200_000,
        ..Default::default()
    };
    let t = Instant::now();
    let planner = Planner::new(robot.clone(), world, config).expect("planner builds");
    let build_ms = t.elapsed().as_secs_f64() * 1e3;
    let mut rng = Rng(seed);
    let mut row = Row {
        name: format!("{name} / {} (build {build_ms:.0} ms)", robot.name),
        times_ms: vec![],
        expansions: vec![],
        lengths: vec![],
        cusps: vec![],
        attempts: 0,
        failures: vec![],
    };
    let mut made = 0;
    let mut tries = 0;
    while made < pairs && tries < pairs * 100 {
        tries += 1;
        let (Some(a), Some(b)) = (
            random_free_pose(&planner, &mut rng),
            random_free_pose(&planner, &mut rng),
        ) else {
            break;
        };
        if a.distance_m(&b) < min_dist_m {
            continue;
        }
        made += 1;
        run_query(&planner, a, b, &mut row);
    }
    print_row(&mut row);
}

/// A 100 m x 100 m office floor at 5 cm (2000 x 2000 cells): rooms 10 m square with 0.2 m
/// walls and a 1.6 m doorway in the middle of every wall (`synthetic::office_floor`).
fn office_2000() -> World {
    World::from_grid(office_floor(10).expect("grid"))
}

fn route_75m() {
    let robot =
        load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/warehouse-amr.toml"))
            .expect("robot loads");
    let t = Instant::now();
    let mut planner = Planner::new(robot.clone(), office_2000(), PlannerConfig::default())
        .expect("planner builds");
    let build_ms = t.elapsed().as_secs_f64() * 1e3;
    let (start, goal) = (Pose2::new(5.0, 5.0, 0.0), Pose2::new(55.0, 55.0, 1.0));
    let mut row = Row {
        name: "75 m office route, 2000 x 2000 cells (5 cm) / warehouse-amr".into(),
        times_ms: vec![],
        expansions: vec![],
        lengths: vec![],
        cusps: vec![],
        attempts: 0,
        failures: vec![],
    };
    // The first query builds the heuristic table; repeat to show the cached replan too.
    run_query(&planner, start, goal, &mut row);
    let first = row.times_ms.first().copied().unwrap_or(f64::NAN);
    for _ in 0..4 {
        run_query(&planner, start, goal, &mut row);
    }
    print_row(&mut row);
    println!("(first query {first:.1} ms including the 2D heuristic table; the rest reuse it)");
    route_updates(&mut planner, robot, start, goal, build_ms);
}

/// Local map updates on the route's office map: 2 m and 10 m square regions (median of 6
/// alternating close/reopen updates) against `Planner::new`, and the replan after closing the
/// route's first doorway. Checked outside the timings: the updated checker equals a rebuild,
/// the replan equals a fresh planner's plan and avoids the closed doorway.
fn route_updates(
    planner: &mut Planner,
    robot: kinoplan::Robot,
    start: Pose2,
    goal: Pose2,
    build_ms: f64,
) {
    use kinoplan::map::CellRegion;
    let original = planner.world().clone();
    let grid = original.grid().expect("grid").clone();
    let cells_of = |r: CellRegion| -> Vec<Cell> {
        (r.row0..r.row_end())
            .flat_map(|row| (r.col0..r.col_end()).map(move |col| (col, row)))
            .map(|(col, row)| grid.cell(col, row).expect("inside"))
            .collect()
    };
    let square = |x: f64, y: f64, side: f64| {
        let h = side / 2.0;
        CellRegion::covering_m(&grid, [x - h, y - h, x + h - 1e-6, y + h - 1e-6]).expect("cells")
    };
    for side in [2.0, 10.0] {
        let r = square(25.0, 35.0, side);
        let (open, closed) = (cells_of(r), vec![Cell::Occupied; r.cell_count()]);
        let mut times = Vec::new();
        for k in 0..6 {
            let cells = if k % 2 == 0 { &closed } else { &open };
            let t = Instant::now();
            planner.update_cells(r, cells).expect("update");
            times.push(t.elapsed().as_secs_f64() * 1e3);
            if k == 0 {
                let fresh = Planner::new(robot.clone(), planner.world().clone(), *planner.config())
                    .expect("fresh");
                assert!(planner.checker().has_same_state_as(fresh.checker()));
            }
        }
        assert_eq!(planner.world(), &original);
        println!(
            "update {side} m x {side} m ({} cells): median {:.2} ms vs Planner::new {build_ms:.1} ms",
            r.cell_count(),
            pct(&mut times, 0.5)
        );
    }
    let tol = GoalTolerance::default();
    let first = planner
        .plan(start, goal, tol, &Budget::default())
        .expect("plan");
    let door = first
        .path
        .samples
        .iter()
        .find(|s| {
            let on = |v: f64| ((v / 10.0).round() * 10.0 - v).abs() < 0.15;
            on(s.pose.x) || on(s.pose.y)
        })
        .expect("the route crosses a wall")
        .pose;
    let (dx, dy) = ((door.x / 5.0).round() * 5.0, (door.y / 5.0).round() * 5.0);
    let r = square(dx, dy, 2.0);
    let t = Instant::now();
    planner.fill_cells(r, Cell::Occupied).expect("update");
    let update_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let replan = planner
        .plan(start, goal, tol, &Budget::default())
        .expect("replan");
    let replan_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let cached = planner
        .plan(start, goal, tol, &Budget::default())
        .expect("replan");
    let cached_ms = t.elapsed().as_secs_f64() * 1e3;
    assert_eq!(cached.motions, replan.motions);
    assert!(
        first
            .motions
            .iter()
            .any(|(p, m)| !planner.checker().check_motion(p, m).is_free())
    );
    let fresh = Planner::new(robot, planner.world().clone(), *planner.config()).expect("fresh");
    let expected = fresh
        .plan(start, goal, tol, &Budget::default())
        .expect("plan");
    assert_eq!(replan.motions, expected.motions);
    println!(
        "closing the doorway at ({dx}, {dy}): update {update_ms:.2} ms; replan {replan_ms:.1} ms \
         ({} expansions, {:.1} m, heuristic rebuilt), then {cached_ms:.1} ms cached",
        replan.stats.expansions,
        replan.path.length_m()
    );
    planner.update_cells(r, &cells_of(r)).expect("restore");
}

fn main() {
    let shared: PathBuf = std::env::var_os("KINOPLAN_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    if std::env::args().any(|a| a == "--list" || a == "--test") {
        return; // cargo test --benches / listing: nothing to do
    }
    if std::env::args().any(|a| a == "route") {
        route_75m();
        return;
    }
    let maps = shared.join("maps");
    if !maps.is_dir() {
        println!(
            "planner_panel: no shared maps at {} (set KINOPLAN_SHARED_DIR); nothing to run",
            maps.display()
        );
        return;
    }
    let pairs: usize = std::env::var("PANEL_PAIRS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100);
    println!(
        "| problem set | n | success | median ms | p95 ms | max ms | median expansions | median length m | median cusps | failures |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");

    // TPCAP parking cases, the benchmark car.
    let mut row = Row {
        name: "TPCAP cases 1-12, 16 / tpcap-car".into(),
        times_ms: vec![],
        expansions: vec![],
        lengths: vec![],
        cusps: vec![],
        attempts: 0,
        failures: vec![],
    };
    let car = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/tpcap-car.toml");
    for c in [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 16] {
        let s = Scenario::from_tpcap(&maps.join(format!("tpcap/Case{c}.csv")), &car)
            .expect("case loads");
        let config = PlannerConfig {
            time_budget_ms: 2_000.0,
            ..Default::default()
        };
        let planner =
            Planner::new(s.robot.clone(), s.world.clone(), config).expect("planner builds");
        run_query(&planner, s.start, s.goal, &mut row);
    }
    print_row(&mut row);

    let ros = |p: &str| World::from_grid(load_ros_map(&maps.join(p)).expect("map loads").0);
    panel(
        "nav2/depot",
        ros("nav2/depot.yaml"),
        "warehouse-amr.toml",
        pairs,
        5.0,
        1,
    );
    panel(
        "nav2/warehouse",
        ros("nav2/warehouse.yaml"),
        "warehouse-amr.toml",
        pairs,
        5.0,
        2,
    );
    panel(
        "nav2/tb3_sandbox",
        ros("nav2/tb3_sandbox.yaml"),
        "turtlebot3-burger.toml",
        pairs,
        1.0,
        3,
    );
    panel(
        "willow/willow-full (0.1 m)",
        ros("willow/willow-full.yaml"),
        "turtlebot3-burger.toml",
        pairs,
        10.0,
        4,
    );
    panel(
        "nav2/depot",
        ros("nav2/depot.yaml"),
        "compact-car.toml",
        pairs,
        5.0,
        5,
    );
    route_75m();
    let berlin = World::from_grid(
        load_movingai(&maps.join("movingai/Berlin_1_256.map"), 1.0).expect("map loads"),
    );
    panel(
        "movingai/Berlin_1_256 (1 m)",
        berlin,
        "compact-car.toml",
        pairs,
        20.0,
        6,
    );
}

#![allow(missing_docs)] // criterion_group! generates undocumented items
//! Local map updates on the 100 m x 100 m office floor of the planner panel's route bench
//! (2000 x 2000 cells at 5 cm, warehouse AMR): a 2 m x 2 m and a 10 m x 10 m region update
//! (`Planner::fill_cells`, alternately closing and reopening the region) against a full
//! `Planner::new`, and the 75 m route's replan after an update that closes a doorway on its
//! path against the first plan on a fresh planner.
//!
//! Measured (2-vCPU VM shared with other jobs, criterion medians): `Planner::new` 304 ms;
//! 2 m x 2 m update 14.3 ms; 10 m x 10 m update 41 ms; first plan on a fresh planner 33 ms;
//! replan after closing the route's first doorway 37 ms (its heuristic table is rebuilt);
//! cached replan on an unchanged map 6.2 ms.
//!
//! Run: `cargo bench --bench map_update`. Before timing, every update is checked against a
//! rebuild (`has_same_state_as`) and the replan against a fresh planner's plan; the timed
//! closures assert nothing.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use kinoplan::Pose2;
use kinoplan::map::synthetic::office_floor;
use kinoplan::map::{Cell, CellRegion, World};
use kinoplan::planner::{Plan, Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::{Robot, load_robot};

/// The planner panel's office floor (2000 x 2000 cells, see `synthetic::office_floor`).
fn office_2000() -> World {
    World::from_grid(office_floor(10).expect("grid"))
}

fn robot() -> Robot {
    load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/warehouse-amr.toml"))
        .expect("robot loads")
}

const START: Pose2 = Pose2 {
    x: 5.0,
    y: 5.0,
    theta: 0.0,
};
const GOAL: Pose2 = Pose2 {
    x: 55.0,
    y: 55.0,
    theta: 1.0,
};

fn plan(p: &Planner) -> Plan {
    p.plan(START, GOAL, GoalTolerance::default(), &Budget::default())
        .expect("the route plans")
}

/// Region of `side_m` square centred at `(x, y)`.
fn region(p: &Planner, x: f64, y: f64, side_m: f64) -> CellRegion {
    let h = side_m / 2.0;
    let grid = p.world().grid().expect("grid");
    CellRegion::covering_m(grid, [x - h, y - h, x + h - 1e-6, y + h - 1e-6]).expect("cells")
}

/// The first doorway the path passes through (on a wall line of the 10 m room grid).
fn first_door(plan: &Plan) -> (f64, f64) {
    let on_wall = |v: f64| ((v / 10.0).round() * 10.0 - v).abs() < 0.15;
    let p = plan
        .path
        .samples
        .iter()
        .find(|s| on_wall(s.pose.x) || on_wall(s.pose.y))
        .expect("the route crosses a wall")
        .pose;
    ((p.x / 5.0).round() * 5.0, (p.y / 5.0).round() * 5.0)
}

fn bench(c: &mut Criterion) {
    let world = office_2000();
    let mut planner =
        Planner::new(robot(), world.clone(), PlannerConfig::default()).expect("build");
    let first = plan(&planner);
    let (dx, dy) = first_door(&first);

    // Correctness outside the timed loops: each update equals a rebuild.
    for side in [2.0, 10.0] {
        // Centre of room (25, 35): the 10 m region covers the room and its four walls.
        let r = region(&planner, 25.0, 35.0, side);
        let st = planner.fill_cells(r, Cell::Occupied).expect("update");
        assert!(st.cells_changed > 0);
        let fresh = Planner::new(robot(), planner.world().clone(), PlannerConfig::default())
            .expect("fresh");
        assert!(planner.checker().has_same_state_as(fresh.checker()));
        planner
            .update_cells(r, &region_cells(&world, r))
            .expect("restore");
        assert_eq!(planner.world(), &world);
    }
    let door = region(&planner, dx, dy, 2.0);
    planner
        .fill_cells(door, Cell::Occupied)
        .expect("close door");
    assert!(
        first
            .motions
            .iter()
            .any(|(p, m)| !planner.checker().check_motion(p, m).is_free())
    );
    let replanned = plan(&planner);
    let fresh =
        Planner::new(robot(), planner.world().clone(), PlannerConfig::default()).expect("fresh");
    assert_eq!(replanned.motions, plan(&fresh).motions);
    assert_ne!(replanned.motions, first.motions);
    planner
        .update_cells(door, &region_cells(&world, door))
        .expect("restore");
    assert_eq!(planner.world(), &world);
    eprintln!(
        "route: first plan {:.1} m / {} expansions; after closing the door at ({dx}, {dy}): \
         {:.1} m / {} expansions",
        first.path.length_m(),
        first.stats.expansions,
        replanned.path.length_m(),
        replanned.stats.expansions
    );

    let mut g = c.benchmark_group("map_update");
    g.sample_size(10);
    g.bench_function("planner_new_office_2000", |b| {
        b.iter(|| {
            black_box(
                Planner::new(robot(), world.clone(), PlannerConfig::default()).expect("build"),
            )
        })
    });
    for (name, side) in [("update_2m_x_2m", 2.0), ("update_10m_x_10m", 10.0)] {
        let r = region(&planner, 25.0, 35.0, side);
        let original = region_cells(&world, r);
        let blocked = vec![Cell::Occupied; r.cell_count()];
        let mut closed = false;
        g.bench_function(name, |b| {
            b.iter(|| {
                closed = !closed;
                let cells = if closed { &blocked } else { &original };
                black_box(planner.update_cells(r, cells).expect("update"))
            })
        });
        if closed {
            planner.update_cells(r, &original).expect("restore");
        }
    }
    assert_eq!(planner.world(), &world);
    g.bench_function("first_plan_fresh_planner", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let p =
                    Planner::new(robot(), world.clone(), PlannerConfig::default()).expect("build");
                let t = Instant::now();
                black_box(plan(&p));
                total += t.elapsed();
            }
            total
        })
    });
    let door_cells = region_cells(&world, door);
    let closed_door = vec![Cell::Occupied; door.cell_count()];
    g.bench_function("replan_after_closing_the_door", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                planner.update_cells(door, &door_cells).expect("reopen");
                let _ = plan(&planner); // warm cache on the open map
                planner.update_cells(door, &closed_door).expect("close");
                let t = Instant::now();
                black_box(plan(&planner));
                total += t.elapsed();
            }
            total
        })
    });
    g.bench_function("replan_cached_same_map", |b| {
        b.iter(|| black_box(plan(&planner)))
    });
    g.finish();
}

fn region_cells(world: &World, r: CellRegion) -> Vec<Cell> {
    let grid = world.grid().expect("grid");
    let mut out = Vec::with_capacity(r.cell_count());
    for row in r.row0..r.row_end() {
        for col in r.col0..r.col_end() {
            out.push(grid.cell(col, row).expect("inside"));
        }
    }
    out
}

criterion_group!(benches, bench);
criterion_main!(benches);

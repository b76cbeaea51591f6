//! Replanning after a local map update: plan across a 30 m x 30 m office floor, close the first
//! doorway the path uses with [`kinoplan::planner::Planner::fill_cells`], replan, and compare
//! with a planner built from scratch on the updated map.
//! Run: `cargo run --example replan_update`. Exits non-zero when an assertion fails.
//!
//! Printed: the time of the region update against a full `Planner::new`, and of the replan
//! against the first plan (which also builds the 2D heuristic table).

use std::path::Path;
use std::time::Instant;

use kinoplan::Pose2;
use kinoplan::map::synthetic::office_floor;
use kinoplan::map::{Cell, CellRegion, World};
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::load_robot;

/// Nine 10 m rooms with 0.2 m walls and a 1.6 m doorway in the middle of every inner wall.
fn office() -> World {
    World::from_grid(office_floor(3).expect("grid"))
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let robot =
        load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/warehouse-amr.toml"))
            .expect("robot loads");
    let t = Instant::now();
    let mut planner =
        Planner::new(robot.clone(), office(), PlannerConfig::default()).expect("planner builds");
    let build_ms = ms(t);
    let (start, goal) = (Pose2::new(5.0, 5.0, 0.0), Pose2::new(25.0, 25.0, 1.0));
    let (tol, budget) = (GoalTolerance::default(), Budget::default());

    let t = Instant::now();
    let first = planner.plan(start, goal, tol, &budget).expect("first plan");
    let first_ms = ms(t);

    // The first doorway the path passes: the first sample on an inner wall line.
    let on_wall = |v: f64| (v - 10.0).abs() < 0.15 || (v - 20.0).abs() < 0.15;
    let door = first
        .path
        .samples
        .iter()
        .find(|s| on_wall(s.pose.x) || on_wall(s.pose.y))
        .expect("the path crosses a wall through a doorway")
        .pose;
    // A 2 m x 2 m block centred on that doorway (snapped to the door's centre line).
    let snap = |v: f64| (v / 5.0).round() * 5.0;
    let (cx, cy) = (snap(door.x), snap(door.y));
    let grid = planner.world().grid().expect("grid world");
    let region =
        CellRegion::covering_m(grid, [cx - 1.0, cy - 1.0, cx + 0.999, cy + 0.999]).expect("cells");
    let t = Instant::now();
    let update = planner
        .fill_cells(region, Cell::Occupied)
        .expect("update applies");
    let update_ms = ms(t);
    assert!(update.cells_changed > 0, "the block closes a doorway");
    assert!(
        first
            .motions
            .iter()
            .any(|(p, m)| !planner.checker().check_motion(p, m).is_free()),
        "the old path must collide with the new block"
    );

    let t = Instant::now();
    let second = planner.plan(start, goal, tol, &budget).expect("replan");
    let replan_ms = ms(t);
    let t = Instant::now();
    let again = planner
        .plan(start, goal, tol, &budget)
        .expect("replan again");
    let cached_ms = ms(t);
    for (p, m) in &second.motions {
        assert!(
            planner.checker().check_motion(p, m).is_free(),
            "the new path collides on the updated map"
        );
    }
    for s in &second.path.samples {
        assert!(planner.checker().is_pose_free(&s.pose));
    }
    assert_ne!(second.motions, first.motions, "the new path differs");
    assert_eq!(again.motions, second.motions);

    let t = Instant::now();
    let fresh = Planner::new(robot, planner.world().clone(), PlannerConfig::default())
        .expect("fresh planner");
    let fresh_build_ms = ms(t);
    let expected = fresh.plan(start, goal, tol, &budget).expect("fresh plan");
    assert_eq!(
        second.motions, expected.motions,
        "same plan as a fresh planner"
    );
    assert_eq!(second.cost.to_bits(), expected.cost.to_bits());

    println!("office 30 m x 30 m, 600 x 600 cells (5 cm), warehouse AMR");
    println!(
        "first plan: {:.1} m, {} expansions, {first_ms:.1} ms (Planner::new {build_ms:.1} ms)",
        first.path.length_m(),
        first.stats.expansions
    );
    println!(
        "blocked the doorway at ({cx:.1}, {cy:.1}): {} cells, update {update_ms:.2} ms \
         ({} field rows recomputed, {} heuristic tables dropped); a fresh Planner::new takes \
         {fresh_build_ms:.1} ms",
        update.cells_changed, update.checker.field_rows_recomputed, update.heuristics_dropped
    );
    println!(
        "replan: {:.1} m, {} expansions, {replan_ms:.1} ms (heuristic rebuilt); again \
         {cached_ms:.1} ms (cached)",
        second.path.length_m(),
        second.stats.expansions
    );
}

//! The pluggable heuristic: a closure through `FnHeuristic`, in both combination modes. A zero
//! heuristic (uniform-cost search) finds a path at most as costly as the built-in heuristic's
//! with more expansions; an inflated one expands fewer states; misleading or NaN estimates
//! never produce an unchecked path.

use std::path::Path;
use std::sync::Arc;

use kinoplan::Pose2;
use kinoplan::check::{CheckOptions, check_plan};
use kinoplan::lattice::{FnHeuristic, Heuristic, HeuristicMode};
use kinoplan::map::{Cell, OccupancyGrid, World};
use kinoplan::planner::{Plan, Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::{Robot, load_robot};

fn amr() -> Robot {
    load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/robots/warehouse-amr.toml"))
        .expect("robot loads")
}

/// A 12 m x 6 m room split by a wall at x = 6 m with two 1.2 m doors.
fn two_door_world() -> World {
    let mut g = OccupancyGrid::new(240, 120, 0.05, [0.0, 0.0], Cell::Free).expect("grid");
    g.fill_rect_m(5.9, 0.0, 6.1, 6.0, Cell::Occupied);
    g.fill_rect_m(5.8, 1.0, 6.2, 2.2, Cell::Free);
    g.fill_rect_m(5.8, 3.8, 6.2, 5.0, Cell::Free);
    World::from_grid(g)
}

/// Weight 1 and no early acceptance: the search returns the cheapest path its heuristic
/// allows it to prove.
fn exact_config() -> PlannerConfig {
    PlannerConfig {
        heuristic_weight: 1.0,
        accept_first_solution: false,
        ..PlannerConfig::default()
    }
}

const START: Pose2 = Pose2 {
    x: 2.0,
    y: 1.6,
    theta: 0.0,
};
const GOAL: Pose2 = Pose2 {
    x: 10.0,
    y: 4.4,
    theta: 1.5,
};

fn plan_with(h: Option<(Arc<dyn Heuristic + Send + Sync>, HeuristicMode)>) -> (Planner, Plan) {
    let mut planner = Planner::new(amr(), two_door_world(), exact_config()).expect("planner");
    if let Some((h, mode)) = h {
        planner = planner.with_heuristic(h, mode);
    }
    let plan = planner
        .plan(START, GOAL, GoalTolerance::default(), &Budget::default())
        .expect("a plan");
    (planner, plan)
}

fn assert_valid(planner: &Planner, plan: &Plan, what: &str) {
    let report = check_plan(
        planner.robot(),
        planner.checker(),
        &plan.path,
        None,
        None,
        &CheckOptions::default(),
    )
    .expect("check runs");
    assert!(report.feasible, "{what}: {}", report.path.summary());
    assert!(
        plan.motions
            .iter()
            .all(|(p, m)| planner.checker().check_motion(p, m).is_free()),
        "{what}: a motion collides"
    );
    let end = plan.path.samples.last().expect("samples").pose;
    assert!(end.distance_m(&GOAL) <= GoalTolerance::default().position_m + 1e-9);
}

fn zero() -> Arc<dyn Heuristic + Send + Sync> {
    Arc::new(FnHeuristic(|_: &Pose2, _: &Pose2| 0.0))
}

#[test]
fn zero_heuristic_is_at_most_as_costly_and_expands_more() {
    let (p_builtin, builtin) = plan_with(None);
    assert_valid(&p_builtin, &builtin, "built-in");
    let (p_zero, zero_plan) = plan_with(Some((zero(), HeuristicMode::Replace)));
    assert_valid(&p_zero, &zero_plan, "zero");
    assert!(
        zero_plan.cost <= builtin.cost + 1e-9,
        "uniform-cost search must not be costlier: {} vs {}",
        zero_plan.cost,
        builtin.cost
    );
    assert!(
        zero_plan.stats.expansions > 2 * builtin.stats.expansions,
        "zero heuristic: {} expansions, built-in {}",
        zero_plan.stats.expansions,
        builtin.stats.expansions
    );
}

#[test]
fn inflated_heuristic_expands_fewer_and_stays_valid() {
    let (_, zero_plan) = plan_with(Some((zero(), HeuristicMode::Replace)));
    let inflated: Arc<dyn Heuristic + Send + Sync> =
        Arc::new(FnHeuristic(|p: &Pose2, g: &Pose2| 3.0 * p.distance_m(g)));
    let (planner, plan) = plan_with(Some((inflated, HeuristicMode::Replace)));
    assert_valid(&planner, &plan, "inflated");
    assert!(
        plan.stats.expansions < zero_plan.stats.expansions,
        "inflated: {} expansions, zero {}",
        plan.stats.expansions,
        zero_plan.stats.expansions
    );
    assert!(
        plan.cost >= zero_plan.cost - 1e-9,
        "zero is optimal on the lattice"
    );
}

#[test]
fn max_mode_with_a_weaker_heuristic_equals_the_built_in() {
    let (_, builtin) = plan_with(None);
    let euclid: Arc<dyn Heuristic + Send + Sync> =
        Arc::new(FnHeuristic(|p: &Pose2, g: &Pose2| 0.5 * p.distance_m(g)));
    let (_, plan) = plan_with(Some((euclid, HeuristicMode::Max)));
    assert_eq!(plan.motions, builtin.motions);
    assert_eq!(plan.stats.expansions, builtin.stats.expansions);
    assert_eq!(plan.cost.to_bits(), builtin.cost.to_bits());
}

#[test]
fn nan_estimates_count_as_zero() {
    let (_, zero_plan) = plan_with(Some((zero(), HeuristicMode::Replace)));
    let nan: Arc<dyn Heuristic + Send + Sync> =
        Arc::new(FnHeuristic(|_: &Pose2, _: &Pose2| f64::NAN));
    let (planner, plan) = plan_with(Some((nan, HeuristicMode::Replace)));
    assert_valid(&planner, &plan, "nan");
    assert_eq!(plan.motions, zero_plan.motions);
    assert_eq!(plan.stats.expansions, zero_plan.stats.expansions);
}

#[test]
fn a_misleading_heuristic_costs_optimality_never_soundness() {
    // Pulls the search toward a point inside the wall, far from the doors.
    let lure: Arc<dyn Heuristic + Send + Sync> = Arc::new(FnHeuristic(|p: &Pose2, _: &Pose2| {
        10.0 * (p.x - 6.0).hypot(p.y - 0.3)
    }));
    let (planner, plan) = plan_with(Some((lure, HeuristicMode::Replace)));
    assert_valid(&planner, &plan, "lure");
    let (_, zero_plan) = plan_with(Some((zero(), HeuristicMode::Replace)));
    assert!(plan.cost >= zero_plan.cost - 1e-9);
}

//! The lattice planner on worlds built in code: optimality in free space, platform laws of every
//! returned path, an independent re-check of every motion, failure labels, determinism.

use std::f64::consts::{FRAC_PI_2, PI};

use kinoplan::Pose2;
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::curves::{dubins_length, reeds_shepp_length};
use kinoplan::geom::angle_diff;
use kinoplan::map::PolygonObstacle;
use kinoplan::map::World;
use kinoplan::path::Motion;
use kinoplan::planner::{PlanError, Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::load_robot;

fn robot(name: &str) -> kinoplan::Robot {
    load_robot(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("maps/robots/{name}.toml")),
    )
    .unwrap()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> PolygonObstacle {
    PolygonObstacle::new(
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
        "test",
        "obstacle",
    )
    .unwrap()
}

fn world(bounds: [f64; 4], obstacles: Vec<PolygonObstacle>) -> World {
    World::from_polygons(bounds, obstacles).unwrap()
}

fn tol() -> GoalTolerance {
    GoalTolerance::default()
}

/// Re-checks a plan with nothing but the path samples and a fresh collision checker: every
/// sample free, every step a free motion of the kind it claims, platform laws hold.
fn recheck(robot: &kinoplan::Robot, world: &World, plan: &kinoplan::planner::Plan) {
    let checker =
        CollisionChecker::new(world, &robot.footprint, CollisionOptions::default()).unwrap();
    let s = &plan.path.samples;
    assert!(s.len() >= 2);
    assert_eq!(s[0].pose.distance_m(&plan.start), 0.0);
    let last = s.last().unwrap().pose;
    assert!(last.distance_m(&plan.goal) <= tol().position_m + 1e-9);
    assert!(angle_diff(last.theta, plan.goal.theta).abs() <= tol().heading_rad + 1e-9);
    let k_max = robot.platform.max_curvature_per_m();
    for (i, w) in s.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        assert!(checker.is_pose_free(&a.pose), "sample {i} collides");
        match a.motion {
            Motion::Rotate => {
                assert!(
                    robot.platform.can_rotate_in_place(),
                    "a car rotated in place at {i}"
                );
                assert!(a.pose.distance_m(&b.pose) < 1e-9);
                let prim = kinoplan::motion::Primitive::Rotate {
                    angle_rad: angle_diff(b.pose.theta, a.pose.theta),
                };
                assert!(
                    checker.check_motion(&a.pose, &prim).is_free(),
                    "rotation {i} collides"
                );
            }
            Motion::Forward | Motion::Reverse => {
                if a.motion == Motion::Reverse {
                    assert!(
                        robot.platform.allows_reverse(),
                        "reverse at {i} for a forward-only robot"
                    );
                }
                let kappa = a.kappa_per_m.unwrap();
                assert!(
                    kappa.abs() <= k_max * (1.0 + 1e-9),
                    "curvature {kappa} at {i}"
                );
                let ds = b.s_m - a.s_m;
                assert!(ds > 0.0 && ds <= 0.05 + 1e-9, "step {ds} at {i}");
                let signed = ds * a.motion.sign();
                let prim = kinoplan::motion::Primitive::Arc {
                    curvature_per_m: kappa,
                    length_m: signed,
                };
                let end = prim.end_pose(&a.pose);
                assert!(
                    end.distance_m(&b.pose) < 1e-6,
                    "sample {} is not where the motion ends: {}",
                    i + 1,
                    end.distance_m(&b.pose)
                );
                assert!(angle_diff(end.theta, b.pose.theta).abs() < 1e-6);
                assert!(
                    checker.check_motion(&a.pose, &prim).is_free(),
                    "motion {i} collides"
                );
            }
        }
    }
}

#[test]
fn free_space_car_paths_are_the_reeds_shepp_optimum() {
    let car = robot("compact-car");
    let w = world([-30.0, -30.0, 30.0, 30.0], vec![]);
    let planner = Planner::new(car.clone(), w.clone(), PlannerConfig::default()).unwrap();
    let r = car.min_turn_radius_m();
    let goals = [
        Pose2::new(10.0, 0.0, 0.0),
        Pose2::new(0.0, 8.0, PI),
        Pose2::new(-6.0, 3.0, FRAC_PI_2),
        Pose2::new(5.0, -5.0, -2.0),
        Pose2::new(1.0, 2.0, 3.0),
    ];
    for goal in goals {
        let start = Pose2::new(0.0, 0.0, 0.3);
        let plan = planner
            .plan(start, goal, tol(), &Budget::default())
            .unwrap();
        let optimum = reeds_shepp_length(&start, &goal, r);
        let length = plan.path.length_m();
        assert!(
            length >= optimum - 1e-6,
            "{length} below the optimum {optimum}"
        );
        assert!(
            length <= 1.05 * optimum,
            "{length} is more than 5 % above {optimum}"
        );
        recheck(&car, &w, &plan);
    }
}

#[test]
fn forward_only_car_never_reverses_and_matches_dubins() {
    let mut car = robot("compact-car");
    if let kinoplan::Platform::Car(c) = &mut car.platform {
        c.reverse = false;
    }
    let w = world([-30.0, -30.0, 30.0, 30.0], vec![]);
    let planner = Planner::new(car.clone(), w.clone(), PlannerConfig::default()).unwrap();
    let (start, goal) = (Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 3.0, PI));
    let plan = planner
        .plan(start, goal, tol(), &Budget::default())
        .unwrap();
    assert!(
        plan.path
            .samples
            .iter()
            .all(|s| s.motion == Motion::Forward)
    );
    let optimum = dubins_length(&start, &goal, car.min_turn_radius_m());
    assert!((plan.path.length_m() - optimum).abs() <= 0.05 * optimum);
    recheck(&car, &w, &plan);
}

#[test]
fn car_detours_around_a_wall() {
    let car = robot("compact-car");
    // A wall across the direct route with a gap at the top.
    let w = world(
        [-5.0, -10.0, 40.0, 20.0],
        vec![rect(14.0, -10.0, 15.0, 10.0)],
    );
    let planner = Planner::new(car.clone(), w.clone(), PlannerConfig::default()).unwrap();
    let plan = planner
        .plan(
            Pose2::new(2.0, 0.0, 0.0),
            Pose2::new(28.0, 0.0, 0.0),
            tol(),
            &Budget::default(),
        )
        .unwrap();
    assert!(
        plan.path.samples.iter().any(|s| s.pose.y > 10.0),
        "must pass the gap above y = 10"
    );
    recheck(&car, &w, &plan);
}

#[test]
fn diff_drive_rotates_and_drives_straight_only() {
    let amr = robot("warehouse-amr");
    let w = world([-1.0, -1.0, 12.0, 8.0], vec![rect(4.0, -1.0, 5.0, 5.0)]);
    let planner = Planner::new(amr.clone(), w.clone(), PlannerConfig::default()).unwrap();
    let plan = planner
        .plan(
            Pose2::new(1.0, 1.0, 0.0),
            Pose2::new(9.0, 1.0, -FRAC_PI_2),
            tol(),
            &Budget::default(),
        )
        .unwrap();
    for s in &plan.path.samples {
        match s.motion {
            Motion::Rotate => assert!(s.kappa_per_m.is_none()),
            _ => assert_eq!(s.kappa_per_m, Some(0.0)),
        }
    }
    assert!(plan.path.rotation_rad() > PI / 2.0);
    recheck(&amr, &w, &plan);
}

#[test]
fn failures_carry_the_right_label() {
    let car = robot("compact-car");
    let w = world(
        [-5.0, -10.0, 40.0, 20.0],
        vec![rect(14.0, -10.0, 15.0, 20.0)],
    );
    let planner = Planner::new(car.clone(), w, PlannerConfig::default()).unwrap();
    let start = Pose2::new(2.0, 0.0, 0.0);
    let cases: Vec<(Pose2, Pose2, &str, &str)> = vec![
        (
            start,
            Pose2::new(14.5, 0.0, 0.0),
            "state_error",
            "goal_in_collision",
        ),
        (
            Pose2::new(14.2, 0.0, 0.0),
            start,
            "state_error",
            "start_in_collision",
        ),
        (
            start,
            Pose2::new(60.0, 0.0, 0.0),
            "state_error",
            "goal_out_of_map",
        ),
        (
            start,
            Pose2::new(30.0, 0.0, 0.0),
            "planning_error",
            "goal_unreachable",
        ),
        (
            Pose2::new(f64::NAN, 0.0, 0.0),
            start,
            "state_error",
            "start_not_finite",
        ),
    ];
    for (s, g, label, kind) in cases {
        let e = planner.plan(s, g, tol(), &Budget::default()).unwrap_err();
        assert_eq!((e.label().name(), e.kind().as_str()), (label, kind), "{e}");
    }
    let e = planner
        .plan(start, Pose2::new(14.5, 0.0, 0.0), tol(), &Budget::default())
        .unwrap_err();
    assert!(e.to_string().contains("obstacle 0"), "{e}");
}

#[test]
fn budgets_are_enforced_and_reported() {
    let car = robot("compact-car");
    let w = world(
        [-5.0, -10.0, 40.0, 20.0],
        vec![rect(14.0, -10.0, 15.0, 10.0)],
    );
    let config = PlannerConfig {
        max_expansions: 5,
        ..Default::default()
    };
    let planner = Planner::new(car, w, config).unwrap();
    let e = planner
        .plan(
            Pose2::new(2.0, 0.0, 0.0),
            Pose2::new(28.0, 0.0, 0.0),
            tol(),
            &Budget::default(),
        )
        .unwrap_err();
    assert_eq!(e.kind(), "budget_exhausted");
    assert_eq!(e.stats().unwrap().expansions, 5);
    let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let planner = Planner::new(
        robot("compact-car"),
        world(
            [-5.0, -10.0, 40.0, 20.0],
            vec![rect(14.0, -10.0, 15.0, 10.0)],
        ),
        PlannerConfig::default(),
    )
    .unwrap();
    let e = planner
        .plan(
            Pose2::new(2.0, 0.0, 0.0),
            Pose2::new(28.0, 0.0, 0.0),
            tol(),
            &Budget {
                cancel: Some(cancel),
                ..Default::default()
            },
        )
        .unwrap_err();
    assert!(matches!(e, PlanError::Cancelled { .. }), "{e}");
}

#[test]
fn forward_only_failure_says_whether_reverse_would_help() {
    // A dead-end corridor just wider than the car: the goal faces out of it, behind the start.
    let mut car = robot("compact-car");
    if let kinoplan::Platform::Car(c) = &mut car.platform {
        c.reverse = false;
    }
    let w = world([0.0, 0.0, 20.0, 3.0], vec![]);
    let planner = Planner::new(
        car,
        w,
        PlannerConfig {
            max_expansions: 20_000,
            ..Default::default()
        },
    )
    .unwrap();
    let e = planner
        .plan(
            Pose2::new(10.0, 1.5, 0.0),
            Pose2::new(5.0, 1.5, 0.0),
            tol(),
            &Budget::default(),
        )
        .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("allowing reverse would have found a path"),
        "{text}"
    );
}

#[test]
fn same_input_same_path_bytes() {
    let car = robot("compact-car");
    let w = world(
        [-5.0, -10.0, 40.0, 20.0],
        vec![rect(14.0, -10.0, 15.0, 10.0)],
    );
    let run = || {
        let planner = Planner::new(car.clone(), w.clone(), PlannerConfig::default()).unwrap();
        let plan = planner
            .plan(
                Pose2::new(2.0, 0.0, 0.0),
                Pose2::new(28.0, 0.0, 0.0),
                tol(),
                &Budget::default(),
            )
            .unwrap();
        serde_json::to_string(&plan.path.samples).unwrap()
    };
    assert_eq!(run(), run());
}

#[test]
fn replanning_reuses_the_heuristic_table() {
    let car = robot("compact-car");
    let w = world(
        [-5.0, -10.0, 40.0, 20.0],
        vec![rect(14.0, -10.0, 15.0, 10.0)],
    );
    let planner = Planner::new(car, w, PlannerConfig::default()).unwrap();
    let goal = Pose2::new(28.0, 0.0, 0.0);
    let a = planner
        .plan(Pose2::new(2.0, 0.0, 0.0), goal, tol(), &Budget::default())
        .unwrap();
    let b = planner
        .plan(Pose2::new(3.0, 1.0, 0.2), goal, tol(), &Budget::default())
        .unwrap();
    assert!(!a.stats.heuristic_cached);
    assert!(b.stats.heuristic_cached);
}

#[test]
fn max_gear_changes_is_a_hard_budget() {
    let s = kinoplan::scenario::load_scenario(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("maps/scenarios/narrow-street-three-point-turn.toml"),
    )
    .unwrap();
    let free = Planner::new(s.robot.clone(), s.world.clone(), PlannerConfig::default()).unwrap();
    let plan = free
        .plan(s.start, s.goal, s.goal_tolerance, &Budget::default())
        .unwrap();
    assert!(
        plan.path.cusps() >= 2,
        "turning around in the street needs cusps"
    );
    let limited = Planner::new(
        s.robot.clone(),
        s.world.clone(),
        PlannerConfig {
            max_gear_changes: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    match limited.plan(s.start, s.goal, s.goal_tolerance, &Budget::default()) {
        Ok(p) => assert!(
            p.path.cusps() <= 1,
            "{} cusps with max_gear_changes = 1",
            p.path.cusps()
        ),
        Err(e) => assert_eq!(e.label(), "planning_error", "{e}"),
    }
}

#[test]
fn a_custom_validator_is_honoured_on_every_motion() {
    // The caller's own "costmap": a forbidden band x in [10, 12] for y < 8, in an otherwise
    // empty world. The validator samples the swept motion densely (fine for a test).
    let amr = robot("warehouse-amr");
    let w = world([-1.0, -1.0, 22.0, 12.0], vec![]);
    let forbidden = |x: f64, y: f64| (9.5..=12.5).contains(&x) && y < 8.5;
    let validator =
        kinoplan::collision::FnValidator(move |start: &Pose2, p: &kinoplan::motion::Primitive| {
            let n = 50;
            (0..=n).all(|k| {
                let q = p.pose_at(start, p.signed_extent() * k as f64 / n as f64);
                !forbidden(q.x, q.y)
            })
        });
    let planner = Planner::new(amr.clone(), w.clone(), PlannerConfig::default())
        .unwrap()
        .with_validator(std::sync::Arc::new(validator));
    let plan = planner
        .plan(
            Pose2::new(2.0, 2.0, 0.0),
            Pose2::new(20.0, 2.0, 0.0),
            tol(),
            &Budget::default(),
        )
        .unwrap();
    assert!(
        plan.path
            .samples
            .iter()
            .all(|s| !forbidden(s.pose.x, s.pose.y))
    );
    assert!(
        plan.path.samples.iter().any(|s| s.pose.y > 8.5),
        "must go around the band"
    );
    recheck(&amr, &w, &plan);
}

#[test]
fn planner_settings_errors_name_the_key() {
    let table: toml::Table = "heading_bins = -3\nturn_penalty = 1.2".parse().unwrap();
    let e = PlannerConfig::from_toml_table(&table).unwrap_err();
    assert!(e.contains("`heading_bins` = -3"), "{e}");
    let table: toml::Table = "turbo = true".parse().unwrap();
    let e = PlannerConfig::from_toml_table(&table).unwrap_err();
    assert!(e.contains("turbo"), "{e}");
    let table: toml::Table = "reverse_penalty = 0.5".parse().unwrap();
    let e = PlannerConfig::from_toml_table(&table).unwrap_err();
    assert!(e.contains("reverse_penalty") && e.contains("0.5"), "{e}");
}

/// The time budget is one deadline for the whole query: a deadline already past stops the
/// query before it expands anything, and the forward-only robot's reverse probe, left with no
/// time, answers "unknown" rather than "reverse would not have helped".
#[test]
fn a_passed_deadline_stops_before_searching_and_leaves_the_reverse_probe_unknown() {
    let w = world([0.0, 0.0, 40.0, 30.0], vec![rect(18.0, 0.0, 22.0, 26.0)]);
    let start = Pose2::new(6.0, 8.0, 0.0);
    let goal = Pose2::new(34.0, 8.0, PI);
    let past = Budget {
        deadline: Some(std::time::Instant::now()),
        cancel: None,
    };
    for name in ["compact-car-forward", "compact-car"] {
        let planner = Planner::new(robot(name), w.clone(), PlannerConfig::default()).unwrap();
        let err = planner.plan(start, goal, tol(), &past).unwrap_err();
        match &err {
            PlanError::BudgetExhausted {
                budget,
                stats,
                reverse_would_help,
            } => {
                assert!(
                    matches!(budget, kinoplan::planner::BudgetLimit::TimeBudgetMs(_)),
                    "{name}: {budget}"
                );
                assert_eq!(stats.expansions, 0, "{name}");
                assert_eq!(*reverse_would_help, None, "{name}");
            }
            other => panic!("{name}: expected budget_exhausted, got {other:?}"),
        }
        assert_eq!(err.kind(), "budget_exhausted");
        assert!(!err.to_string().contains("reverse"), "{name}: {err}");
        // The same query with time to spare succeeds.
        planner
            .plan(start, goal, tol(), &Budget::default())
            .unwrap();
    }
}

/// The heuristic table build polls the budget too: a cancelled query or a budget far shorter
/// than building a large table stops before searching, and a table cut short is not cached.
#[test]
fn the_heuristic_table_build_honours_cancellation_and_the_time_budget() {
    let w = world([0.0, 0.0, 30.0, 30.0], vec![rect(14.0, 0.0, 16.0, 24.0)]);
    let config = PlannerConfig::default();
    let planner = Planner::new(robot("turtlebot3-burger"), w.clone(), config).unwrap();
    let (start, goal) = (Pose2::new(3.0, 3.0, 0.0), Pose2::new(27.0, 3.0, 0.0));
    let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let cancelled = Budget {
        deadline: None,
        cancel: Some(cancel),
    };
    match planner.plan(start, goal, tol(), &cancelled) {
        Err(PlanError::Cancelled { stats }) => {
            assert_eq!(stats.expansions, 0);
            assert_eq!(stats.heuristic_cells, 0, "no table was finished");
        }
        other => panic!("expected cancelled, got {other:?}"),
    }
    // A microsecond is far less than the table's 80,000 cells take.
    let hurried = Planner::new(
        robot("turtlebot3-burger"),
        w,
        PlannerConfig {
            time_budget_ms: 1e-3,
            ..config
        },
    )
    .unwrap();
    match hurried.plan(start, goal, tol(), &Budget::default()) {
        Err(PlanError::BudgetExhausted { stats, .. }) => assert_eq!(stats.expansions, 0),
        other => panic!("expected budget_exhausted, got {other:?}"),
    }
    // With time to spare the same planner builds the table afresh (nothing half-built was
    // cached) and finds the way around the wall.
    let plan = planner
        .plan(start, goal, tol(), &Budget::default())
        .unwrap();
    assert!(!plan.stats.heuristic_cached);
    assert!(
        plan.stats.heuristic_cells > 80_000,
        "{}",
        plan.stats.heuristic_cells
    );
    // Around the wall's end at y = 24: at least 2 x hypot(11, 21) + 2 m.
    assert!(plan.path.length_m() > 2.0 * 11.0f64.hypot(21.0) + 2.0);
}

/// A world whose heuristic table would not fit is refused by the library itself, before any
/// allocation, with the size it would need (it used to overflow `width * height`).
#[test]
fn a_heuristic_table_too_large_is_refused_with_its_size() {
    let huge = world([0.0, 0.0, 1e9, 1e9], vec![]);
    let planner = Planner::new(robot("compact-car"), huge, PlannerConfig::default()).unwrap();
    assert!(planner.heuristic_table_cells() > 1e18);
    let err = planner
        .plan(
            Pose2::new(10.0, 10.0, 0.0),
            Pose2::new(30.0, 10.0, 0.0),
            tol(),
            &Budget::default(),
        )
        .unwrap_err();
    assert_eq!(err.label(), "invalid_input");
    let msg = err.to_string();
    assert!(
        msg.contains("lattice_cell_m") && msg.contains("cells"),
        "{msg}"
    );
    // At the limit it plans: a 100 m x 100 m world at 0.5 m cells has 40,000 table cells.
    let w = world([0.0, 0.0, 100.0, 100.0], vec![]);
    let planner = Planner::new(robot("compact-car"), w.clone(), PlannerConfig::default()).unwrap();
    let cells = planner.heuristic_table_cells();
    assert_eq!(cells, 40_000.0);
    let q = (Pose2::new(10.0, 10.0, 0.0), Pose2::new(30.0, 10.0, 0.0));
    let at_limit = Planner::new(robot("compact-car"), w.clone(), PlannerConfig::default())
        .unwrap()
        .with_max_table_cells(40_000);
    at_limit.plan(q.0, q.1, tol(), &Budget::default()).unwrap();
    let below = Planner::new(robot("compact-car"), w, PlannerConfig::default())
        .unwrap()
        .with_max_table_cells(39_999);
    let err = below.plan(q.0, q.1, tol(), &Budget::default()).unwrap_err();
    assert!(err.to_string().contains("has 40000 cells"), "{err}");
}

/// The heuristic-table cache is bounded: asking for more distinct goals than
/// `MAX_CACHED_TABLES` starts it afresh (the plans themselves do not change).
#[test]
fn the_heuristic_cache_is_bounded() {
    use kinoplan::planner::MAX_CACHED_TABLES;
    let planner = Planner::new(
        robot("turtlebot3-burger"),
        world([0.0, 0.0, 20.0, 20.0], vec![]),
        PlannerConfig::default(),
    )
    .unwrap();
    let start = Pose2::new(1.0, 1.0, 0.0);
    let goal = |k: usize| Pose2::new(2.0 + k as f64, 10.0, 0.0);
    let first = planner
        .plan(start, goal(0), tol(), &Budget::default())
        .unwrap();
    assert!(!first.stats.heuristic_cached);
    let again = planner
        .plan(start, goal(0), tol(), &Budget::default())
        .unwrap();
    assert!(again.stats.heuristic_cached);
    assert_eq!(again.path, first.path);
    for k in 1..=MAX_CACHED_TABLES {
        planner
            .plan(start, goal(k), tol(), &Budget::default())
            .unwrap();
    }
    let after = planner
        .plan(start, goal(0), tol(), &Budget::default())
        .unwrap();
    assert!(
        !after.stats.heuristic_cached,
        "the cache was started afresh"
    );
    assert_eq!(after.path, first.path);
}

// --- The pipeline (Planner::solve): search -> profile -> independent check -> status. ---

use kinoplan::check::{CheckOptions, PathRequest, check_plan};
use kinoplan::planner::{PlanStatus, StageTimings};
use kinoplan::problem::PlanningProblem;
use kinoplan::profile::{ProfileOptions, profile_path};

#[test]
fn solve_plans_a_good_problem_with_a_feasible_check() {
    let car = robot("compact-car");
    let planner = Planner::new(
        car,
        world([0.0, 0.0, 40.0, 30.0], vec![rect(18.0, 10.0, 22.0, 20.0)]),
        PlannerConfig::default(),
    )
    .unwrap();
    let problem = PlanningProblem::new(
        Pose2::new(6.0, 15.0, 0.0),
        Pose2::new(34.0, 15.0, PI),
        tol(),
    );
    let out = planner.solve(&problem, &Budget::default());
    assert_eq!(out.status, PlanStatus::Planned, "{:?}", out.failure);
    assert!(out.is_planned() && out.failure.is_none() && out.error.is_none());
    let check = out.check().expect("the check ran");
    assert!(check.feasible && check.trajectory.as_ref().is_some_and(|t| t.feasible));
    let trajectory = out.trajectory().expect("a trajectory");
    let m = out.metrics.as_ref().expect("metrics");
    assert_eq!(m.duration_s, Some(trajectory.duration_s));
    assert!(m.min_clearance_m > 0.0 && m.goal_position_error_m <= tol().position_m);
    assert!(out.stats().expansions > 0);
    assert!(
        out.timings.search_ms > 0.0 && out.timings.profile_ms > 0.0 && out.timings.check_ms > 0.0
    );
}

#[test]
fn solve_gives_each_failure_its_status() {
    let car = robot("compact-car");
    let planner = Planner::new(
        car,
        world(
            [-5.0, -10.0, 40.0, 20.0],
            vec![rect(14.0, -10.0, 15.0, 20.0)],
        ),
        PlannerConfig::default(),
    )
    .unwrap();
    let start = Pose2::new(2.0, 0.0, 0.0);
    let cases = [
        // A goal inside the wall: the request cannot be served as posed.
        (
            Pose2::new(14.5, 0.0, 0.0),
            tol(),
            PlanStatus::Rejected,
            "state_error",
            "goal_in_collision",
        ),
        // A goal behind the wall: no path.
        (
            Pose2::new(30.0, 0.0, 0.0),
            tol(),
            PlanStatus::NoPath,
            "planning_error",
            "goal_unreachable",
        ),
        // A negative tolerance: invalid input.
        (
            Pose2::new(10.0, 0.0, 0.0),
            GoalTolerance {
                position_m: -1.0,
                ..tol()
            },
            PlanStatus::InvalidInput,
            "invalid_input",
            "invalid_config",
        ),
    ];
    for (goal, tolerance, status, label, kind) in cases {
        let out = planner.solve(
            &PlanningProblem::new(start, goal, tolerance),
            &Budget::default(),
        );
        let f = out.failure.as_ref().expect("a failure");
        assert_eq!(
            (out.status, f.label.name(), f.kind.as_str()),
            (status, label, kind),
            "{}",
            f.message
        );
        assert!(out.plan.is_none() && out.check.is_none() && out.metrics.is_none());
        assert!(out.error.is_some());
    }
}

/// A plan the independent check rejects (one sample 5 cm sideways, the checker's honest
/// verdict on it) is `self_check_failed`, never `planned`, by the rules solve uses.
#[test]
fn a_plan_whose_check_fails_is_self_check_failed() {
    let amr = robot("warehouse-amr");
    let planner = Planner::new(
        amr.clone(),
        world([0.0, 0.0, 10.0, 6.0], vec![]),
        PlannerConfig::default(),
    )
    .unwrap();
    let problem = PlanningProblem::new(Pose2::new(1.0, 3.0, 0.0), Pose2::new(8.0, 3.0, 0.0), tol());
    let out = planner.solve(&problem, &Budget::default());
    assert_eq!(out.status, PlanStatus::Planned, "{:?}", out.failure);
    let mut plan = out.plan.expect("a plan");
    let k = plan.path.samples.len() / 2;
    plan.path.samples[k].pose.y += 0.05;
    let trajectory = profile_path(&amr, &plan.path, &ProfileOptions::default());
    let request = PathRequest {
        start: plan.start,
        goal: plan.goal,
        tolerance: tol(),
    };
    let check = check_plan(
        &amr,
        planner.checker(),
        &plan.path,
        trajectory.as_ref().ok(),
        Some(&request),
        &CheckOptions::default(),
    );
    assert!(
        check.as_ref().is_ok_and(|c| !c.feasible),
        "the tampered plan passes its check"
    );
    let out = planner.outcome_of_stages(&problem, plan, trajectory, check, StageTimings::default());
    assert_eq!(out.status, PlanStatus::SelfCheckFailed);
    assert!(!out.is_planned());
    let f = out.failure.expect("a failure");
    assert_eq!(
        (f.label.name(), f.kind.as_str()),
        ("evaluation_error", "self_check_failed")
    );
    assert!(f.message.contains("lateral_motion"), "{}", f.message);
}

/// Regression (issue 14, hole 4) in the library: a rotation of a few 1e-5 rad (below and
/// above the checker's heading noise) at start or goal plans and passes its own check.
#[test]
fn solve_plans_tiny_rotations_at_start_and_goal() {
    for name in ["turtlebot3-burger", "warehouse-amr"] {
        let planner = Planner::new(
            robot(name),
            world([0.0, 0.0, 6.0, 4.0], vec![]),
            PlannerConfig::default(),
        )
        .unwrap();
        for (a, b) in [
            (3e-5, 0.0),
            (3e-6, 0.0),
            (-3e-5, 0.0),
            (0.0, 3e-5),
            (1.5e-5, -2e-5),
        ] {
            let problem =
                PlanningProblem::new(Pose2::new(1.0, 2.0, a), Pose2::new(3.0, 2.0, b), tol());
            let out = planner.solve(&problem, &Budget::default());
            assert_eq!(
                out.status,
                PlanStatus::Planned,
                "{name} {a} -> {b}: {:?}",
                out.failure
            );
        }
    }
}

/// Regression (issue 18): only the wall clock bounded a query, so a verdict depended on the
/// machine's load. A CPU-time budget stops the search too, and the error names it (not the
/// wall-clock budget); a budget that is not a positive number is refused by name.
#[test]
fn a_cpu_budget_stops_the_search_and_is_named() {
    let w = world([0.0, 0.0, 40.0, 30.0], vec![rect(18.0, 0.0, 22.0, 26.0)]);
    let start = Pose2::new(6.0, 8.0, 0.0);
    let goal = Pose2::new(34.0, 8.0, PI);
    let config = PlannerConfig {
        cpu_budget_ms: Some(1e-3),
        ..PlannerConfig::default()
    };
    let planner = Planner::new(robot("compact-car"), w.clone(), config).unwrap();
    let err = planner
        .plan(start, goal, tol(), &Budget::default())
        .unwrap_err();
    match &err {
        PlanError::BudgetExhausted { budget, .. } => assert_eq!(
            *budget,
            kinoplan::planner::BudgetLimit::CpuBudgetMs(1e-3),
            "{err}"
        ),
        other => panic!("expected budget_exhausted, got {other:?}"),
    }
    assert!(err.to_string().contains("cpu_budget_ms = 0.001"), "{err}");
    // A generous CPU budget lets the same query succeed.
    let roomy = PlannerConfig {
        cpu_budget_ms: Some(60_000.0),
        ..PlannerConfig::default()
    };
    Planner::new(robot("compact-car"), w, roomy)
        .unwrap()
        .plan(start, goal, tol(), &Budget::default())
        .unwrap();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
        let c = PlannerConfig {
            cpu_budget_ms: Some(bad),
            ..PlannerConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("cpu_budget_ms"), "{e}");
        // Regression: a finite but huge wall-time budget (1e300 ms) passed validation and then
        // panicked converting it to a Duration.
        let c = PlannerConfig {
            time_budget_ms: bad,
            ..PlannerConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("time_budget_ms"), "{e}");
    }
}

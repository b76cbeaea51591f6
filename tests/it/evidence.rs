//! The plan record's self-check: a plan that fails its own independent check is reported as
//! an `evaluation_error`, never as a success.

use std::path::Path;

use kinoplan::check::{CheckOptions, PathRequest, check_plan};
use kinoplan::evidence::{PlanStatus, Sources, plan_and_record, record_plan};
use kinoplan::planner::{Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::profile::{ProfileOptions, profile_path};
use kinoplan::scenario::{Scenario, load_scenario};

fn scenario(name: &str) -> Scenario {
    load_scenario(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("maps/scenarios")
            .join(name),
    )
    .unwrap()
}

#[test]
fn a_good_plan_is_planned_and_checked() {
    let s = scenario("parking-lot-perpendicular.toml");
    let planner = Planner::new(s.robot.clone(), s.world.clone(), PlannerConfig::default()).unwrap();
    let r = plan_and_record(
        &planner,
        &Sources::default(),
        s.start,
        s.goal,
        s.goal_tolerance,
        &Budget::default(),
    );
    assert_eq!(r.status, PlanStatus::Planned);
    let check = r.check.as_ref().unwrap();
    assert!(check.feasible && check.trajectory.as_ref().unwrap().feasible);
    assert!(r.metrics.as_ref().unwrap().duration_s.unwrap() > 0.0);
}

#[test]
fn a_tampered_plan_is_an_evaluation_error() {
    let s = scenario("parking-lot-perpendicular.toml");
    let planner = Planner::new(s.robot.clone(), s.world.clone(), PlannerConfig::default()).unwrap();
    let mut plan = planner
        .plan(s.start, s.goal, s.goal_tolerance, &Budget::default())
        .unwrap();
    // A planner bug in miniature: one sample 5 cm sideways.
    let k = plan.path.samples.len() / 2;
    let p = &mut plan.path.samples[k].pose;
    p.x -= 0.05 * p.theta.sin();
    p.y += 0.05 * p.theta.cos();
    let trajectory = profile_path(&s.robot, &plan.path, &ProfileOptions::default());
    let request = PathRequest {
        start: plan.start,
        goal: plan.goal,
        tolerance: s.goal_tolerance,
    };
    let check = check_plan(
        &s.robot,
        planner.checker(),
        &plan.path,
        trajectory.as_ref().ok(),
        Some(&request),
        &CheckOptions::default(),
    );
    let r = record_plan(
        &planner,
        &Sources::default(),
        &plan,
        s.goal_tolerance,
        trajectory,
        check,
    );
    // Issue 14, hole 7: a self-check failure has its own status, never no_path.
    assert_eq!(r.status, PlanStatus::SelfCheckFailed);
    let f = r.failure.unwrap();
    assert_eq!(
        (f.label.name(), f.kind.as_str()),
        ("evaluation_error", "self_check_failed")
    );
    assert!(f.message.contains("lateral_motion"), "{}", f.message);
}

#[test]
fn a_start_already_at_the_goal_is_planned_at_rest() {
    for name in ["parking-lot-parallel.toml", "office-turtlebot-room.toml"] {
        let s = scenario(name);
        let planner =
            Planner::new(s.robot.clone(), s.world.clone(), PlannerConfig::default()).unwrap();
        let r = plan_and_record(
            &planner,
            &Sources::default(),
            s.start,
            s.start,
            s.goal_tolerance,
            &Budget::default(),
        );
        assert_eq!(r.status, PlanStatus::Planned, "{name}: {:?}", r.failure);
        assert_eq!(r.path.len(), 1);
        assert_eq!(r.path[0].pose, s.start.normalized());
        assert_eq!(r.metrics.as_ref().unwrap().length_m, 0.0);
        assert_eq!(r.trajectory.as_ref().unwrap().duration_s, 0.0);
        assert!(r.check.as_ref().unwrap().feasible);
    }
}

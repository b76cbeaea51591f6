//! Property: any path sampled from a Dubins (forward-only car) or Reeds-Shepp (car with
//! reverse) curve of radius >= R_min in free space passes the checker, at any sampling step,
//! with the requested start and goal; and the same curve at radius 0.95 R_min fails with
//! `curvature_exceeded` whenever it turns.

use std::f64::consts::PI;
use std::sync::OnceLock;

use crate::common::check::{checker, open_world, robot};
use kinoplan::Pose2;
use kinoplan::check::{CheckOptions, PathRequest, ViolationKind, check_path};
use kinoplan::collision::CollisionChecker;
use kinoplan::curves::{Curve, dubins_shortest, reeds_shepp_shortest};
use kinoplan::path::TimedPose;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::{Platform, Robot};
use proptest::prelude::*;

fn pose() -> impl Strategy<Value = Pose2> {
    (-8.0..8.0f64, -8.0..8.0f64, -PI..PI).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

/// Sampling steps from 3 mm to 30 m.
fn step() -> impl Strategy<Value = f64> {
    (-2.5..1.5f64).prop_map(|e| 10f64.powf(e))
}

fn samples(c: &Curve, start: &Pose2, step: f64) -> Vec<TimedPose> {
    c.sample(start, step)
        .into_iter()
        .map(|s| TimedPose {
            pose: s.pose,
            t_s: None,
        })
        .collect()
}

fn cars() -> (Robot, Robot) {
    let rs = robot("small-ackermann");
    let mut dubins = rs.clone();
    if let Platform::Car(c) = &mut dubins.platform {
        c.reverse = false;
    }
    (dubins, rs)
}

/// One checker for both cars (same footprint): curves of radius up to 5 R_min between poses
/// within 8 m stay inside +-40 m.
fn world_checker() -> &'static CollisionChecker {
    static CHECKER: OnceLock<CollisionChecker> = OnceLock::new();
    CHECKER.get_or_init(|| checker(&cars().1, &open_world([-40.0, -40.0, 40.0, 40.0])))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]

    #[test]
    fn sampled_dubins_and_reeds_shepp_curves_pass(
        a in pose(), b in pose(), factor in 1.0..5.0f64, step in step()
    ) {
        let (dubins_car, rs_car) = cars();
        let radius = factor * rs_car.min_turn_radius_m();
        let request = PathRequest { start: a, goal: b, tolerance: GoalTolerance { position_m: 1e-6, heading_rad: 1e-6 } };
        for (car, curve) in [
            (&dubins_car, dubins_shortest(&a, &b, radius)),
            (&rs_car, reeds_shepp_shortest(&a, &b, radius)),
        ] {
            let curve = curve.expect("a curve between finite poses");
            let path = samples(&curve, &a, step);
            let c = world_checker();
            let r = check_path(car, c, &path, Some(&request), &CheckOptions::default()).unwrap();
            prop_assert!(r.feasible, "{} r = {radius} step {step}: {}", curve.word, r.summary());
            // Forward-only: every step is read forward, so the length is the curve's. (With
            // reverse, a forward arc of more than pi in one step reads as the rest of its
            // circle in reverse: just as drivable, but shorter.)
            if !car.platform.allows_reverse() {
                prop_assert!((r.length_m - curve.length_m()).abs() <= 1e-6 * (1.0 + curve.length_m()),
                    "{}: length {} vs {}", curve.word, r.length_m, curve.length_m());
            }
        }
    }

    #[test]
    fn the_same_curves_at_095_r_min_fail(a in pose(), b in pose(), step in step()) {
        let (dubins_car, rs_car) = cars();
        let radius = 0.95 * rs_car.min_turn_radius_m();
        for (car, curve) in [
            (&dubins_car, dubins_shortest(&a, &b, radius)),
            (&rs_car, reeds_shepp_shortest(&a, &b, radius)),
        ] {
            let curve = curve.expect("a curve between finite poses");
            let turn: f64 = curve.segments.iter()
                .filter(|s| s.steer != kinoplan::curves::Steer::Straight)
                .map(|s| s.length_m).sum();
            prop_assume!(turn > 1e-3);
            let path = samples(&curve, &a, step);
            let c = world_checker();
            let r = check_path(car, c, &path, None, &CheckOptions::default()).unwrap();
            prop_assert!(r.has(ViolationKind::CurvatureExceeded), "{}: {}", curve.word, r.summary());
        }
    }
}

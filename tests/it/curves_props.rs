//! Property tests of the curve laws (Dubins 1957, Reeds & Shepp 1990): endpoint reached,
//! length >= Euclidean distance, Reeds-Shepp <= Dubins, Reeds-Shepp symmetry, linear scaling,
//! curvature bounded by 1 / radius, consistency of the length-only functions.

use std::f64::consts::PI;

use kinoplan::Pose2;
use kinoplan::curves::{
    Curve, Steer, dubins_all, dubins_length, dubins_shortest, reeds_shepp_all, reeds_shepp_length,
    reeds_shepp_length_bounded, reeds_shepp_shortest,
};
use kinoplan::geom::angle_diff;
use proptest::prelude::*;

fn pose() -> impl Strategy<Value = Pose2> {
    (-15.0..15.0f64, -15.0..15.0f64, -PI..PI).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

fn radius() -> impl Strategy<Value = f64> {
    (-3.0..3.0f64).prop_map(|e| 10f64.powf(e * 0.5))
}

/// Asserts that `c` placed at `start` ends at `goal` within 1e-9 (1 + length) m, 1e-9 rad.
fn assert_reaches(c: &Curve, start: &Pose2, goal: &Pose2) {
    let e = c.end_pose(start);
    let tol = 1e-9 * (1.0 + c.length_m());
    let dp = (e.x - goal.x).hypot(e.y - goal.y);
    let dh = angle_diff(e.theta, goal.theta).abs();
    assert!(dp <= tol, "{}: end {e:?} vs goal {goal:?}: {dp} m", c.word);
    assert!(
        dh <= 1e-9,
        "{}: end {e:?} vs goal {goal:?}: {dh} rad",
        c.word
    );
}

/// Drives the curve in small steps and checks the bicycle-model laws between samples:
/// motion along the heading (no lateral slip) and |dtheta / ds| <= 1 / radius.
fn assert_kinematic(c: &Curve, start: &Pose2) {
    let samples = c.sample(start, c.radius_m * 0.05);
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let ds = b.s_m - a.s_m;
        assert!(ds >= 0.0 && ds <= c.radius_m * 0.05 * (1.0 + 1e-12), "{ds}");
        if ds <= 1e-9 * c.radius_m {
            continue;
        }
        let dth = angle_diff(b.pose.theta, a.pose.theta).abs();
        assert!(
            dth / ds <= (1.0 + 1e-9) / c.radius_m,
            "{}: {dth} over {ds}",
            c.word
        );
        assert!(a.kappa_per_m.abs() <= 1.0 / c.radius_m * (1.0 + 1e-12));
        // Chord length of an arc of length ds is <= ds and close to it for small steps.
        let chord = (b.pose.x - a.pose.x).hypot(b.pose.y - a.pose.y);
        assert!(chord <= ds * (1.0 + 1e-9) + 1e-12, "{chord} > {ds}");
        assert!(chord >= ds * 0.999, "{chord} << {ds}");
        // The chord points along the mean heading (forward or backward).
        let mid = a.pose.theta + 0.5 * angle_diff(b.pose.theta, a.pose.theta);
        let along = (b.pose.x - a.pose.x) * mid.cos() + (b.pose.y - a.pose.y) * mid.sin();
        let sign = if a.gear == kinoplan::curves::Gear::Forward {
            1.0
        } else {
            -1.0
        };
        assert!(
            sign * along >= chord * (1.0 - 1e-6),
            "{}: lateral motion",
            c.word
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, .. ProptestConfig::default() })]

    #[test]
    fn reeds_shepp_is_no_longer_than_dubins(a in pose(), b in pose(), r in radius()) {
        let rs = reeds_shepp_length(&a, &b, r);
        let du = dubins_length(&a, &b, r);
        prop_assert!(rs <= du * (1.0 + 1e-12) + 1e-12 * r, "{rs} > {du}");
    }

    #[test]
    fn lengths_are_at_least_the_euclidean_distance(a in pose(), b in pose(), r in radius()) {
        let d = a.distance_m(&b);
        prop_assert!(reeds_shepp_length(&a, &b, r) >= d * (1.0 - 1e-12));
        prop_assert!(dubins_length(&a, &b, r) >= d * (1.0 - 1e-12));
    }

    #[test]
    fn reeds_shepp_is_symmetric(a in pose(), b in pose(), r in radius()) {
        let ab = reeds_shepp_length(&a, &b, r);
        let ba = reeds_shepp_length(&b, &a, r);
        prop_assert!((ab - ba).abs() <= 1e-9 * ab.max(ba) + 1e-12 * r, "{ab} vs {ba}");
    }

    #[test]
    fn lengths_scale_linearly(a in pose(), b in pose(), r in radius(), k in 0.01..100.0f64) {
        let s = |p: &Pose2| Pose2::new(p.x * k, p.y * k, p.theta);
        for (f, name) in [
            (reeds_shepp_length as fn(&Pose2, &Pose2, f64) -> f64, "rs"),
            (dubins_length, "dubins"),
        ] {
            let l = f(&a, &b, r);
            let lk = f(&s(&a), &s(&b), r * k);
            prop_assert!((lk - k * l).abs() <= 1e-9 * lk.max(k * l) + 1e-12 * r * k,
                "{name}: {lk} vs {}", k * l);
        }
    }

    #[test]
    fn shortest_curves_reach_the_goal_and_obey_the_kinematics(a in pose(), b in pose(), r in radius()) {
        for c in [dubins_shortest(&a, &b, r), reeds_shepp_shortest(&a, &b, r)] {
            let c = c.expect("valid input has a curve");
            prop_assert!(c.radius_m == r);
            assert_reaches(&c, &a, &b);
            assert_kinematic(&c, &a);
            let last = c.sample(&a, 0.37 * r);
            let end = last.last().expect("at least one sample");
            prop_assert!((end.s_m - c.length_m()).abs() <= 1e-12 * (1.0 + c.length_m()));
            prop_assert!(end.pose == c.end_pose(&a));
            for seg in &c.segments {
                prop_assert!(seg.length_m >= 0.0 && seg.length_m.is_finite());
            }
        }
    }

    #[test]
    fn dubins_curves_never_reverse(a in pose(), b in pose(), r in radius()) {
        for c in dubins_all(&a, &b, r) {
            prop_assert!(c.segments.iter().all(|s| s.gear == kinoplan::curves::Gear::Forward));
            prop_assert_eq!(c.segments[1].steer == Steer::Straight, c.word.as_bytes()[1] == b'S');
            assert_reaches(&c, &a, &b);
        }
    }

    #[test]
    fn shortest_is_the_minimum_of_all_words(a in pose(), b in pose(), r in radius()) {
        let rs_all = reeds_shepp_all(&a, &b, r);
        prop_assert!(!rs_all.is_empty());
        let rs_min = rs_all.iter().map(Curve::length_m).fold(f64::INFINITY, f64::min);
        for c in &rs_all {
            assert_reaches(c, &a, &b);
        }
        let rs = reeds_shepp_length(&a, &b, r);
        let rs_curve = reeds_shepp_shortest(&a, &b, r).map(|c| c.length_m()).unwrap_or(f64::NAN);
        prop_assert!((rs - rs_min).abs() <= 1e-12 * (r + rs_min), "{rs} vs {rs_min}");
        prop_assert!((rs_curve - rs_min).abs() <= 1e-12 * (r + rs_min));
        let du_min = dubins_all(&a, &b, r).iter().map(Curve::length_m).fold(f64::INFINITY, f64::min);
        let du = dubins_length(&a, &b, r);
        prop_assert!((du - du_min).abs() <= 1e-12 * (r + du_min), "{du} vs {du_min}");
    }

    #[test]
    fn bounded_length_is_exact_or_infinite(a in pose(), b in pose(), r in radius(), f in 0.5..1.5f64) {
        let l = reeds_shepp_length(&a, &b, r);
        let bound = l * f;
        let lb = reeds_shepp_length_bounded(&a, &b, r, bound);
        if f >= 1.0 {
            prop_assert_eq!(lb, l);
        } else if l * f < l * (1.0 - 1e-9) {
            prop_assert_eq!(lb, f64::INFINITY);
        }
    }

    #[test]
    fn pose_at_is_continuous_and_matches_samples(a in pose(), b in pose(), r in radius()) {
        let c = reeds_shepp_shortest(&a, &b, r).expect("valid input");
        for smp in c.sample(&a, 0.5 * r) {
            let p = c.pose_at(&a, smp.s_m);
            prop_assert!((p.x - smp.pose.x).hypot(p.y - smp.pose.y) <= 1e-9 * (1.0 + c.length_m()));
            let q = c.pose_at(&a, smp.s_m + 1e-7 * r);
            prop_assert!((p.x - q.x).hypot(p.y - q.y) <= 1.1e-7 * r + 1e-12);
        }
    }
}

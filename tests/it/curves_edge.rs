//! Edge cases of issue 3: no NaN, no panic, exact endpoints.

use std::f64::consts::PI;

use kinoplan::Pose2;
use kinoplan::curves::{
    CurveError, CurveModel, dubins_length, dubins_shortest, reeds_shepp_length,
    reeds_shepp_shortest, steer,
};
use kinoplan::geom::angle_diff;

/// Checks both models for one query: finite lengths equal to the curves' lengths, endpoint
/// within 1e-9 (1 + length) m plus the rounding of the world coordinates, 1e-9 rad.
fn check(a: Pose2, b: Pose2, r: f64) -> (f64, f64) {
    let ulp = 4.0 * f64::EPSILON * a.x.abs().max(a.y.abs()).max(b.x.abs()).max(b.y.abs());
    let mut out = [0.0; 2];
    for (i, c) in [dubins_shortest(&a, &b, r), reeds_shepp_shortest(&a, &b, r)]
        .into_iter()
        .enumerate()
    {
        let c = c.expect("valid input");
        let l = c.length_m();
        assert!(l.is_finite() && l >= 0.0, "{l}");
        let fast = if i == 0 {
            dubins_length(&a, &b, r)
        } else {
            reeds_shepp_length(&a, &b, r)
        };
        assert!((fast - l).abs() <= 1e-12 * (l + r), "{fast} vs {l}");
        for s in c.sample(&a, (l / 50.0).max(r * 1e-3)) {
            assert!(s.pose.is_finite() && s.s_m.is_finite() && s.kappa_per_m.is_finite());
        }
        let e = c.end_pose(&a);
        let dp = (e.x - b.x).hypot(e.y - b.y);
        assert!(
            dp <= 1e-9 * (1.0 + l) + ulp,
            "{} {a:?}->{b:?} r={r}: {dp} m",
            c.word
        );
        let dh = angle_diff(e.theta, b.theta).abs();
        assert!(dh <= 1e-9, "{} {a:?}->{b:?}: {dh} rad", c.word);
        out[i] = l;
    }
    (out[0], out[1])
}

#[test]
fn start_equals_goal_has_length_zero() {
    for p in [
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(-3.0, 7.5, PI),
        Pose2::new(1e9, -1e9, -2.0),
    ] {
        assert_eq!(check(p, p, 1.5), (0.0, 0.0));
    }
}

#[test]
fn same_position_other_heading() {
    for k in (1..24).filter(|&k| k != 12) {
        let th = -PI + k as f64 * PI / 12.0;
        let (du, rs) = check(
            Pose2::new(2.0, 3.0, 0.3),
            Pose2::new(2.0, 3.0, 0.3 + th),
            1.0,
        );
        assert!(rs > 0.0 && du >= rs);
        // Turning on the spot needs at least the heading change in arc length.
        assert!(rs >= angle_diff(th, 0.0).abs() - 1e-12);
    }
}

#[test]
fn tiny_displacements() {
    let r = 1.0;
    // Straight ahead: a straight line of 1e-9 m.
    let (du, rs) = check(Pose2::new(0.0, 0.0, 0.0), Pose2::new(1e-9, 0.0, 0.0), r);
    assert!(
        (du - 1e-9).abs() < 1e-18 && (rs - 1e-9).abs() < 1e-18,
        "{du} {rs}"
    );
    // Straight behind: Reeds-Shepp reverses 1e-9 m, Dubins must loop round (about 2 pi R).
    let (du, rs) = check(Pose2::new(0.0, 0.0, 0.0), Pose2::new(-1e-9, 0.0, 0.0), r);
    assert!((rs - 1e-9).abs() < 1e-18, "{rs}");
    assert!(du > 2.0 * PI - 1e-6, "{du}");
    // Sideways and in world coordinates.
    for k in 0..16 {
        let a = k as f64 * PI / 8.0;
        let p = Pose2::new(4.0, -2.0, 0.7);
        check(
            p,
            Pose2::new(4.0 + 1e-9 * a.cos(), -2.0 + 1e-9 * a.sin(), 0.7),
            r,
        );
        check(
            p,
            Pose2::new(4.0 + 1e-9 * a.cos(), -2.0 + 1e-9 * a.sin(), 0.7 + 1e-9),
            r,
        );
    }
}

#[test]
fn antipodal_headings() {
    for (x, y) in [
        (0.0, 0.0),
        (0.0, 2.0),
        (0.0, -2.0),
        (3.0, 0.0),
        (-3.0, 1.0),
        (1e-9, 0.0),
    ] {
        for th0 in [0.0, PI, -PI, PI / 2.0] {
            let (du, rs) = check(Pose2::new(0.0, 0.0, th0), Pose2::new(x, y, th0 + PI), 1.0);
            assert!(rs <= du + 1e-12);
        }
    }
    // Half circle to the left is exact for both.
    let (du, rs) = check(Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 2.0, PI), 1.0);
    assert!(
        (du - PI).abs() < 1e-12 && (rs - PI).abs() < 1e-12,
        "{du} {rs}"
    );
}

#[test]
fn far_goals_cost_about_the_distance() {
    for r in [1e-3, 1.0, 1e3] {
        let d = 1e4 * r;
        for k in 0..8 {
            let a = k as f64 * PI / 4.0 + 0.1;
            let (du, rs) = check(
                Pose2::new(0.0, 0.0, 0.0),
                Pose2::new(d * a.cos(), d * a.sin(), -a),
                r,
            );
            // At most the distance plus a few turns of the radius.
            assert!(
                du <= d + 4.0 * PI * r && rs <= d + 2.0 * PI * r,
                "{du} {rs} {d}"
            );
        }
    }
}

#[test]
fn radii_from_a_millimetre_to_a_kilometre() {
    for e in -3..=3 {
        let r = 10f64.powi(e);
        let (du, rs) = check(
            Pose2::new(r, -r, 0.4),
            Pose2::new(-2.0 * r, 3.0 * r, 2.5),
            r,
        );
        // Both scale with the radius: compare with radius 1.
        let (du1, rs1) = check(Pose2::new(1.0, -1.0, 0.4), Pose2::new(-2.0, 3.0, 2.5), 1.0);
        assert!((du / r - du1).abs() < 1e-9 * du1 && (rs / r - rs1).abs() < 1e-9 * rs1);
    }
}

#[test]
fn coordinates_near_1e9_give_the_same_lengths_as_near_0() {
    for (dx, dy, dth) in [(3.0, 4.0, 1.0), (-5.0, 0.5, -2.5), (0.25, -0.5, PI)] {
        let (du0, rs0) = check(
            Pose2::new(0.0, 0.0, 0.2),
            Pose2::new(dx, dy, 0.2 + dth),
            1.5,
        );
        let o = 1e9;
        let (du, rs) = check(
            Pose2::new(o, -o, 0.2),
            Pose2::new(o + dx, -o + dy, 0.2 + dth),
            1.5,
        );
        assert!(
            (du - du0).abs() < 1e-6 && (rs - rs0).abs() < 1e-6,
            "{du} {du0} {rs} {rs0}"
        );
    }
}

#[test]
fn invalid_input_is_an_error_not_a_panic() {
    let p = Pose2::default();
    let q = Pose2::new(1.0, 1.0, 1.0);
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            steer(CurveModel::Dubins, &p, &q, r),
            Err(CurveError::BadRadius { .. })
        ));
        assert!(dubins_shortest(&p, &q, r).is_none());
        assert_eq!(reeds_shepp_length(&p, &q, r), f64::INFINITY);
    }
    let bad = Pose2::new(f64::NAN, 0.0, 0.0);
    let e = steer(CurveModel::ReedsShepp, &p, &bad, 1.0);
    assert!(
        matches!(e, Err(CurveError::NonFinitePose { which: "goal", .. })),
        "{e:?}"
    );
    assert!(reeds_shepp_shortest(&bad, &p, 1.0).is_none());
    assert_eq!(
        dubins_length(&p, &Pose2::new(0.0, 0.0, f64::INFINITY), 1.0),
        f64::INFINITY
    );
}

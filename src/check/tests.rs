//! Unit tests of the reconstruction and the grouping of violations.

use super::*;
use crate::motion::{StepReading as Step, read_step};
use report::Collector;

/// Reconstructs the motion from `a` to `b` with the one reading of [`crate::motion::read_step`];
/// `hint` is the gear the robot must keep, if any (see [`LOOP_RADIUS_FACTOR`]).
fn reconstruct(
    a: &Pose2,
    b: &Pose2,
    hint: Option<Motion>,
    loop_radius_m: f64,
    o: &CheckOptions,
) -> Step {
    read_step(
        a,
        b,
        &ReadingOptions {
            position_tolerance_m: o.position_tolerance_m,
            heading_noise_rad: o.heading_noise_rad,
            gear: hint,
            loop_radius_m,
        },
    )
}

#[test]
fn reconstruction_of_an_arc_and_its_long_reading() {
    let o = CheckOptions::default();
    let r = 2.0;
    let a = Pose2::new(0.0, 0.0, 0.0);
    // Forward left arc of 4 rad (229 degrees).
    let b = Pose2::new(r * 4f64.sin(), r * (1.0 - 4f64.cos()), 4.0).normalized();
    match reconstruct(&a, &b, None, 0.0, &o) {
        Step::Drive {
            sigma,
            kappa_per_m,
            length_m,
            lateral_m,
            ..
        } => {
            // Short reading: the rest of the circle in reverse.
            assert_eq!(sigma, -1.0);
            assert!((kappa_per_m - 0.5).abs() < 1e-12);
            assert!((length_m - r * (std::f64::consts::TAU - 4.0)).abs() < 1e-12);
            assert!(lateral_m.abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    match reconstruct(&a, &b, Some(Motion::Forward), 0.0, &o) {
        Step::Drive {
            sigma,
            kappa_per_m,
            length_m,
            ..
        } => {
            assert_eq!(sigma, 1.0);
            assert!((kappa_per_m - 0.5).abs() < 1e-12);
            assert!((length_m - 4.0 * r).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn reconstruction_of_straights_rotations_and_offsets() {
    let o = CheckOptions::default();
    let a = Pose2::new(1.0, 2.0, 0.5);
    let (s, c) = 0.5f64.sin_cos();
    // 0.3 m backwards along the heading.
    let b = Pose2::new(1.0 - 0.3 * c, 2.0 - 0.3 * s, 0.5);
    match reconstruct(&a, &b, None, 0.0, &o) {
        Step::Drive {
            sigma,
            length_m,
            kappa_per_m,
            lateral_m,
            ..
        } => {
            assert_eq!(sigma, -1.0);
            assert!((length_m - 0.3).abs() < 1e-12);
            assert!(kappa_per_m.abs() < 1e-12 && lateral_m.abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // A forward-only robot keeps reading it as reverse: the circle would be infinite.
    assert!(matches!(
        reconstruct(&a, &b, Some(Motion::Forward), 5.0, &o),
        Step::Drive { sigma, .. } if sigma < 0.0
    ));
    // 0.1 m forward and 0.02 m to the left, heading unchanged: a lateral offset.
    let b = Pose2::new(1.0 + 0.1 * c - 0.02 * s, 2.0 + 0.1 * s + 0.02 * c, 0.5);
    match reconstruct(&a, &b, None, 0.0, &o) {
        Step::Drive { lateral_m, .. } => assert!((lateral_m - 0.02).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    // Same position: a rotation (shortest way), or nothing.
    let b = Pose2::new(1.0, 2.0, 0.5 - 3.0);
    assert_eq!(
        reconstruct(&a, &b, None, 0.0, &o),
        Step::Rotate { angle_rad: -3.0 }
    );
    assert_eq!(reconstruct(&a, &a, None, 0.0, &o), Step::Still);
}

#[test]
fn grouping_merges_consecutive_runs() {
    let mut c = Collector::default();
    for i in [3, 4, 5, 9] {
        c.push(
            ViolationKind::LateralMotion,
            i,
            i as f64,
            0.01 * i as f64,
            0.002,
            "m",
            None,
            String::new(),
        );
    }
    let v = c.finish(false);
    assert_eq!(v.len(), 2);
    assert_eq!((v[0].index, v[0].count, v[0].end_index), (3, 3, 5));
    assert_eq!(v[0].worst_index, 5);
    assert!((v[0].value - 0.05).abs() < 1e-15);
    assert_eq!((v[1].index, v[1].count), (9, 1));
    assert_eq!(v[0].label, Label::PlanningError);
}

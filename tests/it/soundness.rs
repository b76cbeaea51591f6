//! Soundness of the two collision methods (issue 14): the regressions of the holes found in
//! the planner's swept check and the checker, and a small seeded campaign of both methods on
//! synthetic maps (the large one on real maps is in the shared-data suite).

use crate::common::campaign;

use kinoplan::Pose2;
use kinoplan::check::{
    CheckOptions, IndependentVerdict, ViolationKind, check_motion_independent, check_path,
};
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::World;
use kinoplan::map::synthetic::structured_map;
use kinoplan::motion::Primitive;
use kinoplan::path::TimedPose;
use kinoplan::robot::Robot;

fn hole1_robot() -> Robot {
    Robot::from_toml_str(
        r#"name = "hole-1"
        model = "diff-drive"
        footprint_m = [[-0.3, -0.2], [0.5, -0.2], [0.5, 0.2], [-0.3, 0.2]]
        [diff_drive]
        wheel_radius_m = 0.1
        track_width_m = 0.4
        max_wheel_speed_radps = 10.0
        max_wheel_accel_radps2 = 10.0
        reverse = true"#,
        "<test>",
    )
    .expect("robot")
}

fn at(x: f64, y: f64, theta: f64) -> TimedPose {
    TimedPose {
        pose: Pose2::new(x, y, theta),
        t_s: None,
    }
}

/// Hole 1: an axis-aligned straight whose end pose overlaps the one occupied cell by 2 cm.
/// parry2d-f64 0.25.3's cuboid-cuboid distance put the footprint 0.38 m away when it was
/// 12 mm away, so the swept check stepped over the cell and the checker passed the path.
#[test]
fn regression_axis_aligned_straight_ending_in_a_cell_is_a_collision() {
    let robot = hole1_robot();
    let world = campaign::one_cell_world();
    let checker =
        CollisionChecker::new(&world, &robot.footprint, CollisionOptions::default()).unwrap();
    let start = Pose2::new(5.119, 5.82, 0.0);
    let straight = Primitive::Straight { length_m: 0.438 };
    // The planner's swept check.
    assert!(!checker.check_motion(&start, &straight).is_free());
    // The checker's own method.
    assert!(matches!(
        check_motion_independent(&checker, &robot.footprint, &start, &straight, 1e-3),
        IndependentVerdict::Collides {
            kind: ViolationKind::Collision,
            ..
        }
    ));
    // The path check.
    let path = [at(5.119, 5.82, 0.0), at(5.557, 5.82, 0.0)];
    let report = check_path(&robot, &checker, &path, None, &CheckOptions::default()).unwrap();
    assert!(!report.feasible);
    assert_eq!(report.first().unwrap().kind, ViolationKind::Collision);
    let clearance = report.margins.min_clearance_m.unwrap();
    assert!((clearance + 0.02).abs() < 1e-3, "min clearance {clearance}");
}

/// Hole 8: a rotation in place with a true clearance of 10 mm reported its clearance as a loose
/// lower bound (0.66 mm); the report is now within 1 mm of the true minimum.
#[test]
fn regression_rotation_clearance_is_within_a_millimetre() {
    let robot = hole1_robot();
    let world = campaign::one_cell_world();
    let checker =
        CollisionChecker::new(&world, &robot.footprint, CollisionOptions::default()).unwrap();
    // The cell's nearest corner (6.0, 6.0) is at distance rho from the pivot; the corner of the
    // footprint farthest from the pivot is at hypot(0.5, 0.2) = 0.5385 m. Place the pivot so
    // that the sweep of that corner passes 10 mm from the cell corner.
    let r = 0.5f64.hypot(0.2);
    let rho = r + 0.010;
    let c = 6.0 - rho / 2f64.sqrt();
    // Rotate from heading -3pi/4 ... the farthest corner sweeps the circle of radius r about the
    // pivot, so at the heading that points it at the cell corner the gap is exactly 10 mm.
    let phi = 0.2f64.atan2(0.5); // the corner's angle in the body frame
    let toward = std::f64::consts::FRAC_PI_4; // direction from pivot to the cell corner
    let theta_touch = toward - phi;
    let path = [at(c, c, theta_touch - 0.6), at(c, c, theta_touch + 0.6)];
    let true_min = checker.clearance_m(&Pose2::new(c, c, theta_touch));
    assert!((true_min - 0.010).abs() < 1e-6, "set-up: {true_min}");
    let report = check_path(&robot, &checker, &path, None, &CheckOptions::default()).unwrap();
    assert!(report.feasible, "{:?}", report.violations);
    let got = report.margins.min_clearance_m.unwrap();
    assert!(
        got >= true_min - 1e-12 && got <= true_min + 1e-3,
        "reported {got}, true {true_min}"
    );
}

/// Coordinates near 1e9 m: the same verdicts as the same scene near the origin.
#[test]
fn the_checker_gives_the_same_verdict_far_from_the_origin() {
    let robot = hole1_robot();
    let world = campaign::one_cell_world();
    let far = campaign::shifted(&world, 1e9);
    let near_c =
        CollisionChecker::new(&world, &robot.footprint, CollisionOptions::default()).unwrap();
    let far_c = CollisionChecker::new(&far, &robot.footprint, CollisionOptions::default()).unwrap();
    for (dx, expect) in [(0.438, false), (0.30, true)] {
        let path = [at(5.119, 5.82, 0.0), at(5.119 + dx, 5.82, 0.0)];
        let far_path = [
            at(1e9 + 5.119, 1e9 + 5.82, 0.0),
            at(1e9 + 5.119 + dx, 1e9 + 5.82, 0.0),
        ];
        let a = check_path(&robot, &near_c, &path, None, &CheckOptions::default()).unwrap();
        let b = check_path(&robot, &far_c, &far_path, None, &CheckOptions::default()).unwrap();
        assert_eq!(a.feasible, expect);
        assert_eq!(b.feasible, expect);
    }
}

fn campaign_on(world: &World, per_family: usize, seed: u64) -> campaign::Counts {
    let mut total = campaign::Counts::default();
    for (name, fp, r_min) in campaign::footprints() {
        println!("{name}:");
        let c = campaign::run(world, &fp, r_min, per_family, seed, 1e9);
        total.add(&c);
    }
    total
}

#[test]
fn campaign_on_the_one_cell_map() {
    let c = campaign_on(&campaign::one_cell_world(), 400, 14);
    println!("{}", c.line("one-cell map"));
    assert!(c.failures.is_empty(), "{:#?}", c.failures);
    assert!(
        c.both_hit > 0 && c.both_free > 0,
        "the campaign must exercise both verdicts"
    );
}

#[test]
fn campaign_on_a_structured_map() {
    // With a band of unknown cells, which block (allow_unknown is off).
    let mut grid = structured_map(7);
    grid.fill_rect_m(8.0, 2.0, 9.0, 18.0, kinoplan::map::Cell::Unknown);
    let world = World::from_grid(grid);
    let c = campaign_on(&world, 300, 15);
    println!("{}", c.line("structured map"));
    assert!(c.failures.is_empty(), "{:#?}", c.failures);
    assert!(c.both_hit > 0 && c.both_free > 0);
}

/// A disk driving into unknown cells (found while replacing the checker's method: the
/// capsule test counted only occupied cells as blocking).
#[test]
fn regression_a_disk_sweep_into_unknown_space_is_caught() {
    let fp = kinoplan::Footprint::circle(0.105).unwrap();
    let mut g =
        kinoplan::map::OccupancyGrid::new(100, 40, 0.05, [0.0, 0.0], kinoplan::map::Cell::Free)
            .unwrap();
    g.fill_rect_m(3.0, 0.0, 3.5, 2.0, kinoplan::map::Cell::Unknown);
    let world = World::from_grid(g);
    let c = CollisionChecker::new(&world, &fp, CollisionOptions::default()).unwrap();
    let v = check_motion_independent(
        &c,
        &fp,
        &Pose2::new(2.85, 1.0, 0.0),
        &Primitive::Straight { length_m: 0.05 },
        1e-3,
    );
    assert!(matches!(
        v,
        IndependentVerdict::Collides {
            kind: ViolationKind::UnknownSpace,
            ..
        }
    ));
}

//! Collision checker: exactness of the fast pose path against plain parry queries, soundness
//! of swept checks against dense references, adversarial cases a sampled check misses, causes,
//! clearance, and precision far from the origin.

use std::f64::consts::{FRAC_PI_2, PI};

use kinoplan::collision::{
    CollisionChecker, CollisionOptions, HitCause, MotionVerdict, PoseVerdict,
};
use kinoplan::map::synthetic::{SplitMix64, structured_map};
use kinoplan::map::{Cell, OccupancyGrid, PolygonObstacle, World};
use kinoplan::motion::Primitive;
use kinoplan::{Footprint, Pose2};

use parry2d_f64::math::{Isometry, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::{Compound, Cuboid, SharedShape};

fn study_footprint() -> Footprint {
    Footprint::rectangle(0.2, 0.5, 0.225, 0.225).expect("valid rectangle")
}

fn checker(world: &World, fp: &Footprint) -> CollisionChecker {
    CollisionChecker::new(world, fp, CollisionOptions::default()).expect("checker builds")
}

fn empty_grid(w: usize, h: usize) -> OccupancyGrid {
    OccupancyGrid::new(w, h, 0.05, [0.0, 0.0], Cell::Free).expect("grid")
}

/// Plain parry reference: one cuboid per blocked cell, footprint cuboid, closed bounds test.
struct ParryReference {
    cells: Compound,
    half: Vector<f64>,
    centre: [f64; 2],
    corners: Vec<[f64; 2]>,
    extent: [f64; 2],
}

impl ParryReference {
    fn new(grid: &OccupancyGrid, rear: f64, front: f64, half_w: f64) -> Self {
        let h = grid.resolution_m();
        let mut parts = Vec::new();
        for row in 0..grid.height() {
            for col in 0..grid.width() {
                if grid.cell(col, row) == Some(Cell::Occupied) {
                    parts.push((
                        Isometry::translation((col as f64 + 0.5) * h, (row as f64 + 0.5) * h),
                        SharedShape::cuboid(h / 2.0, h / 2.0),
                    ));
                }
            }
        }
        ParryReference {
            cells: Compound::new(parts),
            half: Vector::new((rear + front) / 2.0, half_w),
            centre: [(front - rear) / 2.0, 0.0],
            corners: vec![
                [-rear, -half_w],
                [front, -half_w],
                [front, half_w],
                [-rear, half_w],
            ],
            extent: grid.extent_m(),
        }
    }

    fn is_free(&self, p: &Pose2) -> bool {
        let (s, c) = p.theta.sin_cos();
        for q in &self.corners {
            let x = p.x + c * q[0] - s * q[1];
            let y = p.y + s * q[0] + c * q[1];
            if x < 0.0 || y < 0.0 || x > self.extent[0] || y > self.extent[1] {
                return false;
            }
        }
        let iso = Isometry::new(Vector::new(p.x, p.y), p.theta)
            * Isometry::translation(self.centre[0], self.centre[1]);
        let hit = query::intersection_test(
            &Isometry::identity(),
            &self.cells,
            &iso,
            &Cuboid::new(self.half),
        )
        .expect("supported pair");
        !hit
    }
}

#[test]
fn fast_pose_path_agrees_with_plain_parry_on_random_poses() {
    let grid = structured_map(7);
    let (occ, _, _) = grid.counts();
    assert!((1500..2600).contains(&occ), "occupied cells {occ}");
    let reference = ParryReference::new(&grid, 0.2, 0.5, 0.225);
    let world = World::from_grid(grid);
    let cc = checker(&world, &study_footprint());
    let mut rng = SplitMix64::new(42);
    let mut colliding = 0;
    let mut stats = kinoplan::collision::CollisionStats::default();
    let n = 4000;
    for _ in 0..n {
        let p = Pose2::new(
            rng.range(-0.3, 20.3),
            rng.range(-0.3, 20.3),
            rng.range(-PI, PI),
        );
        let (fast, work) = cc.is_pose_free_counted(&p);
        stats += work;
        assert_eq!(fast, cc.is_pose_free(&p), "pose {p:?}");
        assert_eq!(fast, reference.is_free(&p), "pose {p:?}");
        assert_eq!(fast, cc.is_pose_free_exact(&p), "pose {p:?}");
        assert_eq!(fast, cc.check_pose(&p) == PoseVerdict::Free, "pose {p:?}");
        if !fast {
            colliding += 1;
        }
    }
    // Both outcomes are exercised (the study's map has ~18 % colliding poses plus the rim).
    assert!(
        colliding > n / 20 && colliding < n / 2,
        "colliding {colliding}"
    );
    // n counted fast checks; most are decided by the distance field.
    assert_eq!(stats.pose_checks, n as u64);
    assert!(stats.exact_pose_checks < n as u64 / 2, "{stats:?}");
}

#[test]
fn non_convex_and_circle_footprints_agree_with_exact_queries() {
    let grid = structured_map(11);
    let world = World::from_grid(grid).with_polygon(
        PolygonObstacle::new(
            vec![
                [3.0, 3.0],
                [6.0, 3.0],
                [6.0, 4.0],
                [4.0, 4.0],
                [4.0, 6.0],
                [3.0, 6.0],
            ],
            "test",
            "l",
        )
        .expect("L polygon"),
    );
    let l_shape = Footprint::polygon(vec![
        [-0.3, -0.3],
        [0.6, -0.3],
        [0.6, 0.0],
        [0.0, 0.0],
        [0.0, 0.4],
        [-0.3, 0.4],
    ])
    .expect("L footprint");
    let circle = Footprint::circle(0.3).expect("circle");
    for fp in [l_shape, circle] {
        let cc = checker(&world, &fp);
        let mut rng = SplitMix64::new(5);
        let mut both = [0, 0];
        for _ in 0..2500 {
            let p = Pose2::new(
                rng.range(0.0, 20.0),
                rng.range(0.0, 20.0),
                rng.range(-PI, PI),
            );
            let fast = cc.is_pose_free(&p);
            assert_eq!(fast, cc.is_pose_free_exact(&p), "{fp:?} at {p:?}");
            both[fast as usize] += 1;
        }
        assert!(both[0] > 100 && both[1] > 100, "{both:?}");
    }
}

/// Dense reference for a motion: exact pose checks every `step_m` of point motion.
fn dense_first_hit(
    cc: &CollisionChecker,
    start: &Pose2,
    prim: &Primitive,
    v_max: f64,
) -> Option<f64> {
    let total = prim.signed_extent().abs();
    let sign = prim.signed_extent().signum();
    let n = ((total * v_max) / 0.002).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| total * i as f64 / n as f64)
        .find(|&u| !cc.is_pose_free_exact(&prim.pose_at(start, sign * u)))
}

#[test]
fn swept_checks_never_miss_a_dense_reference_hit() {
    let world = World::from_grid(structured_map(3));
    sweep_against_dense_reference(&world, &study_footprint(), 200, 99);
}

#[test]
fn swept_checks_of_non_convex_and_circular_footprints_against_polygons_never_miss() {
    let tri = PolygonObstacle::new(vec![[4.0, 4.0], [7.0, 4.5], [5.0, 7.0]], "t", "tri")
        .expect("triangle");
    let comb = PolygonObstacle::new(
        vec![
            [10.0, 10.0],
            [14.0, 10.0],
            [14.0, 13.0],
            [13.0, 11.0],
            [12.0, 13.0],
            [11.0, 11.0],
            [10.0, 13.0],
        ],
        "t",
        "comb",
    )
    .expect("comb");
    let world = World::from_grid(structured_map(5))
        .with_polygon(tri)
        .with_polygon(comb);
    let l_shape = Footprint::polygon(vec![
        [-0.3, -0.3],
        [0.6, -0.3],
        [0.6, 0.0],
        [0.0, 0.0],
        [0.0, 0.4],
        [-0.3, 0.4],
    ])
    .expect("L footprint");
    sweep_against_dense_reference(&world, &l_shape, 80, 7);
    let offset_disk = Footprint::circle(0.25).expect("circle");
    sweep_against_dense_reference(&world, &offset_disk, 80, 8);
}

fn sweep_against_dense_reference(world: &World, fp: &Footprint, n: usize, seed: u64) {
    let cc = checker(world, fp);
    let r_max = fp.max_radius_m();
    let mut rng = SplitMix64::new(seed);
    let (mut hits, mut frees) = (0, 0);
    for i in 0..n {
        let start = loop {
            let p = Pose2::new(
                rng.range(1.0, 19.0),
                rng.range(1.0, 19.0),
                rng.range(-PI, PI),
            );
            if cc.is_pose_free(&p) {
                break p;
            }
        };
        let dir = if rng.next_f64() < 0.25 { -1.0 } else { 1.0 };
        let prim = match i % 10 {
            0 => Primitive::Rotate {
                angle_rad: rng.range(-PI, PI),
            },
            1 | 2 => Primitive::Straight {
                length_m: dir * rng.range(0.5, 2.0),
            },
            _ => Primitive::Arc {
                curvature_per_m: rng.range(-1.5, 1.5),
                length_m: dir * rng.range(0.5, 2.0),
            },
        };
        let v_max = match prim {
            Primitive::Rotate { .. } => r_max,
            Primitive::Straight { .. } => 1.0,
            Primitive::Arc {
                curvature_per_m, ..
            } => 1.0 + curvature_per_m.abs() * r_max,
        };
        let dense = dense_first_hit(&cc, &start, &prim, v_max);
        match cc.check_motion(&start, &prim) {
            MotionVerdict::Free { min_clearance_m } => {
                assert!(
                    dense.is_none(),
                    "missed hit at {dense:?}: {start:?} {prim:?}"
                );
                assert!(min_clearance_m >= 0.0);
                frees += 1;
            }
            MotionVerdict::Hit { at, pose, cause } => {
                assert_ne!(cause, HitCause::Unknown);
                // A reported hit is a pose closer than the tolerance to an obstacle (a real
                // contact, or a near miss).
                assert!(
                    cc.clearance_m(&pose) < CollisionOptions::default().tolerance_m,
                    "false hit {start:?} {prim:?} at {at}"
                );
                assert!(at.abs() <= prim.signed_extent().abs() + 1e-12);
                assert!(at * prim.signed_extent() >= 0.0);
                if let Some(u) = dense {
                    // The first contact is found no later than the dense reference's
                    // (up to its 2 mm grain and the tolerance step).
                    assert!(at.abs() <= u + 0.003, "hit at {at} after reference {u}");
                }
                hits += 1;
            }
        }
    }
    assert!(hits > n / 10 && frees > n / 10, "hits {hits} frees {frees}");
}

/// A sampled check at a fixed spacing, as a naive planner would do it.
fn sampled_free(cc: &CollisionChecker, start: &Pose2, prim: &Primitive, samples: usize) -> bool {
    let e = prim.signed_extent();
    (0..=samples).all(|i| cc.is_pose_free(&prim.pose_at(start, e * i as f64 / samples as f64)))
}

#[test]
fn one_cell_wall_between_two_samples_is_hit() {
    let mut grid = empty_grid(200, 100);
    for row in 0..100 {
        grid.set_cell(100, row, Cell::Occupied); // x in [5.00, 5.05]
    }
    let world = World::from_grid(grid);
    let fp = Footprint::rectangle(0.01, 0.01, 0.01, 0.01).expect("2 cm square");
    let cc = checker(&world, &fp);
    let start = Pose2::new(4.065, 2.5, 0.0);
    let prim = Primitive::Straight { length_m: 2.0 };
    assert!(
        sampled_free(&cc, &start, &prim, 20),
        "the 10 cm sampling should miss the wall"
    );
    match cc.check_motion(&start, &prim) {
        MotionVerdict::Hit { at, cause, .. } => {
            assert_eq!(cause, HitCause::Obstacle);
            // The front face (x + 0.01) reaches the wall at x = 5.0: s = 0.925.
            assert!((at - 0.925).abs() <= 1.5e-3, "at {at}");
        }
        v => panic!("wall missed: {v:?}"),
    }
    // Reverse into the same wall from the other side.
    let back = Pose2::new(6.065, 2.5, 0.0);
    let rev = Primitive::Straight { length_m: -2.0 };
    assert!(sampled_free(&cc, &back, &rev, 20));
    match cc.check_motion(&back, &rev) {
        // The rear face (x - 0.01) reaches x = 5.05: s = -1.005.
        MotionVerdict::Hit { at, .. } => assert!((at + 1.005).abs() <= 1.5e-3, "at {at}"),
        v => panic!("wall missed in reverse: {v:?}"),
    }
}

#[test]
fn long_car_rotating_past_a_corner_is_hit_although_both_ends_are_free() {
    let mut grid = empty_grid(300, 300);
    // Pivot at (5, 5); corner of an L-shaped wall at radius 3.68 m, 45 degrees. The arms run
    // away from the pivot.
    // The corner is the lower-left corner of cell (160, 160), at (8, 8).
    let a = 3.68 / 2f64.sqrt();
    let pivot = Pose2::new(8.0 - a, 8.0 - a, 0.0);
    for k in 0..40 {
        grid.set_cell(160 + k, 160, Cell::Occupied);
        grid.set_cell(160, 160 + k, Cell::Occupied);
    }
    let world = World::from_grid(grid);
    let car = Footprint::rectangle(0.9, 3.6, 0.85, 0.85).expect("compact car");
    let cc = checker(&world, &car);
    let prim = Primitive::Rotate {
        angle_rad: FRAC_PI_2,
    };
    assert!(cc.is_pose_free(&pivot));
    assert!(cc.is_pose_free(&prim.end_pose(&pivot)));
    assert!(
        sampled_free(&cc, &pivot, &prim, 18),
        "5-degree sampling should miss the corner"
    );
    match cc.check_motion(&pivot, &prim) {
        MotionVerdict::Hit { at, pose, cause } => {
            assert_eq!(cause, HitCause::Obstacle);
            assert!(cc.clearance_m(&pose) < CollisionOptions::default().tolerance_m);
            assert!(at > 0.45 && at < 0.62, "first contact at {at} rad");
        }
        v => panic!("corner missed: {v:?}"),
    }
    // Clockwise from 90 degrees back to 0 meets the other side of the window first.
    let back = Pose2::new(pivot.x, pivot.y, FRAC_PI_2);
    match cc.check_motion(
        &back,
        &Primitive::Rotate {
            angle_rad: -FRAC_PI_2,
        },
    ) {
        MotionVerdict::Hit { at, .. } => assert!(at < -0.45 && at > -0.62, "at {at}"),
        v => panic!("corner missed clockwise: {v:?}"),
    }
}

#[test]
fn thin_diagonal_wall_stops_a_crossing_motion() {
    let mut grid = empty_grid(200, 200);
    for i in 20..180 {
        grid.set_cell(i, i, Cell::Occupied); // cells touch only at their corners
    }
    let world = World::from_grid(grid);
    let fp = Footprint::rectangle(0.03, 0.03, 0.03, 0.03).expect("6 cm square");
    let cc = checker(&world, &fp);
    // Cross the diagonal at 45 degrees to it, through a corner-to-corner joint.
    // The motion crosses the line x = y at (5, 5) after 1.5 m; samples every 0.2 m land
    // 0.1 m either side of it.
    let start = Pose2::new(
        5.0 + 1.5 / 2f64.sqrt(),
        5.0 - 1.5 / 2f64.sqrt(),
        3.0 * PI / 4.0,
    );
    let prim = Primitive::Straight { length_m: 2.0 };
    assert!(
        sampled_free(&cc, &start, &prim, 10),
        "20 cm sampling should jump the wall"
    );
    assert!(matches!(
        cc.check_motion(&start, &prim),
        MotionVerdict::Hit {
            cause: HitCause::Obstacle,
            ..
        }
    ));
    // Along the wall, parallel and 0.3 m away, it is free.
    let along = Pose2::new(6.0 + 0.3 / 2f64.sqrt(), 6.0 - 0.3 / 2f64.sqrt(), PI / 4.0);
    assert!(
        cc.check_motion(&along, &Primitive::Straight { length_m: 2.0 })
            .is_free()
    );
}

#[test]
fn footprint_fitting_within_one_centimetre_passes_and_a_wider_one_does_not() {
    // Corridor: free rows y in [1.00, 1.50] (10 cells), walls above and below.
    let mut grid = empty_grid(200, 60);
    grid.fill_rect_m(0.0, 0.0, 10.0, 0.999, Cell::Occupied);
    grid.fill_rect_m(0.0, 1.501, 10.0, 3.0, Cell::Occupied);
    let world = World::from_grid(grid);
    let fits = Footprint::rectangle(0.3, 0.3, 0.24, 0.24).expect("0.48 m wide");
    let cc = checker(&world, &fits);
    let start = Pose2::new(1.0, 1.25, 0.0);
    match cc.check_motion(&start, &Primitive::Straight { length_m: 7.0 }) {
        MotionVerdict::Free { min_clearance_m } => {
            assert!(
                min_clearance_m <= 0.0101 && min_clearance_m > 0.0,
                "{min_clearance_m}"
            );
        }
        v => panic!("1 cm fit rejected: {v:?}"),
    }
    assert!((cc.clearance_m(&start) - 0.01).abs() < 1e-9);
    // A 1 mm heading error on a 0.6 m body still fits; a 5 degree one does not.
    assert!(cc.is_pose_free(&Pose2::new(1.0, 1.25, 0.001)));
    assert!(!cc.is_pose_free(&Pose2::new(1.0, 1.25, 0.09)));
    // An arc that drifts 2 cm sideways must hit.
    let arc = Primitive::Arc {
        curvature_per_m: 0.01,
        length_m: 3.0,
    };
    assert!(!cc.check_motion(&start, &arc).is_free());
    let wide = Footprint::rectangle(0.3, 0.3, 0.255, 0.255).expect("0.51 m wide");
    let cw = checker(&world, &wide);
    assert!(!cw.is_pose_free(&start));
    assert!(
        !cw.check_motion(&start, &Primitive::Straight { length_m: 1.0 })
            .is_free()
    );
}

#[test]
fn in_place_rotation_in_a_closet_fits_within_one_centimetre() {
    // Square closet of side 1.10 m (22 cells) around a 0.89 x 0.58 AMR: R_max = 0.5312 m,
    // so a full turn needs a disk of 1.0624 m; the closet leaves ~1.9 cm.
    let mut grid = empty_grid(60, 60);
    grid.fill_rect_m(0.0, 0.0, 3.0, 3.0, Cell::Occupied);
    grid.fill_rect_m(1.001, 1.001, 2.099, 2.099, Cell::Free);
    let world = World::from_grid(grid);
    let amr = Footprint::rectangle(0.445, 0.445, 0.29, 0.29).expect("amr");
    let cc = checker(&world, &amr);
    let centre = Pose2::new(1.55, 1.55, 0.0);
    assert!(
        cc.check_motion(
            &centre,
            &Primitive::Rotate {
                angle_rad: 2.0 * PI
            }
        )
        .is_free()
    );
    // 2 cm off-centre, the corners sweep into the wall.
    let off = Pose2::new(1.575, 1.55, 0.0);
    assert!(cc.is_pose_free(&off));
    assert!(
        !cc.check_motion(&off, &Primitive::Rotate { angle_rad: PI })
            .is_free()
    );
}

#[test]
fn map_edges_and_edge_cells() {
    let mut grid = empty_grid(100, 100);
    for col in 0..100 {
        grid.set_cell(col, 0, Cell::Occupied); // bottom edge row, y in [0, 0.05]
    }
    let world = World::from_grid(grid);
    let fp = Footprint::rectangle(0.1, 0.1, 0.1, 0.1).expect("square");
    let cc = checker(&world, &fp);
    // Touching the left map edge exactly is inside the map.
    assert!(cc.is_pose_free(&Pose2::new(0.1, 2.0, 0.0)));
    assert!(matches!(
        cc.check_pose(&Pose2::new(0.09, 2.0, 0.0)),
        PoseVerdict::Collision {
            cause: HitCause::OutOfMap,
            ..
        }
    ));
    // Just above the bottom edge cells is free; into them is an obstacle, not out of map.
    assert!(cc.is_pose_free(&Pose2::new(2.0, 0.151, 0.0)));
    assert!(matches!(
        cc.check_pose(&Pose2::new(2.0, 0.12, 0.0)),
        PoseVerdict::Collision {
            cause: HitCause::Obstacle,
            ..
        }
    ));
    // Driving off the right edge.
    match cc.check_motion(
        &Pose2::new(4.0, 2.0, 0.0),
        &Primitive::Straight { length_m: 2.0 },
    ) {
        MotionVerdict::Hit { at, cause, .. } => {
            assert_eq!(cause, HitCause::OutOfMap);
            assert!((at - 0.9).abs() < 1.5e-3, "at {at}");
        }
        v => panic!("{v:?}"),
    }
    // Sliding down into the edge row.
    match cc.check_motion(
        &Pose2::new(2.0, 1.0, -FRAC_PI_2),
        &Primitive::Straight { length_m: 2.0 },
    ) {
        MotionVerdict::Hit { at, cause, .. } => {
            assert_eq!(cause, HitCause::Obstacle);
            assert!((at - 0.85).abs() < 1.5e-3, "at {at}");
        }
        v => panic!("{v:?}"),
    }
}

#[test]
fn causes_polygon_index_depth_and_unknown_policy() {
    let mut grid = empty_grid(100, 100);
    grid.fill_rect_m(1.0, 1.0, 1.5, 1.5, Cell::Unknown);
    let square = |x: f64, y: f64| {
        PolygonObstacle::new(
            vec![[x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]],
            "t",
            "p",
        )
        .expect("square")
    };
    let world = World::from_grid(grid)
        .with_polygon(square(3.0, 3.0))
        .with_polygon(square(3.0, 1.0));
    let fp = Footprint::rectangle(0.2, 0.2, 0.2, 0.2).expect("square");
    let cc = checker(&world, &fp);
    match cc.check_pose(&Pose2::new(3.1, 1.5, 0.0)) {
        PoseVerdict::Collision {
            cause,
            polygon_index,
            depth_m,
        } => {
            assert_eq!(cause, HitCause::Obstacle);
            assert_eq!(polygon_index, Some(1));
            let d = depth_m.expect("depth");
            assert!((d - 0.3).abs() < 1e-6, "depth {d}");
        }
        v => panic!("{v:?}"),
    }
    assert!((cc.clearance_m(&Pose2::new(3.1, 1.5, 0.0)) + 0.3).abs() < 1e-6);
    assert!((cc.clearance_m(&Pose2::new(2.5, 3.5, 0.0)) - 0.3).abs() < 1e-9);
    match cc.check_pose(&Pose2::new(1.25, 1.25, 0.3)) {
        PoseVerdict::Collision { cause, .. } => assert_eq!(cause, HitCause::Unknown),
        v => panic!("{v:?}"),
    }
    match cc.check_motion(
        &Pose2::new(0.3, 1.25, 0.0),
        &Primitive::Straight { length_m: 2.0 },
    ) {
        MotionVerdict::Hit { cause, at, .. } => {
            assert_eq!(cause, HitCause::Unknown);
            assert!((at - 0.5).abs() < 1.5e-3, "at {at}");
        }
        v => panic!("{v:?}"),
    }
    let relaxed = checker(&world.clone().with_allow_unknown(true), &fp);
    assert!(relaxed.is_pose_free(&Pose2::new(1.25, 1.25, 0.3)));
    assert!(
        relaxed
            .check_motion(
                &Pose2::new(0.3, 1.25, 0.0),
                &Primitive::Straight { length_m: 2.0 }
            )
            .is_free()
    );
}

#[test]
fn far_origin_gives_the_same_answers_as_a_near_one() {
    let near = structured_map(21);
    let far_origin = [1.0e9 + 0.25, -2.0e9];
    let far = OccupancyGrid::from_cells(400, 400, 0.05, far_origin, near.cells().to_vec())
        .expect("far grid");
    let fp = study_footprint();
    let cn = checker(&World::from_grid(near), &fp);
    let cf = checker(&World::from_grid(far), &fp);
    let mut rng = SplitMix64::new(8);
    for _ in 0..1500 {
        // Poses on a 1/64 m lattice are exactly representable near 1e9 and near 0.
        let x = (rng.range(0.0, 20.0) * 64.0).round() / 64.0;
        let y = (rng.range(0.0, 20.0) * 64.0).round() / 64.0;
        let th = rng.range(-PI, PI);
        let p = Pose2::new(x, y, th);
        let q = Pose2::new(x + far_origin[0], y + far_origin[1], th);
        assert_eq!(cn.is_pose_free(&p), cf.is_pose_free(&q), "{p:?}");
        let prim = Primitive::Arc {
            curvature_per_m: 0.7,
            length_m: 1.0,
        };
        assert_eq!(
            cn.check_motion(&p, &prim).is_free(),
            cf.check_motion(&q, &prim).is_free()
        );
    }
    assert!(
        (cf.clearance_m(&Pose2::new(far_origin[0] + 10.0, far_origin[1] + 10.0, 0.0))
            - cn.clearance_m(&Pose2::new(10.0, 10.0, 0.0)))
        .abs()
            < 1e-6
    );
}

#[test]
fn non_finite_input_and_bad_options_are_rejected_without_panics() {
    let world = World::from_grid(empty_grid(10, 10));
    let fp = study_footprint();
    let cc = checker(&world, &fp);
    let nan = Pose2::new(f64::NAN, 0.1, 0.0);
    assert!(!cc.is_pose_free(&nan));
    assert!(cc.clearance_m(&nan) == f64::NEG_INFINITY);
    assert!(matches!(
        cc.check_motion(
            &Pose2::new(0.25, 0.25, 0.0),
            &Primitive::Straight {
                length_m: f64::INFINITY
            }
        ),
        MotionVerdict::Hit {
            cause: HitCause::OutOfMap,
            ..
        }
    ));
    // Absurd but finite primitives terminate without panicking.
    let open = checker(&World::from_grid(empty_grid(200, 200)), &fp);
    let mid = Pose2::new(5.0, 5.0, 0.3);
    let out = |prim: Primitive| match open.check_motion(&mid, &prim) {
        MotionVerdict::Hit { cause, .. } => Some(cause),
        MotionVerdict::Free { .. } => None,
    };
    let huge_kappa = Primitive::Arc {
        curvature_per_m: 1e300,
        length_m: 1.0,
    };
    assert_eq!(out(huge_kappa), Some(HitCause::OutOfMap));
    let endless = Primitive::Arc {
        curvature_per_m: 1e-300,
        length_m: 1e300,
    };
    assert_eq!(out(endless), Some(HitCause::OutOfMap));
    assert_eq!(
        out(Primitive::Straight { length_m: -1e300 }),
        Some(HitCause::OutOfMap)
    );
    assert_eq!(out(Primitive::Rotate { angle_rad: 1e300 }), None);
    let bad = CollisionOptions {
        tolerance_m: 0.0,
        ..CollisionOptions::default()
    };
    let err = CollisionChecker::new(&world, &fp, bad)
        .err()
        .expect("rejected");
    assert!(err.to_string().contains("tolerance_m"), "{err}");
}

#[test]
fn checker_is_send_and_sync_and_counts() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<CollisionChecker>();
    let world = World::from_grid(structured_map(1));
    let cc = checker(&world, &study_footprint());
    let start = Pose2::new(10.0, 10.0, 0.0);
    let mut s = kinoplan::collision::CollisionStats::default();
    for p in [
        Primitive::Rotate { angle_rad: 1.0 },
        Primitive::Straight { length_m: 1.0 },
    ] {
        let (verdict, work) = cc.check_motion_counted(&start, &p);
        assert_eq!(verdict, cc.check_motion(&start, &p));
        s += work;
    }
    assert_eq!(s.motion_checks, 2);
    assert!(s.motion_steps >= 2);
    assert!(s.exact_motion_steps <= s.motion_steps);
}

#[test]
fn polygon_world_one_centimetre_gap_and_tpcap_like_slot() {
    let b = |x0: f64, y0: f64, x1: f64, y1: f64| {
        PolygonObstacle::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]], "t", "p").expect("box")
    };
    // Two parked boxes 2.0 m apart; a 1.98 m wide robot fits with 1 cm each side.
    let world = World::from_polygons(
        [-10.0, -10.0, 20.0, 10.0],
        vec![b(0.0, -3.0, 6.0, -1.0), b(0.0, 1.0, 6.0, 3.0)],
    )
    .expect("world");
    let fp = Footprint::rectangle(0.9, 3.1, 0.99, 0.99).expect("car-like box");
    let cc = checker(&world, &fp);
    let start = Pose2::new(-6.0, 0.0, 0.0);
    assert!(
        cc.check_motion(&start, &Primitive::Straight { length_m: 14.0 })
            .is_free()
    );
    let wide = Footprint::rectangle(0.9, 3.1, 1.005, 1.005).expect("wider");
    let cw = checker(&world, &wide);
    match cw.check_motion(&start, &Primitive::Straight { length_m: 14.0 }) {
        MotionVerdict::Hit { at, cause, .. } => {
            assert_eq!(cause, HitCause::Obstacle);
            assert!((at - 2.9).abs() < 1.5e-3, "at {at}");
        }
        v => panic!("{v:?}"),
    }
}

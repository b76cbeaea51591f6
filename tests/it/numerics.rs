//! Numerical robustness: coordinates near 1e9 m, turning radii of 1e-3 m and 1e3 m, headings
//! exactly at +-pi, poses exactly on cell boundaries and footprints exactly on the map edge.
//!
//! Tolerances are derived from the spacing of f64 values: at 1e9 m one ulp is
//! 2^-23 m = 1.19e-7 m, so a coordinate written as `origin + local` is exact to 6e-8 m, and a
//! planner that computes in coordinates relative to the map's corner (as this crate does)
//! should agree with the same query at the origin to a few ulps. The bounds used below,
//! 1e-6 m on positions (8 ulps at 1e9 m) and 1e-6 relative on lengths, allow a handful of
//! roundings per sample, not an accumulation along the path.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use kinoplan::Pose2;
use kinoplan::check::{CheckOptions, ViolationKind, check_path, check_path_in_world};
use kinoplan::collision::{
    CollisionChecker, CollisionOptions, HitCause, MotionVerdict, PoseVerdict,
};
use kinoplan::curves::{CurveModel, steer};
use kinoplan::geom::angle_diff;
use kinoplan::map::{Cell, OccupancyGrid, World};
use kinoplan::motion::Primitive;
use kinoplan::path::{Path, TimedPose};
use kinoplan::planner::{Plan, Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::profile::{ProfileOptions, profile_path};
use kinoplan::robot::Robot;

/// One ulp of f64 at 1e9: 2^(29 - 52).
const ULP_1E9: f64 = 1.0 / (1u64 << 23) as f64;

fn robot(name: &str) -> Robot {
    kinoplan::robot::load_robot(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("maps/robots/{name}.toml")),
    )
    .unwrap()
}

/// A 0.25 m grid of `w x h` cells with its lower-left corner at `origin`, free except a wall
/// (a block of occupied cells) given in cells relative to the corner.
fn grid_world(origin: [f64; 2], w: usize, h: usize, wall: [usize; 4]) -> World {
    let mut g = OccupancyGrid::new(w, h, 0.25, origin, Cell::Free).unwrap();
    for row in wall[1]..wall[3] {
        for col in wall[0]..wall[2] {
            assert!(g.set_cell(col, row, Cell::Occupied));
        }
    }
    World::from_grid(g)
}

fn tol() -> GoalTolerance {
    GoalTolerance::default()
}

fn to_timed(poses: &[Pose2]) -> Vec<TimedPose> {
    poses
        .iter()
        .map(|&pose| TimedPose { pose, t_s: None })
        .collect()
}

/// Plans the same query near the origin and shifted by `(1e9, 1e9)` (the shift is exact for
/// these coordinates, multiples of 1/8 m) and compares the two plans sample by sample.
fn far_origin_agrees(robot: &Robot, w: usize, h: usize, wall: [usize; 4], s: Pose2, g: Pose2) {
    const FAR: f64 = 1e9;
    let shift = |p: Pose2| Pose2::new(p.x + FAR, p.y + FAR, p.theta);
    assert_eq!(shift(s).x - FAR, s.x, "the test's shift must be exact");
    let near_world = grid_world([0.0, 0.0], w, h, wall);
    let far_world = grid_world([FAR, FAR], w, h, wall);
    let plan = |world: &World, s: Pose2, g: Pose2| -> Plan {
        Planner::new(robot.clone(), world.clone(), PlannerConfig::default())
            .unwrap()
            .plan(s, g, tol(), &Budget::default())
            .unwrap()
    };
    let near = plan(&near_world, s, g);
    let far = plan(&far_world, shift(s), shift(g));
    assert_eq!(
        near.path.samples.len(),
        far.path.samples.len(),
        "the far plan takes other motions"
    );
    let mut worst = 0.0f64;
    let mut worst_s = 0.0f64;
    let mut worst_th = 0.0f64;
    for (i, (a, b)) in near.path.samples.iter().zip(&far.path.samples).enumerate() {
        assert_eq!(a.motion, b.motion, "sample {i}");
        let dx = (b.pose.x - FAR) - a.pose.x;
        let dy = (b.pose.y - FAR) - a.pose.y;
        worst = worst.max(dx.abs()).max(dy.abs());
        assert!(
            dx.abs() <= 8.0 * ULP_1E9 && dy.abs() <= 8.0 * ULP_1E9,
            "sample {i}: far plan off by ({dx}, {dy}) m"
        );
        // Headings come from arcs placed in absolute coordinates: a position rounded by a few
        // ulps over a lever arm of at least 1 m turns the heading by at most 8 ulp / 1 m.
        let dth = angle_diff(a.pose.theta, b.pose.theta).abs();
        worst_th = worst_th.max(dth);
        assert!(dth <= 8.0 * ULP_1E9, "sample {i}: {a:?} vs {b:?}");
        // s_m is summed from the chords between consecutive samples, each computed from
        // positions quantised to one ulp: up to ~2 ulps of error per step, accumulated.
        let ds = (a.s_m - b.s_m).abs();
        worst_s = worst_s.max(ds);
        assert!(
            ds <= 2.0 * ULP_1E9 * (i + 1) as f64,
            "sample {i}: s_m off by {ds} m"
        );
    }
    let (ln, lf) = (near.path.length_m(), far.path.length_m());
    let n = near.path.samples.len() as f64;
    assert!((ln - lf).abs() <= 2.0 * ULP_1E9 * n, "lengths {ln} vs {lf}");
    // The independent checker accepts both, with the same verdict and length.
    let rn = check_path_in_world(
        robot,
        &near_world,
        &to_timed(&near.path.poses()),
        None,
        &CheckOptions::default(),
    )
    .unwrap();
    let rf = check_path_in_world(
        robot,
        &far_world,
        &to_timed(&far.path.poses()),
        None,
        &CheckOptions::default(),
    )
    .unwrap();
    assert!(rn.feasible, "{}", rn.summary());
    assert!(rf.feasible, "{}", rf.summary());
    assert!((rn.length_m - rf.length_m).abs() <= 2.0 * ULP_1E9 * n);
    eprintln!(
        "{}: {n} samples, length {ln} m, worst position difference {worst:e} m, worst s_m \
         difference {worst_s:e} m, worst heading difference {worst_th:e} rad, length difference {:e} m",
        robot.name,
        (ln - lf).abs()
    );
}

#[test]
fn far_origin_diff_drive_plan_matches_the_plan_at_the_origin() {
    far_origin_agrees(
        &robot("warehouse-amr"),
        48,
        32,
        [20, 0, 24, 20],
        Pose2::new(1.5, 1.5, 0.0),
        Pose2::new(10.5, 2.0, FRAC_PI_2),
    );
}

#[test]
fn far_origin_car_plan_matches_the_plan_at_the_origin() {
    far_origin_agrees(
        &robot("compact-car"),
        120,
        80,
        [60, 0, 64, 40],
        Pose2::new(4.0, 4.0, 0.0),
        Pose2::new(24.0, 6.0, 0.0),
    );
}

/// A car whose tightest turn has radius `wheelbase / tan(max_steer)`, with a footprint
/// `size` across.
fn scaled_car(wheelbase_m: f64, max_steer_rad: f64, size: f64, reverse: bool) -> Robot {
    let h = size / 2.0;
    Robot::from_toml_str(
        &format!(
            "name = \"scaled\"\nmodel = \"car\"\n\
             footprint_m = [[{}, {}], [{h}, {}], [{h}, {h}], [{}, {h}]]\n\
             [car]\nwheelbase_m = {wheelbase_m:e}\nmax_steer_rad = {max_steer_rad:e}\n\
             reverse = {reverse}\nmax_speed_mps = 2.0\nmax_reverse_speed_mps = 1.0\n\
             max_accel_mps2 = 1.0\nmax_decel_mps2 = 1.0\nmax_lateral_accel_mps2 = 1.0\n",
            -h, -h, -h, -h
        ),
        "scaled.toml",
    )
    .unwrap()
}

/// The shortest curve of `model` with the robot's R_min, sampled every `step_m`, is feasible
/// for the checker and has a profile; the same curve with a 10 % tighter radius is rejected.
fn extreme_radius(robot: &Robot, model: CurveModel, goal: Pose2, step_m: f64, world: &World) {
    let r = robot.min_turn_radius_m();
    let start = Pose2::new(0.0, 0.0, 0.0);
    let checker =
        CollisionChecker::new(world, &robot.footprint, CollisionOptions::default()).unwrap();
    let poses_of = |radius: f64| -> Vec<Pose2> {
        let c = steer(model, &start, &goal, radius).unwrap();
        c.sample(&start, step_m).iter().map(|s| s.pose).collect()
    };
    let poses = poses_of(r);
    let report = check_path(
        robot,
        &checker,
        &to_timed(&poses),
        None,
        &CheckOptions::default(),
    )
    .unwrap();
    assert!(report.feasible, "R = {r} m: {}", report.summary());
    let length = steer(model, &start, &goal, r).unwrap().length_m();
    assert!(
        (report.length_m - length).abs() <= 1e-6 * length,
        "{} vs {length}",
        report.length_m
    );
    let tight = poses_of(0.9 * r);
    let report = check_path(
        robot,
        &checker,
        &to_timed(&tight),
        None,
        &CheckOptions::default(),
    )
    .unwrap();
    assert!(
        report.has(ViolationKind::CurvatureExceeded),
        "R = {r} m, 0.9 R accepted"
    );
    let options = ProfileOptions {
        max_spacing_m: length.min(0.05),
        ..ProfileOptions::default()
    };
    let path = Path::from_poses(&poses).unwrap();
    let t = profile_path(robot, &path, &options).unwrap();
    let v_max = 2.0;
    assert!(t.duration_s.is_finite());
    assert!(
        t.duration_s >= length / v_max * (1.0 - 1e-6),
        "duration {} below length / max speed {}",
        t.duration_s,
        length / v_max
    );
    assert!(
        t.samples
            .iter()
            .all(|s| s.v_mps.abs() <= v_max * (1.0 + 1e-6))
    );
}

#[test]
fn turning_radius_of_a_millimetre_through_checker_and_profile() {
    // wheelbase 1 mm, max steer 45 degrees: R_min = 1e-3 m; a 2 mm robot in a 10 cm world.
    let world = World::from_polygons([-0.05, -0.05, 0.05, 0.05], Vec::new()).unwrap();
    for (model, reverse) in [(CurveModel::Dubins, false), (CurveModel::ReedsShepp, true)] {
        let robot = scaled_car(1e-3, FRAC_PI_4, 2e-3, reverse);
        assert!((robot.min_turn_radius_m() - 1e-3).abs() < 1e-15);
        extreme_radius(
            &robot,
            model,
            Pose2::new(0.004, 0.002, FRAC_PI_2),
            1e-4,
            &world,
        );
        extreme_radius(&robot, model, Pose2::new(-0.001, 0.0005, PI), 1e-4, &world);
    }
}

#[test]
fn turning_radius_of_a_kilometre_through_checker_and_profile() {
    // wheelbase 2.6 m, max steer atan(2.6e-3): R_min = 1000 m.
    let world = World::from_polygons([-3000.0, -3000.0, 3000.0, 3000.0], Vec::new()).unwrap();
    for (model, reverse) in [(CurveModel::Dubins, false), (CurveModel::ReedsShepp, true)] {
        let robot = scaled_car(2.6, (2.6e-3f64).atan(), 4.0, reverse);
        assert!((robot.min_turn_radius_m() - 1000.0).abs() < 1e-9);
        extreme_radius(
            &robot,
            model,
            Pose2::new(1500.0, 800.0, FRAC_PI_2),
            0.5,
            &world,
        );
        extreme_radius(&robot, model, Pose2::new(-200.0, 100.0, PI), 0.5, &world);
    }
}

#[test]
fn headings_pi_and_minus_pi_give_the_same_plan() {
    for name in ["compact-car", "warehouse-amr"] {
        let robot = robot(name);
        let world = grid_world([0.0, 0.0], 120, 80, [60, 0, 64, 40]);
        let planner = Planner::new(robot.clone(), world.clone(), PlannerConfig::default()).unwrap();
        let plan = |st: f64, gt: f64| {
            planner
                .plan(
                    Pose2::new(20.0, 6.0, st),
                    Pose2::new(4.0, 4.0, gt),
                    tol(),
                    &Budget::default(),
                )
                .unwrap()
        };
        let reference = plan(PI, PI);
        for (st, gt) in [(-PI, PI), (PI, -PI), (-PI, -PI)] {
            let p = plan(st, gt);
            assert_eq!(p.path.samples.len(), reference.path.samples.len(), "{name}");
            for (a, b) in p.path.samples.iter().zip(&reference.path.samples) {
                assert_eq!(
                    (a.pose.x, a.pose.y, a.motion),
                    (b.pose.x, b.pose.y, b.motion)
                );
                assert_eq!(angle_diff(a.pose.theta, b.pose.theta), 0.0);
                assert!(a.pose.theta > -PI && a.pose.theta <= PI, "not normalised");
            }
            assert_eq!(p.path.length_m(), reference.path.length_m());
        }
        // The checker and the steering functions agree too.
        let poses = reference.path.poses();
        let mut flipped = to_timed(&poses);
        for p in &mut flipped {
            if p.pose.theta == PI {
                p.pose.theta = -PI;
            }
        }
        let checker = planner.checker();
        let o = CheckOptions::default();
        let a = check_path(&robot, checker, &to_timed(&poses), None, &o).unwrap();
        let b = check_path(&robot, checker, &flipped, None, &o).unwrap();
        assert!(a.feasible && b.feasible);
        assert_eq!(a.length_m, b.length_m);
    }
    for model in [CurveModel::Dubins, CurveModel::ReedsShepp] {
        let s = Pose2::new(1.0, 2.0, PI);
        let g = Pose2::new(-3.0, 0.5, -PI);
        let l = |a: &Pose2, b: &Pose2| steer(model, a, b, 2.0).unwrap().length_m();
        let flip = |p: Pose2| Pose2::new(p.x, p.y, -p.theta);
        assert_eq!(l(&s, &g), l(&flip(s), &g));
        assert_eq!(l(&s, &g), l(&s, &flip(g)));
    }
}

/// A 1 m x 0.5 m rectangle robot (diff-drive) for the exact-boundary tests.
fn box_robot() -> Robot {
    Robot::from_toml_str(
        "name = \"box\"\nmodel = \"diff-drive\"\n\
         footprint_m = [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]\n\
         [diff_drive]\nwheel_radius_m = 0.1\ntrack_width_m = 0.4\n\
         max_wheel_speed_radps = 10.0\nmax_wheel_accel_radps2 = 10.0\nreverse = true\n",
        "box.toml",
    )
    .unwrap()
}

/// The exact test, written independently: the closed axis-aligned box `[x -+ 0.5] x [y -+ 0.25]`
/// (heading 0 or pi) against the closed squares of the occupied cells and the bounds.
fn box_is_free(x: f64, y: f64, res: f64, w: usize, h: usize, occupied: &[(usize, usize)]) -> bool {
    let (x0, x1, y0, y1) = (x - 0.5, x + 0.5, y - 0.25, y + 0.25);
    if x0 < 0.0 || y0 < 0.0 || x1 > w as f64 * res || y1 > h as f64 * res {
        return false;
    }
    !occupied.iter().any(|&(c, r)| {
        let (cx0, cx1) = (c as f64 * res, (c + 1) as f64 * res);
        let (cy0, cy1) = (r as f64 * res, (r + 1) as f64 * res);
        x0 <= cx1 && x1 >= cx0 && y0 <= cy1 && y1 >= cy0
    })
}

#[test]
fn poses_on_cell_boundaries_agree_with_the_exact_shape_test() {
    let robot = box_robot();
    for res in [0.25, 0.1, 0.05] {
        let (w, h) = (40, 30);
        let mut g = OccupancyGrid::new(w, h, res, [0.0, 0.0], Cell::Free).unwrap();
        let occupied = [(20, 10), (21, 10), (20, 11), (5, 20), (33, 3)];
        for &(c, r) in &occupied {
            g.set_cell(c, r, Cell::Occupied);
        }
        let world = World::from_grid(g);
        let checker =
            CollisionChecker::new(&world, &robot.footprint, CollisionOptions::default()).unwrap();
        let (mut free, mut blocked) = (0, 0);
        for k in 0..=(w as i64) {
            for j in 0..=(h as i64) {
                for dx in [0.0, 1e-9, -1e-9] {
                    let x = k as f64 * res + dx;
                    let y = j as f64 * res;
                    for theta in [0.0, PI] {
                        let p = Pose2::new(x, y, theta);
                        let fast = checker.is_pose_free(&p);
                        let exact = checker.is_pose_free_exact(&p);
                        assert_eq!(fast, exact, "res {res}: {p:?}");
                        if theta == 0.0 {
                            let own = box_is_free(x, y, res, w, h, &occupied);
                            // With a resolution that is not a binary fraction (0.1, 0.05) a
                            // cell edge k * res and the footprint edge x -+ 0.5 are rounded
                            // separately: an exact touch (zero depth) may come out one ulp
                            // apart either way. Touches are compared exactly only for 0.25.
                            let touch = res != 0.25
                                && dx == 0.0
                                && box_is_free(x + 1e-12, y, res, w, h, &occupied)
                                    != box_is_free(x - 1e-12, y, res, w, h, &occupied);
                            if !touch {
                                assert_eq!(
                                    fast, own,
                                    "res {res}: {p:?}: library {fast}, shape {own}"
                                );
                            }
                        }
                        if fast { free += 1 } else { blocked += 1 }
                    }
                    for theta in [FRAC_PI_2, -FRAC_PI_2] {
                        let p = Pose2::new(x, y, theta);
                        assert_eq!(
                            checker.is_pose_free(&p),
                            checker.is_pose_free_exact(&p),
                            "res {res}: {p:?}"
                        );
                    }
                }
            }
        }
        assert!(
            free > 500 && blocked > 1000,
            "{free} free, {blocked} blocked"
        );
    }
}

/// Checks the edge semantics of `checker` for the box robot in a free `W x H` world whose lower
/// left corner is `o`: a footprint exactly on the edge is inside (free), `eps` beyond it is
/// out of the map, `eps` inside is free; a swept motion ending exactly on the edge is free, one
/// ending twice the swept tolerance beyond it hits the edge.
fn edge_semantics(checker: &CollisionChecker, o: [f64; 2], size: [f64; 2], eps: f64) {
    let [wx, wy] = size;
    let cases = [
        // (pose on the edge, outward direction)
        (Pose2::new(o[0] + wx - 0.5, o[1] + 2.0, 0.0), [1.0, 0.0]),
        (Pose2::new(o[0] + 0.5, o[1] + 2.0, 0.0), [-1.0, 0.0]),
        (Pose2::new(o[0] + 3.0, o[1] + 0.25, 0.0), [0.0, -1.0]),
        (Pose2::new(o[0] + 3.0, o[1] + wy - 0.25, 0.0), [0.0, 1.0]),
    ];
    for (p, dir) in cases {
        let moved = |d: f64| Pose2::new(p.x + d * dir[0], p.y + d * dir[1], p.theta);
        assert!(checker.is_pose_free(&p), "on the edge: {p:?}");
        assert!(checker.is_pose_free_exact(&p), "on the edge: {p:?}");
        assert_eq!(checker.check_pose(&p), PoseVerdict::Free);
        assert!(checker.clearance_m(&p) >= 0.0);
        assert!(
            checker.is_pose_free(&moved(-eps)),
            "inside: {:?}",
            moved(-eps)
        );
        let out = moved(eps);
        assert!(!checker.is_pose_free(&out), "beyond: {out:?}");
        assert!(!checker.is_pose_free_exact(&out), "beyond: {out:?}");
        match checker.check_pose(&out) {
            PoseVerdict::Collision {
                cause: HitCause::OutOfMap,
                depth_m: Some(d),
                ..
            } => assert!(d > 0.0 && d <= 2.0 * eps, "depth {d}"),
            v => panic!("beyond {out:?}: {v:?}"),
        }
        // Drive straight towards the edge (heading 0 for the x edges; the box turned by pi/2
        // is not used so that the footprint offsets stay exact).
        if dir[1] == 0.0 {
            let back = 1.0;
            let start = moved(-back);
            let towards = |len: f64| Primitive::Straight {
                length_m: dir[0] * len,
            };
            // A motion keeps the collision tolerance from the edge: stopping 2 tolerances short
            // of it is free, reaching it is a near miss (a hit), going past it too.
            let tol = checker.options().tolerance_m;
            assert!(
                checker
                    .check_motion(&start, &towards(back - 2.0 * tol))
                    .is_free()
            );
            match checker.check_motion(&start, &towards(back)) {
                MotionVerdict::Hit {
                    cause: HitCause::OutOfMap,
                    at,
                    ..
                } => assert!(at.abs() >= back - tol - 1e-9 && at.abs() <= back),
                v => panic!("motion to the edge from {start:?}: {v:?}"),
            }
            match checker.check_motion(&start, &towards(back + 2.0 * tol)) {
                MotionVerdict::Hit {
                    cause: HitCause::OutOfMap,
                    at,
                    ..
                } => assert!(at.abs() >= back - tol - 1e-9 && at.abs() <= back + 2.0 * tol),
                v => panic!("motion past the edge from {start:?}: {v:?}"),
            }
        }
    }
}

#[test]
fn footprint_exactly_on_the_map_edge_is_inside_and_a_hair_beyond_is_out() {
    // Documented semantics (collision module): a pose collides when the closed footprint
    // intersects an obstacle or *leaves* the bounds; touching the edge is not leaving.
    let robot = box_robot();
    let fp = &robot.footprint;
    let opts = CollisionOptions::default;
    let grid = OccupancyGrid::new(40, 24, 0.25, [0.0, 0.0], Cell::Free).unwrap();
    let c = CollisionChecker::new(&World::from_grid(grid), fp, opts()).unwrap();
    edge_semantics(&c, [0.0, 0.0], [10.0, 6.0], 1e-9);
    let poly = World::from_polygons([-2.0, -3.0, 8.0, 3.0], Vec::new()).unwrap();
    let c = CollisionChecker::new(&poly, fp, opts()).unwrap();
    edge_semantics(&c, [-2.0, -3.0], [10.0, 6.0], 1e-9);
    // Near 1e9 m a step of 1e-9 is below one ulp (1.2e-7 m): test 8 ulps either side instead.
    let far = OccupancyGrid::new(40, 24, 0.25, [1e9, -1e9], Cell::Free).unwrap();
    let c = CollisionChecker::new(&World::from_grid(far), fp, opts()).unwrap();
    edge_semantics(&c, [1e9, -1e9], [10.0, 6.0], 8.0 * ULP_1E9);
}

// ---- Polygon obstacles far from the origin (issue 14, hole 2) --------------------------------

/// Shifts applied to both coordinates of a polygon scene: near 0, 1e9 m, the x of the TPCAP-like
/// case of issue 14 (4484378810 m) and 1e10 m. All are integers, so `shift + local` is exact for
/// the multiples of 1/8 m the scenes use (one ulp at 1e10 is 2^-19 m).
const POLYGON_SHIFTS_M: [f64; 4] = [0.0, 1e9, 4_484_378_810.0, 1e10];

/// One ulp of f64 at `x` (x > 0).
fn ulp_at(x: f64) -> f64 {
    if x < 1.0 {
        f64::EPSILON
    } else {
        (x.log2().floor() - 52.0).exp2()
    }
}

/// Twice the signed area of `v` computed relative to its first vertex (exact for the small
/// multiples of 1/8 m the tests use, at any shift).
fn local_signed_area_m2(v: &[[f64; 2]]) -> f64 {
    let o = v[0];
    let n = v.len();
    (0..n)
        .map(|i| {
            let a = [v[i][0] - o[0], v[i][1] - o[1]];
            let b = [v[(i + 1) % n][0] - o[0], v[(i + 1) % n][1] - o[1]];
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

fn shifted_polygon(shift: f64, local: &[[f64; 2]]) -> kinoplan::map::PolygonObstacle {
    let v: Vec<[f64; 2]> = local.iter().map(|p| [p[0] + shift, p[1] + shift]).collect();
    kinoplan::map::PolygonObstacle::new(v, "far.toml", "obstacles[0].polygon_m")
        .unwrap_or_else(|e| panic!("shift {shift}: {e}"))
}

/// The 2 m x 12 m wall between start and goal of [`far_polygon_scene`], counter-clockwise.
const WALL_M: [[f64; 2]; 4] = [[19.0, 6.0], [21.0, 6.0], [21.0, 18.0], [19.0, 18.0]];

#[test]
fn far_wall_polygon_keeps_its_area_and_winding() {
    // Issue 14: near x = 4.5e9 m the raw shoelace terms (~2e19 m^2, ulp 4096 m^2) cancel and a
    // real 24-71 m^2 obstacle came out with area 0 (refused) or the wrong winding.
    let clockwise: Vec<[f64; 2]> = WALL_M.iter().rev().copied().collect();
    // An L-shaped 71 m^2 outline (concave), clockwise.
    let l_shape = [
        [0.0, 0.0],
        [0.0, 9.0],
        [3.0, 9.0],
        [3.0, 2.0],
        [10.125, 2.0],
        [10.125, 0.0],
    ];
    for shift in POLYGON_SHIFTS_M {
        for (name, local, area, convex) in [
            ("wall ccw", &WALL_M[..], 24.0, true),
            ("wall cw", &clockwise[..], 24.0, true),
            ("L cw", &l_shape[..], 41.25, false),
        ] {
            let p = shifted_polygon(shift, local);
            let v = p.vertices_m();
            assert_eq!(v.len(), local.len(), "{name} at {shift}");
            let a = local_signed_area_m2(v);
            assert_eq!(a, area, "{name} at {shift}: stored winding/area {a} m^2");
            assert_eq!(p.is_convex(), convex, "{name} at {shift}");
            let inside = if name.starts_with('L') {
                [shift + 1.0, shift + 1.0]
            } else {
                [shift + 20.0, shift + 12.0]
            };
            assert!(p.contains_point(inside), "{name} at {shift}");
            assert_eq!(p.distance_to_point_m(inside), 0.0);
            let outside = [shift + 25.0, shift + 12.0];
            assert!(!p.contains_point(outside), "{name} at {shift}");
            let d = p.distance_to_point_m(outside);
            let want = if name.starts_with('L') {
                ((25.0f64 - 10.125).powi(2) + 100.0).sqrt()
            } else {
                4.0
            };
            assert!(
                (d - want).abs() <= 4.0 * ulp_at(shift),
                "{name} at {shift}: {d}"
            );
        }
    }
}

/// A 40 m x 24 m polygon-only world with its lower-left corner at `(shift, shift)` and the
/// 2 m x 12 m wall across the straight line from start `(5, 12, 0)` to goal `(35, 12, 0)`.
fn far_polygon_scene(shift: f64) -> (World, Pose2, Pose2) {
    let world = World::from_polygons(
        [shift, shift, shift + 40.0, shift + 24.0],
        vec![shifted_polygon(shift, &WALL_M)],
    )
    .unwrap();
    (
        world,
        Pose2::new(shift + 5.0, shift + 12.0, 0.0),
        Pose2::new(shift + 35.0, shift + 12.0, 0.0),
    )
}

#[test]
fn far_polygon_scene_plans_around_the_wall_and_the_checker_sees_it() {
    let robot = robot("tpcap-car");
    let mut lengths = Vec::new();
    for shift in POLYGON_SHIFTS_M {
        let (world, s, g) = far_polygon_scene(shift);
        // A straight drive through the wall is a collision at every shift.
        let straight: Vec<Pose2> = (0..=120)
            .map(|i| Pose2::new(s.x + 0.25 * i as f64, s.y, 0.0))
            .collect();
        let r = check_path_in_world(
            &robot,
            &world,
            &to_timed(&straight),
            None,
            &CheckOptions::default(),
        )
        .unwrap();
        assert!(
            r.has(ViolationKind::Collision),
            "shift {shift}: straight path through the wall: {}",
            r.summary()
        );
        // The planner goes around it.
        let plan = Planner::new(robot.clone(), world.clone(), PlannerConfig::default())
            .unwrap()
            .plan(s, g, tol(), &Budget::default())
            .unwrap_or_else(|e| panic!("shift {shift}: {e}"));
        let around = plan
            .path
            .samples
            .iter()
            .any(|p| p.pose.y - shift < 6.0 || p.pose.y - shift > 18.0);
        assert!(
            around,
            "shift {shift}: the plan does not leave the wall's rows"
        );
        let r = check_path_in_world(
            &robot,
            &world,
            &to_timed(&plan.path.poses()),
            None,
            &CheckOptions::default(),
        )
        .unwrap();
        assert!(r.feasible, "shift {shift}: {}", r.summary());
        let n = plan.path.samples.len() as f64;
        lengths.push((shift, plan.path.length_m(), n));
    }
    let (_, l0, _) = lengths[0];
    for &(shift, l, n) in &lengths {
        // Each sample position is exact to an ulp at `shift`; s_m sums ~2 ulps per step.
        let tol_m = 2.0 * ulp_at(shift) * n + 1e-9;
        eprintln!(
            "shift {shift:e} m: length {l} m, differs by {:e} m",
            (l - l0).abs()
        );
        assert!(
            (l - l0).abs() <= tol_m,
            "shift {shift}: length {l} m vs {l0} m near 0 (tolerance {tol_m:e} m)"
        );
    }
}

//! Fuzzing the consumers of paths: the feasibility checker ([`check_path`] with a
//! [`PathRequest`]), the velocity profile ([`profile_path`]) and the collision checker's swept
//! check ([`CollisionChecker::check_motion`]) with random primitives. Case count as in
//! `fuzz_parsers.rs` (`KINOPLAN_FUZZ_CASES`).
//!
//! Paths mix finite and non-finite values, duplicate poses, zero-length steps, huge
//! coordinates, long paths (up to [`LONG_PATH`] poses) and time stamps that are missing,
//! partial, equal or reversed. Property: every call returns (no panic, no hang); an error is
//! one non-empty line; a report is consistent (`feasible` exactly when there is no violation,
//! one pose count, finite lengths for finite input).

use std::f64::consts::PI;

use crate::common::fuzz::{fuzz, robust};
use kinoplan::Pose2;
use kinoplan::check::{CheckOptions, PathRequest, check_path};
use kinoplan::collision::{CollisionChecker, CollisionOptions, MotionVerdict};
use kinoplan::map::{Cell, OccupancyGrid, PolygonObstacle, World};
use kinoplan::motion::Primitive;
use kinoplan::path::{Motion, Path, PathSample, TimedPose};
use kinoplan::problem::GoalTolerance;
use kinoplan::profile::{ProfileOptions, profile_path};
use kinoplan::robot::Robot;
use proptest::prelude::*;

/// The longest random path, poses.
const LONG_PATH: usize = 3000;

/// Profile sample cap in this suite (the default, 1e6, would let a 50 km path through and
/// make a single case take minutes; what is fuzzed is the refusal and the small programs).
const PROFILE_MAX_SAMPLES: usize = 4000;

fn robots() -> Vec<Robot> {
    [
        include_str!("../../maps/robots/compact-car.toml"),
        include_str!("../../maps/robots/compact-car-forward.toml"),
        include_str!("../../maps/robots/turtlebot3-burger.toml"),
        include_str!("../../maps/robots/warehouse-amr.toml"),
    ]
    .iter()
    .map(|t| Robot::from_toml_str(t, "robot.toml").unwrap())
    .collect()
}

/// A 30 m x 20 m grid world (0.5 m cells) with walls and unknown cells, and a polygon world of
/// the same bounds; both with the origin at (-5, -5).
fn worlds() -> Vec<World> {
    let mut g = OccupancyGrid::new(60, 40, 0.5, [-5.0, -5.0], Cell::Free).unwrap();
    g.fill_rect_m(5.0, -5.0, 5.5, 8.0, Cell::Occupied);
    g.fill_rect_m(12.0, 4.0, 13.0, 15.0, Cell::Occupied);
    g.fill_rect_m(-5.0, 12.0, 0.0, 15.0, Cell::Unknown);
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
        PolygonObstacle::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]], "fuzz", "o").unwrap()
    };
    vec![
        World::from_grid(g),
        World::from_polygons(
            [-5.0, -5.0, 25.0, 15.0],
            vec![rect(5.0, -5.0, 5.5, 8.0), rect(12.0, 4.0, 13.0, 15.0)],
        )
        .unwrap(),
    ]
}

/// Every robot in every world, with its checker.
fn setups() -> Vec<(Robot, CollisionChecker)> {
    let mut out = Vec::new();
    for w in worlds() {
        for r in robots() {
            let c = CollisionChecker::new(&w, &r.footprint, CollisionOptions::default()).unwrap();
            out.push((r, c));
        }
    }
    out
}

const SPECIAL: &[f64] = &[
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    1e308,
    -1e308,
    1e9,
    -1e9,
    1e-300,
    5e-324,
    PI,
    -PI,
];

/// A coordinate: mostly inside the worlds, sometimes special.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -6.0..26.0f64,
        1 => prop::sample::select(SPECIAL),
    ]
}

fn heading() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -4.0..4.0f64,
        1 => prop::sample::select(SPECIAL),
        1 => prop::sample::select(&[PI, -PI, 2.0 * PI, 100.0 * PI][..]),
    ]
}

/// One step of a random path.
#[derive(Debug, Clone)]
enum Step {
    /// Repeat the previous pose (a duplicate, zero-length step).
    Dup,
    /// A small move from the previous pose along or across its heading.
    Move(f64, f64, f64),
    /// An arbitrary pose.
    Jump(f64, f64, f64),
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        1 => Just(Step::Dup),
        6 => (-0.6..0.6f64, -0.05..0.05f64, -0.4..0.4f64).prop_map(|(a, b, c)| Step::Move(a, b, c)),
        1 => (coord(), coord(), heading()).prop_map(|(x, y, t)| Step::Jump(x, y, t)),
    ]
}

/// How time stamps are given.
#[derive(Debug, Clone)]
enum Timing {
    None,
    /// Increasing by random positive steps.
    Increasing(Vec<f64>),
    /// Random values (equal, reversed, negative, non-finite).
    Random(Vec<f64>),
    /// Every other pose stamped.
    Partial,
}

#[derive(Debug, Clone)]
struct RandomPath {
    start: (f64, f64, f64),
    steps: Vec<Step>,
    /// Repeat the steps this many times (long paths).
    repeat: usize,
    timing: Timing,
}

impl RandomPath {
    fn poses(&self) -> Vec<TimedPose> {
        let (x, y, t) = self.start;
        let mut p = Pose2::new(x, y, t);
        let mut out = Vec::new();
        for k in 0..self.repeat.max(1) {
            for (i, s) in self.steps.iter().enumerate() {
                if k > 0 && matches!(s, Step::Jump(..)) {
                    continue;
                }
                if !(k == 0 && i == 0) {
                    p = match *s {
                        Step::Dup => p,
                        Step::Move(a, b, dth) => {
                            let (sn, cs) = p.theta.sin_cos();
                            Pose2::new(p.x + a * cs - b * sn, p.y + a * sn + b * cs, p.theta + dth)
                        }
                        Step::Jump(x, y, t) => Pose2::new(x, y, t),
                    };
                }
                out.push(TimedPose { pose: p, t_s: None });
                if out.len() >= LONG_PATH {
                    break;
                }
            }
        }
        match &self.timing {
            Timing::None => {}
            Timing::Increasing(dts) => {
                let mut t = 0.0;
                for (i, p) in out.iter_mut().enumerate() {
                    p.t_s = Some(t);
                    t += dts[i % dts.len()];
                }
            }
            Timing::Random(ts) => {
                for (i, p) in out.iter_mut().enumerate() {
                    p.t_s = Some(ts[i % ts.len()]);
                }
            }
            Timing::Partial => {
                for (i, p) in out.iter_mut().enumerate() {
                    p.t_s = (i % 2 == 0).then_some(i as f64);
                }
            }
        }
        out
    }
}

fn random_path() -> impl Strategy<Value = RandomPath> {
    let timing = prop_oneof![
        3 => Just(Timing::None),
        3 => prop::collection::vec(prop_oneof![4 => 0.01..3.0f64, 1 => Just(1e-9), 1 => Just(1e9)], 1..5)
            .prop_map(Timing::Increasing),
        1 => prop::collection::vec(prop_oneof![4 => -5.0..5.0f64, 1 => prop::sample::select(SPECIAL)], 1..5)
            .prop_map(Timing::Random),
        1 => Just(Timing::Partial),
    ];
    (
        (coord(), coord(), heading()),
        prop::collection::vec(step(), 0..40),
        prop_oneof![8 => Just(1usize), 1 => 2..100usize],
        timing,
    )
        .prop_map(|(start, steps, repeat, timing)| RandomPath {
            start,
            steps,
            repeat,
            timing,
        })
}

fn tolerance() -> impl Strategy<Value = GoalTolerance> {
    prop_oneof![
        4 => Just(GoalTolerance::default()),
        1 => (prop::sample::select(SPECIAL), prop::sample::select(SPECIAL))
            .prop_map(|(p, h)| GoalTolerance { position_m: p, heading_rad: h }),
    ]
}

fn options() -> impl Strategy<Value = CheckOptions> {
    prop_oneof![
        6 => Just(CheckOptions::default()),
        1 => (prop::sample::select(SPECIAL), prop::sample::select(SPECIAL), any::<bool>())
            .prop_map(|(a, b, rest)| CheckOptions {
                lateral_tolerance_m: a,
                max_step_m: b,
                rest_at_ends: rest,
                ..CheckOptions::default()
            }),
    ]
}

fn assert_report(
    report: &kinoplan::check::FeasibilityReport,
    poses: &[TimedPose],
) -> Result<(), TestCaseError> {
    prop_assert_eq!(report.feasible, report.violations.is_empty());
    prop_assert_eq!(report.poses, poses.len());
    prop_assert!(report.length_m >= 0.0, "length {}", report.length_m);
    for v in &report.violations {
        prop_assert!(
            !v.message.trim().is_empty() && !v.message.contains('\n'),
            "violation message {:?}",
            v.message
        );
        prop_assert!(v.index <= v.end_index && v.end_index < poses.len().max(1));
    }
    Ok(())
}

#[test]
fn fuzz_check_path() {
    let setups = setups();
    fuzz(
        "check_path",
        (
            random_path(),
            0..setups.len(),
            prop::option::of((coord(), coord(), heading(), coord(), coord(), heading())),
            tolerance(),
            options(),
        ),
        |(path, k, request, tolerance, options)| {
            let (robot, checker) = &setups[k];
            let poses = path.poses();
            let request = request.map(|(a, b, c, d, e, f)| PathRequest {
                start: Pose2::new(a, b, c),
                goal: Pose2::new(d, e, f),
                tolerance,
            });
            let input = (&path, k, &request, &options);
            let report = robust("check_path", &input, || {
                check_path(robot, checker, &poses, request.as_ref(), &options)
            })?;
            if let Some(r) = report {
                assert_report(&r, &poses)?;
            }
            Ok(())
        },
    );
}

/// Raw samples for [`Path`] built without [`Path::from_samples`] (the fields are public).
fn raw_samples() -> impl Strategy<Value = Vec<PathSample>> {
    let sample = (
        coord(),
        coord(),
        heading(),
        prop_oneof![3 => 0.0..30.0f64, 1 => prop::sample::select(SPECIAL)],
        prop::option::of(prop_oneof![3 => -0.5..0.5f64, 1 => prop::sample::select(SPECIAL)]),
        prop::sample::select(&[Motion::Forward, Motion::Reverse, Motion::Rotate][..]),
    )
        .prop_map(|(x, y, t, s_m, kappa_per_m, motion)| PathSample {
            pose: Pose2::new(x, y, t),
            s_m,
            kappa_per_m,
            motion,
        });
    prop::collection::vec(sample, 0..12)
}

#[test]
fn fuzz_profile_path() {
    let robots = robots();
    let options = ProfileOptions {
        max_samples: PROFILE_MAX_SAMPLES,
        ..ProfileOptions::default()
    };
    let input = prop_oneof![
        3 => random_path().prop_map(Err::<Vec<PathSample>, RandomPath>),
        1 => raw_samples().prop_map(Ok),
    ];
    fuzz("profile_path", (input, 0..robots.len()), |(input, k)| {
        let robot = &robots[k];
        let path = match &input {
            Ok(samples) => Path {
                samples: samples.clone(),
            },
            Err(random) => {
                let poses: Vec<Pose2> = random.poses().iter().map(|p| p.pose).collect();
                match robust("Path::from_poses", &(random, k), || {
                    Path::from_poses(&poses)
                })? {
                    Some(p) => p,
                    None => return Ok(()),
                }
            }
        };
        let trajectory = robust("profile_path", &(&input, k), || {
            profile_path(robot, &path, &options)
        })?;
        if let Some(t) = trajectory {
            prop_assert!(t.duration_s.is_finite() && t.duration_s >= 0.0);
            prop_assert!(!t.samples.is_empty());
            prop_assert!(t.samples.windows(2).all(|w| w[1].t_s >= w[0].t_s));
        }
        Ok(())
    });
}

fn primitive() -> impl Strategy<Value = Primitive> {
    let length = prop_oneof![
        5 => -12.0..12.0f64,
        1 => prop::sample::select(SPECIAL),
    ];
    let curvature = prop_oneof![
        4 => -2.0..2.0f64,
        1 => prop::sample::select(SPECIAL),
        1 => prop::sample::select(&[1e-12, -1e-9, 1e3, -1e6, 1e12][..]),
    ];
    prop_oneof![
        (length.clone()).prop_map(|length_m| Primitive::Straight { length_m }),
        (curvature, length).prop_map(|(curvature_per_m, length_m)| Primitive::Arc {
            curvature_per_m,
            length_m
        }),
        heading().prop_map(|angle_rad| Primitive::Rotate { angle_rad }),
    ]
}

#[test]
fn fuzz_check_motion() {
    let setups = setups();
    let free = std::cell::Cell::new(0u64);
    fuzz(
        "check_motion",
        (coord(), coord(), heading(), primitive(), 0..setups.len()),
        |(x, y, theta, primitive, k)| {
            let (_, checker) = &setups[k];
            let start = Pose2::new(x, y, theta);
            let input = (start, primitive, k);
            let verdict = robust("check_motion", &input, || {
                Ok::<_, String>(checker.check_motion(&start, &primitive))
            })?;
            match verdict {
                Some(MotionVerdict::Free { min_clearance_m }) => {
                    free.set(free.get() + 1);
                    prop_assert!(!min_clearance_m.is_nan(), "{:?}", input);
                    // A motion that is free starts at a pose that is free (within the
                    // tolerance the swept check allows).
                    prop_assert!(
                        checker.clearance_m(&start) > -2.0 * checker.options().tolerance_m,
                        "free motion from a colliding start: {:?}",
                        input
                    );
                }
                Some(MotionVerdict::Hit { at, .. }) => prop_assert!(!at.is_nan()),
                None => unreachable!(),
            }
            Ok(())
        },
    );
    eprintln!("check_motion: {} free motions", free.get());
}

// ---------------------------------------------------------------------------------------------
// Regression tests: every crash found by the targets above, with its exact input.

#[test]
fn regression_check_path_opposite_huge_headings() {
    // Finite headings of -1e308 and 1e308: their difference overflowed to inf, the heading
    // change became NaN and the report's length NaN. Now each heading is normalised first.
    let (robot, checker) = &setups()[0];
    let at = |x: f64, y: f64, theta: f64| TimedPose {
        pose: Pose2::new(x, y, theta),
        t_s: None,
    };
    let poses = [
        at(0.0, 0.0, 0.0),
        at(0.0, 0.0, 0.0),
        at(0.0, 0.0, -1e308),
        at(0.0, 0.9482892218703791, 1e308),
    ];
    let r = check_path(robot, checker, &poses, None, &CheckOptions::default()).unwrap();
    assert!(r.length_m.is_finite(), "length {}", r.length_m);
    assert!(!r.feasible);
    let d = kinoplan::geom::angle_diff(1e308, -1e308);
    let expected = kinoplan::geom::normalize_angle(
        kinoplan::geom::normalize_angle(1e308) - kinoplan::geom::normalize_angle(-1e308),
    );
    assert_eq!(d, expected);
    assert!(d.is_finite() && d.abs() <= PI);
}

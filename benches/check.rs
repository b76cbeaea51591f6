//! Checking a 1,000-pose path on a 5 cm map (60 m x 30 m, 720,000 cells, seeded clutter):
//! untimed, timed, and the same path with a wall across it. The collision checker is built
//! once, outside the timed loops (the plan command already has one). Results are asserted
//! outside the timed loops.
#![allow(missing_docs)] // criterion_group! generates undocumented functions

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

use kinoplan::Pose2;
use kinoplan::check::{CheckOptions, ViolationKind, check_path};
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::{Cell, OccupancyGrid, World};
use kinoplan::path::TimedPose;
use kinoplan::robot::kinematics::integrate_exact;

/// xorshift64*: a fixed, seeded obstacle layout.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 1,000 poses 5 cm apart: straight, left arc, S-bend, straight (49.95 m).
fn path() -> Vec<Pose2> {
    let pieces = [(15.0, 0.0), (10.0, 0.15), (10.0, -0.15), (14.95, 0.0)];
    let mut out = vec![Pose2::new(3.0, 8.0, 0.0)];
    for (len, kappa) in pieces {
        let n = (len / 0.05f64).round() as usize;
        let q0 = *out.last().unwrap();
        for k in 1..=n {
            out.push(integrate_exact(q0, 1.0, kappa, len * k as f64 / n as f64));
        }
    }
    out
}

fn world(path: &[Pose2], wall: bool) -> World {
    let res = 0.05;
    let (w, h) = (1200, 600);
    let mut g = OccupancyGrid::new(w, h, res, [0.0, 0.0], Cell::Free).unwrap();
    let mut rng = Rng(0x5eed_c0de_1234_5678);
    let mut placed = 0;
    while placed < 400 {
        let (cx, cy) = (rng.next_f64() * 60.0, rng.next_f64() * 30.0);
        let size = 0.1 + 0.4 * rng.next_f64();
        // Keep a 1.2 m corridor around the path free.
        if path.iter().any(|p| (p.x - cx).hypot(p.y - cy) < 1.2 + size) {
            continue;
        }
        g.fill_rect_m(cx, cy, cx + size, cy + size, Cell::Occupied);
        placed += 1;
    }
    if wall {
        // A one-cell wall across the first straight, x in [10.0, 10.05].
        g.fill_rect_m(10.0, 6.0, 10.04, 10.0, Cell::Occupied);
    }
    World::from_grid(g)
}

fn bench(c: &mut Criterion) {
    let robot = kinoplan::robot::load_robot(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/maps/robots/warehouse-amr.toml"
    )))
    .unwrap();
    let poses = path();
    assert_eq!(poses.len(), 1000);
    let untimed: Vec<TimedPose> = poses
        .iter()
        .map(|&pose| TimedPose { pose, t_s: None })
        .collect();
    // 1 m/s cruise with 0.5 m/s^2 ramps at both ends.
    let total = 0.05 * 999.0;
    let timed: Vec<TimedPose> = poses
        .iter()
        .enumerate()
        .map(|(i, &pose)| {
            let s = 0.05 * i as f64;
            let t = if s < 1.0 {
                (4.0 * s).sqrt()
            } else if s <= total - 1.0 {
                2.0 + (s - 1.0)
            } else {
                2.0 + (total - 2.0) + 2.0 - (4.0 * (total - s)).sqrt()
            };
            TimedPose { pose, t_s: Some(t) }
        })
        .collect();
    let options = CheckOptions::default();
    let free = world(&poses, false);
    let checker =
        CollisionChecker::new(&free, &robot.footprint, CollisionOptions::default()).unwrap();
    let r = check_path(&robot, &checker, &untimed, None, &options).unwrap();
    assert!(r.feasible, "{}", r.summary());
    assert!(r.margins.min_clearance_m.unwrap() > 0.5);
    let rt = check_path(&robot, &checker, &timed, None, &options).unwrap();
    assert!(rt.feasible, "{}", rt.summary());
    assert!(rt.timed);
    let walled = world(&poses, true);
    let wall_checker =
        CollisionChecker::new(&walled, &robot.footprint, CollisionOptions::default()).unwrap();
    let rw = check_path(&robot, &wall_checker, &untimed, None, &options).unwrap();
    assert_eq!(rw.first().map(|v| v.kind), Some(ViolationKind::Collision));

    c.bench_function("check_path 1000 poses, 5 cm map", |b| {
        b.iter(|| check_path(&robot, &checker, black_box(&untimed), None, &options).unwrap())
    });
    c.bench_function("check_path 1000 timed poses, 5 cm map", |b| {
        b.iter(|| check_path(&robot, &checker, black_box(&timed), None, &options).unwrap())
    });
    c.bench_function("check_path 1000 poses through a wall", |b| {
        b.iter(|| check_path(&robot, &wall_checker, black_box(&untimed), None, &options).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

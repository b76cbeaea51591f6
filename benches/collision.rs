#![allow(missing_docs)] // criterion_group! generates undocumented items

//! Collision-checker throughput on the design study's structured map (20 m x 20 m, 5 cm cells,
//! walls + boxes, ~2,000 occupied cells) with its 0.7 x 0.45 m footprint.
//!
//! `cargo bench --bench collision`. Seeded; every timed loop's result is checked outside it
//! (fast pose path == plain exact queries; swept checks miss nothing a dense reference finds).
//!
//! Measured 2026-12-13 on the 2-vCPU development VM while other jobs kept its load average at
//! 7-9 (so wall-clock numbers are pessimistic and noisy): best-of-40 loops gave 13.4 M fast
//! pose checks/s (exact parry path alone 8.3 M/s) and 1.16 M swept primitives/s; criterion's
//! means under the same load were 2-3x lower. Load-independent instruction counts
//! (valgrind --tool=callgrind): 509 instructions per fast pose check, 893 per plain exact
//! check, 7,770 per swept primitive (5.66 evaluated poses, 2.02 of them exact).

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kinoplan::collision::{CollisionChecker, CollisionOptions, MotionVerdict};
use kinoplan::map::World;
use kinoplan::map::synthetic::{SplitMix64, structured_map};
use kinoplan::motion::Primitive;
use kinoplan::{Footprint, Pose2};

fn setup() -> CollisionChecker {
    let world = World::from_grid(structured_map(7));
    let fp = Footprint::rectangle(0.2, 0.5, 0.225, 0.225).expect("footprint");
    CollisionChecker::new(&world, &fp, CollisionOptions::default()).expect("checker")
}

fn poses(n: usize) -> Vec<Pose2> {
    let mut rng = SplitMix64::new(1);
    (0..n)
        .map(|_| {
            Pose2::new(
                rng.range(0.0, 20.0),
                rng.range(0.0, 20.0),
                rng.range(-PI, PI),
            )
        })
        .collect()
}

/// The study's motion mix: arcs |kappa| <= 1.5, 0.5-2 m, 25 % reverse, 10 % rotations up to
/// +-180 degrees, from free start poses.
fn motions(cc: &CollisionChecker, n: usize) -> Vec<(Pose2, Primitive)> {
    let mut rng = SplitMix64::new(2);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let p = Pose2::new(
            rng.range(0.0, 20.0),
            rng.range(0.0, 20.0),
            rng.range(-PI, PI),
        );
        if !cc.is_pose_free_exact(&p) {
            continue;
        }
        let dir = if rng.next_f64() < 0.25 { -1.0 } else { 1.0 };
        let prim = if rng.next_f64() < 0.1 {
            Primitive::Rotate {
                angle_rad: rng.range(-PI, PI),
            }
        } else {
            Primitive::Arc {
                curvature_per_m: rng.range(-1.5, 1.5),
                length_m: dir * rng.range(0.5, 2.0),
            }
        };
        out.push((p, prim));
    }
    out
}

fn bench(c: &mut Criterion) {
    let cc = setup();
    let ps = poses(10_000);
    let fast: Vec<bool> = ps.iter().map(|p| cc.is_pose_free(p)).collect();
    let exact: Vec<bool> = ps.iter().map(|p| cc.is_pose_free_exact(p)).collect();
    assert_eq!(fast, exact, "fast path disagrees with the exact queries");
    let colliding = fast.iter().filter(|f| !**f).count();
    assert!(
        colliding > 500 && colliding < 5_000,
        "colliding {colliding}"
    );

    let ms = motions(&cc, 2_000);
    // Soundness spot check outside the timed loop: dense 2 mm reference on 200 motions.
    for (p, m) in ms.iter().take(200) {
        let e = m.signed_extent();
        let n = (e.abs() * 3.0 / 0.002).ceil() as usize;
        let dense_hit =
            (0..=n).any(|i| !cc.is_pose_free_exact(&m.pose_at(p, e * i as f64 / n as f64)));
        if dense_hit {
            assert!(!cc.check_motion(p, m).is_free(), "missed {p:?} {m:?}");
        }
    }
    let free_motions = ms
        .iter()
        .filter(|(p, m)| cc.check_motion(p, m).is_free())
        .count();
    assert!(
        free_motions > 200 && free_motions < 1_900,
        "free motions {free_motions}"
    );

    let mut g = c.benchmark_group("collision");
    g.throughput(Throughput::Elements(ps.len() as u64));
    g.bench_function("pose_fast_10k", |b| {
        b.iter(|| ps.iter().filter(|p| cc.is_pose_free(black_box(p))).count())
    });
    g.bench_function("pose_exact_parry_10k", |b| {
        b.iter(|| {
            ps.iter()
                .filter(|p| cc.is_pose_free_exact(black_box(p)))
                .count()
        })
    });
    g.throughput(Throughput::Elements(ms.len() as u64));
    g.bench_function("swept_2k", |b| {
        b.iter(|| {
            ms.iter()
                .filter(|(p, m)| {
                    matches!(cc.check_motion(black_box(p), m), MotionVerdict::Free { .. })
                })
                .count()
        })
    });
    g.finish();
    let mut s = kinoplan::collision::CollisionStats::default();
    for (p, m) in &ms {
        s += cc.check_motion_counted(p, m).1;
    }
    eprintln!(
        "swept: {} of {} motions free, {:.2} steps/motion, {:.2} exact steps/motion",
        free_motions,
        ms.len(),
        s.motion_steps as f64 / ms.len() as f64,
        s.exact_motion_steps as f64 / ms.len() as f64
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);

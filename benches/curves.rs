//! Steering-function speed: 10,000 seeded random queries, radius 1.5 m, poses uniform in a
//! 20 m square, headings uniform; one thread.
//!
//! Groups (criterion, throughput = queries): Reeds-Shepp shortest length, bounded length
//! (bound = 1.1 x the true length, as an A* incumbent would be; and 0.9 x, where the answer
//! is INFINITY), shortest curve; Dubins
//! shortest length, shortest curve, and the `dubins_paths` crate's shortest path as a peer.
//! Before timing, the bench asserts that the lengths agree with the peer and that
//! Reeds-Shepp <= Dubins, and prints ns/query and the ratio to the peer from plain
//! `Instant` passes, interleaved so that all see the same load (best of 9).
//!
//! Run: `cargo bench --bench curves`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dubins_paths::f64::{DubinsPath, PosRot};
use kinoplan::Pose2;
use kinoplan::curves::{
    dubins_length, dubins_shortest, reeds_shepp_length, reeds_shepp_length_bounded,
    reeds_shepp_shortest,
};

const RADIUS_M: f64 = 1.5;
const N: usize = 10_000;

/// SplitMix64, so the panel is identical on every machine.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn panel() -> Vec<(Pose2, Pose2)> {
    let mut rng = Rng(42);
    let mut p = || {
        Pose2::new(
            rng.uniform(0.0, 20.0),
            rng.uniform(0.0, 20.0),
            rng.uniform(-PI, PI),
        )
    };
    (0..N).map(|_| (p(), p())).collect()
}

fn peer_length(a: &Pose2, b: &Pose2) -> f64 {
    DubinsPath::shortest_from(
        PosRot::from_floats(a.x, a.y, a.theta),
        PosRot::from_floats(b.x, b.y, b.theta),
        RADIUS_M,
    )
    .map(|p| p.length())
    .unwrap_or(f64::INFINITY)
}

/// A length function timed over the panel: (query index, start, goal) -> metres.
type LengthFn<'a> = &'a dyn Fn(usize, &Pose2, &Pose2) -> f64;

/// ns per query of `f` over the panel, one pass (index passed for per-query data).
fn ns_one_pass(q: &[(Pose2, Pose2)], f: LengthFn) -> f64 {
    let t = Instant::now();
    let mut s = 0.0;
    for (i, (a, b)) in q.iter().enumerate() {
        s += f(i, black_box(a), black_box(b));
    }
    black_box(s);
    t.elapsed().as_secs_f64() * 1e9 / q.len() as f64
}

/// Best of 9 interleaved passes of every function, so that all of them see the same
/// machine load (the ratios are then meaningful on a shared machine).
fn ns_per_query_interleaved(q: &[(Pose2, Pose2)], fs: &[LengthFn]) -> Vec<f64> {
    let mut best = vec![f64::INFINITY; fs.len()];
    for _ in 0..9 {
        for (k, f) in fs.iter().enumerate() {
            best[k] = best[k].min(ns_one_pass(q, *f));
        }
    }
    best
}

fn bench(c: &mut Criterion) {
    let q = panel();
    // Assert what is timed, outside the timed loops.
    let rs: Vec<f64> = q
        .iter()
        .map(|(a, b)| reeds_shepp_length(a, b, RADIUS_M))
        .collect();
    for (i, ((a, b), &l)) in q.iter().zip(&rs).enumerate() {
        let du = dubins_length(a, b, RADIUS_M);
        let peer = peer_length(a, b);
        assert!(
            (du - peer).abs() <= 1e-9 * du,
            "query {i}: dubins {du} vs peer {peer}"
        );
        assert!(l <= du * (1.0 + 1e-12), "query {i}: rs {l} > dubins {du}");
        assert_eq!(reeds_shepp_length_bounded(a, b, RADIUS_M, 1.1 * l), l);
        assert_eq!(
            reeds_shepp_length_bounded(a, b, RADIUS_M, 0.9 * l),
            f64::INFINITY
        );
        let curve = reeds_shepp_shortest(a, b, RADIUS_M).expect("valid query");
        assert!((curve.length_m() - l).abs() <= 1e-12 * (1.0 + l));
    }
    let bounds: Vec<f64> = rs.iter().map(|l| 1.1 * l).collect();
    let low_bounds: Vec<f64> = rs.iter().map(|l| 0.9 * l).collect();

    let du_f = |_: usize, a: &Pose2, b: &Pose2| dubins_length(a, b, RADIUS_M);
    let peer_f = |_: usize, a: &Pose2, b: &Pose2| peer_length(a, b);
    let rs_f = |_: usize, a: &Pose2, b: &Pose2| reeds_shepp_length(a, b, RADIUS_M);
    let rs_b_f =
        |i: usize, a: &Pose2, b: &Pose2| reeds_shepp_length_bounded(a, b, RADIUS_M, bounds[i]);
    let rs_low_f =
        |i: usize, a: &Pose2, b: &Pose2| reeds_shepp_length_bounded(a, b, RADIUS_M, low_bounds[i]);
    let ns = ns_per_query_interleaved(&q, &[&du_f, &peer_f, &rs_f, &rs_b_f, &rs_low_f]);
    let (ours_du, peer_du, ours_rs, ours_rs_b, ours_rs_low) = (ns[0], ns[1], ns[2], ns[3], ns[4]);
    println!(
        "curves: dubins_length {ours_du:.1} ns/query, dubins_paths peer {peer_du:.1} ns/query, \
         ratio ours/peer {:.2}",
        ours_du / peer_du
    );
    println!(
        "curves: reeds_shepp_length {ours_rs:.1} ns/query, bounded (1.1 x) {ours_rs_b:.1} \
         ns/query, bounded (0.9 x, answer INFINITY) {ours_rs_low:.1} ns/query, \
         ratio RS/dubins_paths {:.2}",
        ours_rs / peer_du
    );

    let mut g = c.benchmark_group("curves");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("reeds_shepp_length", |bch| {
        bch.iter(|| {
            q.iter()
                .map(|(a, b)| reeds_shepp_length(a, b, RADIUS_M))
                .sum::<f64>()
        })
    });
    g.bench_function("reeds_shepp_length_bounded_1.1", |bch| {
        bch.iter(|| {
            q.iter()
                .zip(&bounds)
                .map(|((a, b), &bd)| reeds_shepp_length_bounded(a, b, RADIUS_M, bd))
                .sum::<f64>()
        })
    });
    g.bench_function("reeds_shepp_length_bounded_0.9", |bch| {
        bch.iter(|| {
            q.iter()
                .zip(&low_bounds)
                .filter(|((a, b), bd)| reeds_shepp_length_bounded(a, b, RADIUS_M, **bd).is_finite())
                .count()
        })
    });
    g.bench_function("reeds_shepp_shortest_curve", |bch| {
        bch.iter(|| {
            q.iter()
                .filter_map(|(a, b)| reeds_shepp_shortest(a, b, RADIUS_M))
                .map(|c| c.segments.len())
                .sum::<usize>()
        })
    });
    g.bench_function("dubins_length", |bch| {
        bch.iter(|| {
            q.iter()
                .map(|(a, b)| dubins_length(a, b, RADIUS_M))
                .sum::<f64>()
        })
    });
    g.bench_function("dubins_shortest_curve", |bch| {
        bch.iter(|| {
            q.iter()
                .filter_map(|(a, b)| dubins_shortest(a, b, RADIUS_M))
                .map(|c| c.segments.len())
                .sum::<usize>()
        })
    });
    g.bench_function("dubins_paths_peer_shortest", |bch| {
        bch.iter(|| q.iter().map(|(a, b)| peer_length(a, b)).sum::<f64>())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

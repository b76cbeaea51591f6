//! Velocity-profile benchmark: `profile_path` on seeded paths of about 500 and 2,000
//! samples (after resampling at 5 cm), for a differential drive and a car: the default
//! (exact pass, then the smoothing program), the exact time-optimal pass alone
//! (`jerk_weight` 0) and the SOCP. Each result is asserted outside the timed loop. Run:
//! `cargo bench --bench profile`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kinoplan::Pose2;
use kinoplan::path::Path;
use kinoplan::profile::{Objective, ProfileOptions, minimum_time_bound_s, profile_path};
use kinoplan::robot::kinematics::integrate_exact;
use kinoplan::robot::{Robot, load_robot};

fn robot(name: &str) -> Robot {
    let file = format!("{}/maps/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    load_robot(std::path::Path::new(&file)).expect("robot file")
}

/// A seeded forward path of `length_m`: arcs of 1-4 m with curvatures up to `kappa_max`,
/// sampled every 0.05 m.
fn seeded_path(seed: u64, length_m: f64, kappa_max: f64) -> Path {
    let mut state = seed;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut poses = vec![Pose2::new(0.0, 0.0, 0.0)];
    let mut p = poses[0];
    let mut done = 0.0;
    while done < length_m - 1e-9 {
        let len = (1.0 + 3.0 * next()).min(length_m - done);
        let kappa = kappa_max * (2.0 * next() - 1.0);
        let n = (len / 0.05).ceil().max(1.0) as usize;
        let q0 = p;
        for k in 1..=n {
            p = integrate_exact(q0, 1.0, kappa, len * k as f64 / n as f64);
            poses.push(p);
        }
        done += len;
    }
    Path::from_poses(&poses).expect("seeded path")
}

fn bench(c: &mut Criterion) {
    let o = ProfileOptions::default();
    for (name, kappa) in [("warehouse-amr", 0.8), ("tpcap-car", 0.3)] {
        let robot = robot(name);
        for samples in [500usize, 2000] {
            let path = seeded_path(7, 0.05 * (samples - 1) as f64, kappa);
            let n_in = path.samples.len();
            let t = profile_path(&robot, &path, &o).expect("profile");
            let bound = minimum_time_bound_s(&robot, &path, &o).expect("bound");
            assert!(
                t.samples.len() >= samples - 5 && t.samples.len() <= samples + 20,
                "{} samples from {n_in}",
                t.samples.len()
            );
            assert!(
                t.duration_s >= bound * (1.0 - 1e-6),
                "{} < {bound}",
                t.duration_s
            );
            if robot.as_car().is_some() {
                assert!(t.duration_s <= bound * 1.01, "{} vs {bound}", t.duration_s);
            }
            c.bench_function(&format!("profile_path/{name}/{samples}"), |b| {
                b.iter(|| {
                    profile_path(black_box(&robot), black_box(&path), &o).map(|t| t.duration_s)
                })
            });
            // The exact time-optimal pass alone (no smoothing, no solver call).
            let pass = ProfileOptions {
                jerk_weight: 0.0,
                ..o
            };
            let exact = profile_path(&robot, &path, &pass).expect("pass");
            assert_eq!(exact.solver.iterations, 0);
            assert!(exact.duration_s >= bound * (1.0 - 1e-6));
            assert!(exact.duration_s <= t.duration_s * (1.0 + 1e-9));
            c.bench_function(&format!("profile_path_pass/{name}/{samples}"), |b| {
                b.iter(|| {
                    profile_path(black_box(&robot), black_box(&path), &pass).map(|t| t.duration_s)
                })
            });
            if samples == 500 {
                let socp = ProfileOptions {
                    objective: Objective::MinTime,
                    jerk_weight: 0.0,
                    ..o
                };
                let exact = profile_path(&robot, &path, &socp).expect("socp");
                assert!(exact.duration_s <= t.duration_s * (1.0 + 1e-6));
                assert!(exact.duration_s >= bound * (1.0 - 1e-6));
                c.bench_function(&format!("profile_path_socp/{name}/{samples}"), |b| {
                    b.iter(|| {
                        profile_path(black_box(&robot), black_box(&path), &socp)
                            .map(|t| t.duration_s)
                    })
                });
            }
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

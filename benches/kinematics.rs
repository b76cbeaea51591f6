//! Exact vs Euler integration throughput, and a 1,000-command rollout.
//! Results are asserted outside the timed loops.
#![allow(missing_docs)] // criterion_group! generates undocumented functions

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use kinoplan::Pose2;
use kinoplan::robot::kinematics::{
    Command, RolloutOptions, TimedCommand, integrate_euler, integrate_exact, rollout,
};

fn bench(c: &mut Criterion) {
    let start = Pose2::new(1.0, 2.0, 0.3);
    // Both integrators agree to first order over a short step (checked before timing).
    let a = integrate_exact(start, 1.0, 0.5, 1e-4);
    let b = integrate_euler(start, 1.0, 0.5, 1e-4);
    assert!(a.distance_m(&b) < 1e-8);
    c.bench_function("integrate_exact", |bch| {
        bch.iter(|| {
            integrate_exact(
                black_box(start),
                black_box(1.0),
                black_box(0.5),
                black_box(0.1),
            )
        })
    });
    c.bench_function("integrate_euler", |bch| {
        bch.iter(|| {
            integrate_euler(
                black_box(start),
                black_box(1.0),
                black_box(0.5),
                black_box(0.1),
            )
        })
    });

    let robot = kinoplan::Robot::from_toml_str(
        include_str!("../maps/robots/small-ackermann.toml"),
        "small-ackermann.toml",
    )
    .expect("shipped robot loads");
    let cmds: Vec<TimedCommand> = (0..=1000)
        .map(|k| TimedCommand {
            t_s: k as f64 * 0.1,
            command: Command::Steer {
                v_mps: 1.0,
                steer_rad: 0.4 * ((k as f64) * 0.05).sin(),
            },
        })
        .collect();
    let options = RolloutOptions {
        dt_s: 0.1,
        ..Default::default()
    };
    let out = rollout(&robot, Pose2::default(), &cmds, &options).expect("valid commands");
    assert_eq!(out.samples.len(), 1001);
    c.bench_function("rollout_1000_commands", |bch| {
        bch.iter(|| rollout(&robot, Pose2::default(), black_box(&cmds), &options))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

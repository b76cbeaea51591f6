//! Test-path building blocks shared by the checker and the profile tests: shipped robots and
//! exact pieces of arcs, straights and in-place turns.
#![allow(dead_code)]

use kinoplan::Pose2;
use kinoplan::robot::kinematics::integrate_exact;
use kinoplan::robot::{Robot, load_robot};

/// A robot from maps/robots.
pub fn robot(name: &str) -> Robot {
    let file = format!("{}/maps/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    load_robot(std::path::Path::new(&file)).expect("robot file loads")
}

/// A piece of a test path.
#[derive(Clone, Copy, Debug)]
pub enum Piece {
    /// Signed length (negative = reverse) and curvature.
    Arc(f64, f64),
    /// In-place rotation by an angle.
    Turn(f64),
}

/// Poses along `pieces` from `start`, about `step_m` apart (rotations every 0.1 rad).
pub fn poses(start: Pose2, pieces: &[Piece], step_m: f64) -> Vec<Pose2> {
    let mut out = vec![start];
    let mut p = start;
    for piece in pieces {
        match *piece {
            Piece::Arc(len, kappa) => {
                let n = ((len.abs() / step_m).ceil() as usize).max(1);
                let sigma = len.signum();
                let q0 = p;
                for k in 1..=n {
                    let u = len.abs() * k as f64 / n as f64;
                    p = integrate_exact(q0, sigma, sigma * kappa, u);
                    out.push(p);
                }
            }
            Piece::Turn(angle) => {
                let n = ((angle.abs() / 0.1).ceil() as usize).max(1);
                let q0 = p;
                for k in 1..=n {
                    p = Pose2::new(q0.x, q0.y, q0.theta + angle * k as f64 / n as f64).normalized();
                    out.push(p);
                }
            }
        }
    }
    out
}

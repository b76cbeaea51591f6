//! Shared helpers of the checker tests: robots, worlds and hand-made paths.
#![allow(dead_code)]

use kinoplan::Pose2;
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::{Cell, OccupancyGrid, PolygonObstacle, World};
use kinoplan::path::TimedPose;
use kinoplan::robot::kinematics::integrate_exact;
use kinoplan::robot::{Robot, load_robot};

/// A robot from maps/robots.
pub fn robot(name: &str) -> Robot {
    let file = format!("{}/maps/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    load_robot(std::path::Path::new(&file)).expect("robot file loads")
}

/// An empty polygon-only world inside `bounds`.
pub fn open_world(bounds: [f64; 4]) -> World {
    World::from_polygons(bounds, Vec::new()).expect("valid bounds")
}

/// A polygon world with one axis-aligned box obstacle.
pub fn box_world(bounds: [f64; 4], boxes: &[[f64; 4]]) -> World {
    let polys = boxes
        .iter()
        .map(|b| {
            PolygonObstacle::new(
                vec![[b[0], b[1]], [b[2], b[1]], [b[2], b[3]], [b[0], b[3]]],
                "<test>",
                "box",
            )
            .expect("valid box")
        })
        .collect();
    World::from_polygons(bounds, polys).expect("valid bounds")
}

/// A free grid of `w x h` cells at `res`, origin (0, 0), with the given cells occupied.
pub fn grid_world(w: usize, h: usize, res: f64, occupied: &[(usize, usize)]) -> World {
    let mut g = OccupancyGrid::new(w, h, res, [0.0, 0.0], Cell::Free).expect("grid");
    for &(c, r) in occupied {
        assert!(g.set_cell(c, r, Cell::Occupied));
    }
    World::from_grid(g)
}

/// The collision checker of `robot` in `world`.
pub fn checker(robot: &Robot, world: &World) -> CollisionChecker {
    CollisionChecker::new(world, &robot.footprint, CollisionOptions::default()).expect("checker")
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

/// Untimed poses.
pub fn untimed(poses: &[Pose2]) -> Vec<TimedPose> {
    poses
        .iter()
        .map(|&pose| TimedPose { pose, t_s: None })
        .collect()
}

/// Poses with the given time stamps.
pub fn timed(poses: &[Pose2], t_s: &[f64]) -> Vec<TimedPose> {
    assert_eq!(poses.len(), t_s.len());
    poses
        .iter()
        .zip(t_s)
        .map(|(&pose, &t)| TimedPose { pose, t_s: Some(t) })
        .collect()
}

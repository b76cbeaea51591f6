//! Shared helpers of the checker tests: robots, worlds and hand-made paths.
#![allow(dead_code)]

use kinoplan::Pose2;
use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::{Cell, OccupancyGrid, PolygonObstacle, World};
use kinoplan::path::TimedPose;
use kinoplan::robot::Robot;

#[allow(unused_imports)]
pub use super::path_pieces::{Piece, poses, robot};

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

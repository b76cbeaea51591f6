//! The plain values several calls share (poses, goal tolerance, grid spec, motions, path and
//! trajectory samples), their defaults and conversions, and the library version:
//! [`kp_version`], [`kp_grid_spec_default`], [`kp_goal_tolerance_default`].

use std::ffi::c_char;

use super::labels::kind;
use super::status::Failure;
use crate::geom::Pose2;
use crate::map::Cell;
use crate::motion::Primitive;
use crate::path::Motion;
use crate::problem::GoalTolerance;

/// The kinoplan version, e.g. `"0.1.0"` (static, never NULL).
#[unsafe(no_mangle)]
pub extern "C" fn kp_version() -> *const c_char {
    static VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");
    VERSION.as_ptr().cast()
}

/// A pose in the world (map) frame.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpPose {
    /// x, metres.
    pub x_m: f64,
    /// y, metres.
    pub y_m: f64,
    /// Heading, radians, counter-clockwise from +x.
    pub theta_rad: f64,
}

/// The shape of an occupancy buffer, as a navigation stack's costmap has it: `width x height`
/// row-major cells, row 0 at the bottom (smallest y, the `nav_msgs/OccupancyGrid` and Nav2
/// `Costmap2D` order), cell `(0, 0)` with its lower-left corner at the origin.
///
/// Each byte `v` is classified as: `v == unknown_value` -> unknown; otherwise
/// `v >= occupied_min` -> occupied; otherwise free. For `nav_msgs/OccupancyGrid` data (int8,
/// 0..100, -1 unknown: pass the bytes as they are, -1 reads as 255): `occupied_min = 65`,
/// `unknown_value = 255` (the defaults of [`kp_grid_spec_default`]). For a Nav2 costmap
/// (0 free, 253 inscribed, 254 lethal, 255 no information): `occupied_min = 254`,
/// `unknown_value = 255` (kinoplan checks the exact footprint, so the inflated costs below
/// lethal are free space to it).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpGridSpec {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Cell side, metres.
    pub resolution_m: f64,
    /// World x of the lower-left corner of cell (0, 0), metres.
    pub origin_x_m: f64,
    /// World y of the lower-left corner of cell (0, 0), metres.
    pub origin_y_m: f64,
    /// Yaw of the grid in the world, radians. Only 0 is supported (a rotated grid is an error).
    pub origin_yaw_rad: f64,
    /// Smallest value that is an obstacle.
    pub occupied_min: u8,
    /// The value that marks unknown space.
    pub unknown_value: u8,
    /// Non-zero: unknown space is free; zero: unknown space is an obstacle (the default).
    pub allow_unknown: u8,
}

/// A [`KpGridSpec`] with the `nav_msgs/OccupancyGrid` conventions: `occupied_min = 65`,
/// `unknown_value = 255` (-1 as int8), unknown space is an obstacle, no rotation.
#[unsafe(no_mangle)]
pub extern "C" fn kp_grid_spec_default(
    width: u32,
    height: u32,
    resolution_m: f64,
    origin_x_m: f64,
    origin_y_m: f64,
) -> KpGridSpec {
    KpGridSpec {
        width,
        height,
        resolution_m,
        origin_x_m,
        origin_y_m,
        origin_yaw_rad: 0.0,
        occupied_min: 65,
        unknown_value: 255,
        allow_unknown: 0,
    }
}

/// A cell value classified as [`KpGridSpec`] says.
pub(super) fn classify(v: u8, spec: &KpGridSpec) -> Cell {
    if v == spec.unknown_value {
        Cell::Unknown
    } else if v >= spec.occupied_min {
        Cell::Occupied
    } else {
        Cell::Free
    }
}

/// How close to the goal a plan must end.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpGoalTolerance {
    /// Position tolerance, metres (>= 0).
    pub position_m: f64,
    /// Heading tolerance, radians (>= 0).
    pub heading_rad: f64,
}

/// The default goal tolerance of scenarios (DESIGN §4): 0.05 m, 0.02 rad.
#[unsafe(no_mangle)]
pub extern "C" fn kp_goal_tolerance_default() -> KpGoalTolerance {
    let t = GoalTolerance::default();
    KpGoalTolerance {
        position_m: t.position_m,
        heading_rad: t.heading_rad,
    }
}

/// How the robot moves from one path sample to the next.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KpMotionKind {
    /// Driving forward.
    KP_MOTION_FORWARD = 0,
    /// Driving in reverse.
    KP_MOTION_REVERSE = 1,
    /// Rotating in place (differential drive only).
    KP_MOTION_ROTATE = 2,
}

/// One sample of a planned path (DESIGN §6): at most half a map cell apart.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpPathSample {
    /// The pose.
    pub pose: KpPose,
    /// Distance travelled by the reference point from the start, metres.
    pub s_m: f64,
    /// Curvature of the motion leaving this sample, 1/m (NaN through rotations in place).
    pub kappa_per_m: f64,
    /// The motion leaving this sample.
    pub motion: KpMotionKind,
}

/// The shape of one planned motion.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KpPrimitiveKind {
    /// A straight segment (`length_m` signed, negative = reverse).
    KP_PRIMITIVE_STRAIGHT = 0,
    /// A constant-curvature arc (`length_m` signed, `curvature_per_m`).
    KP_PRIMITIVE_ARC = 1,
    /// An in-place rotation by `angle_rad` (signed, counter-clockwise positive).
    KP_PRIMITIVE_ROTATE = 2,
}

/// One planned motion (a lattice primitive or a piece of an analytic curve) from its start pose.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpMotion {
    /// Where the motion starts.
    pub start: KpPose,
    /// Its shape.
    pub kind: KpPrimitiveKind,
    /// Signed length of the reference point's travel, metres (0 for rotations).
    pub length_m: f64,
    /// Curvature, 1/m (0 for straights and rotations).
    pub curvature_per_m: f64,
    /// Signed rotation angle, radians (0 unless a rotation).
    pub angle_rad: f64,
}

/// One sample of the time-parameterised trajectory (the velocity profile). Platform commands
/// that do not apply to the robot are NaN.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpTrajectorySample {
    /// Time from the start, seconds.
    pub t_s: f64,
    /// The pose.
    pub pose: KpPose,
    /// Distance travelled, metres.
    pub s_m: f64,
    /// Signed speed of the reference point (negative in reverse), m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub omega_radps: f64,
    /// Left wheel speed, rad/s (differential drive; NaN for a car).
    pub wheel_left_radps: f64,
    /// Right wheel speed, rad/s (differential drive; NaN for a car).
    pub wheel_right_radps: f64,
    /// Steering angle, radians (car; NaN for a differential drive).
    pub steer_rad: f64,
    /// The motion leaving this sample.
    pub motion: KpMotionKind,
}

pub(super) fn finite_pose(p: &KpPose, arg: &str) -> Result<Pose2, Failure> {
    if !(p.x_m.is_finite() && p.y_m.is_finite() && p.theta_rad.is_finite()) {
        return Err(Failure::invalid(
            kind::NOT_FINITE,
            format!(
                "pose `{arg}` ({}, {}, {}) is not finite",
                p.x_m, p.y_m, p.theta_rad
            ),
        ));
    }
    Ok(Pose2::new(p.x_m, p.y_m, p.theta_rad))
}

pub(super) fn kp_pose(p: &Pose2) -> KpPose {
    KpPose {
        x_m: p.x,
        y_m: p.y,
        theta_rad: p.theta,
    }
}

pub(super) fn kp_motion_kind(m: Motion) -> KpMotionKind {
    match m {
        Motion::Forward => KpMotionKind::KP_MOTION_FORWARD,
        Motion::Reverse => KpMotionKind::KP_MOTION_REVERSE,
        Motion::Rotate => KpMotionKind::KP_MOTION_ROTATE,
    }
}

pub(super) fn kp_motion(start: &Pose2, p: &Primitive) -> KpMotion {
    let (kind, length_m, curvature_per_m, angle_rad) = match *p {
        Primitive::Straight { length_m } => {
            (KpPrimitiveKind::KP_PRIMITIVE_STRAIGHT, length_m, 0.0, 0.0)
        }
        Primitive::Arc {
            curvature_per_m,
            length_m,
        } => (
            KpPrimitiveKind::KP_PRIMITIVE_ARC,
            length_m,
            curvature_per_m,
            0.0,
        ),
        Primitive::Rotate { angle_rad } => {
            (KpPrimitiveKind::KP_PRIMITIVE_ROTATE, 0.0, 0.0, angle_rad)
        }
    };
    KpMotion {
        start: kp_pose(start),
        kind,
        length_m,
        curvature_per_m,
        angle_rad,
    }
}

//! ROS conventions without ROS: what a navigation stack hands kinoplan and expects back, as
//! plain values (no ROS dependency).
//!
//! Entry points:
//! - [`parse_footprint`]: the footprint string of Nav2's costmap parameters
//!   (`footprint: "[[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2], [-0.3, 0.2]]"`) into a
//!   [`Footprint`]; [`footprint_string`] writes one back.
//! - [`Quaternion`], [`yaw_of_quaternion`], [`quaternion_of_yaw`], [`RosPose`] with
//!   [`RosPose::from_pose2`] / [`RosPose::to_pose2`]: `geometry_msgs/Pose` with its orientation
//!   quaternion, in and out.
//! - [`NavPath`], [`nav_path_of_path`], [`nav_path_of_trajectory`]: `nav_msgs/Path`-shaped
//!   values (header with `frame_id` and `stamp`, poses with position and orientation) that
//!   serialise with serde to the JSON a ROS bridge reads (`rosbridge`, `ros2 topic pub` YAML).
//!
//! - [`import`]: a robot from ros2_control controller parameters and a URDF
//!   ([`import::import_ros2_control`]), and [`commands`]: a trajectory's commands in the units
//!   those controllers take.
//!
//! Conventions: ROS REP 103 (x forward, y left, z up; yaw counter-clockwise about +z), which is
//! kinoplan's own (DESIGN §3), so the conversion is the identity on positions and headings.
//! Yaw is the rotation about z of the quaternion's Z-Y-X (yaw-pitch-roll) decomposition,
//! `atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))`, normalised to (-pi, pi].

use serde::{Deserialize, Serialize};

use crate::geom::{Pose2, normalize_angle};
use crate::path::Path;
use crate::profile::Trajectory;
use crate::robot::{Footprint, Nav2Defect, RobotError, nav2_points};

pub mod commands;
pub mod import;

/// Why a ROS value cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RosError {
    /// The footprint string is not a list of points.
    #[error("footprint string {text:?}: {reason}; expected \"[[x, y], [x, y], ...]\" in metres")]
    FootprintSyntax {
        /// The string as given.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// A footprint point is not a pair of numbers.
    #[error("footprint string {text:?}: point {index} has {len} coordinates, expected 2 ([x, y])")]
    FootprintPoint {
        /// The string as given.
        text: String,
        /// 0-based point index.
        index: usize,
        /// How many coordinates it has.
        len: usize,
    },
    /// The footprint string has fewer than three points.
    #[error(
        "footprint string {text:?} has {count} points; a polygon footprint needs at least 3 (Nav2 uses robot_radius when the footprint is empty: use Footprint::circle)"
    )]
    FootprintTooFew {
        /// The string as given.
        text: String,
        /// Number of points.
        count: usize,
    },
    /// The points do not make a valid footprint polygon (self-intersecting, zero area, ...).
    #[error("footprint string {text:?}: {source}")]
    FootprintInvalid {
        /// The string as given.
        text: String,
        /// The polygon's error.
        source: RobotError,
    },
    /// A quaternion with a non-finite component or (near) zero norm.
    #[error("quaternion (x {x}, y {y}, z {z}, w {w}) {reason}")]
    Quaternion {
        /// x component.
        x: f64,
        /// y component.
        y: f64,
        /// z component.
        z: f64,
        /// w component.
        w: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// A position with a non-finite component.
    #[error("position ({x}, {y}, {z}) is not finite")]
    Position {
        /// x, metres.
        x: f64,
        /// y, metres.
        y: f64,
        /// z, metres.
        z: f64,
    },
}

/// Parses the footprint string of Nav2's costmap parameter `footprint`: a list of at least
/// three `[x, y]` points in the robot base frame, metres (either winding; a repeated closing
/// point is dropped), read as Nav2 reads it: `.5`, `+0.5`, a trailing comma or none between
/// points are accepted.
///
/// ```
/// use kinoplan::ros::parse_footprint;
/// let f = parse_footprint("[[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2], [-0.3, 0.2]]").unwrap();
/// assert!((f.max_radius_m() - (0.3f64.hypot(0.2))).abs() < 1e-12);
/// assert!(parse_footprint("[[0.3, 0.2], [0.3]]").is_err());
/// ```
pub fn parse_footprint(text: &str) -> Result<Footprint, RosError> {
    let points = nav2_points(text).map_err(|d| match d {
        Nav2Defect::Syntax(reason) => RosError::FootprintSyntax {
            text: text.to_string(),
            reason,
        },
        Nav2Defect::Point { index, len } => RosError::FootprintPoint {
            text: text.to_string(),
            index,
            len,
        },
        Nav2Defect::TooFew(count) => RosError::FootprintTooFew {
            text: text.to_string(),
            count,
        },
    })?;
    Footprint::polygon(points).map_err(|source| RosError::FootprintInvalid {
        text: text.to_string(),
        source,
    })
}

/// The Nav2 footprint string of a polygon footprint (counter-clockwise, as stored), or `None`
/// for a circle (Nav2 takes a circle as `robot_radius` instead).
pub fn footprint_string(footprint: &Footprint) -> Option<String> {
    match footprint {
        Footprint::Polygon { vertices_m } => {
            let pts: Vec<String> = vertices_m
                .iter()
                .map(|p| format!("[{}, {}]", p[0], p[1]))
                .collect();
            Some(format!("[{}]", pts.join(", ")))
        }
        Footprint::Circle { .. } => None,
    }
}

/// A `geometry_msgs/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
    /// w (scalar) component.
    pub w: f64,
}

/// The yaw (rotation about +z, radians in (-pi, pi]) of a quaternion, which need not be
/// normalised. Errors on a non-finite component or a norm below 1e-9.
///
/// ```
/// use kinoplan::ros::{quaternion_of_yaw, yaw_of_quaternion};
/// let q = quaternion_of_yaw(1.2);
/// assert!((yaw_of_quaternion(&q).unwrap() - 1.2).abs() < 1e-12);
/// ```
pub fn yaw_of_quaternion(q: &Quaternion) -> Result<f64, RosError> {
    let bad = |reason| RosError::Quaternion {
        x: q.x,
        y: q.y,
        z: q.z,
        w: q.w,
        reason,
    };
    if ![q.x, q.y, q.z, q.w].iter().all(|v| v.is_finite()) {
        return Err(bad("has a non-finite component"));
    }
    let n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if n2.sqrt() < 1e-9 {
        return Err(bad("has (near) zero norm and is no rotation"));
    }
    // The Z-Y-X decomposition; the common factor 1/|q|^2 cancels in atan2.
    let siny = 2.0 * (q.w * q.z + q.x * q.y);
    let cosy = n2 - 2.0 * (q.y * q.y + q.z * q.z);
    Ok(normalize_angle(siny.atan2(cosy)))
}

/// The unit quaternion of a rotation by `yaw_rad` about +z (`w >= 0` for yaw in (-pi, pi]).
pub fn quaternion_of_yaw(yaw_rad: f64) -> Quaternion {
    let half = 0.5 * normalize_angle(yaw_rad);
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: half.sin(),
        w: half.cos(),
    }
}

/// A `geometry_msgs/Point`, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// z, metres.
    pub z: f64,
}

/// A `geometry_msgs/Pose`: position and orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RosPose {
    /// Position, metres.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

impl RosPose {
    /// The pose of a planar pose (z = 0, rotation about +z only).
    pub fn from_pose2(pose: &Pose2) -> Self {
        RosPose {
            position: Point {
                x: pose.x,
                y: pose.y,
                z: 0.0,
            },
            orientation: quaternion_of_yaw(pose.theta),
        }
    }

    /// The planar pose: x, y and the yaw of the orientation (z, roll and pitch are dropped).
    /// Errors on a non-finite position or an unusable quaternion.
    pub fn to_pose2(&self) -> Result<Pose2, RosError> {
        let p = self.position;
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(RosError::Position {
                x: p.x,
                y: p.y,
                z: p.z,
            });
        }
        Ok(Pose2::new(p.x, p.y, yaw_of_quaternion(&self.orientation)?))
    }
}

/// A `builtin_interfaces/Time` (ROS 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Stamp {
    /// Whole seconds.
    pub sec: i64,
    /// Nanoseconds, 0..1e9.
    pub nanosec: u32,
}

impl Stamp {
    /// The stamp of a time in seconds (rounded to the nanosecond; negative or non-finite
    /// times give 0).
    pub fn from_s(t_s: f64) -> Self {
        if !(t_s.is_finite() && t_s > 0.0) {
            return Stamp::default();
        }
        let total_ns = (t_s * 1e9).round();
        let sec = (total_ns / 1e9).floor();
        let nanosec = (total_ns - sec * 1e9).clamp(0.0, 999_999_999.0);
        Stamp {
            sec: sec as i64,
            nanosec: nanosec as u32,
        }
    }
}

/// A `std_msgs/Header`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Time stamp.
    pub stamp: Stamp,
    /// The frame the poses are expressed in (`"map"` for a global plan).
    pub frame_id: String,
}

/// A `geometry_msgs/PoseStamped`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Header (same frame as the path's).
    pub header: Header,
    /// The pose.
    pub pose: RosPose,
}

/// A `nav_msgs/Path`: serialise it with `serde_json` for the JSON a ROS bridge reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavPath {
    /// Header.
    pub header: Header,
    /// The poses in path order.
    pub poses: Vec<PoseStamped>,
}

/// The `nav_msgs/Path` of a path's samples in `frame_id`, every stamp `stamp`.
///
/// ```
/// use kinoplan::Pose2;
/// use kinoplan::path::Path;
/// use kinoplan::ros::{Stamp, nav_path_of_path};
/// let path = Path::from_poses(&[Pose2::new(0.0, 0.0, 0.0), Pose2::new(1.0, 0.0, 0.0)]).unwrap();
/// let msg = nav_path_of_path(&path, "map", Stamp::default());
/// let json = serde_json::to_value(&msg).unwrap();
/// assert_eq!(json["header"]["frame_id"], "map");
/// assert_eq!(json["poses"][1]["pose"]["position"]["x"], 1.0);
/// assert_eq!(json["poses"][1]["pose"]["orientation"]["w"], 1.0);
/// ```
pub fn nav_path_of_path(path: &Path, frame_id: &str, stamp: Stamp) -> NavPath {
    let header = Header {
        stamp,
        frame_id: frame_id.to_string(),
    };
    NavPath {
        poses: path
            .samples
            .iter()
            .map(|s| PoseStamped {
                header: header.clone(),
                pose: RosPose::from_pose2(&s.pose),
            })
            .collect(),
        header,
    }
}

/// The `nav_msgs/Path` of a trajectory in `frame_id`: pose `i` is stamped
/// `start_s + t_s[i]` (the path header carries `start_s`).
pub fn nav_path_of_trajectory(trajectory: &Trajectory, frame_id: &str, start_s: f64) -> NavPath {
    let header = |t_s: f64| Header {
        stamp: Stamp::from_s(start_s + t_s),
        frame_id: frame_id.to_string(),
    };
    NavPath {
        header: header(0.0),
        poses: trajectory
            .samples
            .iter()
            .map(|s| PoseStamped {
                header: header(s.t_s),
                pose: RosPose::from_pose2(&s.pose),
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn nav2_footprint_strings_parse_in_either_winding() {
        let cw = parse_footprint("[[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2], [-0.3, 0.2]]").unwrap();
        let ccw = parse_footprint(" [[-0.3,-0.2],[0.3,-0.2],[0.3,0.2],[-0.3,0.2]] ").unwrap();
        let Footprint::Polygon { vertices_m } = &cw else {
            panic!("a polygon")
        };
        assert_eq!(vertices_m.len(), 4);
        assert!(cw.contains_point([0.29, 0.19]) && !cw.contains_point([0.31, 0.0]));
        assert!(ccw.contains_point([-0.29, -0.19]));
        // Integers are numbers too, as in Nav2.
        assert!(parse_footprint("[[1, 1], [-1, 1], [-1, -1]]").is_ok());
    }

    #[test]
    fn bad_footprint_strings_say_what_is_wrong() {
        let e = parse_footprint("[[0.3, 0.2], [0.3, -0.2, 1.0], [-0.3, -0.2]]").unwrap_err();
        assert!(
            matches!(
                e,
                RosError::FootprintPoint {
                    index: 1,
                    len: 3,
                    ..
                }
            ),
            "{e}"
        );
        let e = parse_footprint("[[0.3, 0.2], [0.3, -0.2]]").unwrap_err();
        assert!(
            matches!(e, RosError::FootprintTooFew { count: 2, .. }),
            "{e}"
        );
        let e = parse_footprint("[]").unwrap_err();
        assert!(e.to_string().contains("robot_radius"), "{e}");
        let e = parse_footprint("[[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2]").unwrap_err();
        assert!(matches!(e, RosError::FootprintSyntax { .. }), "{e}");
        assert!(e.to_string().contains("[[x, y]"), "{e}");
        let e = parse_footprint("[[0, 0], [1, 1], [1, 0], [0, 1]]").unwrap_err();
        assert!(e.to_string().contains("intersects itself"), "{e}");
        let e = parse_footprint("[[0, 0], [1, 0], [2, 0]]").unwrap_err();
        assert!(e.to_string().contains("zero area"), "{e}");
    }

    #[test]
    fn footprint_string_round_trips() {
        let f =
            parse_footprint("[[0.5, 0.25], [-0.5, 0.25], [-0.5, -0.25], [0.5, -0.25]]").unwrap();
        let s = footprint_string(&f).unwrap();
        assert_eq!(parse_footprint(&s).unwrap(), f);
        assert_eq!(footprint_string(&Footprint::circle(0.2).unwrap()), None);
    }

    #[test]
    fn yaw_and_quaternion_round_trip_over_the_circle() {
        for k in -16..=16 {
            let yaw = k as f64 * PI / 16.0;
            let q = quaternion_of_yaw(yaw);
            assert!((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0).abs() < 1e-12);
            let back = yaw_of_quaternion(&q).unwrap();
            assert!(
                crate::geom::angle_diff(back, yaw).abs() < 1e-12,
                "{yaw} -> {back}"
            );
            assert!(back > -PI && back <= PI);
        }
        // A known value: 90 degrees about z.
        let q = quaternion_of_yaw(PI / 2.0);
        assert!((q.z - 0.5f64.sqrt()).abs() < 1e-12 && (q.w - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn yaw_ignores_scale_and_survives_roll_and_pitch() {
        let q = quaternion_of_yaw(-2.0);
        let scaled = Quaternion {
            x: 3.0 * q.x,
            y: 3.0 * q.y,
            z: 3.0 * q.z,
            w: 3.0 * q.w,
        };
        assert!((yaw_of_quaternion(&scaled).unwrap() + 2.0).abs() < 1e-12);
        // q = yaw(0.7) * roll(0.2): the yaw of the Z-Y-X decomposition is still 0.7.
        let (r2, y2) = (0.1f64, 0.35f64);
        let rolled = Quaternion {
            x: y2.cos() * r2.sin(),
            y: y2.sin() * r2.sin(),
            z: y2.sin() * r2.cos(),
            w: y2.cos() * r2.cos(),
        };
        assert!((yaw_of_quaternion(&rolled).unwrap() - 0.7).abs() < 1e-12);
    }

    #[test]
    fn unusable_quaternions_are_errors() {
        let zero = Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        };
        assert!(
            yaw_of_quaternion(&zero)
                .unwrap_err()
                .to_string()
                .contains("zero norm")
        );
        let nan = Quaternion {
            w: f64::NAN,
            ..zero
        };
        assert!(yaw_of_quaternion(&nan).is_err());
        let pose = RosPose {
            position: Point {
                x: f64::INFINITY,
                y: 0.0,
                z: 0.0,
            },
            orientation: quaternion_of_yaw(0.0),
        };
        assert!(matches!(pose.to_pose2(), Err(RosError::Position { .. })));
    }

    #[test]
    fn ros_pose_round_trips_and_serialises_as_geometry_msgs() {
        let p = Pose2::new(1.5, -2.0, 3.0);
        let r = RosPose::from_pose2(&p);
        let back = r.to_pose2().unwrap();
        assert!((back.x - 1.5).abs() < 1e-15 && (back.theta - 3.0).abs() < 1e-12);
        let json = serde_json::to_value(r).unwrap();
        assert_eq!(json["position"]["z"], 0.0);
        assert!((json["orientation"]["z"].as_f64().unwrap() - 1.5f64.sin()).abs() < 1e-15);
        let parsed: RosPose = serde_json::from_value(json).unwrap();
        assert_eq!(parsed, r);
    }

    #[test]
    fn stamps_split_seconds_and_nanoseconds() {
        assert_eq!(
            Stamp::from_s(12.25),
            Stamp {
                sec: 12,
                nanosec: 250_000_000
            }
        );
        assert_eq!(Stamp::from_s(-1.0), Stamp::default());
        assert_eq!(Stamp::from_s(f64::NAN), Stamp::default());
        assert_eq!(Stamp::from_s(0.999_999_999_9), Stamp { sec: 1, nanosec: 0 });
    }

    #[test]
    fn nav_path_has_header_and_one_pose_per_sample() {
        let poses = [
            Pose2::new(0.0, 0.0, 0.0),
            Pose2::new(1.0, 0.0, 0.0),
            Pose2::new(1.0, 0.0, PI / 2.0),
        ];
        let path = Path::from_poses(&poses).unwrap();
        let msg = nav_path_of_path(&path, "map", Stamp { sec: 5, nanosec: 0 });
        assert_eq!(msg.poses.len(), path.samples.len());
        let json = serde_json::to_value(&msg).unwrap();
        assert_eq!(json["header"]["frame_id"], "map");
        assert_eq!(json["header"]["stamp"]["sec"], 5);
        assert_eq!(json["poses"][2]["header"]["frame_id"], "map");
        let q: Quaternion =
            serde_json::from_value(json["poses"][2]["pose"]["orientation"].clone()).unwrap();
        assert!((yaw_of_quaternion(&q).unwrap() - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn nav_path_of_a_trajectory_is_stamped_by_time() {
        let robot = crate::robot::Robot::from_toml_str(
            r#"name = "disk"
model = "diff-drive"
footprint_radius_m = 0.1
[diff_drive]
wheel_radius_m = 0.05
track_width_m = 0.2
max_wheel_speed_radps = 10.0
max_wheel_accel_radps2 = 20.0
reverse = true
"#,
            "<test>",
        )
        .unwrap();
        let path =
            Path::from_poses(&[Pose2::new(0.0, 0.0, 0.0), Pose2::new(2.0, 0.0, 0.0)]).unwrap();
        let traj =
            crate::profile::profile_path(&robot, &path, &crate::profile::ProfileOptions::default())
                .unwrap();
        let msg = nav_path_of_trajectory(&traj, "odom", 10.0);
        assert_eq!(msg.poses.len(), traj.samples.len());
        assert_eq!(
            msg.header.stamp,
            Stamp {
                sec: 10,
                nanosec: 0
            }
        );
        let last = msg.poses.last().unwrap();
        assert_eq!(last.header.stamp, Stamp::from_s(10.0 + traj.duration_s));
        assert!(traj.duration_s > 0.0 && last.header.frame_id == "odom");
        assert!((last.pose.position.x - 2.0).abs() < 1e-12);
    }
}

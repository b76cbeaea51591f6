//! A trajectory's commands in the units ros2_control controllers take.
//!
//! Every row holds from its `t_s` until the next row's (zero-order hold, the same commands
//! `kinoplan rollout` reproduces the path with: [`Trajectory::hold_commands`]); the last row
//! marks the end and commands zero.
//!
//! Forms ([`CommandForm`]):
//! - `twist`: `linear_x_mps,angular_z_radps`, the `cmd_vel` (`geometry_msgs/Twist`) that
//!   diff_drive_controller and the steering controllers take as reference. For a car the yaw
//!   rate is `v tan(delta) / L`, the bicycle model the steering controllers invert.
//! - `wheel-joints`: one column per joint. Differential drive: each wheel joint's velocity,
//!   rad/s, `(v -/+ omega T / 2) / r` with the robot's (imported: multiplied) track and radius,
//!   which is what diff_drive_controller writes to the joints for that twist. Car: each
//!   traction joint's velocity `v / r` (rad/s; needs the traction wheel radius) and each
//!   steering joint's position (rad): the bicycle angle for one steering joint, the Ackermann
//!   inner and outer angles `atan(L / (R -/+ T / 2))` for two.
//! - `steering`: `linear_x_mps,steering_angle_rad` (cars), as `ackermann_msgs/AckermannDrive`
//!   carries them (speed and the bicycle steering angle).

use serde::Serialize;

use super::import::ControllerJoints;
use crate::profile::Trajectory;
use crate::robot::kinematics::Command;
use crate::robot::{Platform, Robot};

/// Which units the commands are written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CommandForm {
    /// Body twist: linear.x (m/s) and angular.z (rad/s).
    Twist,
    /// Joint commands: wheel velocities (rad/s), steering positions (rad).
    WheelJoints,
    /// Speed (m/s) and bicycle steering angle (rad), cars only.
    Steering,
}

/// Commands as a table: a header (first column `t_s`) and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandTable {
    /// Column names, `t_s` first.
    pub columns: Vec<String>,
    /// One row per trajectory interval plus the final zero command.
    pub rows: Vec<Vec<f64>>,
}

impl CommandTable {
    /// The table as CSV: the header, then each value in Rust's shortest round-trip form.
    pub fn to_csv(&self) -> String {
        let mut out = self.columns.join(",");
        out.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(|v| format!("{}", v + 0.0)).collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }
}

/// Why commands cannot be written in a form.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("commands as {form}: {reason}")]
pub struct CommandError {
    /// The form asked for.
    pub form: &'static str,
    /// Why not.
    pub reason: String,
}

fn err(form: &'static str, reason: &str) -> CommandError {
    CommandError {
        form,
        reason: reason.to_string(),
    }
}

/// The commands of `trajectory` for `robot` in `form`; `joints` names the controller's joints
/// (from [`super::import::import_ros2_control`]); without it, wheel columns are called
/// `left_wheel` and `right_wheel` (diff-drive), and car joint commands are refused (they need
/// the traction wheel radius).
pub fn command_table(
    trajectory: &Trajectory,
    robot: &Robot,
    form: CommandForm,
    joints: Option<&ControllerJoints>,
) -> Result<CommandTable, CommandError> {
    let name = match form {
        CommandForm::Twist => "twist",
        CommandForm::WheelJoints => "wheel-joints",
        CommandForm::Steering => "steering",
    };
    // The last row (the end, commanding zero) is part of the hold commands.
    let held = trajectory.hold_commands(robot);
    let mut columns = vec!["t_s".to_string()];
    let mut rows = Vec::with_capacity(held.len());
    match (form, &robot.platform) {
        (CommandForm::Twist, _) => {
            columns.extend(["linear_x_mps".to_string(), "angular_z_radps".to_string()]);
            for c in &held {
                let (v, w) = crate::robot::kinematics::twist_of_command(robot, &c.command)
                    .ok_or_else(|| err(name, "a command does not match the robot's platform"))?;
                rows.push(vec![c.t_s, v, w]);
            }
        }
        (CommandForm::Steering, Platform::DiffDrive(_)) => {
            return Err(err(
                name,
                "a differential drive has no steering angle: use twist or wheel-joints",
            ));
        }
        (CommandForm::Steering, Platform::Car(_)) => {
            columns.extend(["linear_x_mps".to_string(), "steering_angle_rad".to_string()]);
            for c in &held {
                if let Command::Steer { v_mps, steer_rad } = c.command {
                    rows.push(vec![c.t_s, v_mps, steer_rad]);
                }
            }
        }
        (CommandForm::WheelJoints, Platform::DiffDrive(_)) => {
            let (left, right) = match joints {
                Some(j) if !j.left_or_traction.is_empty() && !j.right_or_steering.is_empty() => {
                    (j.left_or_traction.clone(), j.right_or_steering.clone())
                }
                _ => (
                    vec!["left_wheel".to_string()],
                    vec!["right_wheel".to_string()],
                ),
            };
            columns.extend(
                left.iter()
                    .chain(right.iter())
                    .map(|j| format!("{j}_radps")),
            );
            for c in &held {
                if let Command::Wheels {
                    wheel_left_radps,
                    wheel_right_radps,
                } = c.command
                {
                    let mut row = vec![c.t_s];
                    row.extend(std::iter::repeat_n(wheel_left_radps, left.len()));
                    row.extend(std::iter::repeat_n(wheel_right_radps, right.len()));
                    rows.push(row);
                }
            }
        }
        (CommandForm::WheelJoints, Platform::Car(car)) => {
            let Some(j) = joints else {
                return Err(err(
                    name,
                    "car joint commands need the controller's joints and traction wheel radius: give --ros2-control",
                ));
            };
            let r = j
                .traction_radius_m
                .filter(|r| *r > 0.0)
                .ok_or_else(|| err(name, "the controller gives no traction wheel radius"))?;
            if j.right_or_steering.len() >= 2 && j.steering_track_m.is_none() {
                return Err(err(
                    name,
                    "two steering joints need the steered track (front_wheel_track or steering_track_width)",
                ));
            }
            columns.extend(j.left_or_traction.iter().map(|n| format!("{n}_radps")));
            columns.extend(j.right_or_steering.iter().map(|n| format!("{n}_rad")));
            let l = car.wheelbase_m;
            for c in &held {
                if let Command::Steer { v_mps, steer_rad } = c.command {
                    let mut row = vec![c.t_s];
                    row.extend(std::iter::repeat_n(v_mps / r, j.left_or_traction.len()));
                    match (j.right_or_steering.len(), j.steering_track_m) {
                        (2, Some(t)) => {
                            let (a_left, a_right) = ackermann_angles(steer_rad, l, t);
                            if j.first_steering_is_left {
                                row.extend([a_left, a_right]);
                            } else {
                                row.extend([a_right, a_left]);
                            }
                        }
                        (n, _) => row.extend(std::iter::repeat_n(steer_rad, n)),
                    }
                    rows.push(row);
                }
            }
        }
    }
    Ok(CommandTable { columns, rows })
}

/// The left and right wheel angles of an Ackermann axle for the bicycle angle `delta`
/// (wheelbase `l`, steered track `t`): the centre radius is `R = l / tan(delta)` and each wheel
/// points at the same centre, `atan(l / (R - t / 2))` on the left, `atan(l / (R + t / 2))` on
/// the right (R signed: positive for left turns).
pub fn ackermann_angles(delta: f64, l: f64, t: f64) -> (f64, f64) {
    if delta == 0.0 {
        return (0.0, 0.0);
    }
    let k = delta.tan() / l; // signed curvature
    // atan(l / (R -/+ t/2)) written through the curvature, so it stays finite near delta = 0.
    let left = (l * k).atan2(1.0 - 0.5 * t * k);
    let right = (l * k).atan2(1.0 + 0.5 * t * k);
    (left, right)
}

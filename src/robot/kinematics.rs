//! Exact kinematics of constant commands, forward Euler, and command rollout.
//!
//! Entry points: [`integrate_exact`], [`integrate_euler`], [`Command`], [`rollout`],
//! [`parse_commands_csv`].
//!
//! A constant body twist `(v, omega)` held for `dt` moves the reference point along a
//! straight line (`omega = 0`), an exact circular arc, or not at all (a rotation in place,
//! `v = 0`). [`integrate_exact`] evaluates that motion in closed form, written through the
//! chord `v dt sinc(omega dt / 2)` so that it stays exact as `omega -> 0`.

use serde::Serialize;

use super::{Platform, Robot};
use crate::geom::{Pose2, normalize_angle};
use crate::motion::displace;

mod csv;

pub use csv::parse_commands_csv;
use csv::{STEER_COLUMNS, WHEEL_COLUMNS};

/// The pose after holding the body twist `(v_mps, omega_radps)` for `dt_s`, in closed form
/// (exact arc, exact rotation in place: [`displace`]). The heading is normalised.
#[inline]
pub fn integrate_exact(pose: Pose2, v_mps: f64, omega_radps: f64, dt_s: f64) -> Pose2 {
    displace(&pose, v_mps * dt_s, omega_radps * dt_s).normalized()
}

/// One forward-Euler step of the unicycle `(v cos theta, v sin theta, omega)` over `dt_s`.
#[inline]
pub fn integrate_euler(pose: Pose2, v_mps: f64, omega_radps: f64, dt_s: f64) -> Pose2 {
    Pose2::new(
        pose.x + v_mps * pose.theta.cos() * dt_s,
        pose.y + v_mps * pose.theta.sin() * dt_s,
        normalize_angle(pose.theta + omega_radps * dt_s),
    )
}

/// A platform command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Command {
    /// Differential drive: wheel speeds, rad/s (positive drives forward).
    Wheels {
        /// Left wheel speed, rad/s.
        wheel_left_radps: f64,
        /// Right wheel speed, rad/s.
        wheel_right_radps: f64,
    },
    /// Car: rear-axle speed (negative = reverse) and steering angle (positive = left).
    Steer {
        /// Speed of the reference point, m/s.
        v_mps: f64,
        /// Steering angle, radians.
        steer_rad: f64,
    },
}

/// A command that holds from `t_s` until the next command's `t_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimedCommand {
    /// Start time of the command, seconds.
    pub t_s: f64,
    /// The command.
    pub command: Command,
}

/// How to integrate between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Integration {
    /// Closed form: exact for piecewise-constant commands at any step.
    #[default]
    Exact,
    /// Forward Euler: first-order error in the step.
    Euler,
}

/// Options of [`rollout`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RolloutOptions {
    /// Output (and, for Euler, integration) step, seconds. Default 0.01 s.
    pub dt_s: f64,
    /// Integration method. Default exact.
    pub integration: Integration,
}

impl Default for RolloutOptions {
    fn default() -> Self {
        Self {
            dt_s: 0.01,
            integration: Integration::Exact,
        }
    }
}

/// A pose of a rollout with the body twist being commanded there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RolloutSample {
    /// Time, seconds.
    pub t_s: f64,
    /// The pose.
    #[serde(flatten)]
    pub pose: Pose2,
    /// Commanded speed of the reference point, m/s.
    pub v_mps: f64,
    /// Commanded yaw rate, rad/s.
    pub omega_radps: f64,
}

/// A command that breaks a platform limit. Reported, never silently clamped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitExceedance {
    /// Violation kind (DESIGN §7): `wheel_speed_exceeded`, `speed_exceeded`,
    /// `reverse_forbidden`, `curvature_exceeded`, `lateral_accel_exceeded`,
    /// `rotation_in_place_forbidden`.
    pub kind: &'static str,
    /// Index of the command row (0-based, data rows only).
    pub row: usize,
    /// Start time of that command, seconds.
    pub t_s: f64,
    /// The offending value (unit in `message`).
    pub value: f64,
    /// The limit it breaks.
    pub limit: f64,
    /// One sentence for a person.
    pub message: String,
}

/// The result of [`rollout`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rollout {
    /// Poses at every step and at every command boundary, in time order.
    pub samples: Vec<RolloutSample>,
    /// Commands beyond the platform's limits.
    pub exceedances: Vec<LimitExceedance>,
}

/// Why a rollout could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RolloutError {
    /// Fewer than two rows: the last row only marks the end time.
    #[error("need at least two command rows (the last one marks the end time), got {0}")]
    TooFewCommands(usize),
    /// Times do not increase strictly.
    #[error("row {row}: t_s = {t_s} s does not increase past the previous row's {previous_s} s")]
    TimeNotIncreasing {
        /// Row index.
        row: usize,
        /// Its time, seconds.
        t_s: f64,
        /// The previous row's time, seconds.
        previous_s: f64,
    },
    /// A value is NaN or infinite.
    #[error("row {row}: {field} = {value} is not a finite number")]
    NotFinite {
        /// Row index.
        row: usize,
        /// Column name.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// The command kind does not match the platform.
    #[error("row {row}: {found} commands do not drive a {model} robot (expected {expected})")]
    WrongCommandKind {
        /// Row index.
        row: usize,
        /// What was given.
        found: &'static str,
        /// The robot model.
        model: &'static str,
        /// What the model takes.
        expected: &'static str,
    },
    /// The commands span more steps of `dt_s` than [`MAX_ROLLOUT_SAMPLES`].
    #[error(
        "the commands span {duration_s:e} s, {steps:e} steps of dt_s = {dt_s} s: more than the limit of {MAX_ROLLOUT_SAMPLES} samples (raise dt_s or shorten the commands)"
    )]
    TooManySamples {
        /// Last minus first command time, seconds.
        duration_s: f64,
        /// The output step, seconds.
        dt_s: f64,
        /// Steps needed.
        steps: f64,
    },
    /// The start pose or step is not usable.
    #[error("invalid {what}: {value}")]
    InvalidOption {
        /// What is invalid.
        what: &'static str,
        /// Its value.
        value: String,
    },
}

/// The most samples a rollout writes (a guard against command times such as `1e300` that
/// would ask for more memory than any machine has).
pub const MAX_ROLLOUT_SAMPLES: usize = 5_000_000;

impl Command {
    fn kind_name(&self) -> &'static str {
        match self {
            Command::Wheels { .. } => "wheel-speed",
            Command::Steer { .. } => "speed/steering",
        }
    }

    fn values(&self) -> [(&'static str, f64); 2] {
        match *self {
            Command::Wheels {
                wheel_left_radps,
                wheel_right_radps,
            } => [
                ("wheel_left_radps", wheel_left_radps),
                ("wheel_right_radps", wheel_right_radps),
            ],
            Command::Steer { v_mps, steer_rad } => [("v_mps", v_mps), ("steer_rad", steer_rad)],
        }
    }
}

/// The body twist `(v, omega)` that `command` produces on `robot`.
pub fn twist_of_command(robot: &Robot, command: &Command) -> Option<(f64, f64)> {
    match (&robot.platform, *command) {
        (
            Platform::DiffDrive(d),
            Command::Wheels {
                wheel_left_radps,
                wheel_right_radps,
            },
        ) => Some(d.twist_of_wheels(wheel_left_radps, wheel_right_radps)),
        (Platform::Car(c), Command::Steer { v_mps, steer_rad }) => {
            Some((v_mps, c.yaw_rate_radps(v_mps, steer_rad)))
        }
        _ => None,
    }
}

/// Every limit `command` (row `row`, starting at `t_s`) breaks on `robot`.
pub fn command_exceedances(
    robot: &Robot,
    row: usize,
    t_s: f64,
    command: &Command,
) -> Vec<LimitExceedance> {
    let mut out = Vec::new();
    let mut push = |kind, value: f64, limit: f64, message: String| {
        out.push(LimitExceedance {
            kind,
            row,
            t_s,
            value,
            limit,
            message,
        })
    };
    match (&robot.platform, *command) {
        (
            Platform::DiffDrive(d),
            Command::Wheels {
                wheel_left_radps,
                wheel_right_radps,
            },
        ) => {
            let w_max = d.max_wheel_speed_radps;
            for (side, w) in [("left", wheel_left_radps), ("right", wheel_right_radps)] {
                if w.abs() > w_max {
                    push(
                        "wheel_speed_exceeded",
                        w,
                        w_max,
                        format!("{side} wheel speed {w} rad/s exceeds the limit {w_max} rad/s"),
                    );
                }
            }
            let (v, omega) = d.twist_of_wheels(wheel_left_radps, wheel_right_radps);
            if v < 0.0 && !d.reverse {
                push(
                    "reverse_forbidden",
                    v,
                    0.0,
                    format!("speed {v} m/s drives backwards but the robot may not reverse"),
                );
            }
            let l = &d.limits;
            if let Some(max) = l.max_speed_mps.filter(|&m| v > m) {
                push(
                    "speed_exceeded",
                    v,
                    max,
                    format!("speed {v} m/s exceeds max_speed_mps {max} m/s"),
                );
            }
            if let Some(max) = l.max_reverse_speed_mps.filter(|&m| -v > m) {
                push(
                    "speed_exceeded",
                    v,
                    -max,
                    format!(
                        "reverse speed {} m/s exceeds max_reverse_speed_mps {max} m/s",
                        -v
                    ),
                );
            }
            if let Some(max) = l.max_yaw_rate_radps.filter(|&m| omega.abs() > m) {
                push(
                    "speed_exceeded",
                    omega,
                    max,
                    format!("yaw rate {omega} rad/s exceeds max_yaw_rate_radps {max} rad/s"),
                );
            }
            if let Some(max) = l.max_lateral_accel_mps2.filter(|&m| (v * omega).abs() > m) {
                push(
                    "lateral_accel_exceeded",
                    (v * omega).abs(),
                    max,
                    format!(
                        "lateral acceleration {} m/s^2 exceeds {max} m/s^2",
                        (v * omega).abs()
                    ),
                );
            }
        }
        (Platform::Car(c), Command::Steer { v_mps, steer_rad }) => {
            if v_mps > c.max_speed_mps {
                push(
                    "speed_exceeded",
                    v_mps,
                    c.max_speed_mps,
                    format!(
                        "speed {v_mps} m/s exceeds max_speed_mps {} m/s",
                        c.max_speed_mps
                    ),
                );
            }
            if v_mps < 0.0 {
                if !c.reverse {
                    push(
                        "reverse_forbidden",
                        v_mps,
                        0.0,
                        format!("speed {v_mps} m/s drives backwards but the car may not reverse"),
                    );
                } else if -v_mps > c.reverse_speed_limit_mps() {
                    push(
                        "speed_exceeded",
                        v_mps,
                        -c.reverse_speed_limit_mps(),
                        format!(
                            "reverse speed {} m/s exceeds max_reverse_speed_mps {} m/s",
                            -v_mps,
                            c.reverse_speed_limit_mps()
                        ),
                    );
                }
            }
            if steer_rad.abs() > c.max_steer_rad {
                push(
                    "curvature_exceeded",
                    steer_rad,
                    c.max_steer_rad,
                    format!(
                        "steering angle {steer_rad} rad exceeds max_steer_rad {} rad",
                        c.max_steer_rad
                    ),
                );
            }
            let a_lat = v_mps * v_mps * c.curvature_of_steer(steer_rad).abs();
            if a_lat > c.max_lateral_accel_mps2 {
                push(
                    "lateral_accel_exceeded",
                    a_lat,
                    c.max_lateral_accel_mps2,
                    format!(
                        "lateral acceleration {a_lat} m/s^2 exceeds max_lateral_accel_mps2 {} m/s^2",
                        c.max_lateral_accel_mps2
                    ),
                );
            }
        }
        _ => {}
    }
    out
}

/// Rolls a command sequence out from `start`. A row's command holds from its `t_s` until the
/// next row's `t_s`; the last row only marks the end time. Samples are written every
/// `options.dt_s` within each interval and at every boundary.
///
/// With [`Integration::Exact`] each sample is computed in closed form from the interval's
/// start pose, so the result does not depend on the step. With [`Integration::Euler`] the
/// robot is stepped forward at `dt_s`.
///
/// Commands beyond the platform's limits are integrated as given and listed in
/// [`Rollout::exceedances`].
pub fn rollout(
    robot: &Robot,
    start: Pose2,
    commands: &[TimedCommand],
    options: &RolloutOptions,
) -> Result<Rollout, RolloutError> {
    if !start.is_finite() {
        return Err(RolloutError::InvalidOption {
            what: "start pose",
            value: format!("{start:?}"),
        });
    }
    if !(options.dt_s.is_finite() && options.dt_s > 0.0) {
        return Err(RolloutError::InvalidOption {
            what: "dt_s",
            value: options.dt_s.to_string(),
        });
    }
    if commands.len() < 2 {
        return Err(RolloutError::TooFewCommands(commands.len()));
    }
    let model = robot.platform.model_name();
    let expected = match robot.platform {
        Platform::DiffDrive(_) => WHEEL_COLUMNS,
        Platform::Car(_) => STEER_COLUMNS,
    };
    for (row, c) in commands.iter().enumerate() {
        if !c.t_s.is_finite() {
            return Err(RolloutError::NotFinite {
                row,
                field: "t_s",
                value: c.t_s,
            });
        }
        for (field, value) in c.command.values() {
            if !value.is_finite() {
                return Err(RolloutError::NotFinite { row, field, value });
            }
        }
        if row > 0 && c.t_s <= commands[row - 1].t_s {
            return Err(RolloutError::TimeNotIncreasing {
                row,
                t_s: c.t_s,
                previous_s: commands[row - 1].t_s,
            });
        }
        if twist_of_command(robot, &c.command).is_none() {
            return Err(RolloutError::WrongCommandKind {
                row,
                found: c.command.kind_name(),
                model,
                expected,
            });
        }
    }

    let steps: f64 = commands
        .windows(2)
        .map(|w| ((w[1].t_s - w[0].t_s) / options.dt_s).ceil().max(1.0))
        .sum();
    if steps >= MAX_ROLLOUT_SAMPLES as f64 {
        return Err(RolloutError::TooManySamples {
            duration_s: commands[commands.len() - 1].t_s - commands[0].t_s,
            dt_s: options.dt_s,
            steps,
        });
    }
    let mut samples = Vec::new();
    let mut exceedances = Vec::new();
    let mut pose = start;
    for (row, pair) in commands.windows(2).enumerate() {
        let (c, next) = (&pair[0], &pair[1]);
        exceedances.extend(command_exceedances(robot, row, c.t_s, &c.command));
        let (v, omega) = twist_of_command(robot, &c.command).unwrap_or((0.0, 0.0));
        let duration = next.t_s - c.t_s;
        let steps = ((duration / options.dt_s).ceil() as usize).max(1);
        let interval_start = pose;
        samples.push(RolloutSample {
            t_s: c.t_s,
            pose,
            v_mps: v,
            omega_radps: omega,
        });
        for k in 1..=steps {
            let tau = if k == steps {
                duration
            } else {
                k as f64 * options.dt_s
            };
            pose = match options.integration {
                Integration::Exact => integrate_exact(interval_start, v, omega, tau),
                Integration::Euler => {
                    let prev_tau = if k == 1 {
                        0.0
                    } else {
                        (k - 1) as f64 * options.dt_s
                    };
                    integrate_euler(pose, v, omega, tau - prev_tau)
                }
            };
            if k < steps {
                samples.push(RolloutSample {
                    t_s: c.t_s + tau,
                    pose,
                    v_mps: v,
                    omega_radps: omega,
                });
            }
        }
    }
    let last = commands[commands.len() - 1];
    samples.push(RolloutSample {
        t_s: last.t_s,
        pose,
        v_mps: 0.0,
        omega_radps: 0.0,
    });
    Ok(Rollout {
        samples,
        exceedances,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_matches_arc_formula() {
        let p = Pose2::new(1.0, 2.0, 0.3);
        let (v, w, dt) = (1.3, 0.7, 2.1);
        let q = integrate_exact(p, v, w, dt);
        let r = v / w;
        let x = p.x + r * ((p.theta + w * dt).sin() - p.theta.sin());
        let y = p.y - r * ((p.theta + w * dt).cos() - p.theta.cos());
        assert!((q.x - x).abs() < 1e-12 && (q.y - y).abs() < 1e-12);
    }

    #[test]
    fn small_omega_is_continuous_with_straight() {
        let p = Pose2::new(0.0, 0.0, 1.0);
        let a = integrate_exact(p, 2.0, 1e-9, 3.0);
        let b = integrate_exact(p, 2.0, 0.0, 3.0);
        assert!(a.distance_m(&b) < 1e-8);
        assert_eq!(b.x, 6.0 * 1f64.cos());
    }

    #[test]
    fn csv_header_is_checked() {
        assert!(parse_commands_csv("t_s,v,steer\n0,1,0\n").is_err());
        let c = parse_commands_csv("t_s,v_mps,steer_rad\n0,1,0.1\n1,0,0\n").unwrap();
        assert_eq!(c.len(), 2);
        let e = parse_commands_csv("t_s,v_mps,steer_rad\n0,x,0.1\n").unwrap_err();
        assert!(e.contains("line 2") && e.contains("v_mps"), "{e}");
    }
}

//! Platform models: differential drive and car-like (bicycle) bases, their footprints and
//! limits, exact kinematics, and loading robot files (DESIGN §4).
//!
//! Entry points: [`Robot`], [`Platform`], [`DiffDrive`], [`Car`], [`Footprint`],
//! [`load_robot`] / [`Robot::from_toml_str`], and the kinematics in [`kinematics`].
//!
//! Reference points (DESIGN §3): the midpoint between the wheel centres for a differential
//! drive, the centre of the rear axle for a car. Track width is measured between wheel centres.

mod file;
mod footprint;
pub mod kinematics;

use std::f64::consts::FRAC_PI_2;

use serde::{Deserialize, Serialize};

pub use file::load_robot;
pub(crate) use file::toml_error_sentence;
pub use footprint::Footprint;
pub(crate) use footprint::{Nav2Defect, nav2_points};

/// An error in a robot description: a bad value, a missing or unknown key, or an unreadable
/// file. Every variant names the key (and the file when one was read) and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    /// A key holds a value outside its valid range.
    #[error("{}`{key}` = {value}: {reason}", file_prefix(.file))]
    InvalidValue {
        /// The file the value came from, when it came from a file.
        file: Option<String>,
        /// The key at fault, with its section (`car.max_steer_rad`).
        key: String,
        /// The offending value as written.
        value: String,
        /// Why the value is rejected.
        reason: String,
    },
    /// The file is not valid TOML, has a wrong type, or a missing or unknown key.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// What is wrong, with the line and key.
        message: String,
    },
    /// The file could not be read.
    #[error("cannot read robot file {file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's reason.
        message: String,
    },
}

fn file_prefix(file: &Option<String>) -> String {
    match file {
        Some(f) => format!("{f}: "),
        None => String::new(),
    }
}

impl RobotError {
    pub(crate) fn invalid(key: &str, value: impl Into<String>, reason: &str) -> Self {
        RobotError::InvalidValue {
            file: None,
            key: key.to_string(),
            value: value.into(),
            reason: reason.to_string(),
        }
    }

    /// The same error attributed to `file` (when it names none yet).
    pub fn in_file(self, file: &str) -> Self {
        match self {
            RobotError::InvalidValue {
                file: None,
                key,
                value,
                reason,
            } => RobotError::InvalidValue {
                file: Some(file.to_string()),
                key,
                value,
                reason,
            },
            other => other,
        }
    }

    fn prefixed(self, section: &str) -> Self {
        match self {
            RobotError::InvalidValue {
                file,
                key,
                value,
                reason,
            } => RobotError::InvalidValue {
                file,
                key: format!("{section}.{key}"),
                value,
                reason,
            },
            other => other,
        }
    }
}

fn positive(key: &str, value: f64) -> Result<f64, RobotError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(RobotError::invalid(
            key,
            value.to_string(),
            "must be a finite number greater than zero",
        ))
    }
}

fn positive_opt(key: &str, value: Option<f64>) -> Result<(), RobotError> {
    match value {
        Some(v) => positive(key, v).map(|_| ()),
        None => Ok(()),
    }
}

/// Optional body limits of a differential drive, as velocity smoothers of navigation stacks
/// have them. `None` means no limit beyond the wheels'.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BodyLimits {
    /// Forward speed limit, m/s.
    pub max_speed_mps: Option<f64>,
    /// Reverse speed limit (a positive number), m/s.
    pub max_reverse_speed_mps: Option<f64>,
    /// Acceleration limit, m/s^2.
    pub max_accel_mps2: Option<f64>,
    /// Deceleration limit (a positive number), m/s^2.
    pub max_decel_mps2: Option<f64>,
    /// Yaw-rate limit, rad/s.
    pub max_yaw_rate_radps: Option<f64>,
    /// Lateral (centripetal) acceleration limit, m/s^2.
    pub max_lateral_accel_mps2: Option<f64>,
}

/// A differential-drive base: two driven wheels on one axle; it can spin in place.
///
/// `v = r/2 (wR + wL)`, `omega = r/L (wR - wL)` (DESIGN §1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct DiffDrive {
    /// Wheel radius r, metres.
    pub wheel_radius_m: f64,
    /// Track width L between the wheel centres, metres.
    pub track_width_m: f64,
    /// Wheel speed limit w_max, rad/s (same for both wheels and both directions).
    pub max_wheel_speed_radps: f64,
    /// Wheel angular acceleration limit, rad/s^2.
    pub max_wheel_accel_radps2: f64,
    /// Whether the base may drive backwards.
    pub reverse: bool,
    /// Optional body limits.
    pub limits: BodyLimits,
}

impl DiffDrive {
    /// Checks every parameter; the error names the key and value.
    pub fn validate(&self) -> Result<(), RobotError> {
        positive("wheel_radius_m", self.wheel_radius_m)?;
        positive("track_width_m", self.track_width_m)?;
        positive("max_wheel_speed_radps", self.max_wheel_speed_radps)?;
        positive("max_wheel_accel_radps2", self.max_wheel_accel_radps2)?;
        let l = &self.limits;
        positive_opt("max_speed_mps", l.max_speed_mps)?;
        positive_opt("max_reverse_speed_mps", l.max_reverse_speed_mps)?;
        positive_opt("max_accel_mps2", l.max_accel_mps2)?;
        positive_opt("max_decel_mps2", l.max_decel_mps2)?;
        positive_opt("max_yaw_rate_radps", l.max_yaw_rate_radps)?;
        positive_opt("max_lateral_accel_mps2", l.max_lateral_accel_mps2)?;
        Ok(())
    }

    /// The wheel rim speed limit `r * w_max`, m/s.
    #[inline]
    pub fn max_rim_speed_mps(&self) -> f64 {
        self.wheel_radius_m * self.max_wheel_speed_radps
    }

    /// The forward speed limit: `r * w_max`, or the body limit when it is lower, m/s.
    pub fn max_speed_mps(&self) -> f64 {
        min_opt(self.max_rim_speed_mps(), self.limits.max_speed_mps)
    }

    /// The reverse speed limit (a positive number, zero when reverse is not allowed), m/s.
    pub fn max_reverse_speed_mps(&self) -> f64 {
        if self.reverse {
            min_opt(self.max_rim_speed_mps(), self.limits.max_reverse_speed_mps)
        } else {
            0.0
        }
    }

    /// The yaw-rate limit when spinning in place: `2 r w_max / L`, or the body limit, rad/s.
    pub fn max_yaw_rate_radps(&self) -> f64 {
        min_opt(
            2.0 * self.max_rim_speed_mps() / self.track_width_m,
            self.limits.max_yaw_rate_radps,
        )
    }

    /// Body twist `(v_mps, omega_radps)` of the wheel speeds `(wL, wR)` in rad/s.
    #[inline]
    pub fn twist_of_wheels(&self, wheel_left_radps: f64, wheel_right_radps: f64) -> (f64, f64) {
        let r = self.wheel_radius_m;
        (
            0.5 * r * (wheel_right_radps + wheel_left_radps),
            r / self.track_width_m * (wheel_right_radps - wheel_left_radps),
        )
    }

    /// Wheel speeds `(wL, wR)` in rad/s that produce the body twist `(v, omega)`.
    #[inline]
    pub fn wheels_of_twist(&self, v_mps: f64, omega_radps: f64) -> (f64, f64) {
        let half = 0.5 * self.track_width_m * omega_radps;
        (
            (v_mps - half) / self.wheel_radius_m,
            (v_mps + half) / self.wheel_radius_m,
        )
    }

    /// True when `|v| + |omega| L/2 <= r w_max`: both wheels within their speed limit.
    #[inline]
    pub fn is_twist_within_wheel_limit(&self, v_mps: f64, omega_radps: f64) -> bool {
        v_mps.abs() + omega_radps.abs() * 0.5 * self.track_width_m
            <= self.max_rim_speed_mps() * (1.0 + 1e-12)
    }
}

/// The smallest turning radius a [`Car`] may have, metres: 1 mm. Below it the arcs' closed
/// forms and the checker's tolerances no longer agree (a car with `max_steer_rad` = 1.5707963,
/// R_min = 7e-8 m, planned paths its own check refused), so such a car is refused when loaded.
pub const MIN_CAR_TURN_RADIUS_M: f64 = 1e-3;

/// A car-like base (bicycle model, reference point at the rear-axle centre). It turns with
/// radius at least `R_min = L / tan(delta_max)` and can never rotate in place.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Car {
    /// Wheelbase L, metres.
    pub wheelbase_m: f64,
    /// Steering angle limit delta_max, radians, in (0, pi/2).
    pub max_steer_rad: f64,
    /// Steering-rate limit, rad/s; `None` = no limit.
    pub max_steer_rate_radps: Option<f64>,
    /// Whether the car may reverse (Reeds-Shepp) or not (Dubins).
    pub reverse: bool,
    /// Forward speed limit, m/s.
    pub max_speed_mps: f64,
    /// Reverse speed limit (positive), m/s; required when `reverse` is true.
    pub max_reverse_speed_mps: Option<f64>,
    /// Acceleration limit, m/s^2.
    pub max_accel_mps2: f64,
    /// Deceleration limit (positive), m/s^2.
    pub max_decel_mps2: f64,
    /// Lateral acceleration limit, m/s^2.
    pub max_lateral_accel_mps2: f64,
}

impl Car {
    /// Checks every parameter; the error names the key and value.
    pub fn validate(&self) -> Result<(), RobotError> {
        positive("wheelbase_m", self.wheelbase_m)?;
        if !(self.max_steer_rad.is_finite()
            && self.max_steer_rad > 0.0
            && self.max_steer_rad < FRAC_PI_2)
        {
            return Err(RobotError::invalid(
                "max_steer_rad",
                self.max_steer_rad.to_string(),
                "must lie in the open interval (0, pi/2)",
            ));
        }
        let r_min = self.min_turn_radius_m();
        if r_min.is_nan() || r_min < MIN_CAR_TURN_RADIUS_M {
            return Err(RobotError::invalid(
                "max_steer_rad",
                self.max_steer_rad.to_string(),
                &format!(
                    "gives R_min = wheelbase_m / tan(max_steer_rad) = {} m, below the {MIN_CAR_TURN_RADIUS_M} m the planner's numerics carry (MIN_CAR_TURN_RADIUS_M)",
                    crate::text::number(r_min)
                ),
            ));
        }
        positive_opt("max_steer_rate_radps", self.max_steer_rate_radps)?;
        positive("max_speed_mps", self.max_speed_mps)?;
        positive_opt("max_reverse_speed_mps", self.max_reverse_speed_mps)?;
        if self.reverse && self.max_reverse_speed_mps.is_none() {
            return Err(RobotError::invalid(
                "max_reverse_speed_mps",
                "(missing)",
                "is required when reverse = true",
            ));
        }
        positive("max_accel_mps2", self.max_accel_mps2)?;
        positive("max_decel_mps2", self.max_decel_mps2)?;
        positive("max_lateral_accel_mps2", self.max_lateral_accel_mps2)?;
        Ok(())
    }

    /// The tightest turning radius `R_min = L / tan(delta_max)`, metres.
    #[inline]
    pub fn min_turn_radius_m(&self) -> f64 {
        self.wheelbase_m / self.max_steer_rad.tan()
    }

    /// The largest curvature `tan(delta_max) / L`, 1/m.
    #[inline]
    pub fn max_curvature_per_m(&self) -> f64 {
        self.max_steer_rad.tan() / self.wheelbase_m
    }

    /// The reverse speed limit (positive; zero when reverse is not allowed), m/s.
    pub fn reverse_speed_limit_mps(&self) -> f64 {
        if self.reverse {
            self.max_reverse_speed_mps.unwrap_or(0.0)
        } else {
            0.0
        }
    }

    /// Yaw rate of the command `(v, delta)`: `v / L tan(delta)`, rad/s.
    #[inline]
    pub fn yaw_rate_radps(&self, v_mps: f64, steer_rad: f64) -> f64 {
        v_mps * steer_rad.tan() / self.wheelbase_m
    }

    /// The path curvature of a steering angle: `tan(delta) / L`, 1/m.
    #[inline]
    pub fn curvature_of_steer(&self, steer_rad: f64) -> f64 {
        steer_rad.tan() / self.wheelbase_m
    }

    /// The steering angle for a path curvature: `atan(L kappa)`, radians.
    #[inline]
    pub fn steer_of_curvature(&self, kappa_per_m: f64) -> f64 {
        (self.wheelbase_m * kappa_per_m).atan()
    }

    /// The steering angle that produces the twist `(v, omega)`; `None` when the twist is a
    /// rotation in place (`v = 0`, `omega != 0`), which a car cannot drive.
    pub fn steer_of_twist(&self, v_mps: f64, omega_radps: f64) -> Option<f64> {
        if v_mps == 0.0 {
            (omega_radps == 0.0).then_some(0.0)
        } else {
            Some(self.steer_of_curvature(omega_radps / v_mps))
        }
    }
}

fn min_opt(a: f64, b: Option<f64>) -> f64 {
    b.map_or(a, |b| a.min(b))
}

/// The kinematic platform of a robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Platform {
    /// Differential drive (`model = "diff-drive"`).
    DiffDrive(DiffDrive),
    /// Car-like bicycle model (`model = "car"`).
    Car(Car),
}

impl Platform {
    /// The model name as written in robot files: `"diff-drive"` or `"car"`.
    pub fn model_name(&self) -> &'static str {
        match self {
            Platform::DiffDrive(_) => "diff-drive",
            Platform::Car(_) => "car",
        }
    }

    /// Whether reverse driving is allowed.
    pub fn allows_reverse(&self) -> bool {
        match self {
            Platform::DiffDrive(d) => d.reverse,
            Platform::Car(c) => c.reverse,
        }
    }

    /// Whether the platform can rotate in place (only a differential drive can).
    pub fn can_rotate_in_place(&self) -> bool {
        matches!(self, Platform::DiffDrive(_))
    }

    /// The largest path curvature it can follow while moving, 1/m (infinite for a
    /// differential drive).
    pub fn max_curvature_per_m(&self) -> f64 {
        match self {
            Platform::DiffDrive(_) => f64::INFINITY,
            Platform::Car(c) => c.max_curvature_per_m(),
        }
    }

    fn validate(&self) -> Result<(), RobotError> {
        match self {
            Platform::DiffDrive(d) => d.validate().map_err(|e| e.prefixed("diff_drive")),
            Platform::Car(c) => c.validate().map_err(|e| e.prefixed("car")),
        }
    }
}

/// A robot: a name, a footprint and a kinematic platform with its limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Robot {
    /// A human-readable name.
    pub name: String,
    /// The footprint in the base frame.
    pub footprint: Footprint,
    /// The platform model and its limits.
    pub platform: Platform,
}

impl Robot {
    /// A validated robot. The footprint is validated by its own constructors.
    pub fn new(
        name: impl Into<String>,
        footprint: Footprint,
        platform: Platform,
    ) -> Result<Self, RobotError> {
        let robot = Robot {
            name: name.into(),
            footprint,
            platform,
        };
        robot.validate()?;
        Ok(robot)
    }

    /// Checks every platform parameter (useful after editing fields in place).
    pub fn validate(&self) -> Result<(), RobotError> {
        if self.name.trim().is_empty() {
            return Err(RobotError::invalid("name", "\"\"", "must not be empty"));
        }
        self.platform.validate()
    }

    /// The tightest turning radius while moving, metres: `R_min` for a car, zero for a
    /// differential drive.
    pub fn min_turn_radius_m(&self) -> f64 {
        match &self.platform {
            Platform::DiffDrive(_) => 0.0,
            Platform::Car(c) => c.min_turn_radius_m(),
        }
    }

    /// The robot as a car, if it is one.
    pub fn as_car(&self) -> Option<&Car> {
        match &self.platform {
            Platform::Car(c) => Some(c),
            Platform::DiffDrive(_) => None,
        }
    }

    /// The robot as a differential drive, if it is one.
    pub fn as_diff_drive(&self) -> Option<&DiffDrive> {
        match &self.platform {
            Platform::DiffDrive(d) => Some(d),
            Platform::Car(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn burger() -> DiffDrive {
        DiffDrive {
            wheel_radius_m: 0.033,
            track_width_m: 0.160,
            max_wheel_speed_radps: 6.6667,
            max_wheel_accel_radps2: 20.0,
            reverse: true,
            limits: BodyLimits::default(),
        }
    }

    #[test]
    fn diff_drive_conversions_round_trip() {
        let d = burger();
        let (wl, wr) = d.wheels_of_twist(0.1, -0.7);
        let (v, w) = d.twist_of_wheels(wl, wr);
        assert!((v - 0.1).abs() < 1e-15 && (w + 0.7).abs() < 1e-15);
        assert!((d.max_speed_mps() - 0.22).abs() < 1e-4);
        assert!((d.max_yaw_rate_radps() - 2.0 * 0.22 / 0.16).abs() < 1e-3);
        // Coupled limit: full speed plus any turn is beyond the wheels.
        assert!(d.is_twist_within_wheel_limit(d.max_speed_mps(), 0.0));
        assert!(!d.is_twist_within_wheel_limit(d.max_speed_mps(), 0.1));
    }

    #[test]
    fn car_min_radius() {
        let c = Car {
            wheelbase_m: 2.8,
            max_steer_rad: 0.75,
            max_steer_rate_radps: None,
            reverse: true,
            max_speed_mps: 2.5,
            max_reverse_speed_mps: Some(2.5),
            max_accel_mps2: 1.0,
            max_decel_mps2: 1.0,
            max_lateral_accel_mps2: 2.0,
        };
        assert!((c.min_turn_radius_m() - 3.006).abs() < 1e-3);
        assert!((c.steer_of_curvature(c.max_curvature_per_m()) - 0.75).abs() < 1e-12);
        assert_eq!(c.steer_of_twist(0.0, 0.3), None);
        let mut bad = c;
        bad.max_steer_rad = FRAC_PI_2;
        let e = Platform::Car(bad).validate().unwrap_err();
        assert!(e.to_string().contains("car.max_steer_rad"), "{e}");
    }
}

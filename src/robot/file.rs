//! Robot files (TOML, DESIGN §4): parsing and validation. Unknown keys are errors.

use std::path::Path;

use serde::Deserialize;

use super::{BodyLimits, Car, DiffDrive, Footprint, Platform, Robot, RobotError, nav2_points};
use crate::text::one_line;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: String,
    model: String,
    footprint_m: Option<Vec<[f64; 2]>>,
    footprint_radius_m: Option<f64>,
    /// Nav2's costmap parameter, a string `"[[x, y], ...]"`.
    footprint: Option<String>,
    /// Nav2's costmap parameter for a circular robot, metres.
    robot_radius: Option<f64>,
    car: Option<RawCar>,
    diff_drive: Option<RawDiffDrive>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCar {
    wheelbase_m: f64,
    max_steer_rad: f64,
    max_steer_rate_radps: Option<f64>,
    reverse: bool,
    max_speed_mps: f64,
    max_reverse_speed_mps: Option<f64>,
    max_accel_mps2: f64,
    max_decel_mps2: f64,
    max_lateral_accel_mps2: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDiffDrive {
    wheel_radius_m: f64,
    track_width_m: f64,
    max_wheel_speed_radps: f64,
    max_wheel_accel_radps2: f64,
    reverse: bool,
    max_speed_mps: Option<f64>,
    max_reverse_speed_mps: Option<f64>,
    max_accel_mps2: Option<f64>,
    max_decel_mps2: Option<f64>,
    max_yaw_rate_radps: Option<f64>,
    max_lateral_accel_mps2: Option<f64>,
}

/// Turns a TOML deserialisation error into one sentence naming the file, the line and,
/// where the line has one, the key.
pub(crate) fn toml_error_sentence(text: &str, err: &toml::de::Error) -> String {
    let message = one_line(err.message().trim().trim_end_matches('.'));
    match err.span() {
        Some(span) => {
            let start = span.start.min(text.len());
            let line_no = text[..start].matches('\n').count() + 1;
            let line = text.lines().nth(line_no - 1).unwrap_or("");
            let key = line
                .split_once('=')
                .map(|(k, _)| k.trim())
                .filter(|k| !k.is_empty() && !k.starts_with('#') && !k.starts_with('['));
            let section = text
                .lines()
                .take(line_no)
                .filter_map(|l| {
                    let t = l.trim();
                    t.starts_with('[')
                        .then(|| t.trim_matches(|c| c == '[' || c == ']').trim())
                })
                .last();
            let place = match section {
                Some(sec) => format!("line {line_no}, section [{}]", one_line(sec)),
                None => format!("line {line_no}"),
            };
            match key {
                Some(k) if !message.contains(&format!("`{k}`")) => {
                    format!("{place}, key `{}`: {message}", one_line(k))
                }
                _ => format!("{place}: {message}"),
            }
        }
        None => message,
    }
}

/// The footprint from exactly one of its four keys: `footprint_m` (a polygon),
/// `footprint_radius_m` (a circle), or Nav2's own parameters, `footprint` (the string
/// `"[[x, y], ...]"`, read as Nav2 reads it) and `robot_radius`. As in Nav2, `footprint = "[]"`
/// next to `robot_radius` means the circle; any other pair is refused as ambiguous.
fn footprint_of(
    polygon_m: Option<Vec<[f64; 2]>>,
    radius_m: Option<f64>,
    nav2: Option<String>,
    robot_radius: Option<f64>,
) -> Result<Footprint, RobotError> {
    let nav2 = nav2.filter(|t| !(robot_radius.is_some() && t.trim() == "[]"));
    let given: Vec<&str> = [
        ("footprint_m", polygon_m.is_some()),
        ("footprint_radius_m", radius_m.is_some()),
        ("footprint", nav2.is_some()),
        ("robot_radius", robot_radius.is_some()),
    ]
    .into_iter()
    .filter_map(|(k, given)| given.then_some(k))
    .collect();
    if given.len() > 1 {
        return Err(RobotError::invalid(
            given[1],
            format!("(given with {})", given[0]),
            "give one footprint: footprint_m or footprint (polygon), footprint_radius_m or robot_radius (circle)",
        ));
    }
    let rekey = |e: RobotError, key: &str| match e {
        RobotError::InvalidValue {
            file,
            key: old,
            value,
            reason,
        } => RobotError::InvalidValue {
            file,
            key: old
                .replacen("footprint_radius_m", key, 1)
                .replacen("footprint_m", key, 1),
            value,
            reason,
        },
        other => other,
    };
    if let Some(poly) = polygon_m {
        Footprint::polygon(poly)
    } else if let Some(r) = radius_m {
        Footprint::circle(r)
    } else if let Some(text) = nav2 {
        let echo = format!("{:?}", one_line(&text));
        let points = nav2_points(&text)
            .map_err(|d| RobotError::invalid("footprint", echo.clone(), &d.reason()))?;
        Footprint::polygon(points).map_err(|e| match e {
            RobotError::InvalidValue { reason, value, .. } => {
                RobotError::invalid("footprint", echo.clone(), &format!("{reason} ({value})"))
            }
            other => other,
        })
    } else if let Some(r) = robot_radius {
        Footprint::circle(r).map_err(|e| rekey(e, "robot_radius"))
    } else {
        Err(RobotError::invalid(
            "footprint_m",
            "(missing)",
            "a footprint is required: footprint_m (polygon) or footprint_radius_m (circle), or Nav2's footprint string or robot_radius",
        ))
    }
}

impl Robot {
    /// Parses and validates a robot description. `origin` names the source (a file path)
    /// in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Robot, RobotError> {
        // A section of the other platform is reported as such, before its fields are read.
        if let Ok(table) = text.parse::<toml::Table>() {
            let model = table.get("model").and_then(|m| m.as_str());
            let wrong = match model {
                Some("car") => Some(("diff_drive", "car")),
                Some("diff-drive") => Some(("car", "diff-drive")),
                _ => None,
            };
            if let Some((section, model)) = wrong.filter(|(s, _)| table.contains_key(*s)) {
                return Err(RobotError::invalid(
                    section,
                    "(section present)",
                    &format!(
                        "a [{section}] section does not belong in a model = \"{model}\" robot"
                    ),
                )
                .in_file(origin));
            }
        }
        let raw: RawRobot = toml::from_str(text).map_err(|e| RobotError::Parse {
            file: origin.to_string(),
            message: toml_error_sentence(text, &e),
        })?;
        Self::from_raw(raw).map_err(|e| e.in_file(origin))
    }

    fn from_raw(raw: RawRobot) -> Result<Robot, RobotError> {
        let footprint = footprint_of(
            raw.footprint_m,
            raw.footprint_radius_m,
            raw.footprint,
            raw.robot_radius,
        )?;
        let platform = match raw.model.as_str() {
            "car" => {
                if raw.diff_drive.is_some() {
                    return Err(RobotError::invalid(
                        "diff_drive",
                        "(section present)",
                        "a [diff_drive] section does not belong in a model = \"car\" robot",
                    ));
                }
                let c = raw.car.ok_or_else(|| {
                    RobotError::invalid("car", "(missing)", "model = \"car\" needs a [car] section")
                })?;
                Platform::Car(Car {
                    wheelbase_m: c.wheelbase_m,
                    max_steer_rad: c.max_steer_rad,
                    max_steer_rate_radps: c.max_steer_rate_radps,
                    reverse: c.reverse,
                    max_speed_mps: c.max_speed_mps,
                    max_reverse_speed_mps: c.max_reverse_speed_mps,
                    max_accel_mps2: c.max_accel_mps2,
                    max_decel_mps2: c.max_decel_mps2,
                    max_lateral_accel_mps2: c.max_lateral_accel_mps2,
                })
            }
            "diff-drive" => {
                if raw.car.is_some() {
                    return Err(RobotError::invalid(
                        "car",
                        "(section present)",
                        "a [car] section does not belong in a model = \"diff-drive\" robot",
                    ));
                }
                let d = raw.diff_drive.ok_or_else(|| {
                    RobotError::invalid(
                        "diff_drive",
                        "(missing)",
                        "model = \"diff-drive\" needs a [diff_drive] section",
                    )
                })?;
                Platform::DiffDrive(DiffDrive {
                    wheel_radius_m: d.wheel_radius_m,
                    track_width_m: d.track_width_m,
                    max_wheel_speed_radps: d.max_wheel_speed_radps,
                    max_wheel_accel_radps2: d.max_wheel_accel_radps2,
                    reverse: d.reverse,
                    limits: BodyLimits {
                        max_speed_mps: d.max_speed_mps,
                        max_reverse_speed_mps: d.max_reverse_speed_mps,
                        max_accel_mps2: d.max_accel_mps2,
                        max_decel_mps2: d.max_decel_mps2,
                        max_yaw_rate_radps: d.max_yaw_rate_radps,
                        max_lateral_accel_mps2: d.max_lateral_accel_mps2,
                    },
                })
            }
            other => {
                return Err(RobotError::invalid(
                    "model",
                    format!("\"{other}\""),
                    "must be \"car\" or \"diff-drive\"",
                ));
            }
        };
        Robot::new(raw.name, footprint, platform)
    }
}

/// Reads and validates a robot file. Errors name the file, the key and the value.
pub fn load_robot(path: &Path) -> Result<Robot, RobotError> {
    let origin = one_line(&path.display().to_string());
    let bytes =
        crate::text::read_input_file(path, crate::text::MAX_INPUT_FILE_BYTES).map_err(|e| {
            RobotError::Io {
                file: origin.clone(),
                message: e.to_string(),
            }
        })?;
    let text = String::from_utf8(bytes).map_err(|e| RobotError::Parse {
        file: origin.clone(),
        message: format!(
            "the file is not valid UTF-8 (byte {})",
            e.utf8_error().valid_up_to()
        ),
    })?;
    Robot::from_toml_str(&text, &origin)
}

#[cfg(test)]
mod tests {
    use super::*;

    const CAR: &str = r#"
name = "compact-car"
model = "car"
footprint_m = [[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]]
[car]
wheelbase_m = 2.6
max_steer_rad = 0.55
max_steer_rate_radps = 0.6
reverse = true
max_speed_mps = 3.0
max_reverse_speed_mps = 1.5
max_accel_mps2 = 1.0
max_decel_mps2 = 2.0
max_lateral_accel_mps2 = 1.5
"#;

    #[test]
    fn design_example_parses() {
        let r = Robot::from_toml_str(CAR, "car.toml").unwrap();
        assert!((r.min_turn_radius_m() - 2.6 / 0.55f64.tan()).abs() < 1e-12);
    }

    #[test]
    fn unknown_key_is_named() {
        let text = CAR.replace("wheelbase_m = 2.6", "wheelbase_m = 2.6\nwheel_base = 2.6");
        let e = Robot::from_toml_str(&text, "car.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("car.toml: "), "{e}");
        assert!(e.contains("wheel_base"), "{e}");
    }

    #[test]
    fn wrong_type_names_key_and_line() {
        let text = CAR.replace("wheelbase_m = 2.6", "wheelbase_m = \"long\"");
        let e = Robot::from_toml_str(&text, "car.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("wheelbase_m") && e.contains("line 6"), "{e}");
    }

    #[test]
    fn nan_value_is_named() {
        let text = CAR.replace("max_speed_mps = 3.0", "max_speed_mps = nan");
        let e = Robot::from_toml_str(&text, "car.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("car.max_speed_mps") && e.contains("NaN"), "{e}");
    }
}

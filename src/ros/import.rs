//! Robots from the files a ROS 2 team already has: the ros2_control controller parameters
//! (diff_drive_controller; the bicycle, Ackermann and tricycle steering controllers) and,
//! optionally, the URDF (wheel and steering joints with their `<limit>`, wheel and base
//! collision geometry). The result is a robot TOML (DESIGN §4) whose every value names its
//! source (file and key, or joint), and the [`Robot`] it parses to.
//!
//! Entry point: [`import_ros2_control`] with an [`ImportRequest`]; the CLI is
//! `kinoplan robot import`.
//!
//! Rules (never a silent choice):
//! - A length given by both files that disagrees by more than [`AGREE_M`] is an error naming
//!   both sources, unless the caller says which to prefer ([`Prefer`]); the choice is then
//!   recorded as a note.
//! - A multiplier other than 1 (`wheel_separation_multiplier`, the wheel radius multipliers)
//!   is applied, because the controller drives with the product, and recorded as a note;
//!   different left and right radius multipliers are an error (kinoplan's model has one wheel
//!   radius).
//! - A value no file gives and no rule derives is an error naming the key and the
//!   `--set section.key=value` that supplies it. A value derived by a rule (for example the
//!   wheel speed limit from the linear speed limit at the rim) is marked *assumed*.
//! - The reference point of kinoplan's models is the midpoint of the driven axle (the wheel
//!   axle of a differential drive, the rear axle of a car). With a URDF, footprints given in the
//!   base frame are moved into that frame; without one, the base frame is assumed to be there
//!   (a note says so).
//!
//! Not read: xacro (expand it first), mesh collision geometry, jerk limits, angular
//! acceleration limits (kinoplan has no yaw-acceleration limit), `wheels_per_side`,
//! odometry and covariance parameters, the wildcard node `/**`.

use std::fmt;

use serde::Serialize;

use crate::robot::{Robot, RobotError};

mod car;
mod footprint;
mod params;
mod platform;
mod sheet;
mod urdf;
mod write;

use params::{Node, ParamFile};
use sheet::{Sheet, Val, reconcile};
use urdf::Urdf;
use write::write_toml;

/// Two lengths closer than this (metres) agree.
pub const AGREE_M: f64 = 1e-4;

/// Which source wins when the controller parameters and the URDF disagree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Prefer {
    /// The controller's parameters (what the controller drives with).
    Controller,
    /// The URDF.
    Urdf,
}

/// Where the footprint comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum FootprintSource {
    /// A Nav2 footprint string, `"[[x, y], ...]"`, in the base frame.
    Nav2(String),
    /// A disk of this radius (Nav2's `robot_radius`), centred on the base frame.
    Radius(f64),
    /// The collision geometry of this URDF link (boxes, cylinders, spheres), projected.
    UrdfLink(String),
}

/// The controller families read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// `diff_drive_controller/DiffDriveController`.
    DiffDrive,
    /// `bicycle_steering_controller/BicycleSteeringController`.
    Bicycle,
    /// `ackermann_steering_controller/AckermannSteeringController`.
    Ackermann,
    /// `tricycle_steering_controller/TricycleSteeringController`.
    Tricycle,
}

impl ControllerKind {
    /// The controller's package name.
    pub fn package(self) -> &'static str {
        match self {
            ControllerKind::DiffDrive => "diff_drive_controller",
            ControllerKind::Bicycle => "bicycle_steering_controller",
            ControllerKind::Ackermann => "ackermann_steering_controller",
            ControllerKind::Tricycle => "tricycle_steering_controller",
        }
    }

    fn of_type(t: &str) -> Option<Self> {
        [
            ControllerKind::DiffDrive,
            ControllerKind::Bicycle,
            ControllerKind::Ackermann,
            ControllerKind::Tricycle,
        ]
        .into_iter()
        .find(|k| t.split('/').next() == Some(k.package()))
    }
}

/// What to import.
#[derive(Debug, Clone)]
pub struct ImportRequest {
    /// The parameter file's contents.
    pub params_text: String,
    /// The parameter file's name, for messages and the TOML header.
    pub params_origin: String,
    /// The controller's node name; `None`: the one controller the file holds.
    pub controller: Option<String>,
    /// The URDF's contents and name.
    pub urdf: Option<(String, String)>,
    /// The footprint.
    pub footprint: FootprintSource,
    /// The robot's name; `None`: the URDF's robot name, else the controller's.
    pub name: Option<String>,
    /// The base frame of the URDF and of a footprint string; `None`: the controller's
    /// `base_frame_id`, else `base_link`.
    pub base_frame: Option<String>,
    /// Values given by the caller, `("car.max_accel_mps2", "1.0")`: they win over the files
    /// (a note records what they replace).
    pub set: Vec<(String, String)>,
    /// Which file wins a disagreement; `None`: a disagreement is an error.
    pub prefer: Option<Prefer>,
}

/// One value of the written robot and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ImportedValue {
    /// The robot TOML key with its section, `diff_drive.wheel_radius_m`.
    pub key: String,
    /// The value as written to the TOML.
    pub value: String,
    /// Its source: `file: key`, `file: joint ...`, or `--set`.
    pub source: String,
    /// True when a rule derived it rather than a file or the caller giving it.
    pub assumed: bool,
}

/// The joints a controller commands, for commands written in its units.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ControllerJoints {
    /// Left wheels (diff-drive) or traction wheels (car), in the file's order.
    pub left_or_traction: Vec<String>,
    /// Right wheels (diff-drive) or steering joints (car).
    pub right_or_steering: Vec<String>,
    /// Traction wheel radius, metres (cars; the diff-drive radius is in the robot).
    pub traction_radius_m: Option<f64>,
    /// Track of the steered wheels, metres (Ackermann: two steering joints).
    pub steering_track_m: Option<f64>,
    /// For two steering joints: true when the first one is the left wheel.
    pub first_steering_is_left: bool,
}

/// The imported robot.
#[derive(Debug, Clone)]
pub struct ImportedRobot {
    /// The robot, parsed from [`ImportedRobot::toml`] (so it is exactly what the file says).
    pub robot: Robot,
    /// The robot TOML with its provenance header and comments.
    pub toml: String,
    /// The controller's node name.
    pub controller: String,
    /// Its family.
    pub kind: ControllerKind,
    /// Every value, in file order, with its source.
    pub values: Vec<ImportedValue>,
    /// Everything the caller should know: multipliers applied, preferences used, frames assumed.
    pub notes: Vec<String>,
    /// The commanded joints.
    pub joints: ControllerJoints,
}

/// Why a robot cannot be imported: the file, the field (key, joint or link) and the value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportError {
    /// The file at fault (or `--set`, `--footprint`).
    pub file: String,
    /// The key, joint or link.
    pub field: String,
    /// The offending value as written (empty when the value is missing).
    pub value: String,
    /// What is wrong and, where there is one, how to fix it.
    pub message: String,
}

impl ImportError {
    pub(crate) fn new(file: &str, field: &str, value: &str, message: &str) -> Self {
        ImportError {
            file: file.to_string(),
            field: field.to_string(),
            value: crate::text::one_line(value),
            message: message.to_string(),
        }
    }
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.value.is_empty() {
            write!(f, "{}: `{}`: {}", self.file, self.field, self.message)
        } else {
            write!(
                f,
                "{}: `{}` = {}: {}",
                self.file, self.field, self.value, self.message
            )
        }
    }
}

impl std::error::Error for ImportError {}

/// The files of a request, read.
fn read(request: &ImportRequest) -> Result<(ParamFile, Option<Urdf>), ImportError> {
    let file = ParamFile::parse(&request.params_text, &request.params_origin)?;
    let urdf = match &request.urdf {
        Some((text, origin)) => Some(Urdf::parse(text, origin)?),
        None => None,
    };
    Ok((file, urdf))
}

/// The rules applied to one request: the controller's node, its family, the base frame,
/// the values found (and missing), the robot section's name, the joints and the driven
/// axle's midpoint in the base frame.
struct Ruled<'f> {
    node: &'f Node,
    kind: ControllerKind,
    base: String,
    sheet: Sheet,
    section: &'static str,
    joints: ControllerJoints,
    axle: [f64; 2],
}

fn apply_rules<'f>(
    request: &ImportRequest,
    file: &'f ParamFile,
    urdf: Option<&Urdf>,
) -> Result<Ruled<'f>, ImportError> {
    let (node, kind) = choose_controller(file, request.controller.as_deref())?;
    let base = request
        .base_frame
        .clone()
        .or_else(|| node.string("base_frame_id").map(str::to_string))
        .unwrap_or_else(|| "base_link".to_string());
    let mut sheet = Sheet {
        set: request.set.clone(),
        ..Sheet::default()
    };
    let ctx = platform::Context {
        node,
        origin: &file.origin,
        urdf,
        base: &base,
        prefer: request.prefer,
    };
    let (section, joints, axle) = match kind {
        ControllerKind::DiffDrive => platform::diff_drive(&ctx, &mut sheet)?,
        _ => car::car(&ctx, kind, &mut sheet)?,
    };
    Ok(Ruled {
        node,
        kind,
        base,
        sheet,
        section,
        joints,
        axle,
    })
}

/// The joints the controller of `request` commands, its traction wheel radius and steered
/// track (for [`crate::ros::commands`]), and its geometry (`diff_drive.wheel_radius_m`,
/// `diff_drive.track_width_m` or `car.wheelbase_m`, when the files give them) to compare with
/// the robot the commands are for. Values the robot file would need but no file gives are not
/// an error here; the footprint is not read.
pub fn controller_joints(
    request: &ImportRequest,
) -> Result<(ControllerJoints, Vec<(String, f64)>), ImportError> {
    let (file, urdf) = read(request)?;
    let ruled = apply_rules(request, &file, urdf.as_ref())?;
    let geometry = [
        "diff_drive.wheel_radius_m",
        "diff_drive.track_width_m",
        "car.wheelbase_m",
    ]
    .iter()
    .filter_map(|k| ruled.sheet.num(k).map(|v| (k.to_string(), v)))
    .collect();
    Ok((ruled.joints, geometry))
}

/// Imports the robot `request` describes.
pub fn import_ros2_control(request: &ImportRequest) -> Result<ImportedRobot, ImportError> {
    let (file, urdf) = read(request)?;
    let Ruled {
        node,
        kind,
        base,
        mut sheet,
        section,
        joints,
        axle,
    } = apply_rules(request, &file, urdf.as_ref())?;
    for (k, _) in &request.set {
        let known = sheet.entries.iter().any(|e| &e.0 == k) || sheet.missing.contains(k);
        if !known {
            return Err(ImportError::new(
                "--set",
                k,
                "",
                &format!(
                    "not a key of a {} robot's [{section}] section",
                    kind.package()
                ),
            ));
        }
    }
    if !sheet.missing.is_empty() {
        let sets: Vec<String> = sheet
            .missing
            .iter()
            .map(|k| format!("--set {k}=VALUE"))
            .collect();
        return Err(ImportError::new(
            &file.origin,
            &sheet.missing.join(", "),
            "",
            &format!(
                "no file gives {} and no rule derives {}: give {}",
                if sheet.missing.len() == 1 {
                    "this value"
                } else {
                    "these values"
                },
                if sheet.missing.len() == 1 {
                    "it"
                } else {
                    "them"
                },
                sets.join(" ")
            ),
        ));
    }
    let footprint = footprint::footprint(
        &request.footprint,
        urdf.as_ref(),
        &base,
        axle,
        &mut sheet.notes,
    )?;
    let name = request
        .name
        .clone()
        .or_else(|| {
            urdf.as_ref()
                .map(|u| u.name.clone())
                .filter(|n| !n.is_empty())
        })
        .unwrap_or_else(|| node.name.clone());
    let toml = write_toml(
        request, &name, kind, &node.name, section, &footprint, &sheet,
    );
    let robot = Robot::from_toml_str(&toml, "(imported robot)").map_err(|e| blame(e, &sheet))?;
    let values = sheet
        .entries
        .iter()
        .map(|(k, v, s, a)| ImportedValue {
            key: k.clone(),
            value: v.toml(),
            source: s.clone(),
            assumed: *a,
        })
        .collect();
    Ok(ImportedRobot {
        robot,
        toml,
        controller: node.name.clone(),
        kind,
        values,
        notes: sheet.notes,
        joints,
    })
}

/// A validation error of the written TOML, told against the value's source.
fn blame(e: RobotError, sheet: &Sheet) -> ImportError {
    match e {
        RobotError::InvalidValue {
            key, value, reason, ..
        } => {
            let source = sheet
                .entries
                .iter()
                .find(|en| en.0 == key)
                .map(|en| en.2.clone())
                .unwrap_or_else(|| "(imported robot)".to_string());
            ImportError::new(&source, &key, &value, &reason)
        }
        other => ImportError::new("(imported robot)", "(robot)", "", &other.to_string()),
    }
}

fn choose_controller<'f>(
    file: &'f ParamFile,
    wanted: Option<&str>,
) -> Result<(&'f Node, ControllerKind), ImportError> {
    let kind_of = |n: &Node| -> Option<ControllerKind> {
        let declared = file
            .declared_type(&n.name)
            .or_else(|| n.string("type").map(str::to_string));
        if let Some(t) = declared {
            return ControllerKind::of_type(&t);
        }
        if n.params.contains_key("wheel_separation") || n.params.contains_key("left_wheel_names") {
            Some(ControllerKind::DiffDrive)
        } else if n.params.contains_key("wheelbase") {
            let has = |k: &str| n.params.contains_key(k);
            Some(
                if has("front_wheel_track")
                    || has("rear_wheel_track")
                    || has("steering_track_width")
                {
                    ControllerKind::Ackermann
                } else if has("wheel_track") || has("traction_track_width") {
                    ControllerKind::Tricycle
                } else {
                    ControllerKind::Bicycle
                },
            )
        } else {
            None
        }
    };
    match wanted {
        Some(name) => {
            let node = file.node(name).ok_or_else(|| {
                ImportError::new(
                    &file.origin,
                    name,
                    "",
                    &format!("no such node (nodes: {})", file.names()),
                )
            })?;
            let kind = kind_of(node).ok_or_else(|| {
                ImportError::new(
                    &file.origin,
                    name,
                    "",
                    "is not a diff_drive_controller or a bicycle/ackermann/tricycle steering controller (no known type, no wheel_separation or wheelbase)",
                )
            })?;
            Ok((node, kind))
        }
        None => {
            let found: Vec<(&Node, ControllerKind)> = file
                .nodes
                .iter()
                .filter(|n| n.name != "controller_manager")
                .filter_map(|n| kind_of(n).map(|k| (n, k)))
                .collect();
            match found.as_slice() {
                [one] => Ok(*one),
                [] => Err(ImportError::new(
                    &file.origin,
                    "(controllers)",
                    "",
                    &format!(
                        "holds no diff_drive or steering controller (nodes: {})",
                        file.names()
                    ),
                )),
                many => {
                    let names: Vec<&str> = many.iter().map(|(n, _)| n.name.as_str()).collect();
                    Err(ImportError::new(
                        &file.origin,
                        "(controllers)",
                        "",
                        &format!(
                            "holds several controllers ({}): choose one with --controller",
                            names.join(", ")
                        ),
                    ))
                }
            }
        }
    }
}

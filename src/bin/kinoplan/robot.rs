//! `kinoplan robot import`: a robot TOML from ros2_control controller parameters and a URDF
//! (library: [`kinoplan::ros::import`]); and the `--commands` flags of `plan` and `profile`,
//! which write a trajectory's commands in a controller's units ([`kinoplan::ros::commands`]).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kinoplan::Robot;
use kinoplan::profile::Trajectory;
use kinoplan::ros::commands::{CommandForm, command_table};
use kinoplan::ros::import::{
    FootprintSource, ImportRequest, Prefer, controller_joints, import_ros2_control,
};

use crate::cli_err;
use crate::common::{CliError, Output, read_text};

/// Arguments of `kinoplan robot`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: RobotCommand,
}

#[derive(clap::Subcommand)]
enum RobotCommand {
    /// Write a robot TOML from ros2_control controller parameters (and a URDF); every value
    /// names its source, contradictions are errors (see --prefer).
    Import(ImportArgs),
}

/// `--prefer` values.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum PreferArg {
    /// The controller's parameters win.
    Controller,
    /// The URDF wins.
    Urdf,
}

/// The files that describe a ROS 2 robot.
#[derive(clap::Args)]
pub struct RosFiles {
    /// ROS 2 parameter file of the controllers (`<node>: ros__parameters: ...`, or the older
    /// flat layout).
    #[arg(long = "ros2-control", value_name = "PARAMS.yaml")]
    params: Option<PathBuf>,
    /// The controller's node name in that file (default: the one controller it holds).
    #[arg(long)]
    controller: Option<String>,
    /// The robot's URDF (plain URDF: expand xacro first).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// The base frame of the URDF and of --footprint (default: the controller's
    /// `base_frame_id`, else `base_link`).
    #[arg(long)]
    base_frame: Option<String>,
    /// When the controller and the URDF disagree, take this one (default: refuse).
    #[arg(long, value_enum)]
    prefer: Option<PreferArg>,
}

/// Arguments of `kinoplan robot import`.
#[derive(clap::Args)]
pub struct ImportArgs {
    #[command(flatten)]
    files: RosFiles,
    /// Footprint as a Nav2 string `"[[x, y], ...]"` in the base frame.
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["footprint_radius_m", "footprint_from_urdf"])]
    footprint: Option<String>,
    /// Circular footprint of this radius about the base frame, metres (Nav2 `robot_radius`).
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "footprint_from_urdf"
    )]
    footprint_radius_m: Option<f64>,
    /// Footprint from this URDF link's collision geometry (box, cylinder, sphere), projected.
    #[arg(long, value_name = "LINK")]
    footprint_from_urdf: Option<String>,
    /// The robot's name (default: the URDF's robot name, else the controller's).
    #[arg(long)]
    name: Option<String>,
    /// A value no file gives, or one to replace: `section.key=value`
    /// (`car.max_accel_mps2=1.0`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Write the robot TOML here (atomically); default stdout.
    #[arg(long, short = 'o')]
    out: Option<PathBuf>,
}

impl RosFiles {
    fn request(&self, footprint: FootprintSource) -> Result<Option<ImportRequest>, CliError> {
        let Some(params) = &self.params else {
            if self.controller.is_some() || self.urdf.is_some() {
                return Err(cli_err!(
                    "--controller and --urdf need --ros2-control PARAMS.yaml"
                ));
            }
            return Ok(None);
        };
        let urdf = match &self.urdf {
            Some(p) => Some((read_text(p, "URDF")?, p.display().to_string())),
            None => None,
        };
        Ok(Some(ImportRequest {
            params_text: read_text(params, "ros2_control parameter file")?,
            params_origin: params.display().to_string(),
            controller: self.controller.clone(),
            urdf,
            footprint,
            name: None,
            base_frame: self.base_frame.clone(),
            set: Vec::new(),
            prefer: self.prefer.map(|p| match p {
                PreferArg::Controller => Prefer::Controller,
                PreferArg::Urdf => Prefer::Urdf,
            }),
        }))
    }

    fn inputs(&self) -> Vec<&Path> {
        self.params
            .iter()
            .chain(self.urdf.iter())
            .map(PathBuf::as_path)
            .collect()
    }
}

/// Runs `kinoplan robot`.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    match args.command {
        RobotCommand::Import(a) => import(a),
    }
}

fn import(a: ImportArgs) -> Result<ExitCode, CliError> {
    if a.files.params.is_none() {
        return Err(cli_err!("robot import needs --ros2-control PARAMS.yaml"));
    }
    let footprint = match (&a.footprint, a.footprint_radius_m, &a.footprint_from_urdf) {
        (Some(s), None, None) => FootprintSource::Nav2(s.clone()),
        (None, Some(r), None) => FootprintSource::Radius(r),
        (None, None, Some(l)) => FootprintSource::UrdfLink(l.clone()),
        _ => {
            return Err(cli_err!(
                "robot import needs one footprint: --footprint \"[[x, y], ...]\", --footprint-radius-m R or --footprint-from-urdf LINK"
            ));
        }
    };
    let output = Output::new(a.out.clone(), &a.files.inputs())?;
    let mut request = a
        .files
        .request(footprint)?
        .expect("--ros2-control checked above");
    request.name = a.name.clone();
    for s in &a.set {
        let (k, v) = s
            .split_once('=')
            .ok_or_else(|| cli_err!("--set `{s}`: expected section.key=value"))?;
        request
            .set
            .push((k.trim().to_string(), v.trim().to_string()));
    }
    let imported = import_ros2_control(&request).map_err(|e| cli_err!("{e}"))?;
    for n in &imported.notes {
        eprintln!("kinoplan: note: {n}");
    }
    output.write(imported.toml.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// `--command-form` values.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum FormArg {
    /// `linear_x_mps,angular_z_radps` (cmd_vel).
    Twist,
    /// One column per joint: wheel velocities (rad/s), steering positions (rad).
    WheelJoints,
    /// `linear_x_mps,steering_angle_rad` (cars; AckermannDrive).
    Steering,
}

/// The `--commands` flags of `plan` and `profile`.
#[derive(clap::Args)]
pub struct CommandsArgs {
    /// Also write the trajectory's commands as CSV here (zero-order hold: a row holds until the
    /// next row's t_s).
    #[arg(long, value_name = "FILE.csv")]
    commands: Option<PathBuf>,
    /// The units of --commands.
    #[arg(long, value_enum, default_value = "twist", requires = "commands")]
    command_form: FormArg,
    /// The controller whose joints --command-form wheel-joints names (and whose geometry must
    /// match the robot's).
    #[command(flatten)]
    files: RosFiles,
}

impl CommandsArgs {
    /// The output file of the commands, when asked for (checked against `inputs`).
    pub fn output(&self, inputs: &[&Path]) -> Result<Option<Output>, CliError> {
        self.commands
            .as_ref()
            .map(|p| Output::new(Some(p.clone()), inputs))
            .transpose()
    }

    /// The CSV of `trajectory`'s commands for `robot`.
    pub fn csv(&self, trajectory: &Trajectory, robot: &Robot) -> Result<String, CliError> {
        let form = match self.command_form {
            FormArg::Twist => CommandForm::Twist,
            FormArg::WheelJoints => CommandForm::WheelJoints,
            FormArg::Steering => CommandForm::Steering,
        };
        let joints = match self.files.request(FootprintSource::Radius(1.0))? {
            None => None,
            Some(req) => {
                let (joints, geometry) = controller_joints(&req).map_err(|e| cli_err!("{e}"))?;
                check_geometry(robot, &geometry, &req.params_origin)?;
                Some(joints)
            }
        };
        command_table(trajectory, robot, form, joints.as_ref())
            .map(|t| t.to_csv())
            .map_err(|e| cli_err!("{e}"))
    }
}

/// The controller must drive the robot the trajectory is for.
fn check_geometry(robot: &Robot, geometry: &[(String, f64)], origin: &str) -> Result<(), CliError> {
    for (key, v) in geometry {
        let mine = match (key.as_str(), robot.as_diff_drive(), robot.as_car()) {
            ("diff_drive.wheel_radius_m", Some(d), _) => Some(d.wheel_radius_m),
            ("diff_drive.track_width_m", Some(d), _) => Some(d.track_width_m),
            ("car.wheelbase_m", _, Some(c)) => Some(c.wheelbase_m),
            _ => None,
        };
        if let Some(m) = mine
            && (m - v).abs() > kinoplan::ros::import::AGREE_M
        {
            return Err(cli_err!(
                "{origin}: the controller's {key} is {v:?} but robot `{}` has {m:?}: commands for another robot",
                robot.name
            ));
        }
    }
    Ok(())
}

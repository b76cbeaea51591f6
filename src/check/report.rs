//! The report: violations, their labels, margins and statistics, and the grouping of raw
//! findings into violations.

use serde::Serialize;

use crate::failure::Label;
use crate::geom::Pose2;

use super::CheckOptions;

/// The schema name of a serialised [`FeasibilityReport`].
pub const REPORT_SCHEMA: &str = "kinoplan/check/v1";

/// What breaks (DESIGN §7 kinds, plus `wheel_accel_exceeded`, `yaw_rate_exceeded` and
/// `command_mismatch`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ViolationKind {
    /// The first pose is not the requested start.
    StartMismatch,
    /// Motion not along the heading (the nonholonomic constraint).
    LateralMotion,
    /// An inconsistent step longer than the maximum step.
    PoseJump,
    /// A car rotates in place.
    RotationInPlaceForbidden,
    /// Reverse driving on a robot that may not reverse.
    ReverseForbidden,
    /// Curvature above `tan(delta_max) / L`, or a steering command beyond `delta_max`.
    CurvatureExceeded,
    /// The footprint overlaps an obstacle.
    Collision,
    /// The footprint leaves the map.
    OutOfMap,
    /// The footprint enters unknown space (not allowed).
    UnknownSpace,
    /// Time stamps not increasing while the robot moves.
    TimeNotIncreasing,
    /// Speed above the forward or reverse limit.
    SpeedExceeded,
    /// Acceleration or deceleration of the speed above its limit.
    AccelExceeded,
    /// A wheel speed above `max_wheel_speed_radps`.
    WheelSpeedExceeded,
    /// A wheel acceleration above `max_wheel_accel_radps2`.
    WheelAccelExceeded,
    /// Yaw rate above the body limit `max_yaw_rate_radps`.
    YawRateExceeded,
    /// Steering rate above `max_steer_rate_radps`.
    SteerRateExceeded,
    /// Lateral acceleration above `max_lateral_accel_mps2`.
    LateralAccelExceeded,
    /// The commands (wheel speeds, steering, speed) do not produce the path's motion.
    CommandMismatch,
    /// The last pose is not the requested goal.
    GoalMismatch,
}

impl ViolationKind {
    /// The kind as written in reports.
    pub fn name(self) -> &'static str {
        match self {
            ViolationKind::StartMismatch => "start_mismatch",
            ViolationKind::LateralMotion => "lateral_motion",
            ViolationKind::PoseJump => "pose_jump",
            ViolationKind::RotationInPlaceForbidden => "rotation_in_place_forbidden",
            ViolationKind::ReverseForbidden => "reverse_forbidden",
            ViolationKind::CurvatureExceeded => "curvature_exceeded",
            ViolationKind::Collision => "collision",
            ViolationKind::OutOfMap => "out_of_map",
            ViolationKind::UnknownSpace => "unknown_space",
            ViolationKind::TimeNotIncreasing => "time_not_increasing",
            ViolationKind::SpeedExceeded => "speed_exceeded",
            ViolationKind::AccelExceeded => "accel_exceeded",
            ViolationKind::WheelSpeedExceeded => "wheel_speed_exceeded",
            ViolationKind::WheelAccelExceeded => "wheel_accel_exceeded",
            ViolationKind::YawRateExceeded => "yaw_rate_exceeded",
            ViolationKind::SteerRateExceeded => "steer_rate_exceeded",
            ViolationKind::LateralAccelExceeded => "lateral_accel_exceeded",
            ViolationKind::CommandMismatch => "command_mismatch",
            ViolationKind::GoalMismatch => "goal_mismatch",
        }
    }

    /// The label of an external path's violation (see the module docs).
    pub fn label(self) -> Label {
        use ViolationKind::*;
        match self {
            StartMismatch
            | LateralMotion
            | PoseJump
            | RotationInPlaceForbidden
            | ReverseForbidden
            | CurvatureExceeded
            | Collision
            | OutOfMap
            | UnknownSpace
            | GoalMismatch => Label::PlanningError,
            TimeNotIncreasing | SpeedExceeded | AccelExceeded | WheelSpeedExceeded
            | WheelAccelExceeded | YawRateExceeded | SteerRateExceeded | LateralAccelExceeded
            | CommandMismatch => Label::ControlError,
        }
    }
}

impl std::fmt::Display for ViolationKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One violation, or a run of similar consecutive ones (`count > 1`).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Violation {
    /// What breaks.
    pub kind: ViolationKind,
    /// The DESIGN §7 label.
    pub label: Label,
    /// The first pose index where it breaks (for a motion: the index of the pose it leaves).
    pub index: usize,
    /// Distance travelled at the place it breaks, metres (inside the motion for swept hits).
    pub s_m: f64,
    /// The worst value in the run, in `unit` (for collisions the signed clearance: negative =
    /// penetration depth; for `time_not_increasing` the time step).
    pub value: f64,
    /// The limit it is compared with, in `unit`.
    pub limit: f64,
    /// The unit of `value` and `limit`.
    pub unit: &'static str,
    /// How many consecutive motions or samples break this way.
    pub count: usize,
    /// The last pose index of the run.
    pub end_index: usize,
    /// The index where `value` was reached.
    pub worst_index: usize,
    /// The pose where it breaks (for swept hits: the first contact found).
    pub pose: Option<Pose2>,
    /// One sentence with the values.
    pub message: String,
}

/// How far the path stays from its limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default, schemars::JsonSchema)]
pub struct Margins {
    /// The smallest clearance of the footprint over the whole path, metres (negative when
    /// colliding: minus the deepest penetration found), within 1 mm of the true minimum over
    /// the continuous motions: exact clearances at the poses and at points between them,
    /// refined where the clearance's Lipschitz bound could hide a smaller value. (Computed
    /// with the collision module's exact distance; the collision verdict itself is the
    /// checker's own, see the module docs.)
    pub min_clearance_m: Option<f64>,
    /// The smallest `kappa_max - |kappa|` over translations, 1/m (cars only).
    pub curvature_margin_per_m: Option<f64>,
    /// The smallest `limit - |v|` over all speeds checked, m/s (timed paths only).
    pub speed_margin_mps: Option<f64>,
    /// The largest `|v| / limit` over all speeds checked (timed paths only).
    pub max_speed_fraction: Option<f64>,
    /// The smallest `w_max - |w|` over the wheel speeds checked, rad/s (timed diff-drive).
    pub wheel_speed_margin_radps: Option<f64>,
}

/// Counters of the work done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default, schemars::JsonSchema)]
pub struct CheckStats {
    /// Motions reconstructed.
    pub motions: usize,
    /// Swept collision checks.
    pub swept_checks: usize,
    /// Exact pose checks.
    pub pose_checks: usize,
    /// Exact clearance evaluations for [`Margins::min_clearance_m`].
    pub clearance_evaluations: usize,
}

/// The verdict on a path or trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FeasibilityReport {
    /// Schema name, [`REPORT_SCHEMA`].
    pub schema: &'static str,
    /// True when there is no violation.
    pub feasible: bool,
    /// The robot's name.
    pub robot: String,
    /// `"diff-drive"` or `"car"`.
    pub model: &'static str,
    /// Number of poses checked.
    pub poses: usize,
    /// Whether time stamps were checked.
    pub timed: bool,
    /// Distance travelled by the reference point, metres.
    pub length_m: f64,
    /// Duration (last stamp minus first), seconds, when timed.
    pub duration_s: Option<f64>,
    /// Number of gear changes.
    pub cusps: usize,
    /// Every violation (runs grouped), in path order.
    pub violations: Vec<Violation>,
    /// Margins to the limits.
    pub margins: Margins,
    /// Counters.
    pub stats: CheckStats,
    /// The options used.
    pub options: CheckOptions,
}

impl FeasibilityReport {
    /// The first violation, if any.
    pub fn first(&self) -> Option<&Violation> {
        self.violations.first()
    }

    /// True when some violation has this kind.
    pub fn has(&self, kind: ViolationKind) -> bool {
        self.violations.iter().any(|v| v.kind == kind)
    }

    /// A human-readable summary, one line per violation.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "{} ({}): {} poses, {:.3} m{}: {}\n",
            self.robot,
            self.model,
            self.poses,
            self.length_m,
            self.duration_s
                .map(|d| format!(", {d:.3} s"))
                .unwrap_or_default(),
            if self.feasible {
                "feasible"
            } else {
                "INFEASIBLE"
            }
        );
        for v in &self.violations {
            // A run's message is its first member's; its value is the run's worst.
            let worst = match v.kind {
                _ if v.count == 1 || v.worst_index == v.index => String::new(),
                ViolationKind::Collision
                | ViolationKind::OutOfMap
                | ViolationKind::UnknownSpace => {
                    format!(
                        "; the run's deepest, {:.4} m (clearance {:.4} m), from pose {}",
                        -v.value, v.value, v.worst_index
                    )
                }
                _ => format!(
                    "; the run's worst, {:.4} {} (limit {:.4}), at pose {}",
                    v.value, v.unit, v.limit, v.worst_index
                ),
            };
            s.push_str(&format!(
                "  {} {} at pose {} (s = {:.3} m){}: {}{worst}\n",
                v.label.name(),
                v.kind,
                v.index,
                v.s_m,
                if v.count > 1 {
                    format!(", {} in a row to pose {}", v.count, v.end_index)
                } else {
                    String::new()
                },
                v.message
            ));
        }
        let m = &self.margins;
        let opt = |x: Option<f64>, unit: &str| {
            x.map(|v| format!("{v:.4} {unit}"))
                .unwrap_or_else(|| "-".to_string())
        };
        s.push_str(&format!(
            "  margins: clearance {}, curvature {}, speed {}\n",
            opt(m.min_clearance_m, "m"),
            opt(m.curvature_margin_per_m, "1/m"),
            opt(m.speed_margin_mps, "m/s"),
        ));
        s
    }
}

/// A raw violation before grouping.
#[derive(Debug, Clone)]
pub(super) struct Raw {
    kind: ViolationKind,
    index: usize,
    s_m: f64,
    value: f64,
    limit: f64,
    unit: &'static str,
    /// How bad, for choosing the worst of a run (larger = worse).
    excess: f64,
    pose: Option<Pose2>,
    message: String,
}

#[derive(Default)]
pub(super) struct Collector {
    raw: Vec<Raw>,
}

impl Collector {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn push(
        &mut self,
        kind: ViolationKind,
        index: usize,
        s_m: f64,
        value: f64,
        limit: f64,
        unit: &'static str,
        pose: Option<Pose2>,
        message: String,
    ) {
        let excess = match kind {
            ViolationKind::Collision | ViolationKind::OutOfMap | ViolationKind::UnknownSpace => {
                -value
            }
            ViolationKind::TimeNotIncreasing => -value,
            _ => (value - limit).abs(),
        };
        self.raw.push(Raw {
            kind,
            index,
            s_m,
            value,
            limit,
            unit,
            excess,
            pose,
            message,
        });
    }

    /// Groups runs of the same kind on consecutive (or equal) indices; path order.
    pub(super) fn finish(mut self, own_plan: bool) -> Vec<Violation> {
        self.raw
            .sort_by(|a, b| a.index.cmp(&b.index).then(a.kind.cmp(&b.kind)));
        let mut out: Vec<Violation> = Vec::new();
        for r in self.raw {
            let open = out
                .iter_mut()
                .rev()
                .find(|v| v.kind == r.kind && v.end_index + 1 >= r.index);
            if let Some(v) = open {
                if r.index > v.end_index {
                    v.count += 1;
                    v.end_index = r.index;
                }
                let worst = match v.kind {
                    ViolationKind::Collision
                    | ViolationKind::OutOfMap
                    | ViolationKind::UnknownSpace
                    | ViolationKind::TimeNotIncreasing => -v.value,
                    _ => (v.value - v.limit).abs(),
                };
                if r.excess > worst {
                    v.value = r.value;
                    v.limit = r.limit;
                    v.worst_index = r.index;
                }
                continue;
            }
            out.push(Violation {
                kind: r.kind,
                label: if own_plan {
                    Label::EvaluationError
                } else {
                    r.kind.label()
                },
                index: r.index,
                s_m: r.s_m,
                value: r.value,
                limit: r.limit,
                unit: r.unit,
                count: 1,
                end_index: r.index,
                worst_index: r.index,
                pose: r.pose,
                message: r.message,
            });
        }
        out.sort_by(|a, b| a.index.cmp(&b.index).then(a.kind.cmp(&b.kind)));
        out
    }
}

pub(super) fn min_opt(a: Option<f64>, b: f64) -> Option<f64> {
    Some(a.map_or(b, |a| a.min(b)))
}

pub(super) fn max_opt(a: Option<f64>, b: f64) -> Option<f64> {
    Some(a.map_or(b, |a| a.max(b)))
}

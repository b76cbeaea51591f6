//! Velocity profiles: a near time-optimal, smooth speed schedule along a fixed path, within
//! every platform limit, solved as a convex program with clarabel.
//!
//! Entry points: [`profile_path`] (path + robot -> [`Trajectory`]), [`ProfileOptions`],
//! [`Trajectory::hold_commands`] (zero-order-hold commands for
//! [`crate::robot::kinematics::rollout`]), and [`minimum_time_bound_s`] (an independent
//! forward/backward-integration reference).
//!
//! # Formulation
//!
//! The path is split at every stop: start, goal, cusp (gear change), each end of an in-place
//! rotation, a change of rotation direction, and, for a car with a steering-rate limit, every
//! steering jump larger than [`ProfileOptions::steer_jump_rad`] (the car stops there and
//! steers at standstill for `|d delta| / max_steer_rate`). Each stop-to-stop segment is
//! resampled to at most [`ProfileOptions::max_spacing_m`] (exact arcs) and solved as one
//! program over `b = sdot^2` at the samples and a constant path acceleration `a` per
//! interval, the classic convex form of Verscheure et al. (IEEE TAC 2009) and Lipp & Boyd
//! (Int. J. Control 2014): `b_{i+1} - b_i = 2 ds_i a_i` exactly, so speed varies linearly in
//! time inside each interval and `dt_i = 2 ds_i / (sqrt b_i + sqrt b_{i+1})`.
//!
//! Each segment is first solved exactly without a solver by the classic forward/backward
//! pass of time-optimal path parameterisation (`topp.rs`, the bound TOPP-RA computes): the
//! greatest feasible profile `b*`, so exactly time-optimal whenever the constraint set is a
//! lattice (the pointwise maximum of feasible profiles is feasible), which holds unless a
//! coupled wheel-acceleration row has two positive coefficients (a very tight arc). With
//! `jerk_weight = 0` and [`Objective::MaxSpeed`] that pass is the profile (program `"topp"`,
//! no solver call); where the lattice argument does not hold the LP surrogate
//! `max sum w_j b_j` decides instead. [`Objective::MinTime`] minimises the exact duration as
//! a second-order-cone program (same optimum; the tests check pass = LP = SOCP = TOPP-RA).
//!
//! The clarabel program then only smooths: it maximises the time surrogate minus a convex
//! jerk surrogate `lambda sum omega_i (a_{i+1} - a_i)^2 / J_ref` with
//! `omega_i = (v_ref + v_floor) / ds_mid` from `v_ref = sqrt(b*)`, normalised by its value
//! `J_ref` at `b*` (a penalty, not a hard jerk limit; see [`ProfileOptions::jerk_weight`]),
//! inside the trust box `0.81 b* <= b <= b*` (speeds within 10 % below the optimum). clarabel
//! 0.11 has no warm start (an interior-point method), so the pass shrinks the program
//! instead: the caps become the box, and every acceleration or coupled row that the box
//! already implies is left out. A smoothed segment that costs more than
//! [`ProfileOptions::max_time_loss`] of its time-optimal duration is mixed with `b*` until it
//! does not (both are feasible and the constraints convex). If the solver fails, or its
//! answer breaks a limit, the segment keeps `b*` unsmoothed and the report's status says
//! `"fallback"`: a solver failure is never a claim that the robot cannot drive the path.
//! Each segment's program is scaled by the largest `b` it can reach and by its length, so
//! that a 1 mm segment is solved as accurately as a 100 m one.
//!
//! Constraints (all hard; a limit absent from the robot file is not imposed). Between two
//! samples the curvature is constant (see [`crate::path`]); the limits are stated for the
//! samples and for the finite differences between consecutive samples, which is also what
//! [`Trajectory`] reports:
//!
//! - differential drive: wheel speeds `|v (1 +- kappa L/2)| / r <= w_max` at both ends of every
//!   interval; wheel accelerations `|dw/dt| <= alpha_max` between consecutive samples
//!   (exact `|c a|` inside an arc; where the curvature changes at a sample, two linear rows
//!   bound the coupled term from both sides, which is sound and slightly conservative);
//!   through rotations `omega L / (2 r) <= w_max` and the same acceleration limit; optional
//!   body limits: speed (forward/reverse), accel/decel of `|v|`, yaw rate, lateral accel
//!   `|v omega|`;
//! - car: forward/reverse speed, accel/decel of `|v|`, lateral `v^2 |kappa| <= a_lat`,
//!   curvature `|kappa| <= tan(delta_max) / L` (a path property, checked before solving),
//!   and the steering rate: `|d delta| (sdot_i + sdot_{i+1}) / (2 ds_i) <= delta_dot_max`
//!   between samples, imposed as the sound per-sample caps `sdot <= ds delta_dot_max / |d delta|`
//!   at both ends.
//!
//! Limits are shrunk by [`ProfileOptions::limit_margin`] before solving, and every solution
//! is checked against the constraints again (with the solver out of the loop) before it is
//! returned: a profile that breaks a limit is an error, never a silent result.

mod bounds;
mod error;
mod program;
mod smooth;
mod solve;
mod topp;
mod trajectory;

pub use bounds::minimum_time_bound_s;
use bounds::{binding_description, forward_backward, jerk_weights, verify};
pub use error::ProfileError;
pub(crate) use program::SegmentProblem;
use program::{Node, Segment, build_problem, check_options, check_path, segments, steer_of};
use smooth::{SMOOTHING_BOX, emit, limit_time_loss};
use trajectory::{make_sample, program_name};

use serde::Serialize;

use crate::geom::{Pose2, angle_diff, normalize_angle};
use crate::path::{Motion, Path};
use crate::robot::kinematics::{Command, TimedCommand, integrate_exact};
use crate::robot::{Car, DiffDrive, Platform, Robot};

/// The objective of the speed program.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Maximise `sum w_j b_j` (an LP, or a QP with the jerk penalty): exactly time-optimal
    /// for these constraint sets, and the faster program. The default.
    #[default]
    MaxSpeed,
    /// Minimise the exact duration (an SOCP with two 3-D cones per sample and interval).
    MinTime,
}

/// Options of [`profile_path`]. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProfileOptions {
    /// Weight lambda of the jerk surrogate, relative to the time surrogate (0 = exactly
    /// time-optimal, no smoothing; the time lost is capped by
    /// [`ProfileOptions::max_time_loss`]). Default 1e-2: measured against the exact
    /// time-optimal profile it costs 0.014-0.28 % of time on the plans of the shipped
    /// scenarios and 0.02-0.23 % on the test paths (0.45 % on issue 17's car path, where the
    /// 0.5 % cap binds; 1.5 % before the cap), and lowers the peak jerk 1.0-6.3x.
    pub jerk_weight: f64,
    /// Longest interval between samples along a translation, metres; longer intervals are
    /// subdivided along their exact arc. Default 0.05 m.
    pub max_spacing_m: f64,
    /// Largest heading step between samples through a rotation in place, radians.
    /// Default 0.05 rad.
    pub max_rotation_step_rad: f64,
    /// Fewest intervals per stop-to-stop segment (short segments are subdivided further;
    /// at least 2 are needed for a finite time). Default 8.
    pub min_segment_intervals: usize,
    /// For a car with a steering-rate limit: steering changes between two samples larger
    /// than this are steered at standstill (the car stops there). Default 0.1 rad.
    pub steer_jump_rad: f64,
    /// Speed floor v_floor of the jerk weights, m/s (capped at a tenth of a segment's
    /// reachable speed). Default 0.05 m/s.
    pub speed_floor_mps: f64,
    /// Relative margin by which every limit is shrunk inside the program, so that solver
    /// tolerances never show as violations. Default 1e-7.
    pub limit_margin: f64,
    /// Iteration limit of the interior-point solver per segment. Default 200.
    pub max_iterations: u32,
    /// The objective. Default [`Objective::MaxSpeed`].
    pub objective: Objective,
    /// Most samples after resampling (a guard against absurd inputs such as a 1e9 m path).
    /// Default 1,000,000.
    pub max_samples: usize,
    /// Largest fraction of time the smoothing may cost on each stop-to-stop segment against
    /// the exact time-optimal profile there (so on the whole path too): a smoothed profile
    /// that costs more is mixed with the time-optimal one until it does not. Default 0.005.
    pub max_time_loss: f64,
}

impl Default for ProfileOptions {
    fn default() -> Self {
        Self {
            jerk_weight: 1e-2,
            max_spacing_m: 0.05,
            max_rotation_step_rad: 0.05,
            min_segment_intervals: 8,
            steer_jump_rad: 0.1,
            speed_floor_mps: 0.05,
            limit_margin: 1e-7,
            max_iterations: 200,
            objective: Objective::MaxSpeed,
            max_samples: 1_000_000,
            max_time_loss: 0.005,
        }
    }
}

/// A platform limit, named as in robot files and violation kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// Wheel speed limit (diff-drive `max_wheel_speed_radps`).
    WheelSpeed,
    /// Wheel acceleration limit (diff-drive `max_wheel_accel_radps2`).
    WheelAccel,
    /// Forward speed limit (`max_speed_mps`).
    Speed,
    /// Reverse speed limit (`max_reverse_speed_mps`).
    ReverseSpeed,
    /// Acceleration limit of `|v|` (`max_accel_mps2`).
    Accel,
    /// Deceleration limit of `|v|` (`max_decel_mps2`).
    Decel,
    /// Yaw-rate limit (`max_yaw_rate_radps`).
    YawRate,
    /// Lateral acceleration limit (`max_lateral_accel_mps2`).
    LateralAccel,
    /// Steering-rate limit (`max_steer_rate_radps`).
    SteerRate,
}

impl Limit {
    /// The robot-file key of the limit.
    pub fn key(self) -> &'static str {
        match self {
            Limit::WheelSpeed => "max_wheel_speed_radps",
            Limit::WheelAccel => "max_wheel_accel_radps2",
            Limit::Speed => "max_speed_mps",
            Limit::ReverseSpeed => "max_reverse_speed_mps",
            Limit::Accel => "max_accel_mps2",
            Limit::Decel => "max_decel_mps2",
            Limit::YawRate => "max_yaw_rate_radps",
            Limit::LateralAccel => "max_lateral_accel_mps2",
            Limit::SteerRate => "max_steer_rate_radps",
        }
    }
}

/// One sample of a trajectory: the state at `t_s` and the platform command there.
///
/// `motion`, `kappa_per_m` and `steer_rate_radps` describe the motion leaving the sample (as
/// in [`crate::path`]). The command fields are the instantaneous commands at `t_s`
/// (`wheels_of_twist(v, omega)` or `atan(L kappa)`); [`Trajectory::hold_commands`] gives the
/// zero-order-hold commands that reproduce the path exactly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct TrajectorySample {
    /// Time from the start, seconds.
    pub t_s: f64,
    /// The pose.
    #[serde(flatten)]
    pub pose: Pose2,
    /// Distance travelled, metres.
    pub s_m: f64,
    /// The motion leaving this sample.
    pub motion: Motion,
    /// Curvature of the motion leaving this sample, 1/m (`None` through rotations).
    pub kappa_per_m: Option<f64>,
    /// Signed speed of the reference point (negative in reverse), m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub omega_radps: f64,
    /// Left wheel speed, rad/s (differential drive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_left_radps: Option<f64>,
    /// Right wheel speed, rad/s (differential drive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_right_radps: Option<f64>,
    /// Steering angle, radians (car).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steer_rad: Option<f64>,
    /// Steering rate to the next sample, rad/s (car; 0 at the last sample).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steer_rate_radps: Option<f64>,
}

/// What the solver did, summed over the stop-to-stop segments.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SolverReport {
    /// The solver.
    pub solver: &'static str,
    /// The program solved: `"topp"` (the exact time-optimal pass alone, no solver call),
    /// `"lp"` (time surrogate), `"qp"` (surrogate + jerk penalty) or `"socp"` (exact time,
    /// with or without the jerk penalty).
    pub program: &'static str,
    /// The worst status over the segments: `"solved"`, `"almost_solved"`, or `"fallback"`
    /// (the solver failed on a segment, which keeps its exact time-optimal profile,
    /// unsmoothed).
    pub status: &'static str,
    /// Interior-point iterations, summed over segments.
    pub iterations: u32,
    /// Objective value, summed over segments (dimensionless).
    pub objective: f64,
    /// Number of stop-to-stop segments (one program each).
    pub segments: usize,
    /// Decision variables, summed.
    pub variables: usize,
    /// Constraint rows, summed.
    pub constraints: usize,
}

/// A time-parameterised path with its platform commands.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Trajectory {
    /// The robot model: `"diff-drive"` or `"car"`.
    pub model: &'static str,
    /// Samples in time order.
    pub samples: Vec<TrajectorySample>,
    /// Total duration, seconds.
    pub duration_s: f64,
    /// Solver summary.
    pub solver: SolverReport,
}

/// Computes a near time-optimal, smooth velocity profile of `path` for `robot` within every
/// platform limit (see the module docs for the program). Zero speed at start, goal, cusps
/// and rotation pivots.
pub fn profile_path(
    robot: &Robot,
    path: &Path,
    options: &ProfileOptions,
) -> Result<Trajectory, ProfileError> {
    check_options(options)?;
    check_path(robot, path, options)?;
    let segs = segments(robot, path, options);
    if segs.is_empty() {
        // Only rotations by a zero angle: the robot stays where it is.
        let first = path.samples[0];
        let node = Node {
            pose: first.pose,
            s_m: first.s_m,
            source: 0,
            kappa: first.kappa_per_m.unwrap_or(0.0),
            turn: 0.0,
        };
        let sample = make_sample(robot, 0.0, &node, first.motion, first.kappa_per_m, 0.0, 0.0);
        return Ok(Trajectory {
            model: robot.platform.model_name(),
            samples: vec![sample],
            duration_s: 0.0,
            solver: SolverReport {
                solver: "clarabel",
                program: program_name(options),
                status: "solved",
                iterations: 0,
                objective: 0.0,
                segments: 0,
                variables: 0,
                constraints: 0,
            },
        });
    }
    let mut report = SolverReport {
        solver: "clarabel",
        program: program_name(options),
        status: "solved",
        iterations: 0,
        objective: 0.0,
        segments: segs.len(),
        variables: 0,
        constraints: 0,
    };
    let mut samples: Vec<TrajectorySample> = Vec::new();
    let mut t = 0.0;
    let min_time = options.objective == Objective::MinTime;
    let smoothing = options.jerk_weight > 0.0;
    for (k, seg) in segs.iter().enumerate() {
        let p = build_problem(robot, seg, options);
        let fail = |status| ProfileError::SolverFailed {
            status,
            segment: k,
            first_index: seg.first_index,
            last_index: seg.last_index,
            s_from_m: seg.nodes[0].s_m,
            s_to_m: seg.nodes[seg.nodes.len() - 1].s_m,
            binding: binding_description(&p, seg),
        };
        // 1. The exact time-optimal pass (no solver), checked like any solution.
        let pass = topp::time_optimal(&p);
        let positive = |b: &[f64]| b[1..b.len() - 1].iter().all(|&bj| bj > 0.0);
        let pass_ok = verify(&p, seg, &pass.b).is_ok() && positive(&pass.b);
        if pass_ok && pass.exact && !smoothing && !min_time {
            emit(robot, &segs, k, &pass.b, &p.ds, &mut samples, &mut t);
            continue;
        }
        if !smoothing && !min_time {
            // The pass may not be the optimum (a row couples both ends): the LP decides.
            report.program = "lp";
        }
        // 2. The convex program: smoothing inside the trust box c b* <= b <= b* around the
        // pass (which bounds the time lost), or the exact LP / SOCP without smoothing.
        let reference = if pass_ok {
            pass.b.clone()
        } else {
            forward_backward(&p)
        };
        let jerk = jerk_weights(&p, &reference, options);
        let trust = (smoothing && pass_ok).then(|| {
            let keep = (1.0 - SMOOTHING_BOX).powi(2);
            solve::Trust {
                lo: pass.b.iter().map(|&b| keep * b).collect(),
                hi: pass.b.clone(),
            }
        });
        let solved =
            solve::solve_segment(&p, &jerk, options.max_iterations, min_time, trust.as_ref())
                .map_err(|_| "setup_failed")
                .and_then(|out| if out.ok { Ok(out) } else { Err(out.status) })
                .and_then(|out| {
                    // Project away solver noise: 0 <= b <= cap (caps are already shrunk by the margin).
                    let b: Vec<f64> = out
                        .b
                        .iter()
                        .zip(&p.cap)
                        .map(|(&b, c)| b.clamp(0.0, c.value))
                        .collect();
                    match verify(&p, seg, &b) {
                        Ok(()) if positive(&b) => Ok((out, b)),
                        Ok(()) => Err("zero_speed"),
                        Err(_) => Err("limit_violated"),
                    }
                });
        let b = match solved {
            Ok((out, b)) => {
                if out.status != "solved" && report.status == "solved" {
                    report.status = out.status;
                }
                report.iterations += out.iterations;
                report.objective += out.objective;
                report.variables += out.variables;
                report.constraints += out.rows;
                if trust.is_some() {
                    let mixed = limit_time_loss(&p.ds, &pass.b, b, options.max_time_loss);
                    if verify(&p, seg, &mixed).is_ok() && positive(&mixed) {
                        mixed
                    } else {
                        report.status = "fallback";
                        pass.b
                    }
                } else {
                    b
                }
            }
            // A solver failure is not a limit of the robot: the pass is a feasible,
            // time-optimal profile of the segment, used unsmoothed.
            Err(_) if pass_ok => {
                report.status = "fallback";
                pass.b
            }
            // Neither the pass nor the solver: say where, with the solver's word.
            Err(status) => return Err(fail(status)),
        };
        emit(robot, &segs, k, &b, &p.ds, &mut samples, &mut t);
    }
    // Steering rates to the next sample.
    if let Platform::Car(_) = robot.platform {
        for i in 0..samples.len() {
            let rate = if i + 1 < samples.len() {
                let (a, b) = (&samples[i], &samples[i + 1]);
                (b.steer_rad.unwrap_or(0.0) - a.steer_rad.unwrap_or(0.0)) / (b.t_s - a.t_s)
            } else {
                0.0
            };
            samples[i].steer_rate_radps = Some(rate);
        }
    }
    Ok(Trajectory {
        model: robot.platform.model_name(),
        duration_s: t,
        samples,
        solver: report,
    })
}

#[cfg(test)]
mod tests {
    use super::program::Bound;
    use super::*;
    use crate::failure::Label;

    /// A solver failure is kinoplan's own failure, never a claim that the robot cannot drive
    /// the path (issue 17).
    #[test]
    fn solver_failure_is_an_evaluation_error_not_infeasible() {
        let e = ProfileError::SolverFailed {
            status: "insufficient_progress",
            segment: 0,
            first_index: 0,
            last_index: 61,
            s_from_m: 0.0,
            s_to_m: 3.0,
            binding: String::new(),
        };
        assert_eq!(e.label(), Label::EvaluationError);
        assert_eq!(e.kind(), "solver_failed");
    }

    #[test]
    fn forward_backward_is_bang_bang_on_a_straight() {
        // 10 intervals of 0.1 m, accel 1, decel 2, cap 1: b rises 0.2 per interval.
        let p = SegmentProblem {
            ds: vec![0.1; 10],
            cap: vec![
                Bound {
                    value: 1.0,
                    limit: Limit::Speed
                };
                11
            ],
            a_lo: vec![
                Bound {
                    value: -2.0,
                    limit: Limit::Decel
                };
                10
            ],
            a_hi: vec![
                Bound {
                    value: 1.0,
                    limit: Limit::Accel
                };
                10
            ],
            rows: vec![],
            objective_scale: 1.0,
            time_scale: 1.0,
            b_ref: 1.0,
        };
        let b = forward_backward(&p);
        assert!((b[1] - 0.2).abs() < 1e-12 && (b[4] - 0.8).abs() < 1e-12);
        assert_eq!(b[5], 1.0);
        assert!((b[9] - 0.4).abs() < 1e-12 && b[10] == 0.0);
    }
}

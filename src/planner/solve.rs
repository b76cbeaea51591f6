//! The pipeline: search, velocity profile, independent check, one library call.
//!
//! Entry points: [`Planner::solve`] ([`PlanningProblem`] in, [`Outcome`] out), [`PlanStatus`]
//! (DESIGN §6), [`Failure`], [`Metrics`], [`StageTimings`]; [`Planner::outcome_of_stages`]
//! classifies stages the caller ran itself with the same rules.
//!
//! Every entry that hands out a plan as a success (the CLI `plan` and `bench`, the plan record
//! of [`crate::evidence`], the C ABI's `kp_plan`) goes through [`Planner::solve`], so a plan
//! whose independent check fails is [`PlanStatus::SelfCheckFailed`] everywhere, never
//! [`PlanStatus::Planned`].
//!
//! Status of a failure, from its DESIGN §7 label ([`PlanStatus::of_label`]): `state_error`
//! (start or goal invalid) -> [`PlanStatus::Rejected`]; `planning_error` and `control_error`
//! (no drivable path within the budget, no velocity profile within the limits) ->
//! [`PlanStatus::NoPath`]; `evaluation_error` (the independent check disagrees with the
//! planner, or an internal invariant failed) -> [`PlanStatus::SelfCheckFailed`];
//! `invalid_input` and `perception_error` (a setting out of range, a world that cannot be
//! used) -> [`PlanStatus::InvalidInput`].

use std::time::Instant;

use serde::Serialize;

use super::{Plan, PlanError, PlanStats, Planner};
use crate::check::{CheckError, CheckOptions, PathRequest, PlanCheck, check_plan};
pub use crate::failure::Failure;
use crate::failure::Label;
use crate::geom::angle_diff;
use crate::problem::{Budget, PlanningProblem};
use crate::profile::{ProfileError, ProfileOptions, Trajectory, profile_path};

/// The outcome of a planning request (DESIGN §6): the same names in the plan record, the SVG
/// title, the bench summary and the C ABI.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// A path was found, profiled, and passed the independent check.
    Planned,
    /// The request cannot be served as posed: start or goal invalid (a `state_error`).
    Rejected,
    /// No drivable path within the budget (a `planning_error` or `control_error`).
    NoPath,
    /// The independent check disagrees with the planner (an `evaluation_error`: a bug,
    /// reported, never hidden).
    SelfCheckFailed,
    /// The request itself is invalid (a setting out of range, a world that cannot be used).
    InvalidInput,
}

impl PlanStatus {
    /// Every status, in the order of DESIGN §6.
    pub const ALL: [PlanStatus; 5] = [
        PlanStatus::Planned,
        PlanStatus::Rejected,
        PlanStatus::NoPath,
        PlanStatus::SelfCheckFailed,
        PlanStatus::InvalidInput,
    ];

    /// The status as written in records: `planned`, `rejected`, `no_path`,
    /// `self_check_failed`, `invalid_input`.
    pub fn name(self) -> &'static str {
        match self {
            PlanStatus::Planned => "planned",
            PlanStatus::Rejected => "rejected",
            PlanStatus::NoPath => "no_path",
            PlanStatus::SelfCheckFailed => "self_check_failed",
            PlanStatus::InvalidInput => "invalid_input",
        }
    }

    /// The status of a failure with this DESIGN §7 label (see the module docs); an unknown
    /// label is an `evaluation_error`.
    pub fn of_label(label: Label) -> Self {
        match label {
            Label::StateError => PlanStatus::Rejected,
            Label::PlanningError | Label::ControlError => PlanStatus::NoPath,
            Label::InvalidInput | Label::PerceptionError => PlanStatus::InvalidInput,
            Label::EvaluationError => PlanStatus::SelfCheckFailed,
        }
    }
}

impl std::fmt::Display for PlanStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The failures of the pipeline's stages ([`Failure`] is [`crate::failure::Failure`]).
impl Failure {
    /// The failure of a search that found no plan.
    pub fn of_plan_error(e: &PlanError) -> Self {
        Self::new(e.label(), e.kind(), e.to_string())
    }

    /// The failure, if any, of a found plan given its profile and its independent check. A
    /// check that could not run or that rejects the plan is an `evaluation_error` (kinds
    /// `check_failed`, `self_check_failed`); otherwise a failed profile is a `control_error`
    /// (kind `profile_failed`): the path exists but no speed along it respects every
    /// actuator limit.
    pub fn of_stages(
        trajectory: &Result<Trajectory, ProfileError>,
        check: &Result<PlanCheck, CheckError>,
    ) -> Option<Self> {
        match (check, trajectory) {
            (Err(e), _) => Some(Self::new(
                Label::EvaluationError,
                "check_failed",
                format!("the independent check of the plan could not run: {e}"),
            )),
            (Ok(c), _) if !c.feasible => {
                let first = c
                    .path
                    .first()
                    .or_else(|| c.trajectory.as_ref().and_then(|t| t.first()));
                Some(Self::new(
                    Label::EvaluationError,
                    "self_check_failed",
                    match first {
                        Some(v) => format!(
                            "the independent check rejects the planner's own plan: {} at sample {}: {}",
                            v.kind, v.index, v.message
                        ),
                        None => "the independent check rejects the planner's own plan".to_string(),
                    },
                ))
            }
            (_, Err(e)) => Some(Self::new(
                Label::ControlError,
                "profile_failed",
                format!("the path was found but its velocity profile failed: {e}"),
            )),
            _ => None,
        }
    }
}

/// Quality of the path.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Metrics {
    /// Distance travelled by the reference point, metres.
    pub length_m: f64,
    /// Duration of the trajectory, seconds (null until a velocity profile is attached).
    pub duration_s: Option<f64>,
    /// Gear changes.
    pub cusps: usize,
    /// Total in-place rotation, radians.
    pub rotation_rad: f64,
    /// Smallest footprint clearance over the path samples, metres.
    pub min_clearance_m: f64,
    /// Largest |curvature| while moving, 1/m.
    pub max_abs_kappa_per_m: f64,
    /// Distance from the last sample to the goal, metres.
    pub goal_position_error_m: f64,
    /// Heading error at the last sample, radians.
    pub goal_heading_error_rad: f64,
    /// Cost under the planner's cost model.
    pub cost: f64,
}

/// Wall time of each stage of [`Planner::solve`], milliseconds (not deterministic).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StageTimings {
    /// The whole [`Planner::plan`] call: heuristic table, search, reverse probe.
    pub search_ms: f64,
    /// The velocity profile.
    pub profile_ms: f64,
    /// The independent check.
    pub check_ms: f64,
}

/// What [`Planner::solve`] found: the status and, as far as the pipeline got, the plan, its
/// trajectory, its independent check and its metrics.
#[derive(Debug)]
pub struct Outcome {
    /// The request.
    pub problem: PlanningProblem,
    /// The status (DESIGN §6). [`PlanStatus::Planned`] exactly when `failure` is `None`.
    pub status: PlanStatus,
    /// Why it failed (`None` when planned).
    pub failure: Option<Failure>,
    /// The search's error, when it found no plan.
    pub error: Option<PlanError>,
    /// The plan, when the search found one (also when a later stage failed).
    pub plan: Option<Plan>,
    /// The velocity profile of the plan's path (`None` when there is no plan).
    pub trajectory: Option<Result<Trajectory, ProfileError>>,
    /// The independent check of the plan's path and trajectory (`None` when there is no plan).
    pub check: Option<Result<PlanCheck, CheckError>>,
    /// Path metrics (`None` when there is no plan).
    pub metrics: Option<Metrics>,
    /// Wall time of each stage.
    pub timings: StageTimings,
}

impl Outcome {
    /// Whether the request was planned: a plan, a trajectory and a feasible check.
    pub fn is_planned(&self) -> bool {
        self.status == PlanStatus::Planned
    }

    /// Counters and timings of the search (of the plan, or of the error when a search ran).
    pub fn stats(&self) -> PlanStats {
        match (&self.plan, &self.error) {
            (Some(p), _) => p.stats,
            (None, Some(e)) => e.stats().unwrap_or_default(),
            (None, None) => PlanStats::default(),
        }
    }

    /// The trajectory, when the profile succeeded.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        self.trajectory.as_ref().and_then(|t| t.as_ref().ok())
    }

    /// The independent check's report, when it ran.
    pub fn check(&self) -> Option<&PlanCheck> {
        self.check.as_ref().and_then(|c| c.as_ref().ok())
    }
}

impl Planner {
    /// The pipeline: [`Planner::plan`] (the search), then [`profile_path`] on the path, then
    /// [`check_plan`] (the independent check) on path and trajectory against the request,
    /// each with its default options. The outcome is [`PlanStatus::Planned`] only when all
    /// three succeed; see the module docs for the other statuses.
    pub fn solve(&self, problem: &PlanningProblem, budget: &Budget) -> Outcome {
        let t0 = Instant::now();
        let result = self.plan(problem.start, problem.goal, problem.tolerance, budget);
        let search_ms = t0.elapsed().as_secs_f64() * 1e3;
        let plan = match result {
            Ok(plan) => plan,
            Err(e) => {
                return Outcome {
                    problem: *problem,
                    status: PlanStatus::of_label(e.label()),
                    failure: Some(Failure::of_plan_error(&e)),
                    error: Some(e),
                    plan: None,
                    trajectory: None,
                    check: None,
                    metrics: None,
                    timings: StageTimings {
                        search_ms,
                        ..StageTimings::default()
                    },
                };
            }
        };
        let t1 = Instant::now();
        let trajectory = profile_path(&self.robot, &plan.path, &ProfileOptions::default());
        let profile_ms = t1.elapsed().as_secs_f64() * 1e3;
        let t2 = Instant::now();
        let request = PathRequest {
            start: plan.start,
            goal: plan.goal,
            tolerance: problem.tolerance,
        };
        let check = check_plan(
            &self.robot,
            &self.checker,
            &plan.path,
            trajectory.as_ref().ok(),
            Some(&request),
            &CheckOptions::default(),
        );
        let check_ms = t2.elapsed().as_secs_f64() * 1e3;
        let timings = StageTimings {
            search_ms,
            profile_ms,
            check_ms,
        };
        self.outcome_of_stages(problem, plan, trajectory, check, timings)
    }

    /// The outcome of stages the caller ran itself (a plan, maybe edited, its profile and its
    /// check), classified by the rules of [`Planner::solve`] ([`Failure::of_stages`],
    /// [`PlanStatus::of_label`]); the metrics are computed here. [`Planner::solve`] ends with
    /// this call.
    pub fn outcome_of_stages(
        &self,
        problem: &PlanningProblem,
        plan: Plan,
        trajectory: Result<Trajectory, ProfileError>,
        check: Result<PlanCheck, CheckError>,
        timings: StageTimings,
    ) -> Outcome {
        let failure = Failure::of_stages(&trajectory, &check);
        let status = failure
            .as_ref()
            .map_or(PlanStatus::Planned, |f| PlanStatus::of_label(f.label));
        let metrics = self.metrics_of(&plan, trajectory.as_ref().ok());
        Outcome {
            problem: *problem,
            status,
            failure,
            error: None,
            plan: Some(plan),
            trajectory: Some(trajectory),
            check: Some(check),
            metrics: Some(metrics),
            timings,
        }
    }

    fn metrics_of(&self, plan: &Plan, trajectory: Option<&Trajectory>) -> Metrics {
        let path = &plan.path;
        let last = path.samples.last().map_or(plan.start, |s| s.pose);
        let min_clearance_m = path
            .samples
            .iter()
            .map(|s| self.checker.clearance_m(&s.pose))
            .fold(f64::INFINITY, f64::min);
        Metrics {
            length_m: path.length_m(),
            duration_s: trajectory.map(|t| t.duration_s),
            cusps: path.cusps(),
            rotation_rad: path.rotation_rad(),
            min_clearance_m,
            max_abs_kappa_per_m: path.max_abs_kappa_per_m(),
            goal_position_error_m: last.distance_m(&plan.goal),
            goal_heading_error_rad: angle_diff(last.theta, plan.goal.theta).abs(),
            cost: plan.cost,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_follow_the_labels_of_design_section_7() {
        let of = |l: &str| PlanStatus::of_label(Label::from_name(l).expect("a label")).name();
        assert_eq!(of("state_error"), "rejected");
        assert_eq!(of("planning_error"), "no_path");
        assert_eq!(of("control_error"), "no_path");
        assert_eq!(of("evaluation_error"), "self_check_failed");
        assert_eq!(of("invalid_input"), "invalid_input");
        assert_eq!(of("perception_error"), "invalid_input");
        for s in PlanStatus::ALL {
            let json = serde_json::to_string(&s).expect("serialises");
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
    }
}

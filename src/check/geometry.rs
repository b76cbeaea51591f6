//! Geometric and kinematic checks of the path: the platform, the world, the requested ends.

use crate::geom::{Pose2, angle_diff};
use crate::motion::Primitive;
use crate::motion::StepReading as Step;
use crate::problem::GoalTolerance;

use super::context::{Context, primitive_of};
use super::report::{ViolationKind, min_opt};

impl Context<'_> {
    pub(super) fn geometry(&mut self) {
        let n = self.poses.len();
        if let Some(r) = self.request {
            self.endpoint(0, &r.start, ViolationKind::StartMismatch, r.tolerance);
            self.endpoint(n - 1, &r.goal, ViolationKind::GoalMismatch, r.tolerance);
        }
        if n == 1 || self.steps.iter().all(|s| *s == Step::Still) {
            self.check_pose_at(0);
        }
        let o = *self.o;
        let platform = self.robot.platform;
        let kappa_max = platform.max_curvature_per_m();
        for i in 0..self.steps.len() {
            let step = self.steps[i];
            let s_i = self.s[i];
            match step {
                Step::Still => {}
                Step::Rotate { angle_rad } => {
                    if !platform.can_rotate_in_place() {
                        self.out.push(
                            ViolationKind::RotationInPlaceForbidden,
                            i,
                            s_i,
                            angle_rad.abs(),
                            0.0,
                            "rad",
                            Some(self.pose(i)),
                            format!(
                                "poses {i} and {} share a position but the heading turns by {angle_rad:.4} rad: a rotation in place, which a car cannot drive",
                                i + 1
                            ),
                        );
                    }
                    self.sweep(i, &Primitive::Rotate { angle_rad });
                }
                Step::Drive {
                    sigma,
                    length_m,
                    kappa_per_m,
                    dtheta_rad,
                    lateral_m,
                    along_m,
                    chord_m,
                } => {
                    let allowance =
                        o.lateral_tolerance_m + along_m * (0.5 * o.angle_tolerance_rad).tan();
                    let consistent = lateral_m.abs() <= allowance;
                    if !consistent {
                        if chord_m > o.max_step_m {
                            self.out.push(
                                ViolationKind::PoseJump,
                                i,
                                s_i,
                                chord_m,
                                o.max_step_m,
                                "m",
                                Some(self.pose(i + 1)),
                                format!(
                                    "pose {} is {chord_m:.4} m from pose {i} (more than max_step_m {} m) and no straight or arc joins them: lateral offset {:.4} m, allowed {allowance:.4} m",
                                    i + 1,
                                    o.max_step_m,
                                    lateral_m.abs()
                                ),
                            );
                        } else {
                            self.out.push(
                                ViolationKind::LateralMotion,
                                i,
                                s_i,
                                lateral_m.abs(),
                                allowance,
                                "m",
                                Some(self.pose(i + 1)),
                                format!(
                                    "the step from pose {i} to pose {} moves {:.4} m sideways of the mean heading (allowed {allowance:.4} m): motion not along the heading",
                                    i + 1,
                                    lateral_m.abs()
                                ),
                            );
                        }
                    }
                    if sigma < 0.0 && !platform.allows_reverse() {
                        self.out.push(
                            ViolationKind::ReverseForbidden,
                            i,
                            s_i,
                            length_m,
                            0.0,
                            "m",
                            Some(self.pose(i)),
                            format!(
                                "the step from pose {i} to pose {} drives {length_m:.4} m in reverse but the robot file has reverse = false",
                                i + 1
                            ),
                        );
                    }
                    if kappa_max.is_finite() {
                        let k = kappa_per_m.abs();
                        self.margins.curvature_margin_per_m =
                            min_opt(self.margins.curvature_margin_per_m, kappa_max - k);
                        let allowed_turn = kappa_max * (1.0 + o.curvature_tolerance) * length_m
                            + o.heading_noise_rad;
                        if dtheta_rad.abs() > allowed_turn {
                            self.out.push(
                                ViolationKind::CurvatureExceeded,
                                i,
                                s_i,
                                k,
                                kappa_max,
                                "1/m",
                                Some(self.pose(i)),
                                format!(
                                    "the step from pose {i} to pose {} turns with curvature {k:.5} 1/m (radius {:.4} m), above the limit {kappa_max:.5} 1/m (R_min {:.4} m)",
                                    i + 1,
                                    1.0 / k,
                                    1.0 / kappa_max
                                ),
                            );
                        }
                    }
                    if consistent || chord_m <= o.max_step_m {
                        if let Some(p) = primitive_of(&step) {
                            self.sweep(i, &p);
                        }
                        if !consistent {
                            self.check_pose_at(i + 1);
                        }
                    } else {
                        self.check_pose_at(i);
                        self.check_pose_at(i + 1);
                    }
                }
            }
        }
        self.clearance_margin();
    }

    pub(super) fn endpoint(
        &mut self,
        index: usize,
        want: &Pose2,
        kind: ViolationKind,
        tol: GoalTolerance,
    ) {
        let p = self.pose(index);
        let dp = p.distance_m(want);
        let dh = angle_diff(p.theta, want.theta).abs();
        let what = if kind == ViolationKind::StartMismatch {
            "start"
        } else {
            "goal"
        };
        let (value, limit, unit) = if dp > tol.position_m {
            (dp, tol.position_m, "m")
        } else if dh > tol.heading_rad {
            (dh, tol.heading_rad, "rad")
        } else {
            return;
        };
        self.out.push(
            kind,
            index,
            self.s[index],
            value,
            limit,
            unit,
            Some(p),
            format!(
                "pose {index} ({:.4}, {:.4}, {:.4}) is {dp:.4} m and {dh:.4} rad from the requested {what} ({:.4}, {:.4}, {:.4}); tolerance {} m, {} rad",
                p.x, p.y, p.theta, want.x, want.y, want.theta, tol.position_m, tol.heading_rad
            ),
        );
    }
}

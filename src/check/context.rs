//! The checker's state over one path: the reconstructed motions, the collision verdict of
//! every pose and motion, and the report it fills.

use crate::collision::CollisionChecker;
use crate::geom::Pose2;
use crate::motion::Primitive;
use crate::motion::{StepReading as Step, read_step};
use crate::path::TimedPose;
use crate::robot::Robot;

use super::CLEARANCE_ACCURACY_M;
use super::collide::{Body, Contact, Motion as SweepMotion, MotionShape, Scene, SweepVerdict};
use super::report::{CheckStats, Collector, FeasibilityReport, Margins, ViolationKind, min_opt};
use super::{CheckError, CheckOptions, PathRequest, REPORT_SCHEMA, reading_for, validate_input};

pub(super) struct Context<'a> {
    pub(super) robot: &'a Robot,
    pub(super) checker: &'a CollisionChecker,
    /// The world as the checker's own collision verdict sees it.
    pub(super) scene: Scene<'a>,
    pub(super) body: Body,
    pub(super) poses: &'a [TimedPose],
    pub(super) request: Option<&'a PathRequest>,
    pub(super) o: &'a CheckOptions,
    pub(super) timed: bool,
    pub(super) steps: Vec<Step>,
    /// Distance travelled at each pose.
    pub(super) s: Vec<f64>,
    pub(super) out: Collector,
    pub(super) margins: Margins,
    pub(super) stats: CheckStats,
}

impl<'a> Context<'a> {
    pub(super) fn new(
        robot: &'a Robot,
        checker: &'a CollisionChecker,
        poses: &'a [TimedPose],
        request: Option<&'a PathRequest>,
        o: &'a CheckOptions,
    ) -> Result<Self, CheckError> {
        o.validate()?;
        let timed = validate_input(poses)?;
        if let Some(r) = request {
            for (field, v) in [
                ("position_m", r.tolerance.position_m),
                ("heading_rad", r.tolerance.heading_rad),
            ] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(CheckError::InvalidTolerance { field, value: v });
                }
            }
        }
        // Reconstruct every motion.
        let mut steps = Vec::with_capacity(poses.len().saturating_sub(1));
        let mut s = Vec::with_capacity(poses.len());
        s.push(0.0);
        let reading = reading_for(robot, o);
        for w in poses.windows(2) {
            let step = read_step(&w[0].pose, &w[1].pose, &reading);
            let last = s[s.len() - 1];
            s.push(last + step.length_m());
            steps.push(step);
        }
        Ok(Context {
            robot,
            checker,
            scene: Scene::new(checker.world(), checker.row_runs()),
            body: Body::new(&robot.footprint),
            poses,
            request,
            o,
            timed,
            steps,
            s,
            out: Collector::default(),
            margins: Margins::default(),
            stats: CheckStats::default(),
        })
    }

    pub(super) fn pose(&self, i: usize) -> Pose2 {
        self.poses[i].pose
    }

    pub(super) fn finish(self) -> FeasibilityReport {
        let violations = self.out.finish(self.o.own_plan);
        let mut gear = None;
        let mut cusps = 0;
        for st in &self.steps {
            if let Step::Drive { sigma, .. } = st {
                if gear.is_some_and(|g| g != *sigma) {
                    cusps += 1;
                }
                gear = Some(*sigma);
            }
        }
        let duration_s = if self.timed {
            match (self.poses.first(), self.poses.last()) {
                (Some(a), Some(b)) => Some(b.t_s.unwrap_or(0.0) - a.t_s.unwrap_or(0.0)),
                _ => None,
            }
        } else {
            None
        };
        FeasibilityReport {
            schema: REPORT_SCHEMA,
            feasible: violations.is_empty(),
            robot: self.robot.name.clone(),
            model: self.robot.platform.model_name(),
            poses: self.poses.len(),
            timed: self.timed,
            length_m: self.s.last().copied().unwrap_or(0.0),
            duration_s,
            cusps,
            violations,
            margins: self.margins,
            stats: CheckStats {
                motions: self.steps.len(),
                ..self.stats
            },
            options: *self.o,
        }
    }

    /// The checker's own verdict on one pose; a violation at `index` when it collides.
    pub(super) fn check_pose_at(&mut self, index: usize) {
        self.stats.pose_checks += 1;
        let pose = self.pose(index);
        if let Some(contact) = self
            .scene
            .pose_contact(&self.body, pose.x, pose.y, pose.theta)
        {
            let clearance = self.checker.clearance_m(&pose).min(0.0);
            self.margins.min_clearance_m = min_opt(self.margins.min_clearance_m, clearance);
            self.out.push(
                kind_of(contact),
                index,
                self.s[index],
                clearance,
                0.0,
                "m",
                Some(pose),
                format!(
                    "the footprint at pose {index} ({:.3}, {:.3}, {:.4}) {} (clearance {clearance:.4} m)",
                    pose.x,
                    pose.y,
                    pose.theta,
                    cause_text(contact)
                ),
            );
        }
    }

    /// The checker's own swept verdict on motion `i`; a violation when it collides.
    pub(super) fn sweep(&mut self, i: usize, primitive: &Primitive) {
        self.stats.swept_checks += 1;
        let a = self.pose(i);
        let verdict = self.scene.sweep(
            &self.body,
            [a.x, a.y, a.theta],
            sweep_motion(primitive),
            self.checker.options().tolerance_m,
        );
        if let SweepVerdict::Hit { at, pose, contact } = verdict {
            let pose = Pose2::new(pose[0], pose[1], pose[2]).normalized();
            // The deepest penetration on the rest of the motion, within a millimetre (branch
            // and bound on the clearance, which changes no faster than the fastest point).
            let extent = primitive.signed_extent();
            let speed = self.body.max_speed(sweep_motion(primitive).shape);
            let clearance_at = |u: f64| {
                self.checker
                    .clearance_m(&primitive.pose_at(&a, u).normalized())
            };
            let depth = min_along(clearance_at, at, extent, speed, PENETRATION_EVALUATIONS)
                .min(self.checker.clearance_m(&pose));
            let depth = depth.min(0.0);
            self.margins.min_clearance_m = min_opt(self.margins.min_clearance_m, depth);
            let s_at = match primitive {
                Primitive::Rotate { .. } => self.s[i],
                _ => self.s[i] + at.abs(),
            };
            self.out.push(
                kind_of(contact),
                i,
                s_at,
                depth,
                0.0,
                "m",
                Some(pose),
                format!(
                    "the motion from pose {i} to pose {} {} from ({:.3}, {:.3}, {:.4}) on, s = {s_at:.3} m, up to {:.4} m deep (clearance {:.4} m)",
                    i + 1,
                    cause_text(contact),
                    pose.x,
                    pose.y,
                    pose.theta,
                    -depth,
                    depth
                ),
            );
        }
    }
}

/// The most clearance queries spent on the depth of one swept hit ([`min_along`]).
const PENETRATION_EVALUATIONS: usize = 128;

/// The smallest value of `clearance` over the motion parameters between `u0` and `u1`, within
/// [`CLEARANCE_ACCURACY_M`] of the true minimum when `rate` bounds how fast it changes per unit
/// of the parameter: branch and bound (an interval with end values `ca`, `cb` and length `d`
/// holds nothing below `(ca + cb - rate d) / 2`), with at most `budget` evaluations (past it,
/// the smallest value found).
fn min_along(clearance: impl Fn(f64) -> f64, u0: f64, u1: f64, rate: f64, budget: usize) -> f64 {
    let (c0, c1) = (clearance(u0), clearance(u1));
    let mut best = c0.min(c1);
    if !(rate.is_finite() && (u1 - u0).is_finite()) {
        return best;
    }
    let bound = |(a, b, ca, cb): (f64, f64, f64, f64)| 0.5 * (ca + cb - rate * (b - a).abs());
    let mut open = vec![(u0, u1, c0, c1)];
    for _ in 2..budget {
        let Some((k, lb)) = open
            .iter()
            .map(|&iv| bound(iv))
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(&y.1))
        else {
            break;
        };
        // (A NaN bound ends the refinement too.)
        if lb.is_nan() || lb >= best - CLEARANCE_ACCURACY_M {
            break;
        }
        let (a, b, ca, cb) = open.swap_remove(k);
        let m = 0.5 * (a + b);
        let cm = clearance(m);
        best = best.min(cm);
        open.extend(
            [(a, m, ca, cm), (m, b, cm, cb)]
                .into_iter()
                .filter(|&iv| bound(iv) < best - CLEARANCE_ACCURACY_M),
        );
    }
    best
}

/// The checker's primitive for a reconstructed motion.
pub(super) fn primitive_of(step: &Step) -> Option<Primitive> {
    match *step {
        Step::Still => None,
        Step::Rotate { angle_rad } => Some(Primitive::Rotate { angle_rad }),
        Step::Drive {
            sigma,
            length_m,
            kappa_per_m,
            ..
        } => Some(if kappa_per_m == 0.0 {
            Primitive::Straight {
                length_m: sigma * length_m,
            }
        } else {
            Primitive::Arc {
                curvature_per_m: kappa_per_m,
                length_m: sigma * length_m,
            }
        }),
    }
}

pub(super) fn kind_of(contact: Contact) -> ViolationKind {
    match contact {
        Contact::Obstacle(_) => ViolationKind::Collision,
        Contact::OutOfMap => ViolationKind::OutOfMap,
        Contact::Unknown => ViolationKind::UnknownSpace,
    }
}

pub(super) fn cause_text(contact: Contact) -> String {
    match contact {
        Contact::Obstacle(None) => "overlaps an occupied map cell".to_string(),
        Contact::Obstacle(Some(i)) => format!("overlaps polygon obstacle {i}"),
        Contact::OutOfMap => "leaves the map".to_string(),
        Contact::Unknown => "enters unknown space".to_string(),
    }
}

/// The checker's reading of a motion primitive as a motion to sweep.
pub(super) fn sweep_motion(p: &Primitive) -> SweepMotion {
    match *p {
        Primitive::Straight { length_m } => SweepMotion {
            shape: MotionShape::Straight,
            extent: length_m,
        },
        Primitive::Arc {
            curvature_per_m,
            length_m,
        } => SweepMotion {
            shape: MotionShape::Arc {
                kappa: curvature_per_m,
            },
            extent: length_m,
        },
        Primitive::Rotate { angle_rad } => SweepMotion {
            shape: MotionShape::Rotate,
            extent: angle_rad,
        },
    }
}

//! The sound swept check of one motion (conservative advancement).

use std::f64::consts::TAU;

use super::footprint::{MAX_COVER, tf};
use super::shapes::PartTag;
use super::{CollisionChecker, CollisionStats, HitCause, MotionVerdict, Primitive};
use crate::geom::Pose2;

impl CollisionChecker {
    /// Sound swept check of `primitive` from `start`; see the module docs. A non-finite input,
    /// or a curvature so large that point speeds overflow, is a hit at 0 with cause
    /// [`HitCause::OutOfMap`]. Arcs and rotations longer than a full turn are checked over
    /// one full turn (the poses repeat).
    pub fn check_motion(&self, start: &Pose2, primitive: &Primitive) -> MotionVerdict {
        self.check_motion_counted(start, primitive).0
    }

    /// [`CollisionChecker::check_motion`] with the work it did: one motion check, its
    /// conservative-advancement steps and how many of them needed parry's exact distance.
    /// Per query, so a checker shared across threads counts nothing shared.
    pub fn check_motion_counted(
        &self,
        start: &Pose2,
        primitive: &Primitive,
    ) -> (MotionVerdict, CollisionStats) {
        let mut n = CollisionStats {
            motion_checks: 1,
            ..CollisionStats::default()
        };
        let verdict = self.sweep(start, primitive, &mut n);
        (verdict, n)
    }

    fn sweep(&self, start: &Pose2, primitive: &Primitive, n: &mut CollisionStats) -> MotionVerdict {
        if !start.is_finite() || !primitive.is_finite() {
            return MotionVerdict::Hit {
                at: 0.0,
                pose: *start,
                cause: HitCause::OutOfMap,
            };
        }
        let extent = primitive.signed_extent();
        let sign = if extent < 0.0 { -1.0 } else { 1.0 };
        // Poses repeat after a full turn.
        let period = match *primitive {
            Primitive::Straight { .. } => f64::INFINITY,
            Primitive::Arc {
                curvature_per_m, ..
            } => TAU / curvature_per_m.abs(),
            Primitive::Rotate { .. } => TAU,
        };
        let total = extent.abs().min(period);
        let (x0, y0, th0) = self.local(start);
        let local_start = Pose2::new(x0, y0, th0);
        let v_max = self.fp.max_speed(primitive);
        if !(v_max.is_finite() && total.is_finite()) {
            // Point speeds overflow (an absurd curvature): not a motion that can be checked.
            return MotionVerdict::Hit {
                at: 0.0,
                pose: *start,
                cause: HitCause::OutOfMap,
            };
        }
        let mut disk_speeds = [0.0; MAX_COVER];
        for (v, d) in disk_speeds.iter_mut().zip(&self.fp.cover) {
            *v = primitive.point_speed(d.c);
        }
        let circ_speed = primitive.point_speed(self.fp.circ.c);
        let tol = self.options.tolerance_m;
        let switch_m = 0.25 * self.field.h_m;
        let search_m = 3.0 * self.field.h_m;
        let step_of = |gap: f64, speed: f64| {
            if speed > 0.0 {
                gap / speed
            } else if gap > 0.0 {
                f64::INFINITY
            } else {
                0.0
            }
        };
        let eval = PoseEval::new(primitive, local_start);
        let mut u = 0.0;
        let mut min_clear = f64::INFINITY;
        let mut steps = 0u64;
        let mut exact_steps = 0u64;
        let verdict = loop {
            steps += 1;
            let (p, s, c) = eval.at(sign * u);
            if !p.is_finite() {
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: *start,
                    cause: HitCause::OutOfMap,
                };
            }
            // Distance-field certificates (the circumscribed disk, or all disks of the cover)
            // that the footprint keeps the tolerance over the step.
            let circ_gap = self.lb(tf(p.x, p.y, c, s, self.fp.circ.c)) - self.fp.circ.r - tol;
            if circ_gap > 0.0 {
                let circ_step = step_of(circ_gap, circ_speed);
                if u + circ_step >= total {
                    min_clear = min_clear.min(circ_gap + tol);
                    break MotionVerdict::Free {
                        min_clearance_m: min_clear,
                    };
                }
            }
            let mut cover_gap = f64::INFINITY;
            let mut cover_step = f64::INFINITY;
            for (d, &v) in self.fp.cover.iter().zip(&disk_speeds) {
                let gap = self.lb(tf(p.x, p.y, c, s, d.c)) - d.r - tol;
                cover_gap = cover_gap.min(gap);
                cover_step = cover_step.min(step_of(gap, v));
            }
            let field_step = step_of(circ_gap, circ_speed).max(cover_step);
            let field_gap = circ_gap.max(cover_gap);
            if field_gap > 0.0 && (field_step * v_max >= switch_m || u + field_step >= total) {
                min_clear = min_clear.min(field_gap + tol);
                if u + field_step >= total {
                    break MotionVerdict::Free {
                        min_clearance_m: min_clear,
                    };
                }
                u += field_step;
                continue;
            }
            exact_steps += 1;
            let bd = self.boundary_clearance(p.x, p.y, c, s);
            if bd < 0.0 {
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: self.global(p.x, p.y, p.theta),
                    cause: HitCause::OutOfMap,
                };
            }
            let q = self
                .obstacles
                .near(&self.fp.shape, p.x, p.y, p.theta, search_m);
            if let Some(tag) = q.hit {
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: self.global(p.x, p.y, p.theta),
                    cause: cause_of(tag),
                };
            }
            let d = q.distance_m.min(bd);
            if d < tol {
                // Closer than the tolerance: a hit (the motion never overlaps what it passes).
                break MotionVerdict::Hit {
                    at: sign * u,
                    pose: self.global(p.x, p.y, p.theta),
                    cause: if bd <= q.distance_m {
                        HitCause::OutOfMap
                    } else {
                        q.nearest.map_or(HitCause::Obstacle, cause_of)
                    },
                };
            }
            min_clear = min_clear.min(d);
            if u >= total {
                break MotionVerdict::Free {
                    min_clearance_m: min_clear,
                };
            }
            // Over `keep / V` the footprint keeps the tolerance; a step of at least
            // `tol / V` (clearance `d - tol >= 0` kept) ends the loop, and the end pose itself
            // is evaluated unless the tolerance is kept up to it.
            let keep = d - tol;
            if keep > 0.0 && u + step_of(keep, v_max) >= total {
                break MotionVerdict::Free {
                    min_clearance_m: min_clear,
                };
            }
            u = (u + step_of(keep.max(tol), v_max)).min(total);
        };
        n.motion_steps = steps;
        n.exact_motion_steps = exact_steps;
        verdict
    }
}

/// Closed-form poses along one primitive, with the heading's sine and cosine (one `sin_cos`
/// per pose: arcs are evaluated about their instantaneous centre of rotation).
pub(super) struct PoseEval {
    start: Pose2,
    prim: Primitive,
    /// `(centre_x, centre_y, 1/kappa)` for arcs with |kappa| >= 1e-3 (the centre formula
    /// then loses at most ~1e-13 m).
    icr: Option<(f64, f64, f64)>,
    sc0: (f64, f64),
}

impl PoseEval {
    pub(super) fn new(prim: &Primitive, start: Pose2) -> Self {
        let sc0 = start.theta.sin_cos();
        let icr = match *prim {
            Primitive::Arc {
                curvature_per_m, ..
            } if curvature_per_m.abs() >= 1e-3 => {
                let r = 1.0 / curvature_per_m;
                Some((start.x - r * sc0.0, start.y + r * sc0.1, r))
            }
            _ => None,
        };
        PoseEval {
            start,
            prim: *prim,
            icr,
            sc0,
        }
    }

    #[inline]
    pub(super) fn at(&self, at: f64) -> (Pose2, f64, f64) {
        match (self.prim, self.icr) {
            (Primitive::Straight { .. }, _) => (
                Pose2::new(
                    self.start.x + at * self.sc0.1,
                    self.start.y + at * self.sc0.0,
                    self.start.theta,
                ),
                self.sc0.0,
                self.sc0.1,
            ),
            (Primitive::Arc { .. }, Some((cx, cy, r))) => {
                let theta = self.start.theta + at / r;
                let (s, c) = theta.sin_cos();
                (Pose2::new(cx + r * s, cy - r * c, theta), s, c)
            }
            _ => {
                let p = self.prim.pose_at(&self.start, at);
                let (s, c) = p.theta.sin_cos();
                (p, s, c)
            }
        }
    }
}

pub(super) fn cause_of(tag: PartTag) -> HitCause {
    match tag {
        PartTag::Occupied | PartTag::Polygon(_) => HitCause::Obstacle,
        PartTag::Unknown => HitCause::Unknown,
    }
}

//! Pose checks: exact, fast (distance field first), with cause, and signed clearance.

use super::build::RejectField;
use super::footprint::tf;
use super::shapes::PartTag;
use super::sweep::cause_of;
use super::{CollisionChecker, CollisionStats, HitCause, PoseVerdict};
use crate::geom::Pose2;

impl CollisionChecker {
    /// Local-frame lower bound on the distance to obstacles and the bounds.
    #[inline]
    pub(super) fn lb(&self, p: [f64; 2]) -> f64 {
        let bd = p[0]
            .min(p[1])
            .min(self.size[0] - p[0])
            .min(self.size[1] - p[1]);
        if bd <= 0.0 {
            return bd;
        }
        self.field.lower_bound_m(p).min(bd)
    }

    /// Exact distance from the footprint at a local pose to the world's boundary (negative
    /// when it sticks out).
    #[inline]
    pub(super) fn boundary_clearance(&self, x: f64, y: f64, c: f64, s: f64) -> f64 {
        let gap = |p: [f64; 2]| {
            p[0].min(p[1])
                .min(self.size[0] - p[0])
                .min(self.size[1] - p[1])
        };
        match self.fp.circle_r {
            Some(r) => gap([x, y]) - r,
            None => self
                .fp
                .vertices
                .iter()
                .map(|&q| gap(tf(x, y, c, s, q)))
                .fold(f64::INFINITY, f64::min),
        }
    }

    pub(super) fn local(&self, pose: &Pose2) -> (f64, f64, f64) {
        (pose.x - self.origin[0], pose.y - self.origin[1], pose.theta)
    }

    pub(super) fn global(&self, x: f64, y: f64, theta: f64) -> Pose2 {
        Pose2::new(x + self.origin[0], y + self.origin[1], theta).normalized()
    }

    /// True when the footprint at `pose` touches no obstacle and stays inside the bounds.
    /// Exact (agrees with [`CollisionChecker::is_pose_free_exact`]); a non-finite pose is not
    /// free.
    pub fn is_pose_free(&self, pose: &Pose2) -> bool {
        self.is_pose_free_counted(pose).0
    }

    /// [`CollisionChecker::is_pose_free`] with the work it did: one pose check, and whether
    /// parry's exact narrow phase had to decide (the distance field decides most poses).
    pub fn is_pose_free_counted(&self, pose: &Pose2) -> (bool, CollisionStats) {
        let mut n = CollisionStats {
            pose_checks: 1,
            ..CollisionStats::default()
        };
        (self.pose_free(pose, &mut n), n)
    }

    fn pose_free(&self, pose: &Pose2, n: &mut CollisionStats) -> bool {
        if !pose.is_finite() {
            return false;
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        let cc = tf(x, y, c, s, self.fp.circ.c);
        if self.lb(cc) > self.fp.circ.r {
            return true;
        }
        if let Some(ins) = self.fp.inscribed {
            let field = match &self.reject_field {
                RejectField::Same => Some(&self.field),
                RejectField::Own(f) => Some(f),
                RejectField::None => None,
            };
            if let Some(f) = field
                && f.upper_bound_to_center_m(tf(x, y, c, s, ins.c)) < ins.r
            {
                return false;
            }
        }
        if self
            .fp
            .cover
            .iter()
            .all(|d| self.lb(tf(x, y, c, s, d.c)) > d.r)
        {
            return true;
        }
        n.exact_pose_checks += 1;
        self.exact_free(x, y, th, c, s)
    }

    pub(super) fn exact_free(&self, x: f64, y: f64, th: f64, c: f64, s: f64) -> bool {
        self.boundary_clearance(x, y, c, s) >= 0.0
            && !self.obstacles.any_hit(&self.fp.shape, x, y, th)
    }

    /// The same answer as [`CollisionChecker::is_pose_free`] from the plain exact queries
    /// (bounds test and parry intersection tests against every nearby part), without the
    /// distance-field shortcuts. For cross-checks and debugging.
    pub fn is_pose_free_exact(&self, pose: &Pose2) -> bool {
        if !pose.is_finite() {
            return false;
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        self.exact_free(x, y, th, c, s)
    }

    /// Which cause, which polygon, how deep: the pose-level verdict for error messages.
    pub fn check_pose(&self, pose: &Pose2) -> PoseVerdict {
        if !pose.is_finite() {
            return PoseVerdict::Collision {
                cause: HitCause::OutOfMap,
                polygon_index: None,
                depth_m: None,
            };
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        let bd = self.boundary_clearance(x, y, c, s);
        if bd < 0.0 {
            return PoseVerdict::Collision {
                cause: HitCause::OutOfMap,
                polygon_index: None,
                depth_m: Some(-bd),
            };
        }
        match self.obstacles.first_hit(&self.fp.shape, x, y, th) {
            None => PoseVerdict::Free,
            Some(tag) => PoseVerdict::Collision {
                cause: cause_of(tag),
                polygon_index: match tag {
                    PartTag::Polygon(i) => Some(i),
                    _ => None,
                },
                depth_m: self.obstacles.depth(&self.fp.shape, x, y, th, tag),
            },
        }
    }

    /// Signed clearance of the footprint at `pose`, metres: the exact distance to the nearest
    /// obstacle or to the world's boundary when free; minus the penetration depth when
    /// colliding (minus how far it sticks out of the bounds when it does). `-inf` for a
    /// non-finite pose.
    pub fn clearance_m(&self, pose: &Pose2) -> f64 {
        if !pose.is_finite() {
            return f64::NEG_INFINITY;
        }
        let (x, y, th) = self.local(pose);
        let (s, c) = th.sin_cos();
        let bd = self.boundary_clearance(x, y, c, s);
        if bd < 0.0 {
            return bd;
        }
        if let Some(tag) = self.obstacles.first_hit(&self.fp.shape, x, y, th) {
            let depth = [PartTag::Occupied, PartTag::Unknown, tag]
                .iter()
                .filter_map(|&t| self.obstacles.depth(&self.fp.shape, x, y, th, t))
                .fold(0.0, f64::max);
            return -depth;
        }
        let mut radius = self.field.h_m.max(1e-3);
        loop {
            let q = self.obstacles.near(&self.fp.shape, x, y, th, radius);
            if q.distance_m < radius || radius >= bd {
                return q.distance_m.min(bd);
            }
            radius *= 4.0;
        }
    }
}

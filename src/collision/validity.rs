//! Validity roles: whether a pose (state validity) or a whole motion (motion validity) is free,
//! as traits a caller can implement (a closure works through [`FnStateValidator`] and
//! [`FnValidator`]), the motion validity of a state validator by sampling
//! ([`SampledMotions`], which the C ABI's pose callback uses too), and the planner's validator:
//! the world's swept check with the caller's check on top ([`WorldValidator`]).
//!
//! There is no "everything is valid" default: the world is always checked.

use crate::geom::Pose2;
use crate::motion::{Primitive, poses_along};

use super::CollisionChecker;

/// Decides whether a pose is free (OMPL's state validity checker).
pub trait StateValidator: Sync {
    /// True when the footprint at `pose` is free.
    fn is_pose_free(&self, pose: &Pose2) -> bool;
}

impl<S: StateValidator + ?Sized> StateValidator for &S {
    fn is_pose_free(&self, pose: &Pose2) -> bool {
        (**self).is_pose_free(pose)
    }
}

/// A [`StateValidator`] from a closure.
pub struct FnStateValidator<F>(pub F);

impl<F: Fn(&Pose2) -> bool + Sync> StateValidator for FnStateValidator<F> {
    fn is_pose_free(&self, pose: &Pose2) -> bool {
        (self.0)(pose)
    }
}

/// Decides whether a motion is free. The planner's default is the swept collision checker;
/// a navigation stack may plug in its own costmap (a closure works through
/// [`FnValidator`]).
pub trait MotionValidator: Sync {
    /// True when the whole continuous motion from `start` is collision-free.
    fn is_motion_free(&self, start: &Pose2, primitive: &Primitive) -> bool;
}

/// A [`MotionValidator`] from a closure.
pub struct FnValidator<F>(pub F);

impl<F: Fn(&Pose2, &Primitive) -> bool + Sync> MotionValidator for FnValidator<F> {
    fn is_motion_free(&self, start: &Pose2, primitive: &Primitive) -> bool {
        (self.0)(start, primitive)
    }
}

/// The motion validity of a [`StateValidator`]: every pose of
/// [`crate::motion::poses_along`] the motion, at most `step_m` apart in position and
/// `step_rad` in heading, both ends included, must be free. Only as sound as the steps are
/// fine: the poses between samples are not checked.
pub struct SampledMotions<S> {
    /// The state validity check.
    pub states: S,
    /// Largest position step between checked poses, metres (finite, > 0).
    pub step_m: f64,
    /// Largest heading step between checked poses, radians (finite, > 0).
    pub step_rad: f64,
}

impl<S: StateValidator> MotionValidator for SampledMotions<S> {
    fn is_motion_free(&self, start: &Pose2, primitive: &Primitive) -> bool {
        poses_along(start, primitive, self.step_m, self.step_rad)
            .iter()
            .all(|q| self.states.is_pose_free(q))
    }
}

impl StateValidator for CollisionChecker {
    fn is_pose_free(&self, pose: &Pose2) -> bool {
        CollisionChecker::is_pose_free(self, pose)
    }
}

impl MotionValidator for CollisionChecker {
    fn is_motion_free(&self, start: &Pose2, primitive: &Primitive) -> bool {
        self.check_motion(start, primitive).is_free()
    }
}

/// The planner's motion validity: the world's sound swept check, then the caller's own check
/// on top, if any.
pub struct WorldValidator<'a> {
    /// The world.
    pub checker: &'a CollisionChecker,
    /// The footprint is a disk about the reference point: rotating in place sweeps nothing,
    /// so a rotation is decided by its start pose.
    pub round: bool,
    /// The caller's own validity check, applied on top of the world's.
    pub extra: Option<&'a (dyn MotionValidator + Send + Sync)>,
}

impl MotionValidator for WorldValidator<'_> {
    fn is_motion_free(&self, start: &Pose2, primitive: &Primitive) -> bool {
        let world_free = if self.round && matches!(primitive, Primitive::Rotate { .. }) {
            self.checker.is_pose_free(start)
        } else {
            self.checker.check_motion(start, primitive).is_free()
        };
        world_free
            && self
                .extra
                .is_none_or(|v| v.is_motion_free(start, primitive))
    }
}

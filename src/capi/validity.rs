//! The caller's validity check: the C callback types [`kp_motion_valid_fn`] and
//! [`kp_pose_valid_fn`], the [`KpValidator`] that holds them ([`kp_validator_default`]), the
//! adapter that puts them behind the Rust [`MotionValidator`] trait (pose sampling along each
//! motion included), and [`kp_planner_with_validator`].

use std::ffi::c_void;
use std::ptr;
use std::sync::Arc;

use super::args::{boxed, handle, out_slot};
use super::labels::{kind, label};
use super::status::{Failure, boundary};
use super::types::{kp_motion, kp_pose};
use super::*;
use crate::collision::{MotionValidator, SampledMotions, StateValidator};
use crate::geom::Pose2;
use crate::motion::Primitive;
use crate::planner::Planner;

/// The caller's motion check: true when the whole continuous motion `*motion` (which starts at
/// `*start`, equal to `motion->start`) is free in the caller's own world model (a costmap, a
/// keep-out zone, ...). Both pointers are valid only during the call. Must not unwind (no C++
/// exception, no `longjmp` out of it): catch everything and return false.
pub type kp_motion_valid_fn = Option<
    unsafe extern "C" fn(
        user_data: *mut c_void,
        start: *const KpPose,
        motion: *const KpMotion,
    ) -> bool,
>;

/// The caller's pose check: true when the robot at `*pose` (heading normalised to (-pi, pi]) is
/// free in the caller's own world model. The pointer is valid only during the call. Must not
/// unwind (as [`kp_motion_valid_fn`]).
pub type kp_pose_valid_fn =
    Option<unsafe extern "C" fn(user_data: *mut c_void, pose: *const KpPose) -> bool>;

/// The caller's validity check for [`kp_planner_with_validator`], as a navigation stack's
/// planner plugin checks motions against its own costmap: the OMPL motion-validator role. A
/// motion is taken only when the planner's world calls it free (the exact swept footprint check)
/// and every callback set here does too. At least one callback is set; start from
/// [`kp_validator_default`].
///
/// - `motion_valid` gets each candidate motion whole (a lattice primitive or a piece of an
///   analytic curve): exact if the callback checks the continuous sweep.
/// - `pose_valid` gets poses the library samples along each motion: both ends and poses in
///   between, consecutive ones at most `pose_step_m` of reference-point travel and
///   `pose_step_rad` of heading apart. It is only as sound as that sampling: between two samples
///   a footprint point at distance `r` from the reference point moves up to
///   `pose_step_m + r * pose_step_rad`, so an obstacle thinner than that can be jumped over.
///   Choose steps below the costmap resolution (and inflate the obstacles by that bound) when
///   that matters. The pose callback also vets the start and goal of [`kp_plan`].
///
/// Threading: the callbacks are called only inside [`kp_plan`], synchronously, on the thread
/// that called it (the lattice search is sequential; rayon works only on the 2-D heuristic,
/// which never calls them). A planner used by several threads at once calls them concurrently,
/// one call per planning thread. By creating the planner the caller promises that `user_data`
/// and the functions may be used from every thread that plans with it, concurrently when it
/// plans concurrently, and stay valid until [`kp_planner_free`]. The heuristic does not know
/// the callbacks' obstacles: a callback that blocks much space slows the search, and a goal
/// walled off only by the callbacks is reported as [`KpStatus::KP_ERR_NO_PATH`] or
/// [`KpStatus::KP_ERR_BUDGET_EXHAUSTED`] after the search has run.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct KpValidator {
    /// The motion callback, or NULL.
    pub motion_valid: kp_motion_valid_fn,
    /// The pose callback, or NULL.
    pub pose_valid: kp_pose_valid_fn,
    /// Largest reference-point travel between two poses given to `pose_valid`, metres
    /// (finite, >= 1e-4; ignored without `pose_valid`).
    pub pose_step_m: f64,
    /// Largest heading change between two poses given to `pose_valid`, radians (finite,
    /// >= 1e-4; ignored without `pose_valid`).
    pub pose_step_rad: f64,
    /// Passed unchanged to every callback (may be NULL).
    pub user_data: *mut c_void,
}

/// A [`KpValidator`] with no callbacks (set at least one), `user_data = NULL`, and pose steps
/// of 0.05 m and 0.05 rad.
#[unsafe(no_mangle)]
pub extern "C" fn kp_validator_default() -> KpValidator {
    KpValidator {
        motion_valid: None,
        pose_valid: None,
        pose_step_m: 0.05,
        pose_step_rad: 0.05,
        user_data: ptr::null_mut(),
    }
}

/// The smallest pose step accepted, metres or radians.
const MIN_POSE_STEP: f64 = 1e-4;

/// A [`KpValidator`] behind the Rust [`MotionValidator`] trait.
pub(super) struct CValidator {
    v: KpValidator,
}

// SAFETY: `user_data` and the functions are only used by calling the callbacks; the caller of
// `kp_planner_with_validator` promised (see `KpValidator`) that they may be called from every
// thread that plans with the planner, concurrently.
unsafe impl Send for CValidator {}
// SAFETY: as above.
unsafe impl Sync for CValidator {}

impl CValidator {
    fn new(v: KpValidator) -> Result<Self, Failure> {
        if v.motion_valid.is_none() && v.pose_valid.is_none() {
            return Err(Failure::invalid(
                kind::NO_CALLBACK,
                "the validator has neither `motion_valid` nor `pose_valid` set".to_string(),
            ));
        }
        if v.pose_valid.is_some() {
            for (field, step) in [
                ("pose_step_m", v.pose_step_m),
                ("pose_step_rad", v.pose_step_rad),
            ] {
                if !(step.is_finite() && step >= MIN_POSE_STEP) {
                    return Err(Failure::invalid(
                        kind::BAD_STEP,
                        format!(
                            "validator `{field}` = {step}: must be a finite number >= {MIN_POSE_STEP}"
                        ),
                    ));
                }
            }
        }
        Ok(Self { v })
    }

    /// With a pose callback: refuses a start or goal it calls occupied.
    pub(super) fn check_endpoint(
        &self,
        pose: &Pose2,
        which: &str,
        status: KpStatus,
        kind: &str,
    ) -> Result<(), Failure> {
        if StateValidator::is_pose_free(self, pose) {
            return Ok(());
        }
        Err(Failure::new(
            status,
            label::STATE_ERROR,
            kind,
            format!(
                "{which} pose ({}, {}, {}) is rejected by the caller's pose validator",
                pose.x, pose.y, pose.theta
            ),
        ))
    }
}

impl MotionValidator for CValidator {
    fn is_motion_free(&self, start: &Pose2, primitive: &Primitive) -> bool {
        if let Some(f) = self.v.motion_valid {
            let s = kp_pose(start);
            let m = kp_motion(start, primitive);
            // SAFETY: the caller's contract of `KpValidator`; `s` and `m` live for the call.
            if !unsafe { f(self.v.user_data, &s, &m) } {
                return false;
            }
        }
        if self.v.pose_valid.is_some() {
            // The poses handed to the pose callback: both ends, consecutive ones at most
            // `pose_step_m` of travel and `pose_step_rad` of heading apart (steps are at least
            // MIN_POSE_STEP, so the count is bounded for the motions of a planning query).
            let sampled = SampledMotions {
                states: self,
                step_m: self.v.pose_step_m,
                step_rad: self.v.pose_step_rad,
            };
            return sampled.is_motion_free(start, primitive);
        }
        true
    }
}

/// The pose callback; a validator without one accepts every pose.
impl StateValidator for CValidator {
    fn is_pose_free(&self, pose: &Pose2) -> bool {
        let Some(f) = self.v.pose_valid else {
            return true;
        };
        let p = kp_pose(&pose.normalized());
        // SAFETY: the caller's contract of `KpValidator`; `p` lives for the call.
        unsafe { f(self.v.user_data, &p) }
    }
}

/// A new planner: `planner`'s robot, world and settings, with the caller's validity check
/// `*validator` on top of the world's (see [`KpValidator`] for what is called when, on which
/// threads, and the caller's promises). `planner` is unchanged (handles are immutable, so a
/// planner in use on other threads is never modified); the new one rebuilds the collision
/// checker, as [`kp_planner_new`] does, and replaces any validator `planner` had. Errors:
/// NULL pointers, no callback set or a bad pose step ([`KpStatus::KP_ERR_INVALID_ARGUMENT`],
/// kinds `no_callback`, `bad_step`).
///
/// # Safety
/// `planner` is a live planner; `validator` is readable and upholds the contract of
/// [`KpValidator`]; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_planner_with_validator(
    planner: *const KpPlanner,
    validator: *const KpValidator,
    out: *mut *mut KpPlanner,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let base = &unsafe { handle(planner, "planner") }?.planner;
        let v = *unsafe { handle(validator, "validator") }?;
        let validator = Arc::new(CValidator::new(v)?);
        let planner = Planner::new(base.robot().clone(), base.world().clone(), *base.config())
            .map_err(|e| Failure::plan(&e))?
            .with_validator(validator.clone());
        boxed(
            slot,
            KpPlanner {
                planner,
                validator: Some(validator),
            },
        );
        Ok(())
    })
}

//! Status codes, the calling thread's last error and the boundary every entry point runs in
//! (panics caught, failures recorded): [`KpStatus`], [`kp_last_error_message`],
//! [`kp_last_error_label`], [`kp_last_error_kind`].

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::labels::{kind, label};
use crate::failure::Label;
use crate::planner::PlanError;

/// The result of every fallible call. `KP_OK` is 0; every other value is a failure whose
/// details are in [`kp_last_error_message`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KpStatus {
    /// Success.
    KP_OK = 0,
    /// A required pointer argument was NULL.
    KP_ERR_NULL_POINTER = 1,
    /// An argument is out of range: non-finite number, bad size, invalid UTF-8, ...
    KP_ERR_INVALID_ARGUMENT = 2,
    /// The caller's buffer is too small; `*len` holds the needed number of elements.
    KP_ERR_BUFFER_TOO_SMALL = 3,
    /// A robot file or string is invalid (unreadable, malformed, out-of-range value).
    KP_ERR_ROBOT = 4,
    /// A map or world is invalid (unreadable file, bad image, bad grid).
    KP_ERR_MAP = 5,
    /// A scenario file is invalid.
    KP_ERR_SCENARIO = 6,
    /// A planner setting is invalid.
    KP_ERR_CONFIG = 7,
    /// The start pose is invalid (outside the map, in collision, in unknown space, NaN).
    KP_ERR_START_INVALID = 8,
    /// The goal pose is invalid (outside the map, in collision, in unknown space, NaN).
    KP_ERR_GOAL_INVALID = 9,
    /// No path exists (the goal is unreachable or every lattice state was expanded).
    KP_ERR_NO_PATH = 10,
    /// The expansion or time budget ran out before a path was found.
    KP_ERR_BUDGET_EXHAUSTED = 11,
    /// The search was cancelled.
    KP_ERR_CANCELLED = 12,
    /// No velocity profile could be computed for the path.
    KP_ERR_PROFILE = 13,
    /// The feasibility check could not run (invalid input or options).
    KP_ERR_CHECK = 14,
    /// A bug inside kinoplan (an internal invariant failed).
    KP_ERR_INTERNAL = 15,
    /// A panic was caught at the boundary (a bug, please report it).
    KP_ERR_PANIC = 16,
    /// The independent feasibility check rejects the planner's own plan (an
    /// `evaluation_error`: a bug, reported, never returned as a plan). Plan record status
    /// `self_check_failed`.
    KP_ERR_SELF_CHECK_FAILED = 17,
}

struct LastError {
    message: CString,
    label: CString,
    kind: CString,
}

thread_local! {
    static LAST_ERROR: RefCell<Option<LastError>> = const { RefCell::new(None) };
}

/// A failure on its way to the boundary.
pub(super) struct Failure {
    status: KpStatus,
    failure: crate::failure::Failure,
}

impl Failure {
    pub(super) fn new(status: KpStatus, label: Label, kind: &str, message: String) -> Self {
        Self {
            status,
            failure: crate::failure::Failure::new(label, kind, message),
        }
    }

    pub(super) fn null(arg: &str) -> Self {
        Self::new(
            KpStatus::KP_ERR_NULL_POINTER,
            label::INVALID_INPUT,
            kind::NULL_POINTER,
            format!("argument `{arg}` is NULL"),
        )
    }

    pub(super) fn invalid(kind: &str, message: String) -> Self {
        Self::new(
            KpStatus::KP_ERR_INVALID_ARGUMENT,
            label::INVALID_INPUT,
            kind,
            message,
        )
    }

    pub(super) fn plan(e: &PlanError) -> Self {
        let status = match e {
            PlanError::InvalidConfig { .. } => KpStatus::KP_ERR_CONFIG,
            PlanError::InvalidWorld(_) => KpStatus::KP_ERR_MAP,
            PlanError::Internal(_) => KpStatus::KP_ERR_INTERNAL,
            PlanError::StartInvalid { .. } => KpStatus::KP_ERR_START_INVALID,
            PlanError::GoalInvalid { .. } => KpStatus::KP_ERR_GOAL_INVALID,
            PlanError::GoalUnreachable | PlanError::NoPath { .. } => KpStatus::KP_ERR_NO_PATH,
            PlanError::BudgetExhausted { .. } => KpStatus::KP_ERR_BUDGET_EXHAUSTED,
            PlanError::Cancelled { .. } => KpStatus::KP_ERR_CANCELLED,
        };
        Self::new(status, e.label(), &e.kind(), e.to_string())
    }
}

pub(super) fn c_string(s: &str) -> CString {
    // Interior NULs cannot occur in our messages except through user data; replace them.
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}

fn set_last_error(f: &Failure) {
    let e = LastError {
        message: c_string(&f.failure.message),
        label: c_string(f.failure.label.name()),
        kind: c_string(&f.failure.kind),
    };
    LAST_ERROR.with(|slot| {
        if let Ok(mut slot) = slot.try_borrow_mut() {
            *slot = Some(e);
        }
    });
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// Runs one entry point: catches panics and records failures for the last-error getters.
pub(super) fn boundary(f: impl FnOnce() -> Result<(), Failure>) -> KpStatus {
    let failure = match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => return KpStatus::KP_OK,
        Ok(Err(failure)) => failure,
        Err(payload) => Failure::new(
            KpStatus::KP_ERR_PANIC,
            label::EVALUATION_ERROR,
            kind::PANIC,
            format!(
                "internal panic caught at the C boundary (a bug, please report it): {}",
                panic_text(payload.as_ref())
            ),
        ),
    };
    set_last_error(&failure);
    failure.status
}

/// The message of the last failure on this thread (one sentence naming the file, field or value
/// at fault), or an empty string when nothing failed yet. Valid until the next failing call on
/// this thread; never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn kp_last_error_message() -> *const c_char {
    last_error_field(|e| e.message.as_ptr())
}

/// The failure label (DESIGN §7) of the last failure on this thread: `state_error`,
/// `planning_error`, `perception_error`, `control_error`, `evaluation_error` or `invalid_input`;
/// empty when nothing failed yet. Same lifetime as [`kp_last_error_message`].
#[unsafe(no_mangle)]
pub extern "C" fn kp_last_error_label() -> *const c_char {
    last_error_field(|e| e.label.as_ptr())
}

/// A finer, stable kind of the last failure on this thread: `start_in_collision`,
/// `goal_out_of_map`, `no_path`, `budget_exhausted`, `null_pointer`, `buffer_too_small`, ...;
/// empty when nothing failed yet. Same lifetime as [`kp_last_error_message`].
#[unsafe(no_mangle)]
pub extern "C" fn kp_last_error_kind() -> *const c_char {
    last_error_field(|e| e.kind.as_ptr())
}

fn last_error_field(f: impl Fn(&LastError) -> *const c_char) -> *const c_char {
    static EMPTY: &CStr = c"";
    catch_unwind(AssertUnwindSafe(|| {
        LAST_ERROR.with(|slot| {
            slot.try_borrow()
                .ok()
                .and_then(|e| e.as_ref().map(&f))
                .unwrap_or(EMPTY.as_ptr())
        })
    }))
    .unwrap_or(EMPTY.as_ptr())
}

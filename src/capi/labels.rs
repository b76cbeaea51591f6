//! The failure labels (DESIGN §7) and kinds the C ABI itself writes into the last error
//! ([`super::kp_last_error_label`], [`super::kp_last_error_kind`]), in one place. Failures
//! passed on from the library (a `PlanError`, a profile error, a planner pipeline failure)
//! keep the label and kind of that error; the checker's violations keep theirs.

/// DESIGN §7 failure labels.
pub(super) mod label {
    use crate::failure::Label;

    /// The caller's input is invalid (a NULL pointer, a bad size, a malformed file).
    pub(in crate::capi) const INVALID_INPUT: Label = Label::InvalidInput;
    /// A map or world is invalid.
    pub(in crate::capi) const PERCEPTION_ERROR: Label = Label::PerceptionError;
    /// A start or goal pose is invalid.
    pub(in crate::capi) const STATE_ERROR: Label = Label::StateError;
    /// A bug inside kinoplan, or a plan that fails its own check.
    pub(in crate::capi) const EVALUATION_ERROR: Label = Label::EvaluationError;
}

/// The finer kinds of the C ABI's own failures.
pub(super) mod kind {
    /// A required pointer argument is NULL.
    pub(in crate::capi) const NULL_POINTER: &str = "null_pointer";
    /// A string argument is not UTF-8.
    pub(in crate::capi) const INVALID_UTF8: &str = "invalid_utf8";
    /// An array size does not fit, or disagrees with the grid size.
    pub(in crate::capi) const BAD_SIZE: &str = "bad_size";
    /// A pointer is not aligned for its element type.
    pub(in crate::capi) const BAD_ALIGNMENT: &str = "bad_alignment";
    /// The caller's buffer is too small.
    pub(in crate::capi) const BUFFER_TOO_SMALL: &str = "buffer_too_small";
    /// A number is NaN or infinite.
    pub(in crate::capi) const NOT_FINITE: &str = "not_finite";
    /// A panic was caught at the boundary.
    pub(in crate::capi) const PANIC: &str = "panic";
    /// An internal invariant failed.
    pub(in crate::capi) const INTERNAL: &str = "internal";
    /// The independent check rejects the planner's own plan.
    pub(in crate::capi) const SELF_CHECK_FAILED: &str = "self_check_failed";
    /// A robot file or string is invalid.
    pub(in crate::capi) const INVALID_ROBOT: &str = "invalid_robot";
    /// A Nav2 footprint string is invalid.
    pub(in crate::capi) const INVALID_FOOTPRINT: &str = "invalid_footprint";
    /// A map is invalid.
    pub(in crate::capi) const INVALID_MAP: &str = "invalid_map";
    /// An occupancy grid is rotated against the world frame.
    pub(in crate::capi) const UNSUPPORTED_ROTATION: &str = "unsupported_rotation";
    /// A scenario file is invalid.
    pub(in crate::capi) const INVALID_SCENARIO: &str = "invalid_scenario";
    /// A planner setting is invalid.
    pub(in crate::capi) const INVALID_CONFIG: &str = "invalid_config";
    /// A validator has no callback.
    pub(in crate::capi) const NO_CALLBACK: &str = "no_callback";
    /// A validator's pose step is out of range.
    pub(in crate::capi) const BAD_STEP: &str = "bad_step";
    /// The caller's pose callback rejects the start.
    pub(in crate::capi) const START_REJECTED_BY_VALIDATOR: &str = "start_rejected_by_validator";
    /// The caller's pose callback rejects the goal.
    pub(in crate::capi) const GOAL_REJECTED_BY_VALIDATOR: &str = "goal_rejected_by_validator";
    /// Poses do not make a path.
    pub(in crate::capi) const INVALID_PATH: &str = "invalid_path";
    /// The checker's input is invalid.
    pub(in crate::capi) const INVALID_CHECK_INPUT: &str = "invalid_check_input";
    /// A checker option is out of range.
    pub(in crate::capi) const INVALID_CHECK_OPTIONS: &str = "invalid_check_options";
    /// A violation index at or past the count.
    pub(in crate::capi) const INDEX_OUT_OF_RANGE: &str = "index_out_of_range";
}

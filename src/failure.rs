//! Failure labels (DESIGN §7) as a type, and the one failure value every layer reports:
//! [`Label`] and [`Failure`] `{label, kind, message}`. The planner, the velocity profile, the
//! checker, the plan record and the C ABI all use them.

use std::fmt;

use serde::{Deserialize, Serialize};

/// A failure label of DESIGN §7, plus `invalid_input` for requests that cannot be read.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Label {
    /// The map or world cannot be used (a perception fault).
    PerceptionError,
    /// A start or goal pose is invalid (in collision, off the map, not finite, too close).
    StateError,
    /// No path solves the problem for this robot, or a path does not.
    PlanningError,
    /// The timing or the commands break an actuator limit.
    ControlError,
    /// kinoplan disagrees with itself: its own plan fails its final check, or a bug.
    EvaluationError,
    /// The request cannot be read: a bad setting, file, argument or value.
    InvalidInput,
}

impl Label {
    /// Every label, in the order of DESIGN §7.
    pub const ALL: [Label; 6] = [
        Label::PerceptionError,
        Label::StateError,
        Label::PlanningError,
        Label::ControlError,
        Label::EvaluationError,
        Label::InvalidInput,
    ];

    /// The label as written in records, reports and the C ABI.
    pub fn name(self) -> &'static str {
        match self {
            Label::PerceptionError => "perception_error",
            Label::StateError => "state_error",
            Label::PlanningError => "planning_error",
            Label::ControlError => "control_error",
            Label::EvaluationError => "evaluation_error",
            Label::InvalidInput => "invalid_input",
        }
    }

    /// The label written as `name`, if any.
    pub fn from_name(name: &str) -> Option<Label> {
        Label::ALL.into_iter().find(|l| l.name() == name)
    }
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl PartialEq<&str> for Label {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

impl PartialEq<str> for Label {
    fn eq(&self, other: &str) -> bool {
        self.name() == other
    }
}

/// Why a request failed: a label of DESIGN §7, a stable finer kind (`start_in_collision`,
/// `no_path`, `self_check_failed`, ...), and one sentence for a person.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Failure {
    /// The label.
    pub label: Label,
    /// A stable finer kind.
    pub kind: String,
    /// One sentence for a person.
    pub message: String,
}

impl Failure {
    /// A failure from its three parts.
    pub fn new(label: Label, kind: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            label,
            kind: kind.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({}): {}", self.label, self.kind, self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_serialise_as_written() {
        for l in Label::ALL {
            assert_eq!(Label::from_name(l.name()), Some(l));
            assert_eq!(
                serde_json::to_string(&l).unwrap(),
                format!("\"{}\"", l.name())
            );
        }
        assert_eq!(Label::from_name("no_such_label"), None);
        assert!(Label::StateError == "state_error");
        assert!(Label::StateError != "planning_error");
    }
}

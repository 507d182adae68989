//! The steps as the executive shows them: a stable id, the robot, the action, a status.

use serde::{Deserialize, Serialize};

/// A step's id: given once, kept by every revision that keeps the step, never reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct StepId(pub u64);

impl std::fmt::Display for StepId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// Where a step is in its life.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// In the plan, not dispatched yet.
    Pending,
    /// Sent to its robot, not reported started yet.
    Dispatched,
    /// Its robot reported it started.
    Started,
    /// Its robot reported it done.
    Done,
    /// Its robot reported it failed, or an observation stopped it halfway.
    Failed,
}

impl Status {
    /// Its name in the protocol: `pending`, `dispatched`, ...
    pub fn name(self) -> &'static str {
        match self {
            Status::Pending => "pending",
            Status::Dispatched => "dispatched",
            Status::Started => "started",
            Status::Done => "done",
            Status::Failed => "failed",
        }
    }

    /// Whether the step is on its robot now (dispatched or started).
    pub fn in_flight(self) -> bool {
        matches!(self, Status::Dispatched | Status::Started)
    }
}

/// One step of the plan (or one that failed and left it), as the protocol lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepView {
    /// Its id.
    pub step: StepId,
    /// Its robot, if it has one.
    pub robot: Option<String>,
    /// The action as plans print it: `(photo picker cam1 shelf_end)`.
    pub action: String,
    /// Its status.
    pub status: Status,
    /// When it started (dispatched), or is scheduled to, seconds.
    pub start: f64,
    /// When it ended, or is expected to.
    pub end: f64,
}

/// One robot, as the protocol lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotView {
    /// Its name.
    pub name: String,
    /// Where it is, or will be once its step in flight is done: `[x, y, heading]`.
    pub pose: [f64; 3],
}

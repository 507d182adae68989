//! What the planner answers: [`Motion`], [`Manoeuvre`], [`Nearest`], and the entry the
//! history keeps for each kind of request.

use crate::behaviour::Leg;
use crate::error::Impossible;
use crate::shortest_path::Path;
use crate::vehicle::Segment;
use crate::world::RobotState;
use serde::{Deserialize, Serialize};

/// A motion answering an attitude request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// Collision-free path from the start position to the final position.
    pub path: Path,
    /// Path length (m).
    pub length: f64,
    /// Time (s): driving at max speed plus turning in place (see [`crate::kinematics`]).
    pub duration: f64,
    /// Total turning (rad), start and final turns included.
    pub turning: f64,
    /// Final state.
    pub end: RobotState,
    /// The path as lines and arcs, for a vehicle with a turning radius (`path` then
    /// samples it); empty for a holonomic robot, whose path is the polyline.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<Segment>,
}

/// An attitude motion followed by a behaviour leg.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manoeuvre {
    /// The approach to the leg's start pose.
    pub approach: Motion,
    /// The straight leg.
    pub leg: Leg,
}

impl Manoeuvre {
    /// State after the leg.
    pub fn end(&self) -> RobotState {
        self.leg.end
    }

    /// Approach plus leg time.
    pub fn duration(&self) -> f64 {
        self.approach.duration + self.leg.duration
    }
}

/// The nearest of several candidates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nearest {
    /// Index in the candidate list.
    pub index: usize,
    /// Shortest collision-free path length to it.
    pub distance: f64,
}

/// A cached answer: one variant per kind of request, so a key never returns an answer
/// of another kind.
#[derive(Debug, Clone)]
pub(crate) enum Answer {
    Motion(Result<Motion, Impossible>),
    Manoeuvre(Result<Manoeuvre, Impossible>),
    Leg(Result<Leg, Impossible>),
    Distances(Result<Vec<Option<f64>>, Impossible>),
    Path(Result<Path, Impossible>),
}

impl Answer {
    /// The refusal this answer holds, if any (the history lists them).
    pub(crate) fn impossible(&self) -> Option<Impossible> {
        match self {
            Answer::Motion(Err(e))
            | Answer::Manoeuvre(Err(e))
            | Answer::Leg(Err(e))
            | Answer::Distances(Err(e))
            | Answer::Path(Err(e)) => Some(e.clone()),
            _ => None,
        }
    }
}

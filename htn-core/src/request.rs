//! The messages the task planner sends to the path planner.

use std::fmt;

use smallvec::SmallVec;

use crate::symbol::{Args, Sym};
use crate::vocabulary::{Constraint, Quantity};

/// A few constraints, inline: operators rarely state more than four per section.
pub type Constraints = SmallVec<[Constraint; 4]>;

/// The ground action a request is about: the operator's name and arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionRef {
    /// The operator's name.
    pub name: &'static str,
    /// Its arguments (the header's parameters).
    pub args: Args,
}

/// An attitude request: "bring `agent` to a pose where these constraints hold, by the
/// shortest collision-free path" (the pose in which the action may start).
#[derive(Clone, Debug, PartialEq)]
pub struct AttitudeRequest {
    /// The robot that moves.
    pub agent: Sym,
    /// The action the pose is for.
    pub action: ActionRef,
    /// The conjunction of constraints on the final pose.
    pub constraints: Constraints,
    /// The behaviour constraints that will follow once the pose is reached, so that the
    /// path planner can choose a pose from which the behaviour is feasible.
    pub then: Constraints,
}

/// A behaviour request: "run the action with these constraints held" (e.g. a straight
/// leg at constant heading and speed for 10 s).
#[derive(Clone, Debug, PartialEq)]
pub struct BehaviourRequest {
    /// The robot that acts.
    pub agent: Sym,
    /// The action being run.
    pub action: ActionRef,
    /// The constraints that hold while the action runs.
    pub constraints: Constraints,
}

/// An information request: "measure this quantity in the current geometric state" (the
/// distance to an objective, to rank candidates nearest first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InformationRequest {
    /// The quantity to measure.
    pub quantity: Quantity,
}

/// A system request: the interface's bookkeeping with the path planner.
#[derive(Clone, Debug, PartialEq)]
pub enum SystemRequest {
    /// A search starts (the path planner may reset per-search state).
    Init,
    /// Step `index` of the plan found is `action`: sent for every step, in order, once a
    /// plan is found (the path planner may commit or refine its trajectories).
    NextStep {
        /// 0-based position in the plan.
        index: usize,
        /// The action.
        action: ActionRef,
    },
    /// The search ended; `solved` says whether with a plan.
    Finalise {
        /// Whether a plan was found.
        solved: bool,
    },
}

/// The kinds of request, for counting and logging.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RequestKind {
    /// [`AttitudeRequest`].
    Attitude,
    /// [`BehaviourRequest`].
    Behaviour,
    /// [`InformationRequest`].
    Information,
    /// [`SystemRequest`].
    System,
}

impl fmt::Display for RequestKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RequestKind::Attitude => "attitude",
            RequestKind::Behaviour => "behaviour",
            RequestKind::Information => "information",
            RequestKind::System => "system",
        })
    }
}

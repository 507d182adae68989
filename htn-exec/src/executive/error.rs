//! What the executive refuses: each names what is wrong and where; the mission goes on.

use thiserror::Error;

use super::step::{Status, StepId};

/// An input the executive does not apply (its state is unchanged).
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum ExecutiveError {
    /// A time before the executive's clock.
    #[error("time {got} s is before the executive's clock, {now} s: time never goes back")]
    TimeBack {
        /// The time given.
        got: f64,
        /// The clock.
        now: f64,
    },
    /// A time that is not a finite number of seconds, 0 or more.
    #[error("time {0} is not a finite number of seconds, 0 or more")]
    BadTime(f64),
    /// A robot the mission does not have.
    #[error("unknown robot `{name}`: known are {known}{hint}")]
    UnknownRobot {
        /// The name given.
        name: String,
        /// The robots, listed.
        known: String,
        /// `; did you mean `picker`?`, or nothing.
        hint: String,
    },
    /// A step id the plan never had.
    #[error("unknown step {0}: no step of this mission has that id (`hello` lists them)")]
    UnknownStep(StepId),
    /// A report about a step of another robot.
    #[error("step {step} is {owner}'s, not {robot}'s")]
    NotItsStep {
        /// The step.
        step: StepId,
        /// Its robot.
        owner: String,
        /// The robot that reported it.
        robot: String,
    },
    /// A report that does not follow the step's life (done before started, a step never
    /// dispatched).
    #[error("step {step} is {}: it cannot be reported {got} (expected {expected})", was.name())]
    OutOfOrder {
        /// The step.
        step: StepId,
        /// Its status.
        was: Status,
        /// The status reported.
        got: &'static str,
        /// What may be reported now.
        expected: &'static str,
    },
    /// An observation that does not make sense (a cancelled task not in the mission, a
    /// polygon with fewer than three points, a new goal naming an unknown object...).
    #[error("{0}")]
    Observation(String),
    /// The mission stopped: no plan can be mended any more.
    #[error("the mission stopped ({0}): nothing more is applied")]
    Stopped(String),
}

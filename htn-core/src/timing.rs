//! What a step touches and when, as the timelines key it: a fact, a predicate or a
//! fluent ([`Key`]), and an operator's declared [`Timing`] (what it reads and changes at
//! its start, whether its steps overlap). Below the tasks that declare it and the
//! [`schedule`](mod@crate::schedule) that places steps by it; its public paths are the
//! schedule's.

use crate::schema::{FunId, PredId};
use crate::state::Fact;

/// What a step reads or changes on the timelines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// One ground fact (present or absent).
    Fact(PredId, Fact),
    /// Every fact of a predicate (a test for absence with `_`, `!at(r, _)`).
    Any(PredId),
    /// One ground fluent.
    Value(FunId, Fact),
}

/// A predicate or a function, as an operator's [`Timing`] names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Named {
    /// Every fact of a predicate.
    Predicate(PredId),
    /// Every fluent of a function.
    Function(FunId),
}

impl From<PredId> for Named {
    fn from(id: PredId) -> Self {
        Named::Predicate(id)
    }
}

impl From<FunId> for Named {
    fn from(id: FunId) -> Self {
        Named::Function(id)
    }
}

impl Named {
    /// Whether `key` is a fact or fluent of this name.
    pub fn names(&self, key: &Key) -> bool {
        match (self, key) {
            (Named::Predicate(p), Key::Fact(q, _) | Key::Any(q)) => p == q,
            (Named::Function(f), Key::Value(g, _)) => f == g,
            _ => false,
        }
    }
}

/// When an operator's steps read and change what they touch, for the timelines (see the
/// module's rules); [`Timing::WHOLE`] unless the domain says more.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Timing {
    /// What a step reads and changes at its start only (PDDL 2.1 `at start` conditions
    /// and effects): every fact or fluent of these predicates and functions. The rest is
    /// read and changed over the whole step.
    pub at_start: &'static [Named],
    /// Whether a step may overlap its robot's other steps: it does not wait for the
    /// robot's clock (it still advances it), only for the clocks of what it reads,
    /// changes and uses.
    pub overlaps: bool,
}

impl Timing {
    /// Everything over the whole step, one step at a time per robot.
    pub const WHOLE: Timing = Timing { at_start: &[], overlaps: false };
}

impl Default for Timing {
    fn default() -> Self {
        Timing::WHOLE
    }
}

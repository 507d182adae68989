//! The failure memory ([`Pruning::memo_failures`](super::Pruning::memo_failures)):
//! nodes whose every alternative failed, by state and tasks left, so that a node reached
//! again by another path (a one-hop move written two ways, steps that commute) is not
//! searched again.

use rustc_hash::FxHashSet;

use super::dfs::Frame;
use super::{Search, SearchConfig};
use crate::path_planner::PathPlanner;

/// How many failed nodes are remembered at most (16 bytes each): past it, no more are
/// added, which only costs the pruning of the later ones.
const CAPACITY: usize = 1 << 22;

/// The failed nodes, keyed by (state fingerprint, agenda fingerprint).
#[derive(Default)]
pub(super) struct Failures(FxHashSet<(u64, u64)>);

impl Failures {
    /// The memory for a search under `config`, if it asks for one. Where a node's outcome
    /// depends on more than its state and tasks (a bound: branch and bound, the timelines;
    /// geometry checked after the search: hierarchical couplings), [`SearchConfig::check`]
    /// has already refused the configuration before the search starts.
    pub(super) fn for_search(config: &SearchConfig) -> Option<Self> {
        config.pruning.memo_failures.then(Self::default)
    }
}

impl<P: PathPlanner> Search<'_, P> {
    /// The key of `frame`, the state being the frame's.
    fn key(&self, frame: &Frame<P::Geometry>) -> (u64, u64) {
        (self.state.fingerprint(), frame.agenda.fingerprint(&self.cells))
    }

    /// Remembers that node `top` (the state being its) has no plan below it.
    pub(super) fn remember_failure(&mut self, top: usize) {
        let Some(frame) = self.frames.get(top) else { return };
        let key = self.key(frame);
        if let Some(failed) = self.failures.as_mut().filter(|f| f.0.len() < CAPACITY) {
            failed.0.insert(key);
        }
    }

    /// Whether the top node (the state being its) is a node that failed before.
    pub(super) fn known_failure(&self) -> bool {
        self.failures
            .as_ref()
            .is_some_and(|failed| self.frames.last().is_some_and(|child| failed.0.contains(&self.key(child))))
    }
}

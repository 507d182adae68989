//! Explorations kept past their state, with what they read of it: a later state that
//! asks for a task one settled takes its descent when none of those facts has changed.

use rustc_hash::FxHashMap;

use super::explore::{EXPLORE, Explore};
use super::memo::{Descents, Key};
use super::{DescentOrder, Search};
use crate::path_planner::PathPlanner;
use crate::watch::Read;

/// How many tasks [`Kept`] holds descents of; past that it forgets them all and starts again
/// (a bound on memory, whatever the search's length).
const KEPT: usize = 1 << 16;

/// Explorations kept past their state: each one's reads, end to end in one list, and
/// the descents they settled, by task.
#[derive(Default)]
pub(in crate::search) struct Kept {
    /// By task: the last exploration that settled it, and its descent then.
    by_task: FxHashMap<Key, (u32, u32)>,
    /// Where each exploration's reads end.
    ends: Vec<u32>,
    /// Each bucket an exploration read, with its version then.
    reads: Vec<Read>,
    /// Explorations made in all.
    explored: u64,
    /// Explorations made since one was served from here.
    unserved: u32,
    /// Descents taken from here, in all.
    pub(in crate::search) served: u64,
}

/// The exploration at which keeping them starts.
const WARM_UP: u64 = 8;

/// How many explorations in a row no kept one serves before keeping stops.
const GIVE_UP: u32 = 16;

impl Kept {
    /// The reads of exploration `i`.
    fn reads(&self, i: u32) -> Option<&[Read]> {
        let i = i as usize;
        let end = *self.ends.get(i)?;
        let from = i.checked_sub(1).map_or(0, |p| self.ends[p]);
        self.reads.get(from as usize..end as usize)
    }
}

impl<P: PathPlanner> Search<'_, P> {
    /// Counts an exploration that no kept one could serve. Keeping starts at the
    /// [`WARM_UP`]th (a search that explores less would only pay for it), and stops after
    /// [`GIVE_UP`] in a row: in this search, states do not repeat what explorations read,
    /// and keeping costs more than it saves.
    pub(super) fn count_exploration(&self) {
        if self.config.order.descent_order != DescentOrder::Kept {
            return;
        }
        let mut kept = self.kept.borrow_mut();
        kept.explored += 1;
        if kept.explored == WARM_UP {
            self.state.watch.enable();
        }
        if kept.explored >= WARM_UP {
            kept.unserved = kept.unserved.saturating_add(1);
            if kept.unserved == GIVE_UP {
                self.state.watch.disable();
                *kept = Kept {
                    explored: kept.explored,
                    unserved: GIVE_UP,
                    served: kept.served,
                    ..Kept::default()
                };
            }
        }
    }

    /// Settles `key` (memo index `start`) from the last kept exploration that settled
    /// it, if none of the buckets that one read has changed.
    pub(super) fn reuse(&self, memo: &mut Descents, key: &Key, start: usize) -> bool {
        let mut kept = self.kept.borrow_mut();
        let Some(&(id, value)) = kept.by_task.get(key) else { return false };
        if !kept.reads(id).is_some_and(|reads| self.state.watch.unchanged(reads)) {
            return false;
        }
        memo.value[start] = value;
        kept.unserved = 0;
        kept.served += 1;
        true
    }

    /// Stops noting reads, and keeps (if `keep`) the exploration just made from
    /// `ex.tasks[0]` (memo index `start`) with the reads noted since it started. Each task
    /// it saw had all its first subtasks explored too (unless the exploration was cut
    /// short, and then only its root is kept), so each one's descent is the one an
    /// exploration from it would find.
    pub(super) fn keep(&self, memo: &Descents, start: usize, ex: &Explore, keep: bool) {
        let mut kept = self.kept.borrow_mut();
        let whole = ex.tasks.len() < EXPLORE;
        let count = if whole { ex.tasks.len() } else { 1 };
        if kept.by_task.len() + count > KEPT {
            let Kept { by_task, ends, reads, .. } = &mut *kept;
            by_task.clear();
            ends.clear();
            reads.clear();
        }
        let Kept { by_task, ends, reads, .. } = &mut *kept;
        let from = reads.len();
        self.state.watch.stop(reads);
        if !keep {
            reads.truncate(from);
            return;
        }
        let id = ends.len() as u32;
        ends.push(reads.len() as u32);
        for (t, &v) in ex.tasks.iter().take(count).zip(&memo.value[start..]) {
            if let Some(k) = Key::new(t.def, &t.args) {
                by_task.insert(k, (id, v));
            }
        }
    }
}

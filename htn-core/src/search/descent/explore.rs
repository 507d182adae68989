//! One exploration: the graph of first compound subtasks from a task, searched breadth
//! first in the node's state, and the descents it settles.

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::memo::{Compound, Descents, Seen};
use super::shape::shapes;
use super::{First, NEVER, Search};
use crate::group::Groups;
use crate::path_planner::PathPlanner;
use crate::task::{Args, Bindings, Task, TaskBody};

/// How many tasks one exploration may visit; those beyond count as able to start at once
/// (an estimate, never a cut), which bounds the cost of a node in a huge task graph.
pub(super) const EXPLORE: usize = 4096;

/// What one exploration of [`Search::descent`] works in.
#[derive(Default)]
pub(super) struct Explore {
    pub(super) scratch: Bindings,
    pub(super) bindings: Bindings,
    /// The tasks of this exploration, in the order seen (from the memo's `start`).
    pub(super) tasks: Vec<Task>,
    /// (task, parent), indices from the exploration's first task: the task is the first
    /// subtask of one of the parent's alternatives.
    edges: Vec<(usize, usize)>,
    /// The parents of each task (`edges` grouped by task).
    parents: Groups<usize>,
    heap: BinaryHeap<Reverse<(u32, usize)>>,
}

thread_local! {
    /// The buffers of [`Search::descent`]'s exploration, kept between calls.
    static EXPLORING: RefCell<Explore> = RefCell::new(Explore::default());
}

impl<P: PathPlanner> Search<'_, P> {
    /// The descent of compound `task` in the current state: the fewest compound tasks
    /// decomposed one inside the other, from it, before an action applies ([`NEVER`] if
    /// none can). Explores the graph of first compound subtasks from `task` (up to
    /// [`EXPLORE`] tasks), then settles every task it saw, nearest to an action first.
    pub(super) fn descent(&self, memo: &mut Descents, task: Compound) -> u32 {
        let start = match memo.see(&task, true) {
            Seen::At(i) => return memo.value.get(i).copied().unwrap_or(NEVER),
            Seen::New(start) => start,
            Seen::Absent => return NEVER,
        };
        if let Compound::Inline(key) = &task
            && self.reuse(memo, key, start)
        {
            return memo.value[start];
        }
        self.count_exploration();
        // The buffers of the last exploration, reused (explorations do not nest).
        EXPLORING.with_borrow_mut(|ex| {
            ex.tasks.push(task.task());
            let noting = self.state.watch.start();
            let leaned = self.explore(memo, start, ex);
            if noting {
                // One that took a descent settled before depends on what that one read
                // too: not kept (rare; the next state explores again).
                self.keep(memo, start, ex, !leaned);
            }
            ex.tasks.clear();
            ex.edges.clear();
        });
        memo.value[start]
    }

    /// Explores from `ex.tasks[0]` (memo index `start`), then settles `value[start..]`.
    /// Returns whether it took a descent the memo had settled before.
    pub(super) fn explore(&self, memo: &mut Descents, start: usize, ex: &mut Explore) -> bool {
        let Explore { scratch, bindings, tasks, edges, parents, heap } = ex;
        let mut leaned = false;
        let mut next = 0;
        while next < tasks.len() {
            let x = Task { def: tasks[next].def, args: Args::from_slice(&tasks[next].args) };
            let i = next;
            next += 1;
            let TaskBody::Method(m) = &x.def.body else { continue };
            let shapes = shapes(m);
            for (d, shape) in m.decompositions.iter().zip(shapes.iter()) {
                bindings.reset(d.variables);
                (d.bindings)(&x.args, self.state, bindings);
                for b in 0..bindings.len() {
                    match self.first_of(shape, d, bindings.get(b), scratch) {
                        First::Now => memo.value[start + i] = 0,
                        First::Blocked => {}
                        First::Compound(y) => match memo.see(&y, tasks.len() < EXPLORE) {
                            Seen::At(j) if j < start => {
                                // Settled by an earlier exploration.
                                leaned = true;
                                let v = memo.value[j].saturating_add(1);
                                memo.value[start + i] = memo.value[start + i].min(v);
                            }
                            Seen::At(j) => edges.push((j - start, i)),
                            Seen::New(_) => {
                                edges.push((tasks.len(), i));
                                tasks.push(y.task());
                            }
                            Seen::Absent => {
                                // Unexplored: counted as starting at once.
                                memo.value[start + i] = memo.value[start + i].min(1);
                            }
                        },
                    }
                }
            }
        }
        let value = &mut memo.value[start..];
        // Unit steps from each task to the tasks it is the first subtask of.
        parents.regroup(value.len(), edges);
        heap.extend(value.iter().enumerate().filter(|(_, v)| **v != NEVER).map(|(i, &v)| Reverse((v, i))));
        while let Some(Reverse((v, i))) = heap.pop() {
            if v > value[i] {
                continue;
            }
            for &p in parents.of(i) {
                if v + 1 < value[p] {
                    value[p] = v + 1;
                    heap.push(Reverse((v + 1, p)));
                }
            }
        }
        leaned
    }
}

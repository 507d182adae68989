//! Descent ordering ([`DescentOrder`]):
//! a compound task's alternatives tried by how many compound tasks must be decomposed,
//! one inside the other, before the first action can be applied, computed in the node's
//! state; those whose first task can never start there are not tried.
//!
//! A recursive navigation task (`get_to(v, l) -> get_to(v, m) drive(v, m, l)`) descends
//! depth first into the first binding of its recursion, which in a road network explores
//! every simple path from the far end before the near one (exponential when the first
//! roads lead into a part of the network cut off from the vehicle). Within the descent
//! no step is applied, so the state is fixed: the chains of first subtasks form a graph
//! of tasks, searched breadth first once per state, and its distances (the nesting to a
//! first action) order each level's bindings. A binding closer to an applicable first
//! action goes first: the road towards the vehicle, the vehicle nearest the package, a
//! method that acts now before one that recurses.
//!
//! An exploration depends only on the facts it read, so it is kept past its state
//! ([`Kept`]): the descents it settled, by task, and the state buckets it read (see
//! [`crate::watch`]). A later state that asks for one of those tasks, where none of
//! those buckets changed, takes its descent instead of exploring again: after a truck
//! drives, the other trucks' distances to a package stand
//! ([`DescentOrder::Kept`]).
//!
//! Ordering a node's decompositions keys every binding of each, and keeps their bindings
//! and keys: loading a decomposition reuses them unless another node has ordered its own
//! since (see [`Search::load_ranked`]), instead of computing them again. The memo is
//! keyed by plain values (a task's definition and inline arguments), and the work
//! buffers are kept between calls.

mod explore;
mod kept;
mod memo;
mod shape;

use std::cell::RefCell;

pub(super) use kept::Kept;
pub(super) use memo::{MemoId, Memos};

use super::{DescentOrder, Search};
use crate::network::NetworkBuilder;
use crate::path_planner::PathPlanner;
use crate::symbol::Sym;
use crate::task::{Bindings, DecompositionDef, MethodDef, Task, TaskBody};
use memo::Compound;
use shape::{Lead, Shape, instantiate, lead, shapes};

/// No first action can be reached: the alternative cannot start in this state.
pub(super) const NEVER: u32 = u32::MAX;

/// What descent ordering works in, kept between calls: the bindings and keys of each
/// decomposition of the last candidate whose decompositions were ordered, so that
/// loading one of them (at once the first, and the next when one has no alternative)
/// reuses them; and buffers.
#[derive(Default)]
struct Ranking {
    /// Which ordering the bindings and keys are of (see [`Search::decomposition_order`]).
    generation: u64,
    /// Per decomposition (by index in its method): its bindings in the node's state
    /// (copied out when loaded, so that their allocations stay here).
    bindings: Vec<Bindings>,
    /// The keys of every binding, decomposition after decomposition.
    keys: Vec<u32>,
    /// Where each decomposition's keys start in `keys` (and, last, their end).
    starts: Vec<usize>,
    /// The keys of a decomposition keyed alone.
    loose: Vec<u32>,
    scratch: Bindings,
    sorted: Vec<u64>,
}

thread_local! {
    /// The last ordering of decompositions, and the buffers of descent ordering.
    static RANKING: RefCell<Ranking> = RefCell::new(Ranking::default());
}

/// Appends to `order` the indices of `keys` that are not [`NEVER`], by increasing key
/// (ties in index order: each key is sorted with its index below it, so that an
/// unstable sort, which allocates nothing, gives the stable order); returns false,
/// appending nothing, when that order is every index in turn (keys already in order,
/// all able to start), which an empty order means too.
fn nearest_first(keys: &[u32], sorted: &mut Vec<u64>, order: &mut Vec<u32>) -> bool {
    if keys.last().is_none_or(|&k| k != NEVER) && keys.is_sorted() {
        return false;
    }
    sorted.clear();
    sorted.extend(
        keys.iter().enumerate().filter(|(_, k)| **k != NEVER).map(|(i, &k)| (u64::from(k) << 32) | i as u64),
    );
    sorted.sort_unstable();
    order.extend(sorted.iter().map(|&x| x as u32));
    true
}

/// What the first task of a decomposition is, for the estimate.
enum First {
    /// An action that applies now, several tasks, or none: starts at once.
    Now,
    /// An action that does not apply in this state: the decomposition cannot start.
    Blocked,
    /// A compound task: one more level, then its own descent.
    Compound(Compound),
}

impl<P: PathPlanner> Search<'_, P> {
    /// The first task of decomposition `d` (of shape `shape`) under `binding`.
    fn first_of(
        &self,
        shape: &Shape,
        d: &DecompositionDef,
        binding: &[Sym],
        scratch: &mut Bindings,
    ) -> First {
        let t = match shape {
            Shape::Nothing => return First::Now,
            Shape::Task(def, slots) => instantiate(def, slots, binding),
            Shape::Opaque => {
                let mut builder = NetworkBuilder::new();
                (d.subtasks)(binding, &mut builder);
                match lead(&builder.take()) {
                    Lead::Nothing | Lead::Several => return First::Now,
                    Lead::Task(t) => Compound::of(t.clone()),
                }
            }
        };
        let (def, args) = match &t {
            Compound::Inline(key) => (key.def, key.args()),
            Compound::Long(task) => (task.def, &task.args[..]),
        };
        match &def.body {
            TaskBody::Operator(op) => {
                scratch.reset(op.variables);
                (op.bindings)(args, self.state, scratch);
                if scratch.is_empty() { First::Blocked } else { First::Now }
            }
            TaskBody::Method(_) => First::Compound(t),
        }
    }

    /// Appends to `keys` the key of each of `bindings`, of decomposition `d` (of shape
    /// `shape`): 0 if its first action applies now, one more than its first compound
    /// task's descent, or [`NEVER`].
    fn keys_of(
        &self,
        memo: MemoId,
        shape: &Shape,
        d: &DecompositionDef,
        bindings: &Bindings,
        scratch: &mut Bindings,
        keys: &mut Vec<u32>,
    ) {
        for b in 0..bindings.len() {
            keys.push(match self.first_of(shape, d, bindings.get(b), scratch) {
                First::Now => 0,
                First::Blocked => NEVER,
                First::Compound(t) => {
                    // (A node's memo outlives it: a missing one estimates, never cuts.)
                    let d =
                        self.memos.0.get(memo as usize).map_or(0, |m| self.descent(&mut m.borrow_mut(), t));
                    if d == NEVER { NEVER } else { d + 1 }
                }
            });
        }
    }

    /// Loads the bindings of decomposition `decomp` of `task` (method `m`) into
    /// `bindings`, and appends to `order` those that can start, nearest a first action
    /// first; false if it did not (`keyed` false, or all of them in their own order).
    /// Reuses what [`Search::decomposition_order`] computed when `ranked` is still its
    /// latest ordering (the same node, so the same state), else computes them; with
    /// `keyed` false, only the bindings.
    #[allow(clippy::too_many_arguments, reason = "the cursor's fields, borrowed apart")]
    pub(super) fn load_ranked(
        &self,
        memo: MemoId,
        task: &Task,
        m: &MethodDef,
        decomp: usize,
        ranked: u64,
        keyed: bool,
        bindings: &mut Bindings,
        order: &mut Vec<u32>,
    ) -> bool {
        let Some(d) = m.decompositions.get(decomp) else { return false };
        RANKING.with_borrow_mut(|ranking| {
            let Ranking { generation, bindings: ranked_bindings, keys, starts, loose, scratch, sorted } =
                ranking;
            let cached = match (starts.get(decomp), starts.get(decomp + 1), ranked_bindings.get_mut(decomp)) {
                (Some(&from), Some(&to), Some(b)) if ranked != 0 && ranked == *generation => {
                    bindings.reset(b.stride());
                    bindings.extend_from(b);
                    Some(from..to)
                }
                _ => None,
            };
            let keys = match cached {
                Some(range) => &keys[range],
                None => {
                    bindings.reset(d.variables);
                    (d.bindings)(&task.args, self.state, bindings);
                    loose.clear();
                    if keyed {
                        let shapes = shapes(m);
                        if let Some(shape) = shapes.get(decomp) {
                            self.keys_of(memo, shape, d, bindings, scratch, loose);
                        }
                    }
                    &loose[..]
                }
            };
            keyed && nearest_first(keys, sorted, order)
        })
    }

    /// Appends to `order` the order to try the decompositions of `task` (method `m`) in:
    /// by their nearest alternative (stable, so ties keep the author's order), those
    /// that can never start last. Returns the ordering's generation (never 0), for
    /// [`Search::load_ranked`] to reuse the bindings and keys it computed.
    pub(super) fn decomposition_order(
        &self,
        memo: MemoId,
        task: &Task,
        m: &MethodDef,
        order: &mut Vec<u16>,
    ) -> u64 {
        let shapes = shapes(m);
        RANKING.with_borrow_mut(|ranking| {
            let Ranking { generation, bindings, keys, starts, scratch, sorted, .. } = ranking;
            if bindings.len() < m.decompositions.len() {
                bindings.resize_with(m.decompositions.len(), Bindings::default);
            }
            keys.clear();
            starts.clear();
            sorted.clear();
            for (i, (d, shape)) in m.decompositions.iter().zip(shapes.iter()).enumerate() {
                let b = &mut bindings[i];
                b.reset(d.variables);
                (d.bindings)(&task.args, self.state, b);
                let from = keys.len();
                starts.push(from);
                self.keys_of(memo, shape, d, b, scratch, keys);
                let nearest = keys[from..].iter().copied().min().unwrap_or(NEVER);
                sorted.push((u64::from(nearest) << 32) | i as u64);
            }
            starts.push(keys.len());
            sorted.sort_unstable();
            order.extend(sorted.iter().map(|&x| x as u16));
            *generation += 1;
            *generation
        })
    }
}

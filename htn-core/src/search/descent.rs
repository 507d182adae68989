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

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::collections::hash_map::Entry;
use std::hash::{Hash, Hasher};
use std::rc::Rc;

use rustc_hash::FxHashMap;

use super::{DescentOrder, Search};
use crate::group::Groups;
use crate::network::{Network, NetworkBuilder};
use crate::path_planner::PathPlanner;
use crate::symbol::Sym;
use crate::task::{Args, Bindings, DecompositionDef, MethodDef, Task, TaskBody, TaskDef};
use crate::watch::Read;

/// No first action can be reached: the alternative cannot start in this state.
pub(super) const NEVER: u32 = u32::MAX;

/// How many tasks one exploration may visit; those beyond count as able to start at once
/// (an estimate, never a cut), which bounds the cost of a node in a huge task graph.
const EXPLORE: usize = 4096;

/// The descent of each compound task seen in one state, shared by the nodes of that
/// state (a decomposition's child inherits it; a step's child starts afresh).
#[derive(Default)]
pub(super) struct Descents {
    /// By task: its index in `value`.
    known: FxHashMap<Key, u32>,
    /// The same, for tasks of more arguments than a [`Key`] holds (boxed: few memos
    /// have any, and a deep search keeps hundreds of memos).
    long: Option<Box<FxHashMap<(usize, Args), u32>>>,
    /// Each task's descent, in the order seen.
    value: Vec<u32>,
}

/// How many tasks [`Kept`] holds descents of; past that it forgets them all and starts again
/// (a bound on memory, whatever the search's length).
const KEPT: usize = 1 << 16;

/// Explorations kept past their state: each one's reads, end to end in one list, and
/// the descents they settled, by task.
#[derive(Default)]
pub(super) struct Kept {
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
    pub(super) served: u64,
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

/// The tasks a memo first has room for.
const FIRST: usize = 14;

/// The arguments a [`Key`] holds.
const INLINE: usize = 6;

/// A task as the memo knows it: its definition and its arguments, inline (a plain
/// value: hashed and compared without following a pointer).
#[derive(Clone, Copy)]
struct Key {
    def: &'static TaskDef,
    len: usize,
    /// The arguments, then [`Sym::NONE`].
    args: [Sym; INLINE],
}

impl Key {
    fn new(def: &'static TaskDef, args: &[Sym]) -> Option<Self> {
        let mut key = Key { def, len: args.len(), args: [Sym::NONE; INLINE] };
        key.args.get_mut(..args.len())?.copy_from_slice(args);
        Some(key)
    }

    fn args(&self) -> &[Sym] {
        &self.args[..self.len.min(INLINE)]
    }
}

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.def, other.def) && self.len == other.len && self.args == other.args
    }
}

impl Eq for Key {}

impl Hash for Key {
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_usize(std::ptr::from_ref(self.def) as usize ^ (self.len << 56));
        for pair in self.args.chunks_exact(2) {
            state.write_u64(u64::from(pair[0].0) | (u64::from(pair[1].0) << 32));
        }
    }
}

/// A compound task met as a first task.
enum Compound {
    /// One of at most [`INLINE`] arguments (nearly all).
    Inline(Key),
    /// One of more.
    Long(Task),
}

impl Compound {
    fn of(task: Task) -> Self {
        match Key::new(task.def, &task.args) {
            Some(key) => Compound::Inline(key),
            None => Compound::Long(task),
        }
    }

    fn task(&self) -> Task {
        match self {
            Compound::Inline(key) => Task::new(key.def, key.args()),
            Compound::Long(task) => task.clone(),
        }
    }
}

/// Where a task stands in the memo.
enum Seen {
    /// At this index of `value` (settled if below the exploration's start).
    At(usize),
    /// Just added, at this index.
    New(usize),
    /// Not there, and not added (no room).
    Absent,
}

impl Descents {
    /// Where `task` stands; added (with descent [`NEVER`]) if new and `room`.
    fn see(&mut self, task: &Compound, room: bool) -> Seen {
        let next = self.value.len();
        if next == 0 {
            // Room at once for a few explorations, rather than growing through the
            // smallest tables.
            self.known.reserve(FIRST);
            self.value.reserve(FIRST);
        }
        let found = match task {
            Compound::Inline(key) => match self.known.entry(*key) {
                Entry::Occupied(e) => Some(*e.get()),
                Entry::Vacant(e) => {
                    if room {
                        e.insert(next as u32);
                    }
                    None
                }
            },
            Compound::Long(task) => {
                let long = self.long.get_or_insert_with(Box::default);
                match long.entry((std::ptr::from_ref(task.def) as usize, Args::from_slice(&task.args))) {
                    Entry::Occupied(e) => Some(*e.get()),
                    Entry::Vacant(e) => {
                        if room {
                            e.insert(next as u32);
                        }
                        None
                    }
                }
            }
        };
        match found {
            Some(i) => Seen::At(i as usize),
            None if room => {
                self.value.push(NEVER);
                Seen::New(next)
            }
            None => Seen::Absent,
        }
    }
}

/// A node's memo, by its index in [`Memos`]: shared along a chain of decompositions.
pub(super) type MemoId = u32;

/// The memos of the nodes on the search's stack, in the order made.
///
/// A node's memo is made when it first loads a compound task, by the node on top of the
/// stack, and shared by the decompositions above it; so the memos of the nodes above a
/// node come after its own, and popping the node that made one forgets it with those
/// after it ([`Memos::release`]). An empty memo allocates nothing.
#[derive(Default)]
pub(super) struct Memos(Vec<RefCell<Descents>>);

impl Memos {
    /// A new, empty memo.
    pub(super) fn open(&mut self) -> MemoId {
        self.0.push(RefCell::default());
        (self.0.len() - 1) as u32
    }

    /// Forgets memo `memo` and those made after it.
    pub(super) fn release(&mut self, memo: MemoId) {
        self.0.truncate(memo as usize);
    }
}

/// What goes first in a network.
enum Lead<'a> {
    /// Nothing (an empty network).
    Nothing,
    /// This task, alone.
    Task(&'a Task),
    /// Several unordered tasks may: nothing is estimated.
    Several,
}

fn lead(network: &Network) -> Lead<'_> {
    match network {
        Network::Task(t) => Lead::Task(t),
        Network::Ordered(children) => {
            children.iter().map(lead).find(|l| !matches!(l, Lead::Nothing)).unwrap_or(Lead::Nothing)
        }
        Network::Unordered(children) => {
            let mut leads = children.iter().map(lead).filter(|l| !matches!(l, Lead::Nothing));
            match (leads.next(), leads.next()) {
                (Some(only), None) => only,
                (None, _) => Lead::Nothing,
                (Some(_), Some(_)) => Lead::Several,
            }
        }
    }
}

/// The first task of a decomposition as a function of its binding, learned once per
/// decomposition from its subtask function, so that ordering the alternatives does not
/// build (and drop) each one's whole network.
enum Shape {
    /// No single first task (an empty network, or several unordered tasks).
    Nothing,
    /// This task; each argument is a binding slot or a fixed symbol.
    Task(&'static TaskDef, Vec<Slot>),
    /// Not a plain function of the binding: the network is built each time.
    Opaque,
}

/// Where an argument of a learned first task comes from.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Slot {
    /// The binding's value at this index.
    Binding(usize),
    /// This symbol, whatever the binding.
    Fixed(Sym),
}

thread_local! {
    /// The learned shapes of each method's decompositions, by the address of the
    /// (static) method.
    static LEADS: RefCell<Leads> = RefCell::new(Leads::default());
    /// The last ordering of decompositions, and the buffers of descent ordering.
    static RANKING: RefCell<Ranking> = RefCell::new(Ranking::default());
    /// The buffers of [`Search::descent`]'s exploration, kept between calls.
    static EXPLORING: RefCell<Explore> = RefCell::new(Explore::default());
}

/// The shapes of the decompositions of `m`, learned on first sight.
fn shapes(m: &MethodDef) -> Rc<[Shape]> {
    let key = std::ptr::from_ref(m) as usize;
    LEADS.with_borrow_mut(|leads| {
        if let Some((last, shapes)) = &leads.last
            && *last == key
        {
            return shapes.clone();
        }
        let shapes =
            leads.by_method.entry(key).or_insert_with(|| m.decompositions.iter().map(learn).collect());
        leads.last = Some((key, shapes.clone()));
        shapes.clone()
    })
}

/// The learned shapes, by the address of their (static) method; the last asked for
/// first (a method is often asked for again at once).
#[derive(Default)]
struct Leads {
    last: Option<(usize, Rc<[Shape]>)>,
    by_method: FxHashMap<usize, Rc<[Shape]>>,
}

/// What one exploration of [`Search::descent`] works in.
#[derive(Default)]
struct Explore {
    scratch: Bindings,
    bindings: Bindings,
    /// The tasks of this exploration, in the order seen (from the memo's `start`).
    tasks: Vec<Task>,
    /// (task, parent), indices from the exploration's first task: the task is the first
    /// subtask of one of the parent's alternatives.
    edges: Vec<(usize, usize)>,
    /// The parents of each task (`edges` grouped by task).
    parents: Groups<usize>,
    heap: BinaryHeap<Reverse<(u32, usize)>>,
}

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

/// Two sets of stand-in symbols, far above any real object's index (never `Sym::NONE`).
const PROBES: [u32; 2] = [u32::MAX - (1 << 20), u32::MAX - (2 << 20)];

/// The shape of `d`'s first task. The subtask functions `method!` generates replay the
/// binding and copy its values into the subtasks' arguments, so calling one on stand-in
/// symbols shows which slot each argument comes from; it is called on two sets of
/// stand-ins, and a shape they disagree on (a hand-written function that looks at the
/// values) is left [`Shape::Opaque`].
fn learn(d: &DecompositionDef) -> Shape {
    let shape = |base: u32| -> Option<Shape> {
        // Far fewer variables than stand-ins (1 << 20 apart); beyond that, opaque.
        let count = u32::try_from(d.variables).ok().filter(|&n| n < 1 << 20)?;
        let row: Vec<Sym> = (0..count).map(|i| Sym(base + i)).collect();
        let mut builder = NetworkBuilder::new();
        (d.subtasks)(&row, &mut builder);
        Some(match lead(&builder.take()) {
            Lead::Nothing | Lead::Several => Shape::Nothing,
            Lead::Task(t) => {
                let slots = t
                    .args
                    .iter()
                    .map(|s| match s.0.checked_sub(base) {
                        Some(i) if (i as usize) < d.variables => Slot::Binding(i as usize),
                        _ => Slot::Fixed(*s),
                    })
                    .collect();
                Shape::Task(t.def, slots)
            }
        })
    };
    match (shape(PROBES[0]), shape(PROBES[1])) {
        (Some(Shape::Nothing), Some(Shape::Nothing)) => Shape::Nothing,
        (Some(Shape::Task(a, x)), Some(Shape::Task(b, y))) if std::ptr::eq(a, b) && x == y => {
            Shape::Task(a, x)
        }
        _ => Shape::Opaque,
    }
}

/// The first task of shape `def(slots)` under `binding`.
#[inline]
fn instantiate(def: &'static TaskDef, slots: &[Slot], binding: &[Sym]) -> Compound {
    let arg = |s: &Slot| match *s {
        Slot::Binding(i) => binding.get(i).copied().unwrap_or(Sym::NONE),
        Slot::Fixed(sym) => sym,
    };
    if slots.len() <= INLINE {
        let mut key = Key { def, len: slots.len(), args: [Sym::NONE; INLINE] };
        for (a, s) in key.args.iter_mut().zip(slots) {
            *a = arg(s);
        }
        return Compound::Inline(key);
    }
    Compound::Long(Task { def, args: slots.iter().map(arg).collect() })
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

    /// The descent of compound `task` in the current state: the fewest compound tasks
    /// decomposed one inside the other, from it, before an action applies ([`NEVER`] if
    /// none can). Explores the graph of first compound subtasks from `task` (up to
    /// [`EXPLORE`] tasks), then settles every task it saw, nearest to an action first.
    fn descent(&self, memo: &mut Descents, task: Compound) -> u32 {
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

    /// Counts an exploration that no kept one could serve. Keeping starts at the
    /// [`WARM_UP`]th (a search that explores less would only pay for it), and stops after
    /// [`GIVE_UP`] in a row: in this search, states do not repeat what explorations read,
    /// and keeping costs more than it saves.
    fn count_exploration(&self) {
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
    fn reuse(&self, memo: &mut Descents, key: &Key, start: usize) -> bool {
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
    fn keep(&self, memo: &Descents, start: usize, ex: &Explore, keep: bool) {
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

    /// Explores from `ex.tasks[0]` (memo index `start`), then settles `value[start..]`.
    /// Returns whether it took a descent the memo had settled before.
    fn explore(&self, memo: &mut Descents, start: usize, ex: &mut Explore) -> bool {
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

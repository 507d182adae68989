//! Descent ordering ([`SearchConfig::descent_order`](super::SearchConfig::descent_order)):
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

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::rc::Rc;

use rustc_hash::FxHashMap;

use super::Search;
use crate::network::{Network, NetworkBuilder};
use crate::path_planner::PathPlanner;
use crate::symbol::Sym;
use crate::task::{Args, Bindings, MethodDef, Task, TaskBody, TaskDef};

/// No first action can be reached: the alternative cannot start in this state.
pub(super) const NEVER: u32 = u32::MAX;

/// How many tasks one exploration may visit; those beyond count as able to start at once
/// (an estimate, never a cut), which bounds the cost of a node in a huge task graph.
const EXPLORE: usize = 4096;

/// The descent of each compound task seen in one state, shared by the nodes of that
/// state (a decomposition's child inherits it; a step's child starts afresh).
#[derive(Default)]
pub(super) struct Descents {
    known: FxHashMap<(usize, Args), u32>,
}

/// The memo of a node: shared along a chain of decompositions.
pub(super) type SharedDescents = Rc<RefCell<Descents>>;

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
    /// The learned shapes, by the address of their (static) decomposition.
    static LEADS: RefCell<FxHashMap<usize, Shape>> = RefCell::new(FxHashMap::default());
    /// The bindings [`Search::decomposition_order`] works in, kept between calls.
    static ORDERING: RefCell<(Bindings, Bindings)> = RefCell::new(Default::default());
    /// The buffers of [`Search::descent`]'s exploration, kept between calls.
    static EXPLORING: RefCell<Explore> = RefCell::new(Explore::default());
}

/// What one exploration of [`Search::descent`] works in.
#[derive(Default)]
struct Explore {
    scratch: Bindings,
    bindings: Bindings,
    /// The tasks seen, by key: their index in `tasks`.
    index: FxHashMap<(usize, Args), usize>,
    tasks: Vec<Task>,
    /// Per task seen: its estimate so far.
    value: Vec<u32>,
    /// (task, parent): the task is the first subtask of one of the parent's alternatives.
    edges: Vec<(usize, usize)>,
    heap: BinaryHeap<Reverse<(u32, usize)>>,
}

/// Two sets of stand-in symbols, far above any real object's index (never `Sym::NONE`).
const PROBES: [u32; 2] = [u32::MAX - (1 << 20), u32::MAX - (2 << 20)];

/// The shape of `d`'s first task. The subtask functions `method!` generates replay the
/// binding and copy its values into the subtasks' arguments, so calling one on stand-in
/// symbols shows which slot each argument comes from; it is called on two sets of
/// stand-ins, and a shape they disagree on (a hand-written function that looks at the
/// values) is left [`Shape::Opaque`].
fn learn(d: &crate::task::DecompositionDef) -> Shape {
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

/// The arguments of a learned first task under `binding`.
fn instantiate(slots: &[Slot], binding: &[Sym]) -> Args {
    let arg = |s: &Slot| match *s {
        Slot::Binding(i) => binding.get(i).copied().unwrap_or(Sym::NONE),
        Slot::Fixed(sym) => sym,
    };
    // Filled in place when the arguments fit inline, as nearly all do.
    let mut inline = [Sym::NONE; 6];
    if slots.len() <= inline.len() {
        for (a, s) in inline.iter_mut().zip(slots) {
            *a = arg(s);
        }
        return Args::from_buf_and_len(inline, slots.len());
    }
    slots.iter().map(arg).collect()
}

fn key(task: &Task) -> (usize, Args) {
    (std::ptr::from_ref(task.def) as usize, Args::from_slice(&task.args))
}

/// What the first task of a decomposition is, for the estimate.
enum First {
    /// An action that applies now, several tasks, or none: starts at once.
    Now,
    /// An action that does not apply in this state: the decomposition cannot start.
    Blocked,
    /// A compound task: one more level, then its own descent.
    Compound(Task),
}

impl<P: PathPlanner> Search<'_, P> {
    /// The first task of the decomposition `decomp` of `task` under `binding`.
    fn first_of(&self, task: &Task, decomp: usize, binding: &[Sym], scratch: &mut Bindings) -> First {
        let TaskBody::Method(m) = &task.def.body else { return First::Now };
        let Some(d) = m.decompositions.get(decomp) else { return First::Blocked };
        let known = LEADS.with_borrow_mut(|leads| {
            let key = std::ptr::from_ref(d) as usize;
            match leads.get(&key) {
                Some(Shape::Task(def, slots)) => Some(Some(Task { def, args: instantiate(slots, binding) })),
                Some(Shape::Nothing) => Some(None),
                Some(Shape::Opaque) => None,
                None => {
                    let shape = learn(d);
                    let out = match &shape {
                        Shape::Task(def, slots) => {
                            Some(Some(Task { def, args: instantiate(slots, binding) }))
                        }
                        Shape::Nothing => Some(None),
                        Shape::Opaque => None,
                    };
                    leads.insert(key, shape);
                    out
                }
            }
        });
        let first = match known {
            Some(first) => first,
            None => {
                let mut builder = NetworkBuilder::new();
                (d.subtasks)(binding, &mut builder);
                match lead(&builder.take()) {
                    Lead::Nothing | Lead::Several => None,
                    Lead::Task(t) => Some(t.clone()),
                }
            }
        };
        let Some(t) = first else { return First::Now };
        match &t.def.body {
            TaskBody::Operator(op) => {
                scratch.reset(op.variables);
                (op.bindings)(&t.args, &self.state, scratch);
                if scratch.is_empty() { First::Blocked } else { First::Now }
            }
            TaskBody::Method(_) => First::Compound(t),
        }
    }

    /// The key of one alternative of `task` (decomposition `decomp`, `binding`): 0 if
    /// its first action applies now, one more than its first compound task's descent,
    /// or [`NEVER`].
    pub(super) fn descent_key(
        &self,
        memo: &SharedDescents,
        task: &Task,
        decomp: usize,
        binding: &[Sym],
        scratch: &mut Bindings,
    ) -> u32 {
        match self.first_of(task, decomp, binding, scratch) {
            First::Now => 0,
            First::Blocked => NEVER,
            First::Compound(t) => {
                let d = self.descent(memo, &t);
                if d == NEVER { NEVER } else { d + 1 }
            }
        }
    }

    /// The order to try the decompositions of `task` (method `m`) in: by their nearest
    /// alternative (stable, so ties keep the author's order), those that can never start
    /// last.
    pub(super) fn decomposition_order(&self, memo: &SharedDescents, task: &Task, m: &MethodDef) -> Vec<u16> {
        let (mut bindings, mut scratch) = ORDERING.take();
        let mut keyed: Vec<(u32, u16)> = m
            .decompositions
            .iter()
            .enumerate()
            .map(|(i, d)| {
                bindings.reset(d.variables);
                (d.bindings)(&task.args, &self.state, &mut bindings);
                let nearest = (0..bindings.len())
                    .map(|b| self.descent_key(memo, task, i, bindings.get(b), &mut scratch))
                    .min()
                    .unwrap_or(NEVER);
                (nearest, i as u16)
            })
            .collect();
        ORDERING.set((bindings, scratch));
        keyed.sort_by_key(|&(k, _)| k);
        keyed.into_iter().map(|(_, i)| i).collect()
    }

    /// The descent of compound `task` in the current state: the fewest compound tasks
    /// decomposed one inside the other, from it, before an action applies ([`NEVER`] if
    /// none can). Explores the graph of first compound subtasks from `task` (up to
    /// [`EXPLORE`] tasks), then settles every task it saw, nearest to an action first.
    pub(super) fn descent(&self, memo: &SharedDescents, task: &Task) -> u32 {
        if let Some(&d) = memo.borrow().known.get(&key(task)) {
            return d;
        }
        // The buffers of the last exploration, reused (a nested one would start afresh).
        let mut ex = EXPLORING.take();
        let Explore { scratch, bindings, index, tasks, value, edges, heap } = &mut ex;
        tasks.push(task.clone());
        value.push(NEVER);
        index.insert(key(task), 0);
        let mut next = 0;
        while next < tasks.len() {
            let x = Task { def: tasks[next].def, args: Args::from_slice(&tasks[next].args) };
            next += 1;
            let TaskBody::Method(m) = &x.def.body else { continue };
            let i = next - 1;
            for (decomp, d) in m.decompositions.iter().enumerate() {
                bindings.reset(d.variables);
                (d.bindings)(&x.args, &self.state, bindings);
                for b in 0..bindings.len() {
                    match self.first_of(&x, decomp, bindings.get(b), scratch) {
                        First::Now => value[i] = 0,
                        First::Blocked => {}
                        First::Compound(y) => {
                            let k = key(&y);
                            if let Some(&known) = memo.borrow().known.get(&k) {
                                value[i] = value[i].min(known.saturating_add(1));
                            } else if let Some(&j) = index.get(&k) {
                                edges.push((j, i));
                            } else if tasks.len() < EXPLORE {
                                edges.push((tasks.len(), i));
                                index.insert(k, tasks.len());
                                tasks.push(y);
                                value.push(NEVER);
                            } else {
                                // Unexplored: counted as starting at once.
                                value[i] = value[i].min(1);
                            }
                        }
                    }
                }
            }
        }
        // Unit steps from each task to the tasks it is the first subtask of (the edges
        // by task, so that each task's are a range).
        edges.sort_unstable();
        heap.extend(value.iter().enumerate().filter(|(_, v)| **v != NEVER).map(|(i, &v)| Reverse((v, i))));
        while let Some(Reverse((v, i))) = heap.pop() {
            if v > value[i] {
                continue;
            }
            let from = edges.partition_point(|e| e.0 < i);
            for &(_, p) in edges[from..].iter().take_while(|e| e.0 == i) {
                if v + 1 < value[p] {
                    value[p] = v + 1;
                    heap.push(Reverse((v + 1, p)));
                }
            }
        }
        let first = value[0];
        let mut memo = memo.borrow_mut();
        for (t, v) in tasks.drain(..).zip(value.iter()) {
            memo.known.insert((std::ptr::from_ref(t.def) as usize, t.args), *v);
        }
        drop(memo);
        value.clear();
        edges.clear();
        index.clear();
        EXPLORING.set(ex);
        first
    }
}

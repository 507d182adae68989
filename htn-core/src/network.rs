//! Task networks: ordered and unordered task lists, nested.
//!
//! [`Network`] is the tree users and generated code build. The search keeps the tasks
//! still to do as an agenda (crate-private `Agenda`): a persistent list shared between search nodes, so that a
//! node costs the tasks it changed, not a copy of the whole network. The lists' cells
//! are kept in one store per search (crate-private `Cells`), in the order made, and
//! forgotten by the nodes popped.

use smallvec::SmallVec;

use crate::state::{hash_syms, mix};
use crate::symbol::Sym;
use crate::task::{Task, TaskDef};

/// A task network: a task, or ordered / unordered lists of networks.
#[derive(Clone, Debug, PartialEq)]
pub enum Network {
    /// One task.
    Task(Task),
    /// Each child before the next.
    Ordered(Vec<Network>),
    /// The children in any order (any child with no predecessor may go next; their tasks
    /// may interleave).
    Unordered(Vec<Network>),
}

impl Network {
    /// The empty network.
    pub const fn empty() -> Self {
        Network::Ordered(Vec::new())
    }

    /// Every task of the network, depth first.
    pub fn tasks(&self) -> Vec<&Task> {
        let mut out = Vec::new();
        self.collect(&mut out);
        out
    }

    fn collect<'a>(&'a self, out: &mut Vec<&'a Task>) {
        match self {
            Network::Task(t) => out.push(t),
            Network::Ordered(c) | Network::Unordered(c) => c.iter().for_each(|n| n.collect(out)),
        }
    }
}

/// Builds a [`Network`]; the generated code of methods writes subtasks with it.
///
/// The builder records the subtasks flat (tasks and the bounds of nested lists), inline
/// up to a few: the search turns them into agenda cells directly (see
/// `NetworkBuilder::take_onto`), with no intermediate [`Network`] to allocate and copy.
#[derive(Debug, Default)]
pub struct NetworkBuilder {
    ops: SmallVec<[Op; 8]>,
    /// Whether `ops` holds a nested list (if not, it is a plain sequence of tasks).
    nested: bool,
}

/// One entry of a [`NetworkBuilder`]'s flat record.
#[derive(Debug)]
enum Op {
    Task(Task),
    /// A nested list starts: unordered?
    Open(bool),
    /// The nested list ends: unordered? (the agenda is built from the end, where the
    /// kind of a list is read first).
    Close(bool),
}

/// A list being turned into agenda cells, from its end (see [`NetworkBuilder::take_onto`]).
enum Level {
    /// The cells built so far, onto the list's tail.
    Ordered(Agenda),
    /// The children built so far (last first), and what follows the group.
    Unordered(Agenda, Vec<Agenda>),
}

impl NetworkBuilder {
    /// A builder whose top level is ordered.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends the task `def(args)` to the current list.
    pub fn task(&mut self, def: &'static TaskDef, args: &[Sym]) -> &mut Self {
        self.push_task(Task::new(def, args))
    }

    /// Appends `task` to the current list.
    pub(crate) fn push_task(&mut self, task: Task) -> &mut Self {
        self.ops.push(Op::Task(task));
        self
    }

    /// Appends a network to the current list.
    pub fn network(&mut self, network: Network) -> &mut Self {
        let (unordered, children) = match network {
            Network::Task(t) => return self.push_task(t),
            Network::Ordered(children) => (false, children),
            Network::Unordered(children) => (true, children),
        };
        self.nested(unordered, |b| children.into_iter().for_each(|c| _ = b.network(c)))
    }

    /// Appends an ordered list built by `f`.
    pub fn ordered(&mut self, f: impl FnOnce(&mut Self)) -> &mut Self {
        self.nested(false, f)
    }

    /// Appends an unordered list built by `f`.
    pub fn unordered(&mut self, f: impl FnOnce(&mut Self)) -> &mut Self {
        self.nested(true, f)
    }

    fn nested(&mut self, unordered: bool, f: impl FnOnce(&mut Self)) -> &mut Self {
        self.nested = true;
        self.ops.push(Op::Open(unordered));
        f(self);
        self.ops.push(Op::Close(unordered));
        self
    }

    /// The network built so far, leaving the builder empty.
    pub fn take(&mut self) -> Network {
        self.nested = false;
        let mut ops = std::mem::take(&mut self.ops).into_iter();
        let mut children = Vec::new();
        Self::children(&mut ops, &mut children);
        if children.len() == 1 {
            children.pop().unwrap_or_else(Network::empty)
        } else {
            Network::Ordered(children)
        }
    }

    /// Reads the networks of one list into `out`, up to the list's end.
    fn children(ops: &mut impl Iterator<Item = Op>, out: &mut Vec<Network>) {
        while let Some(op) = ops.next() {
            match op {
                Op::Task(t) => out.push(Network::Task(t)),
                Op::Open(unordered) => {
                    let mut children = Vec::new();
                    Self::children(ops, &mut children);
                    out.push(if unordered {
                        Network::Unordered(children)
                    } else {
                        Network::Ordered(children)
                    });
                }
                Op::Close(_) => return,
            }
        }
    }

    /// The agenda of the network built so far followed by `tail`, leaving the builder
    /// empty: the same agenda as [`Agenda::from_network`] of [`NetworkBuilder::take`],
    /// its tasks moved into the cells rather than copied.
    pub(crate) fn take_onto(&mut self, cells: &mut Cells, tail: Agenda) -> Agenda {
        self.take_onto_from(cells, tail, ROOT_ORIGIN)
    }

    /// [`NetworkBuilder::take_onto`], its tasks introduced by the search node at depth
    /// `origin` (see `Cell::origin`).
    pub(crate) fn take_onto_from(&mut self, cells: &mut Cells, tail: Agenda, origin: u32) -> Agenda {
        if !std::mem::take(&mut self.nested) {
            // Tasks only (the usual subtasks): each goes before the ones after it.
            let mut acc = tail;
            while let Some(op) = self.ops.pop() {
                if let Op::Task(t) = op {
                    acc = cells.cons(Item::Task(t), acc, origin);
                }
            }
            return acc;
        }
        let mut stack: SmallVec<[Level; 4]> = SmallVec::new();
        stack.push(Level::Ordered(tail));
        while let Some(op) = self.ops.pop() {
            match op {
                Op::Task(t) => match stack.last_mut() {
                    Some(Level::Ordered(acc)) => *acc = cells.cons(Item::Task(t), *acc, origin),
                    Some(Level::Unordered(_, kids)) => {
                        kids.push(cells.cons(Item::Task(t), Agenda::EMPTY, origin))
                    }
                    None => {}
                },
                Op::Close(unordered) => {
                    // The group goes before what its parent has so far when the parent is
                    // ordered; an unordered parent's children each end the group.
                    let tail = match stack.last_mut() {
                        Some(Level::Ordered(acc)) => std::mem::take(acc),
                        _ => Agenda::EMPTY,
                    };
                    stack.push(if unordered {
                        Level::Unordered(tail, Vec::new())
                    } else {
                        Level::Ordered(tail)
                    });
                }
                Op::Open(_) => {
                    // An unbalanced record (not written by `nested`) keeps what it has.
                    if stack.len() < 2 {
                        continue;
                    }
                    let built = match stack.pop() {
                        Some(Level::Ordered(acc)) => acc,
                        Some(Level::Unordered(tail, kids)) => cells.group(kids.into_iter().rev(), tail),
                        None => Agenda::EMPTY,
                    };
                    match stack.last_mut() {
                        Some(Level::Ordered(acc)) => *acc = built,
                        Some(Level::Unordered(_, kids)) if !built.is_empty() => kids.push(built),
                        _ => {}
                    }
                }
            }
        }
        // Balanced (as `nested` writes them), the record leaves the top level alone.
        match stack.into_iter().next() {
            Some(Level::Ordered(acc)) => acc,
            _ => Agenda::EMPTY,
        }
    }
}

/// Where a task sits in an [`Agenda`]: the child taken at each unordered group.
#[derive(Debug, Default, PartialEq, Eq)]
pub(crate) struct Route(SmallVec<[u16; 4]>);

impl Clone for Route {
    // By hand: `SmallVec`'s clone extends from an iterator; the search clones a route
    // with each candidate it takes.
    #[inline]
    fn clone(&self) -> Self {
        Route(SmallVec::from_slice(&self.0))
    }
}

impl std::ops::Deref for Route {
    type Target = [u16];

    fn deref(&self) -> &[u16] {
        &self.0
    }
}

/// The tasks still to do, as a persistent list: the index of its first cell in the
/// search's [`Cells`] (0: the empty list), copied freely.
///
/// Invariant: no unordered group is empty and no group has an empty child, so the head of
/// a non-empty agenda always leads to a task.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Agenda(u32);

/// The cells of the agendas of one search, in the order they were made.
///
/// An agenda is built onto the cells of the agenda it continues and never changes, so the
/// agendas of the search's stack are built one onto the other, each node's cells after
/// those of the nodes below it: popping a node forgets the cells made since it was reached
/// ([`Cells::release`]), and no cell is allocated or freed alone. (Indices are `u32`: four
/// billion cells would take some 240 GB.)
#[derive(Default)]
pub(crate) struct Cells {
    cells: Vec<Cell>,
    /// The children of the unordered groups, each group's a run (made just before its
    /// cell, so in the cells' order too).
    kids: Vec<Agenda>,
}

struct Cell {
    head: Item,
    tail: Agenda,
    /// For a task: the depth of the search node whose decomposition put it here, or
    /// [`ROOT_ORIGIN`] for the problem's own tasks (the loop check and the decomposition
    /// tree follow it up). Not part of the fingerprint.
    origin: u32,
    /// [`Agenda::fingerprint`] of the list from this cell on, computed when it is made.
    hash: u64,
}

/// The [`Cell::origin`] of the problem's own tasks (and of groups, which have none).
pub(crate) const ROOT_ORIGIN: u32 = u32::MAX;

enum Item {
    Task(Task),
    /// An unordered group: its children are `kids[start..start + len]`.
    Unordered {
        start: u32,
        len: u32,
    },
}

/// How many cells a [`Cells`] holds: what [`Cells::release`] goes back to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Mark(u32);

impl Cells {
    /// Cells with room for `cells` cells: growing them by doubling would copy them each
    /// time (a large reservation is mapped lazily: pages never reached cost nothing).
    pub(crate) fn with_capacity(cells: usize) -> Self {
        Cells { cells: Vec::with_capacity(cells), kids: Vec::new() }
    }

    /// Where the cells made from now on start.
    pub(crate) fn mark(&self) -> Mark {
        Mark(self.cells.len() as u32)
    }

    /// Forgets every cell made since `mark` (and their groups' children): no agenda kept
    /// may lead to them.
    pub(crate) fn release(&mut self, mark: Mark) {
        let from = mark.0 as usize;
        let kids = self.cells.get(from..).unwrap_or_default().iter().find_map(|c| match c.head {
            Item::Unordered { start, .. } => Some(start as usize),
            Item::Task(_) => None,
        });
        self.cells.truncate(from);
        if let Some(start) = kids {
            self.kids.truncate(start);
        }
    }

    fn cell(&self, agenda: Agenda) -> Option<&Cell> {
        self.cells.get(agenda.0.checked_sub(1)? as usize)
    }

    /// The children of the group at `start`, `len` of them.
    fn kids(&self, start: u32, len: u32) -> &[Agenda] {
        self.kids.get(start as usize..(start + len) as usize).unwrap_or_default()
    }

    fn cons(&mut self, head: Item, tail: Agenda, origin: u32) -> Agenda {
        let head_hash = match &head {
            Item::Task(t) => {
                let def = std::ptr::from_ref::<TaskDef>(t.def) as usize as u64;
                hash_syms(mix(def), &t.args)
            }
            Item::Unordered { start, len } => {
                self.kids(*start, *len).iter().fold(0x5bd1_e995, |h, k| mix(h ^ k.fingerprint(self)))
            }
        };
        let hash = mix(head_hash ^ tail.fingerprint(self).rotate_left(17));
        self.cells.push(Cell { head, tail, origin, hash });
        Agenda(self.cells.len() as u32)
    }

    /// The unordered group of `kids` (none empty) followed by `tail`: no group for one
    /// child (its cells go before `tail`), nothing for none.
    fn group(&mut self, kids: impl IntoIterator<Item = Agenda>, tail: Agenda) -> Agenda {
        let kids: SmallVec<[Agenda; 8]> = kids.into_iter().collect();
        match kids[..] {
            [] => tail,
            [only] => only.concat(self, tail),
            _ => {
                let start = self.kids.len() as u32;
                self.kids.extend_from_slice(&kids);
                self.cons(Item::Unordered { start, len: kids.len() as u32 }, tail, ROOT_ORIGIN)
            }
        }
    }
}

impl Agenda {
    /// The empty agenda.
    pub(crate) const EMPTY: Agenda = Agenda(0);

    pub(crate) fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// A hash of the tasks and their order (the same tasks in the same shape hash the
    /// same, however the agenda was reached), in constant time: each cell keeps it.
    pub(crate) fn fingerprint(self, cells: &Cells) -> u64 {
        cells.cell(self).map_or(0, |cell| cell.hash)
    }

    /// The agenda for `network` (the problem's own tasks: [`ROOT_ORIGIN`]) followed by
    /// `tail`.
    pub(crate) fn from_network(cells: &mut Cells, network: &Network, tail: Agenda) -> Agenda {
        match network {
            Network::Task(t) => cells.cons(Item::Task(t.clone()), tail, ROOT_ORIGIN),
            Network::Ordered(children) => {
                children.iter().rev().fold(tail, |acc, child| Agenda::from_network(cells, child, acc))
            }
            Network::Unordered(children) => {
                let kids: Vec<Agenda> = children
                    .iter()
                    .map(|c| Agenda::from_network(cells, c, Agenda::EMPTY))
                    .filter(|a| !a.is_empty())
                    .collect();
                cells.group(kids, tail)
            }
        }
    }

    /// The task at `route` (a route [`Agenda::candidates`] gives) and its origin (see
    /// `Cell::origin`), found by following the route, nothing copied.
    pub(crate) fn task_at<'a>(self, cells: &'a Cells, route: &[u16]) -> Option<(&'a Task, u32)> {
        let mut cur = self;
        for &i in route {
            match cells.cell(cur)?.head {
                Item::Unordered { start, len } => cur = *cells.kids(start, len).get(usize::from(i))?,
                Item::Task(_) => return None,
            }
        }
        let cell = cells.cell(cur)?;
        match &cell.head {
            Item::Task(t) => Some((t, cell.origin)),
            Item::Unordered { .. } => None,
        }
    }

    /// `self` followed by `tail` (copies the cells of `self`).
    fn concat(self, cells: &mut Cells, tail: Agenda) -> Agenda {
        if tail.is_empty() {
            return self;
        }
        if self.is_empty() {
            return tail;
        }
        let mut items = Vec::new();
        let mut cur = self;
        while let Some(cell) = cells.cell(cur) {
            let item = match &cell.head {
                Item::Task(t) => Item::Task(t.clone()),
                &Item::Unordered { start, len } => Item::Unordered { start, len },
            };
            items.push((item, cell.origin));
            cur = cell.tail;
        }
        items.into_iter().rev().fold(tail, |acc, (item, origin)| cells.cons(item, acc, origin))
    }

    /// The routes of the tasks that may go next (those with no predecessor), appended
    /// to `out` (the task at each is [`Agenda::task_at`] it).
    pub(crate) fn candidates(self, cells: &Cells, out: &mut Vec<Route>) {
        let mut route = Route::default();
        self.collect_candidates(cells, &mut route, out);
    }

    /// The route of the first task that may go next (the first that
    /// [`Agenda::candidates`] gives).
    pub(crate) fn first_candidate(self, cells: &Cells) -> Option<Route> {
        let mut route = Route::default();
        let mut cur = self;
        loop {
            match cells.cell(cur)?.head {
                Item::Task(_) => return Some(route),
                Item::Unordered { start, len } => {
                    // No child is empty (the invariant); the search would skip one.
                    let children = cells.kids(start, len);
                    let (i, child) = children.iter().enumerate().find(|(_, c)| !c.is_empty())?;
                    route.0.push(i as u16);
                    cur = *child;
                }
            }
        }
    }

    fn collect_candidates(self, cells: &Cells, route: &mut Route, out: &mut Vec<Route>) {
        let Some(cell) = cells.cell(self) else { return };
        match cell.head {
            Item::Task(_) => out.push(route.clone()),
            Item::Unordered { start, len } => {
                for (i, child) in cells.kids(start, len).iter().enumerate() {
                    route.0.push(i as u16);
                    child.collect_candidates(cells, route, out);
                    route.0.pop();
                }
            }
        }
    }

    /// The agenda with the task at `route` replaced by `replacement` (which then comes
    /// before everything the task came before).
    #[cfg(test)]
    pub(crate) fn replace(self, cells: &mut Cells, route: &[u16], replacement: Agenda) -> Agenda {
        self.replace_with(cells, route, replacement, false)
    }

    /// [`Agenda::replace`]; with `sequential`, the task's unordered group (at every level
    /// of the route) is no longer parallel for what is left of the task's child: that
    /// remainder comes first, before the group's other children, so a child once started
    /// is finished before a sibling starts (the group is linearised one child at a time).
    pub(crate) fn replace_with(
        self,
        cells: &mut Cells,
        route: &[u16],
        replacement: Agenda,
        sequential: bool,
    ) -> Agenda {
        self.replace_by(cells, route, sequential, |cells, tail| replacement.concat(cells, tail))
    }

    /// [`Agenda::replace_with`], the replacement built onto what follows the task by
    /// `build` (called at most once), so that its cells need no copy: `build(cells, tail)`
    /// must be the replacement followed by `tail`.
    pub(crate) fn replace_by(
        self,
        cells: &mut Cells,
        route: &[u16],
        sequential: bool,
        build: impl FnOnce(&mut Cells, Agenda) -> Agenda,
    ) -> Agenda {
        self.replace_onto(cells, route, sequential, build, Agenda::EMPTY)
    }

    /// [`Agenda::replace_by`] followed by `tail` (built onto it, not copied: a started
    /// child linearised before its group goes onto the rest of the group this way).
    fn replace_onto(
        self,
        cells: &mut Cells,
        route: &[u16],
        sequential: bool,
        build: impl FnOnce(&mut Cells, Agenda) -> Agenda,
        tail: Agenda,
    ) -> Agenda {
        let Some(cell) = cells.cell(self) else { return build(cells, tail) };
        let (next, head) = (
            cell.tail,
            match cell.head {
                Item::Unordered { start, len } => Some((start, len)),
                Item::Task(_) => None,
            },
        );
        match (route.split_first(), head) {
            (None, _) => {
                let after = next.concat(cells, tail);
                build(cells, after)
            }
            (Some((&i, rest)), Some((start, len))) => {
                let i = usize::from(i);
                let children: SmallVec<[Agenda; 8]> = cells.kids(start, len).iter().copied().collect();
                let Some(&child) = children.get(i) else { return self.concat(cells, tail) };
                let after = next.concat(cells, tail);
                let others = || children.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &k)| k);
                if sequential {
                    let after = cells.group(others(), after);
                    return child.replace_onto(cells, rest, sequential, build, after);
                }
                let new_child = child.replace_onto(cells, rest, sequential, build, Agenda::EMPTY);
                if new_child.is_empty() {
                    return cells.group(others(), after);
                }
                let mut kids = children.clone();
                kids[i] = new_child;
                cells.group(kids, after)
            }
            // A route deeper than the agenda: routes come from `candidates`, so this is
            // unreachable; leave the agenda unchanged rather than panic.
            (Some(_), None) => self.concat(cells, tail),
        }
    }

    /// Number of tasks in the agenda.
    #[cfg(test)]
    pub(crate) fn len(self, cells: &Cells) -> usize {
        let mut n = 0;
        let mut cur = self;
        while let Some(cell) = cells.cell(cur) {
            n += match cell.head {
                Item::Task(_) => 1,
                Item::Unordered { start, len } => cells.kids(start, len).iter().map(|k| k.len(cells)).sum(),
            };
            cur = cell.tail;
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{MethodDef, TaskBody};

    static A: TaskDef =
        TaskDef { name: "a", params: &[], body: TaskBody::Method(MethodDef { decompositions: &[] }) };

    const E: Agenda = Agenda::EMPTY;

    fn t(i: u32) -> Network {
        Network::Task(Task::new(&A, &[Sym(i)]))
    }

    fn names(list: &[(Task, Route)]) -> Vec<u32> {
        list.iter().map(|(t, _)| t.args[0].0).collect()
    }

    fn cands(c: &Cells, a: Agenda) -> Vec<(Task, Route)> {
        let mut out = Vec::new();
        a.candidates(c, &mut out);
        out.into_iter()
            .map(|r| (a.task_at(c, &r).expect("a candidate's route leads to it").0.clone(), r))
            .collect()
    }

    #[test]
    fn ordered_offers_only_its_first_task() {
        let c = &mut Cells::default();
        let a = Agenda::from_network(c, &Network::Ordered(vec![t(1), t(2)]), E);
        assert_eq!(names(&cands(c, a)), vec![1]);
        assert_eq!(a.len(c), 2);
    }

    #[test]
    fn unordered_offers_every_first_task_and_keeps_order_inside() {
        let c = &mut Cells::default();
        let net =
            Network::Ordered(vec![Network::Unordered(vec![Network::Ordered(vec![t(1), t(2)]), t(3)]), t(4)]);
        let a = Agenda::from_network(c, &net, E);
        let found = cands(c, a);
        assert_eq!(names(&found), vec![1, 3]);
        // Do 3 first: then 1 is the only candidate, then 2, then 4.
        let a = a.replace(c, &found[1].1, E);
        let found = cands(c, a);
        assert_eq!(names(&found), vec![1]);
        let a = a.replace(c, &found[0].1, E);
        assert_eq!(names(&cands(c, a)), vec![2]);
        let a = a.replace(c, &cands(c, a)[0].1, E);
        assert_eq!(names(&cands(c, a)), vec![4]);
        let a = a.replace(c, &cands(c, a)[0].1, E);
        assert!(a.is_empty());
    }

    #[test]
    fn replacement_takes_the_place_of_the_task() {
        let c = &mut Cells::default();
        let net = Network::Unordered(vec![t(1), t(2)]);
        let a = Agenda::from_network(c, &net, E);
        let sub = Agenda::from_network(c, &Network::Ordered(vec![t(10), t(11)]), E);
        let found = cands(c, a);
        let a2 = a.replace(c, &found[0].1, sub);
        assert_eq!(names(&cands(c, a2)), vec![10, 2]);
        // The original agenda is untouched (persistence).
        assert_eq!(names(&cands(c, a)), vec![1, 2]);
        assert_eq!(a2.len(c), 3);
    }

    #[test]
    fn a_started_child_is_finished_before_its_siblings_when_sequential() {
        let c = &mut Cells::default();
        // {[1, 2], 3} then 4: decomposing 1 into 10 puts [10, 2] before {3}, then 4.
        let net =
            Network::Ordered(vec![Network::Unordered(vec![Network::Ordered(vec![t(1), t(2)]), t(3)]), t(4)]);
        let a = Agenda::from_network(c, &net, E);
        let sub = Agenda::from_network(c, &t(10), E);
        let found = cands(c, a);
        let seq = a.replace_with(c, &found[0].1, sub, true);
        assert_eq!(names(&cands(c, seq)), vec![10]);
        assert_eq!(seq.len(c), 4);
        // Without it, 3 may still go between 10 and 2.
        let par = a.replace(c, &found[0].1, sub);
        assert_eq!(names(&cands(c, par)), vec![10, 3]);
        // Nested groups: {{5, 6}, 7}; starting 6 starts its group too, so 5 comes before 7.
        let net = Network::Unordered(vec![Network::Unordered(vec![t(5), t(6)]), t(7)]);
        let a = Agenda::from_network(c, &net, E);
        let found = cands(c, a);
        assert_eq!(names(&found), vec![5, 6, 7]);
        let seq = a.replace_with(c, &found[1].1, sub, true);
        assert_eq!(names(&cands(c, seq)), vec![10]);
        let seq = seq.replace_with(c, &cands(c, seq)[0].1, E, true);
        assert_eq!(names(&cands(c, seq)), vec![5]);
    }

    #[test]
    fn fingerprints_follow_the_tasks_and_their_shape() {
        let c = &mut Cells::default();
        let net = Network::Ordered(vec![Network::Unordered(vec![t(1), t(2)]), t(3)]);
        let a = Agenda::from_network(c, &net, E);
        let b = Agenda::from_network(c, &net, E);
        assert_eq!(a.fingerprint(c), b.fingerprint(c), "built twice");
        assert_eq!(E.fingerprint(c), 0);
        // Doing 1 leaves [2, 3], the same agenda as one built so.
        let done = a.replace(c, &cands(c, a)[0].1, E);
        let direct = Agenda::from_network(c, &Network::Ordered(vec![t(2), t(3)]), E);
        assert_eq!(done.fingerprint(c), direct.fingerprint(c));
        let swapped = Agenda::from_network(c, &Network::Ordered(vec![t(3), t(2)]), E);
        assert_ne!(direct.fingerprint(c), swapped.fingerprint(c), "order matters");
    }

    #[test]
    fn builder_nests() {
        let mut b = NetworkBuilder::new();
        b.task(&A, &[Sym(1)]).unordered(|b| {
            b.task(&A, &[Sym(2)]).task(&A, &[Sym(3)]);
        });
        let net = b.take();
        assert_eq!(net, Network::Ordered(vec![t(1), Network::Unordered(vec![t(2), t(3)])]));
        assert_eq!(b.take(), Network::empty());
    }

    /// Every task of the agenda with its shape, for comparing agendas built two ways.
    fn shape(c: &Cells, a: Agenda) -> String {
        let mut out = String::new();
        let mut cur = a;
        while let Some(cell) = c.cell(cur) {
            match cell.head {
                Item::Task(ref t) => out += &format!("{} ", t.args[0].0),
                Item::Unordered { start, len } => {
                    out += "{ ";
                    c.kids(start, len).iter().for_each(|&k| out += &format!("[{}] ", shape(c, k)));
                    out += "} ";
                }
            }
            cur = cell.tail;
        }
        out
    }

    /// A builder with nested lists: a task, an unordered group with an ordered child,
    /// a group with one non-empty child, an empty group, and a last task.
    fn nested_builder() -> NetworkBuilder {
        let mut b = NetworkBuilder::new();
        b.task(&A, &[Sym(1)])
            .unordered(|b| {
                b.task(&A, &[Sym(2)]).ordered(|b| {
                    b.task(&A, &[Sym(3)]).task(&A, &[Sym(4)]);
                });
            })
            .unordered(|b| {
                b.ordered(|_| {}).task(&A, &[Sym(5)]);
            })
            .ordered(|b| {
                b.unordered(|_| {});
            })
            .network(Network::Unordered(vec![t(6), Network::Ordered(vec![t(7), t(8)])]))
            .task(&A, &[Sym(9)]);
        b
    }

    #[test]
    fn builder_cells_are_the_networks_agenda() {
        let c = &mut Cells::default();
        let tail = Agenda::from_network(c, &Network::Ordered(vec![t(20), t(21)]), E);
        let net = nested_builder().take();
        let via_network = Agenda::from_network(c, &net, tail);
        let mut b = nested_builder();
        let direct = b.take_onto(c, tail);
        assert_eq!(shape(c, direct), shape(c, via_network));
        assert_eq!(shape(c, direct), "1 { [2 ] [3 4 ] } 5 { [6 ] [7 8 ] } 9 20 21 ");
        assert_eq!(direct.fingerprint(c), via_network.fingerprint(c));
        let left = b.take_onto(c, E);
        assert_eq!(shape(c, left), "", "the builder is left empty");
        assert_eq!(b.take(), Network::empty());
    }

    #[test]
    fn every_candidate_is_found_at_its_route_with_its_origin() {
        let c = &mut Cells::default();
        // The problem's tasks, then a decomposition at depth 3 replacing task 5 (the
        // unordered group's second child) by the builder's tasks.
        let root =
            Agenda::from_network(c, &Network::Ordered(vec![t(1), Network::Unordered(vec![t(5), t(6)])]), E);
        let after = root.replace_with(c, &[], E, false);
        let found = cands(c, after);
        let (_, route) = found.iter().find(|(t, _)| t.args[0] == Sym(5)).expect("task 5 is a candidate");
        let mut b = NetworkBuilder::new();
        b.task(&A, &[Sym(7)]).task(&A, &[Sym(8)]);
        let child = after.replace_by(c, route, false, |c, tail| b.take_onto_from(c, tail, 3));
        let mut routes = Vec::new();
        child.candidates(c, &mut routes);
        let origins: Vec<(u32, u32)> = routes
            .iter()
            .map(|r| {
                let (at, origin) = child.task_at(c, r).expect("a candidate's route leads to it");
                (at.args[0].0, origin)
            })
            .collect();
        assert_eq!(origins, [(7, 3), (6, ROOT_ORIGIN)]);
        // A route that leads nowhere finds nothing.
        assert_eq!(child.task_at(c, &[9]), None);
        assert_eq!(shape(c, child), "{ [7 8 ] [6 ] } ");
    }

    #[test]
    fn replacing_by_a_builder_is_replacing_by_its_agenda() {
        let c = &mut Cells::default();
        let net = Network::Ordered(vec![
            Network::Unordered(vec![
                Network::Ordered(vec![t(1), t(2)]),
                t(3),
                Network::Unordered(vec![t(4), Network::Ordered(vec![t(5), t(6)])]),
            ]),
            t(7),
        ]);
        let a = Agenda::from_network(c, &net, E);
        for sequential in [false, true] {
            for (task, route) in cands(c, a) {
                let sub = Agenda::from_network(c, &nested_builder().take(), E);
                let old = a.replace_with(c, &route, sub, sequential);
                let mut b = nested_builder();
                let new = a.replace_by(c, &route, sequential, |c, tail| b.take_onto(c, tail));
                assert_eq!(shape(c, new), shape(c, old), "{task:?} sequential {sequential}");
                assert_eq!(new.fingerprint(c), old.fingerprint(c));
                let done = a.replace_with(c, &route, E, sequential);
                assert_eq!(done.len(c), a.len(c) - 1);
            }
        }
        // Sequential: starting 5 puts [sub, 6] first, then {4}'s rest {[1 2], 3}, then 7.
        let found = cands(c, a);
        let mut b = NetworkBuilder::new();
        b.task(&A, &[Sym(10)]);
        let seq = a.replace_by(c, &found[3].1, true, |c, tail| b.take_onto(c, tail));
        assert_eq!(shape(c, seq), "10 6 4 { [1 2 ] [3 ] } 7 ");
    }

    #[test]
    fn first_candidate_is_the_first_of_the_candidates() {
        let c = &mut Cells::default();
        let net = Network::Unordered(vec![Network::Unordered(vec![t(5), t(6)]), t(7)]);
        let a = Agenda::from_network(c, &net, E);
        let route = a.first_candidate(c).unwrap();
        let all = cands(c, a);
        assert_eq!(route, all[0].1);
        assert_eq!(a.task_at(c, &route).unwrap().0.args[0], Sym(5));
        assert!(E.first_candidate(c).is_none());
    }

    #[test]
    fn released_cells_go_and_the_older_stay() {
        let c = &mut Cells::default();
        let root =
            Agenda::from_network(c, &Network::Unordered(vec![t(1), Network::Ordered(vec![t(2), t(3)])]), E);
        let mark = c.mark();
        let (cells, kids) = (c.cells.len(), c.kids.len());
        // A node below: a group replaced (new cells and a new group's children).
        let found = cands(c, root);
        let sub = Agenda::from_network(c, &Network::Unordered(vec![t(10), t(11)]), E);
        let child = root.replace(c, &found[1].1, sub);
        assert_eq!(shape(c, child), "{ [1 ] [{ [10 ] [11 ] } 3 ] } ");
        assert!(c.cells.len() > cells && c.kids.len() > kids);
        c.release(mark);
        assert_eq!((c.cells.len(), c.kids.len()), (cells, kids));
        assert_eq!(shape(c, root), "{ [1 ] [2 3 ] } ");
        assert_eq!(names(&cands(c, root)), vec![1, 2]);
    }

    #[test]
    fn long_agendas_are_built_and_walked() {
        let c = &mut Cells::default();
        let net = Network::Ordered((0..200_000).map(t).collect());
        let a = Agenda::from_network(c, &net, E);
        assert_eq!(a.len(c), 200_000);
    }
}

//! Task networks: ordered and unordered task lists, nested.
//!
//! [`Network`] is the tree users and generated code build. The search keeps the tasks
//! still to do as an agenda (crate-private `Agenda`): a persistent list shared between search nodes, so that a
//! node costs the tasks it changed, not a copy of the whole network.

use std::rc::Rc;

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
    pub(crate) fn take_onto(&mut self, tail: Agenda) -> Agenda {
        self.take_onto_from(tail, ROOT_ORIGIN)
    }

    /// [`NetworkBuilder::take_onto`], its tasks introduced by the search node at depth
    /// `origin` (see `Cell::origin`).
    pub(crate) fn take_onto_from(&mut self, tail: Agenda, origin: u32) -> Agenda {
        if !std::mem::take(&mut self.nested) {
            // Tasks only (the usual subtasks): each goes before the ones after it.
            let mut acc = tail;
            while let Some(op) = self.ops.pop() {
                if let Op::Task(t) = op {
                    acc = Agenda::cons(Item::Task(t), acc, origin);
                }
            }
            return acc;
        }
        let mut stack: SmallVec<[Level; 4]> = SmallVec::new();
        stack.push(Level::Ordered(tail));
        while let Some(op) = self.ops.pop() {
            match op {
                Op::Task(t) => match stack.last_mut() {
                    Some(Level::Ordered(acc)) => {
                        *acc = Agenda::cons(Item::Task(t), std::mem::take(acc), origin)
                    }
                    Some(Level::Unordered(_, kids)) => {
                        kids.push(Agenda::cons(Item::Task(t), Agenda::default(), origin))
                    }
                    None => {}
                },
                Op::Close(unordered) => {
                    // The group goes before what its parent has so far when the parent is
                    // ordered; an unordered parent's children each end the group.
                    let tail = match stack.last_mut() {
                        Some(Level::Ordered(acc)) => std::mem::take(acc),
                        _ => Agenda::default(),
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
                        Some(Level::Unordered(tail, kids)) => Agenda::group(kids.into_iter().rev(), tail),
                        None => Agenda::default(),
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
            _ => Agenda::default(),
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

/// The tasks still to do, as a persistent list.
///
/// Invariant: no unordered group is empty and no group has an empty child, so the head of
/// a non-empty agenda always leads to a task.
#[derive(Clone, Default)]
pub(crate) struct Agenda(Option<Rc<Cell>>);

struct Cell {
    head: Item,
    tail: Agenda,
    /// [`Agenda::fingerprint`] of the list from this cell on, computed when it is made.
    hash: u64,
    /// For a task: the depth of the search node whose decomposition put it here, or
    /// [`ROOT_ORIGIN`] for the problem's own tasks (the loop check and the decomposition
    /// tree follow it up). Not part of the fingerprint.
    origin: u32,
}

/// The [`Cell::origin`] of the problem's own tasks (and of groups, which have none).
pub(crate) const ROOT_ORIGIN: u32 = u32::MAX;

enum Item {
    Task(Task),
    Unordered(Rc<[Agenda]>),
}

impl Agenda {
    pub(crate) fn is_empty(&self) -> bool {
        self.0.is_none()
    }

    fn cons(head: Item, tail: Agenda, origin: u32) -> Agenda {
        let head_hash = match &head {
            Item::Task(t) => {
                let def = std::ptr::from_ref::<TaskDef>(t.def) as usize as u64;
                hash_syms(mix(def), &t.args)
            }
            Item::Unordered(kids) => kids.iter().fold(0x5bd1_e995, |h, k| mix(h ^ k.fingerprint())),
        };
        let hash = mix(head_hash ^ tail.fingerprint().rotate_left(17));
        Agenda(Some(Rc::new(Cell { head, tail, hash, origin })))
    }

    /// A hash of the tasks and their order (the same tasks in the same shape hash the
    /// same, however the agenda was reached), in constant time: each cell keeps it.
    pub(crate) fn fingerprint(&self) -> u64 {
        self.0.as_ref().map_or(0, |cell| cell.hash)
    }

    /// The agenda for `network` (the problem's own tasks: [`ROOT_ORIGIN`]) followed by
    /// `tail`.
    pub(crate) fn from_network(network: &Network, tail: Agenda) -> Agenda {
        match network {
            Network::Task(t) => Agenda::cons(Item::Task(t.clone()), tail, ROOT_ORIGIN),
            Network::Ordered(children) => {
                children.iter().rev().fold(tail, |acc, child| Agenda::from_network(child, acc))
            }
            Network::Unordered(children) => Agenda::group(
                children.iter().map(|c| Agenda::from_network(c, Agenda::default())).filter(|a| !a.is_empty()),
                tail,
            ),
        }
    }

    /// The task at `route` (a route [`Agenda::candidates`] gives) and its origin (see
    /// `Cell::origin`), found by following the route, nothing copied.
    pub(crate) fn task_at(&self, route: &[u16]) -> Option<(&Task, u32)> {
        let mut cur = self;
        for &i in route {
            match &cur.0.as_ref()?.head {
                Item::Unordered(children) => cur = children.get(usize::from(i))?,
                Item::Task(_) => return None,
            }
        }
        let cell = cur.0.as_ref()?;
        match &cell.head {
            Item::Task(t) => Some((t, cell.origin)),
            Item::Unordered(_) => None,
        }
    }

    /// The unordered group of `kids` (none empty) followed by `tail`: no group for one
    /// child (its cells go before `tail`), nothing for none.
    fn group(kids: impl Iterator<Item = Agenda>, tail: Agenda) -> Agenda {
        let mut kids: Vec<Agenda> = kids.collect();
        match kids.len() {
            0 => tail,
            1 => kids.pop().map_or(tail.clone(), |k| k.concat(&tail)),
            _ => Agenda::cons(Item::Unordered(kids.into()), tail, ROOT_ORIGIN),
        }
    }

    /// `self` followed by `tail` (copies the cells of `self`).
    fn concat(&self, tail: &Agenda) -> Agenda {
        if tail.is_empty() {
            return self.clone();
        }
        if self.is_empty() {
            return tail.clone();
        }
        let mut items = Vec::new();
        let mut cur = &self.0;
        while let Some(cell) = cur {
            let item = match &cell.head {
                Item::Task(t) => Item::Task(t.clone()),
                Item::Unordered(k) => Item::Unordered(k.clone()),
            };
            items.push((item, cell.origin));
            cur = &cell.tail.0;
        }
        items.into_iter().rev().fold(tail.clone(), |acc, (item, origin)| Agenda::cons(item, acc, origin))
    }

    /// The tasks that may go next (those with no predecessor), with their routes.
    pub(crate) fn candidates(&self, out: &mut Vec<(Task, Route)>) {
        let mut route = Route::default();
        self.collect_candidates(&mut route, out);
    }

    /// The first task that may go next (the first that [`Agenda::candidates`] gives).
    pub(crate) fn first_candidate(&self) -> Option<(Task, Route)> {
        let mut route = Route::default();
        let mut cur = self;
        loop {
            match &cur.0.as_ref()?.head {
                Item::Task(t) => return Some((t.clone(), route)),
                Item::Unordered(children) => {
                    // No child is empty (the invariant); the search would skip one.
                    let (i, child) = children.iter().enumerate().find(|(_, c)| !c.is_empty())?;
                    route.0.push(i as u16);
                    cur = child;
                }
            }
        }
    }

    fn collect_candidates(&self, route: &mut Route, out: &mut Vec<(Task, Route)>) {
        let Some(cell) = &self.0 else { return };
        match &cell.head {
            Item::Task(t) => out.push((t.clone(), route.clone())),
            Item::Unordered(children) => {
                for (i, child) in children.iter().enumerate() {
                    route.0.push(i as u16);
                    child.collect_candidates(route, out);
                    route.0.pop();
                }
            }
        }
    }

    /// The agenda with the task at `route` replaced by `replacement` (which then comes
    /// before everything the task came before).
    #[cfg(test)]
    pub(crate) fn replace(&self, route: &[u16], replacement: &Agenda) -> Agenda {
        self.replace_with(route, replacement, false)
    }

    /// [`Agenda::replace`]; with `sequential`, the task's unordered group (at every level
    /// of the route) is no longer parallel for what is left of the task's child: that
    /// remainder comes first, before the group's other children, so a child once started
    /// is finished before a sibling starts (the group is linearised one child at a time).
    pub(crate) fn replace_with(&self, route: &[u16], replacement: &Agenda, sequential: bool) -> Agenda {
        self.replace_by(route, sequential, |tail| replacement.concat(&tail))
    }

    /// [`Agenda::replace_with`], the replacement built onto what follows the task by
    /// `build` (called at most once), so that its cells need no copy: `build(tail)` must
    /// be the replacement followed by `tail`.
    pub(crate) fn replace_by(
        &self,
        route: &[u16],
        sequential: bool,
        build: impl FnOnce(Agenda) -> Agenda,
    ) -> Agenda {
        self.replace_onto(route, sequential, build, &Agenda::default())
    }

    /// [`Agenda::replace_by`] followed by `tail` (built onto it, not copied: a started
    /// child linearised before its group goes onto the rest of the group this way).
    fn replace_onto(
        &self,
        route: &[u16],
        sequential: bool,
        build: impl FnOnce(Agenda) -> Agenda,
        tail: &Agenda,
    ) -> Agenda {
        let Some(cell) = &self.0 else { return build(tail.clone()) };
        match (route.split_first(), &cell.head) {
            (None, _) => build(cell.tail.concat(tail)),
            (Some((&i, rest)), Item::Unordered(children)) => {
                let i = usize::from(i);
                let Some(child) = children.get(i) else { return self.concat(tail) };
                let after = cell.tail.concat(tail);
                let others = || children.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, k)| k.clone());
                if sequential {
                    let after = Agenda::group(others(), after);
                    return child.replace_onto(rest, sequential, build, &after);
                }
                let new_child = child.replace_onto(rest, sequential, build, &Agenda::default());
                if new_child.is_empty() {
                    return Agenda::group(others(), after);
                }
                let mut kids: Vec<Agenda> = children.to_vec();
                kids[i] = new_child;
                Agenda::group(kids.into_iter(), after)
            }
            // A route deeper than the agenda: routes come from `candidates`, so this is
            // unreachable; leave the agenda unchanged rather than panic.
            (Some(_), Item::Task(_)) => self.concat(tail),
        }
    }

    /// Number of tasks in the agenda.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        let mut n = 0;
        let mut cur = &self.0;
        while let Some(cell) = cur {
            n += match &cell.head {
                Item::Task(_) => 1,
                Item::Unordered(k) => k.iter().map(Agenda::len).sum(),
            };
            cur = &cell.tail.0;
        }
        n
    }
}

impl Drop for Agenda {
    // Long lists would otherwise drop recursively, one stack frame per cell.
    #[inline]
    fn drop(&mut self) {
        // Empty and shared agendas (most temporaries) cost a test and a decrement.
        if self.0.as_ref().is_some_and(|rc| Rc::strong_count(rc) == 1) {
            self.drop_cells();
        }
    }
}

impl Agenda {
    #[inline(never)]
    fn drop_cells(&mut self) {
        let mut cur = self.0.take();
        while let Some(rc) = cur {
            match Rc::try_unwrap(rc) {
                Ok(mut cell) => cur = cell.tail.0.take(),
                Err(_) => break,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{MethodDef, TaskBody};

    static A: TaskDef =
        TaskDef { name: "a", params: &[], body: TaskBody::Method(MethodDef { decompositions: &[] }) };

    fn t(i: u32) -> Network {
        Network::Task(Task::new(&A, &[Sym(i)]))
    }

    fn names(list: &[(Task, Route)]) -> Vec<u32> {
        list.iter().map(|(t, _)| t.args[0].0).collect()
    }

    fn cands(a: &Agenda) -> Vec<(Task, Route)> {
        let mut out = Vec::new();
        a.candidates(&mut out);
        out
    }

    #[test]
    fn ordered_offers_only_its_first_task() {
        let a = Agenda::from_network(&Network::Ordered(vec![t(1), t(2)]), Agenda::default());
        assert_eq!(names(&cands(&a)), vec![1]);
        assert_eq!(a.len(), 2);
    }

    #[test]
    fn unordered_offers_every_first_task_and_keeps_order_inside() {
        let net =
            Network::Ordered(vec![Network::Unordered(vec![Network::Ordered(vec![t(1), t(2)]), t(3)]), t(4)]);
        let a = Agenda::from_network(&net, Agenda::default());
        let c = cands(&a);
        assert_eq!(names(&c), vec![1, 3]);
        // Do 3 first: then 1 is the only candidate, then 2, then 4.
        let a = a.replace(&c[1].1, &Agenda::default());
        let c = cands(&a);
        assert_eq!(names(&c), vec![1]);
        let a = a.replace(&c[0].1, &Agenda::default());
        assert_eq!(names(&cands(&a)), vec![2]);
        let a = a.replace(&cands(&a)[0].1, &Agenda::default());
        assert_eq!(names(&cands(&a)), vec![4]);
        let a = a.replace(&cands(&a)[0].1, &Agenda::default());
        assert!(a.is_empty());
    }

    #[test]
    fn replacement_takes_the_place_of_the_task() {
        let net = Network::Unordered(vec![t(1), t(2)]);
        let a = Agenda::from_network(&net, Agenda::default());
        let sub = Agenda::from_network(&Network::Ordered(vec![t(10), t(11)]), Agenda::default());
        let c = cands(&a);
        let a2 = a.replace(&c[0].1, &sub);
        assert_eq!(names(&cands(&a2)), vec![10, 2]);
        // The original agenda is untouched (persistence).
        assert_eq!(names(&cands(&a)), vec![1, 2]);
        assert_eq!(a2.len(), 3);
    }

    #[test]
    fn a_started_child_is_finished_before_its_siblings_when_sequential() {
        // {[1, 2], 3} then 4: decomposing 1 into 10 puts [10, 2] before {3}, then 4.
        let net =
            Network::Ordered(vec![Network::Unordered(vec![Network::Ordered(vec![t(1), t(2)]), t(3)]), t(4)]);
        let a = Agenda::from_network(&net, Agenda::default());
        let sub = Agenda::from_network(&t(10), Agenda::default());
        let c = cands(&a);
        let seq = a.replace_with(&c[0].1, &sub, true);
        assert_eq!(names(&cands(&seq)), vec![10]);
        assert_eq!(seq.len(), 4);
        // Without it, 3 may still go between 10 and 2.
        let par = a.replace(&c[0].1, &sub);
        assert_eq!(names(&cands(&par)), vec![10, 3]);
        // Nested groups: {{5, 6}, 7}; starting 6 starts its group too, so 5 comes before 7.
        let net = Network::Unordered(vec![Network::Unordered(vec![t(5), t(6)]), t(7)]);
        let a = Agenda::from_network(&net, Agenda::default());
        let c = cands(&a);
        assert_eq!(names(&c), vec![5, 6, 7]);
        let seq = a.replace_with(&c[1].1, &sub, true);
        assert_eq!(names(&cands(&seq)), vec![10]);
        let seq = seq.replace_with(&cands(&seq)[0].1, &Agenda::default(), true);
        assert_eq!(names(&cands(&seq)), vec![5]);
    }

    #[test]
    fn fingerprints_follow_the_tasks_and_their_shape() {
        let net = Network::Ordered(vec![Network::Unordered(vec![t(1), t(2)]), t(3)]);
        let a = Agenda::from_network(&net, Agenda::default());
        let b = Agenda::from_network(&net, Agenda::default());
        assert_eq!(a.fingerprint(), b.fingerprint(), "built twice");
        assert_eq!(Agenda::default().fingerprint(), 0);
        // Doing 1 leaves [2, 3], the same agenda as one built so.
        let done = a.replace(&cands(&a)[0].1, &Agenda::default());
        let direct = Agenda::from_network(&Network::Ordered(vec![t(2), t(3)]), Agenda::default());
        assert_eq!(done.fingerprint(), direct.fingerprint());
        let swapped = Agenda::from_network(&Network::Ordered(vec![t(3), t(2)]), Agenda::default());
        assert_ne!(direct.fingerprint(), swapped.fingerprint(), "order matters");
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
    fn shape(a: &Agenda) -> String {
        let mut out = String::new();
        let mut cur = &a.0;
        while let Some(cell) = cur {
            match &cell.head {
                Item::Task(t) => out += &format!("{} ", t.args[0].0),
                Item::Unordered(k) => {
                    out += "{ ";
                    k.iter().for_each(|k| out += &format!("[{}] ", shape(k)));
                    out += "} ";
                }
            }
            cur = &cell.tail.0;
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
        let tail = Agenda::from_network(&Network::Ordered(vec![t(20), t(21)]), Agenda::default());
        let net = nested_builder().take();
        let via_network = Agenda::from_network(&net, tail.clone());
        let mut b = nested_builder();
        let direct = b.take_onto(tail.clone());
        assert_eq!(shape(&direct), shape(&via_network));
        assert_eq!(shape(&direct), "1 { [2 ] [3 4 ] } 5 { [6 ] [7 8 ] } 9 20 21 ");
        assert_eq!(direct.fingerprint(), via_network.fingerprint());
        assert_eq!(shape(&b.take_onto(Agenda::default())), "", "the builder is left empty");
        assert_eq!(b.take(), Network::empty());
    }

    #[test]
    fn every_candidate_is_found_at_its_route_with_its_origin() {
        // The problem's tasks, then a decomposition at depth 3 replacing task 5 (the
        // unordered group's second child) by the builder's tasks.
        let root = Agenda::from_network(
            &Network::Ordered(vec![t(1), Network::Unordered(vec![t(5), t(6)])]),
            Agenda::default(),
        );
        let after = root.replace_with(&[], &Agenda::default(), false);
        let mut found = Vec::new();
        after.candidates(&mut found);
        let (_, route) = found.iter().find(|(t, _)| t.args[0] == Sym(5)).expect("task 5 is a candidate");
        let mut b = NetworkBuilder::new();
        b.task(&A, &[Sym(7)]).task(&A, &[Sym(8)]);
        let child = after.replace_by(route, false, |tail| b.take_onto_from(tail, 3));
        found.clear();
        child.candidates(&mut found);
        let origins: Vec<(u32, u32)> = found
            .iter()
            .map(|(t, r)| {
                let (at, origin) = child.task_at(r).expect("a candidate's route leads to it");
                assert_eq!(at, t);
                (t.args[0].0, origin)
            })
            .collect();
        assert_eq!(origins, [(7, 3), (6, ROOT_ORIGIN)]);
        // A route that leads nowhere finds nothing.
        assert_eq!(child.task_at(&[9]), None);
        assert_eq!(shape(&child), "{ [7 8 ] [6 ] } ");
    }

    #[test]
    fn replacing_by_a_builder_is_replacing_by_its_agenda() {
        let net = Network::Ordered(vec![
            Network::Unordered(vec![
                Network::Ordered(vec![t(1), t(2)]),
                t(3),
                Network::Unordered(vec![t(4), Network::Ordered(vec![t(5), t(6)])]),
            ]),
            t(7),
        ]);
        let a = Agenda::from_network(&net, Agenda::default());
        for sequential in [false, true] {
            for (task, route) in cands(&a) {
                let sub = Agenda::from_network(&nested_builder().take(), Agenda::default());
                let old = a.replace_with(&route, &sub, sequential);
                let mut b = nested_builder();
                let new = a.replace_by(&route, sequential, |tail| b.take_onto(tail));
                assert_eq!(shape(&new), shape(&old), "{task:?} sequential {sequential}");
                assert_eq!(new.fingerprint(), old.fingerprint());
                let done = a.replace_with(&route, &Agenda::default(), sequential);
                assert_eq!(done.len(), a.len() - 1);
            }
        }
        // Sequential: starting 5 puts [sub, 6] first, then {4}'s rest {[1 2], 3}, then 7.
        let c = cands(&a);
        let mut b = NetworkBuilder::new();
        b.task(&A, &[Sym(10)]);
        let seq = a.replace_by(&c[3].1, true, |tail| b.take_onto(tail));
        assert_eq!(shape(&seq), "10 6 4 { [1 2 ] [3 ] } 7 ");
    }

    #[test]
    fn first_candidate_is_the_first_of_the_candidates() {
        let net = Network::Unordered(vec![Network::Unordered(vec![t(5), t(6)]), t(7)]);
        let a = Agenda::from_network(&net, Agenda::default());
        let (task, route) = a.first_candidate().unwrap();
        let all = cands(&a);
        assert_eq!((task.args[0], route), (all[0].0.args[0], all[0].1.clone()));
        assert!(Agenda::default().first_candidate().is_none());
    }

    #[test]
    fn long_agendas_drop_without_overflow() {
        let net = Network::Ordered((0..200_000).map(t).collect());
        let a = Agenda::from_network(&net, Agenda::default());
        assert_eq!(a.len(), 200_000);
    }
}

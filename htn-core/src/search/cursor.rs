//! Where a node stands among its alternatives: which candidate task, which
//! decomposition, which binding; bindings are loaded (and, with advice, ordered) only
//! when their (candidate, decomposition) is reached.

use super::advice::{measure, nearest_first};
use super::dead_end::Blocker;
use super::{MethodSemantics, Search};
use crate::network::{Agenda, Cells, Route};
use crate::path_planner::{Impossible, PathPlanner};
use crate::request::RequestKind;
use crate::symbol::Sym;
use crate::task::{Bindings, Task, TaskBody};

/// A run of a lane's entries: one node's.
#[derive(Clone, Copy, Default)]
pub(super) struct Span {
    start: u32,
    len: u32,
}

impl Span {
    /// An empty run at the end of a lane of `len` entries.
    fn at(len: usize) -> Self {
        Span { start: len as u32, len: 0 }
    }

    /// Where the run's entries are in its lane.
    pub(super) fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.start as usize + self.len as usize
    }

    /// The run from its start to the end of a lane of `end` entries.
    pub(super) fn to(self, end: usize) -> Self {
        Span { start: self.start, len: (end - self.start as usize) as u32 }
    }
}

/// The lists of every node's cursor (its candidates, bindings and orders), each node's
/// a run after the runs of the node below it.
///
/// Only the top node's cursor moves on (the nodes below it wait for the search to come
/// back to them, and it comes back once the nodes above have been popped), so each list
/// is a stack: the top node's runs end each lane, and it refills them by truncating its
/// lanes to where its runs start. A node costs a few entries of each lane, not an
/// allocation per list, and popping one truncates them.
#[derive(Default)]
pub(super) struct Lanes {
    /// The candidates' routes in their nodes' agendas (where their tasks are).
    pub(super) candidates: Vec<Route>,
    /// The loaded bindings, filled in place by the bindings functions (the top node's
    /// rows from its `rows` on).
    pub(super) bindings: Bindings,
    pub(super) order: Vec<u32>,
    pub(super) decomp_order: Vec<u16>,
}

impl Lanes {
    /// Lanes with room for a stack of `depth` nodes (a candidate, and a few bindings,
    /// per node): growing them by doubling would copy them each time. Large
    /// reservations are mapped lazily, so pages a search never reaches cost nothing.
    /// (The orders, used by few nodes, grow as needed.)
    pub(super) fn with_depth(depth: usize) -> Self {
        Lanes {
            candidates: Vec::with_capacity(depth),
            bindings: Bindings::with_capacity(depth * 16),
            ..Lanes::default()
        }
    }

    /// The routes of the candidates of `c`.
    pub(super) fn candidates(&self, c: &Cursor) -> &[Route] {
        self.candidates.get(c.cands.range()).unwrap_or_default()
    }

    /// The route of candidate `i` of `c`.
    pub(super) fn candidate(&self, c: &Cursor, i: usize) -> Option<&Route> {
        self.candidates(c).get(i)
    }

    /// Candidate `i` of `c`, the cursor of a node with `agenda`: its task and route.
    pub(super) fn task<'a>(
        &'a self,
        c: &Cursor,
        i: usize,
        agenda: Agenda,
        cells: &'a Cells,
    ) -> Option<(&'a Task, &'a Route)> {
        let route = self.candidate(c, i)?;
        Some((agenda.task_at(cells, route)?.0, route))
    }

    /// Loaded binding `i` of `c`.
    pub(super) fn binding(&self, c: &Cursor, i: usize) -> &[Sym] {
        self.bindings.row(c.rows as usize, c.stride as usize, i)
    }

    /// The order `c` tries its loaded bindings in (empty: their own).
    pub(super) fn order(&self, c: &Cursor) -> &[u32] {
        self.order.get(c.order.range()).unwrap_or_default()
    }

    fn decomp_order(&self, c: &Cursor) -> &[u16] {
        self.decomp_order.get(c.decomp_order.range()).unwrap_or_default()
    }

    /// Forgets the runs of `c` and of every node above it (`c`'s node is popped).
    pub(super) fn truncate(&mut self, c: &Cursor) {
        self.candidates.truncate(c.cands.start as usize);
        self.bindings.restart_at(c.rows as usize, 0);
        self.order.truncate(c.order.start as usize);
        self.decomp_order.truncate(c.decomp_order.start as usize);
    }

    /// Sets the candidates of `c` (whose runs end the lanes) to every candidate of
    /// `agenda`.
    pub(super) fn fill_candidates(&mut self, c: &mut Cursor, agenda: Agenda, cells: &Cells) {
        self.candidates.truncate(c.cands.start as usize);
        agenda.candidates(cells, &mut self.candidates);
        c.cands = c.cands.to(self.candidates.len());
    }

    /// Replaces the candidates of `c` (whose runs end the lanes) by `ranked`.
    pub(super) fn set_candidates(&mut self, c: &mut Cursor, ranked: Vec<Route>) {
        self.candidates.truncate(c.cands.start as usize);
        self.candidates.extend(ranked);
        c.cands = c.cands.to(self.candidates.len());
    }

    /// Replaces the binding order of `c` (whose runs end the lanes) by `order`.
    pub(super) fn set_order(&mut self, c: &mut Cursor, order: impl IntoIterator<Item = u32>) {
        self.order.truncate(c.order.start as usize);
        self.order.extend(order);
        c.order = c.order.to(self.order.len());
    }
}

/// Where a node stands in the enumeration of its alternatives (its lists are runs of
/// the search's [`Lanes`]).
#[derive(Clone, Copy, Default)]
pub(super) struct Cursor {
    /// Which ordering of descent ordering made `decomp_order` (see
    /// [`Search::load_ranked`]).
    ranked: u64,
    /// The candidate tasks, by their routes in the node's agenda.
    pub(super) cands: Span,
    pub(super) cand: u32,
    /// The position of the decomposition being tried, in `decomp_order` if that is set
    /// (see [`Cursor::decomposition`]).
    decomp: u32,
    /// The order to try the current candidate's decompositions in, when descent
    /// ordering ranked them ([`DescentOrder`]); empty: their own order.
    ///
    /// [`DescentOrder`]: super::DescentOrder
    decomp_order: Span,
    /// Where the loaded bindings start in the bindings lane, and their width.
    rows: u32,
    stride: u32,
    /// The order to try the loaded bindings in, when advice measured them.
    order: Span,
    /// Alternatives to try among the loaded bindings (fewer than them when advice pruned
    /// some).
    pub(super) count: u32,
    pub(super) next: u32,
    /// How many decompositions the current candidate has (0: none, or an operator).
    decomps: u16,
    /// Whether `cands` holds every candidate of the agenda (else only its first).
    pub(super) all_candidates: bool,
    /// Whether the loaded bindings are to be ordered by probing each one's finish time
    /// (see [`probe`](super::probe)) before the first is tried.
    pub(super) probe_pending: bool,
    /// Whether the candidates are to be ordered by probing each one's finish time.
    pub(super) rank_pending: bool,
    loaded: bool,
    /// Whether some decomposition of the current candidate had a binding.
    applicable: bool,
}

impl Cursor {
    /// The alternative last returned, which made the frame above this one:
    /// (candidate, decomposition, binding).
    pub(super) fn current(&self, lanes: &Lanes) -> Option<(usize, usize, usize)> {
        let last = self.next.checked_sub(1)? as usize;
        let binding = lanes.order(self).get(last).map_or(last, |&i| i as usize);
        Some((self.cand as usize, self.decomposition(lanes), binding))
    }

    /// The index, in its method, of the decomposition being tried.
    pub(super) fn decomposition(&self, lanes: &Lanes) -> usize {
        let decomp = self.decomp as usize;
        lanes.decomp_order(self).get(decomp).map_or(decomp, |&d| usize::from(d))
    }

    /// The cursor at the first alternative of a node with `agenda`, its runs starting
    /// at the ends of `lanes`.
    fn first(agenda: Agenda, cells: &Cells, lanes: &mut Lanes) -> Self {
        let cands = Span::at(lanes.candidates.len());
        let rows = lanes.bindings.end() as u32;
        let mut c = Cursor {
            cands,
            rows,
            order: Span::at(lanes.order.len()),
            decomp_order: Span::at(lanes.decomp_order.len()),
            ..Cursor::default()
        };
        if let Some(first) = agenda.first_candidate(cells) {
            lanes.candidates.push(first);
            c.cands.len = 1;
        }
        c
    }
}

/// One alternative of a node: candidate task, decomposition, binding.
pub(super) struct Alternative {
    pub(super) cand: usize,
    pub(super) decomp: usize,
    pub(super) binding: usize,
}

impl<P: PathPlanner> Search<'_, P> {
    /// A cursor at the first alternative of a node with `agenda` in `geometry`, its runs
    /// at the ends of the lanes.
    pub(super) fn new_cursor(&mut self, agenda: Agenda, geometry: &P::Geometry) -> Cursor {
        let mut c = Cursor::first(agenda, &self.cells, &mut self.lanes);
        if self.config.order.rank_candidates && self.timeline.is_some() {
            self.rank_by_time(&mut c, agenda);
        } else if self.config.order.rank_candidates && self.config.order.advice {
            self.rank(&mut c, agenda, geometry);
        }
        c
    }

    /// The next alternative of node `top` (the top of the stack), loading bindings as
    /// candidates and decompositions are reached. The state must be the node's.
    pub(super) fn next_alternative(&mut self, top: usize) -> Option<Alternative> {
        // The cursor is a few words: moved on apart from its frame, then put back.
        let mut c = self.frames.get(top)?.cursor;
        let alternative = self.move_on(&mut c, top);
        self.frames[top].cursor = c;
        alternative
    }

    /// [`Search::next_alternative`] of `c`, node `top`'s cursor.
    fn move_on(&mut self, c: &mut Cursor, top: usize) -> Option<Alternative> {
        loop {
            if c.cand >= c.cands.len && c.all_candidates {
                return None; // none (a probe may have given the node up)
            }
            if c.loaded {
                if c.next < c.count {
                    let next = c.next as usize;
                    let binding = self.lanes.order(c).get(next).map_or(next, |&i| i as usize);
                    c.next += 1;
                    let decomp = c.decomposition(&self.lanes);
                    return Some(Alternative { cand: c.cand as usize, decomp, binding });
                }
                c.loaded = false;
                let more_decompositions = c.decomp + 1 < u32::from(c.decomps)
                    && !(self.config.order.methods == MethodSemantics::FirstApplicable && c.applicable);
                if more_decompositions {
                    c.decomp += 1;
                } else if self.config.pruning.commit_candidate && c.applicable {
                    // Committed to a task that could progress: no other goes first here.
                    c.all_candidates = true;
                    c.cand = c.cands.len;
                    return None;
                } else {
                    c.cand += 1;
                    c.decomp = 0;
                    self.lanes.decomp_order.truncate(c.decomp_order.start as usize);
                    c.decomp_order.len = 0;
                    c.applicable = false;
                    if c.cand >= c.cands.len && !c.all_candidates {
                        c.all_candidates = true;
                        self.lanes.fill_candidates(c, self.frames[top].agenda, &self.cells);
                    }
                    if c.cand >= c.cands.len {
                        return None;
                    }
                }
            }
            self.load(c, top);
        }
    }

    /// Loads the bindings of the cursor's (candidate, decomposition), `c` being node
    /// `top`'s cursor.
    fn load(&mut self, c: &mut Cursor, top: usize) {
        let cand = c.cands.start as usize + c.cand as usize;
        // Every path below fills the node's rows, from where they start.
        self.lanes.bindings.restart_at(c.rows as usize, 0);
        c.rows = self.lanes.bindings.start() as u32;
        let agenda = self.frames[top].agenda;
        let candidate = self.lanes.candidates.get(cand).filter(|_| c.cand < c.cands.len);
        let Some((task, origin)) = candidate.and_then(|r| agenda.task_at(&self.cells, r)) else {
            c.loaded = true;
            c.stride = 0;
            c.decomps = 0;
            return;
        };
        self.lanes.order.truncate(c.order.start as usize);
        c.next = 0;
        c.loaded = true;
        c.probe_pending = false;
        let mut last_decomposition = true;
        let mut ordered = false;
        let mut pruned: Option<Impossible> = None;
        let mut looping = false;
        let def = task.def;
        // Only a method's bindings are ordered by it.
        let assigned = match def.body {
            TaskBody::Method(_) => self.config.allocation.as_ref().and_then(|a| a.robot_for(task)),
            TaskBody::Operator(_) => None,
        };
        c.decomps = match &def.body {
            TaskBody::Method(m) => u16::try_from(m.decompositions.len()).unwrap_or(u16::MAX),
            TaskBody::Operator(_) => 0,
        };
        // The memo of this node's state, shared with the decompositions below it.
        let descents = match &def.body {
            TaskBody::Method(_) if self.config.order.descent_order.on() => {
                Some(*self.frames[top].descents.get_or_insert_with(|| self.memos.open()))
            }
            _ => None,
        };
        let frame = &self.frames[top];
        match &def.body {
            TaskBody::Operator(op) => {
                self.lanes.bindings.reset(op.variables);
                (op.bindings)(&task.args, self.state, &mut self.lanes.bindings);
            }
            TaskBody::Method(_)
                if frame.loop_check && self.repeats_ancestor(origin, frame.plan_len(), task) =>
            {
                // A loop: no decomposition of it is tried (and it is no dead end). It
                // counts as able to progress, so that a node committed to it
                // (`commit_candidate`) fails instead of starting the other tasks.
                c.applicable = true;
                looping = true;
            }
            TaskBody::Method(m) => {
                if let Some(memo) = descents
                    && c.decomp == 0
                    && c.decomp_order.len == 0
                    && m.decompositions.len() > 1
                {
                    let mut lane = std::mem::take(&mut self.lanes.decomp_order);
                    lane.truncate(c.decomp_order.start as usize);
                    c.ranked = self.decomposition_order(memo, task, m, &mut lane);
                    c.decomp_order = c.decomp_order.to(lane.len());
                    self.lanes.decomp_order = lane;
                }
                let decomp = c.decomposition(&self.lanes);
                if let Some(d) = m.decompositions.get(decomp) {
                    last_decomposition = c.decomp as usize + 1 >= m.decompositions.len();
                    // Nearest a first action first; one that can never start is not
                    // tried (unless the decomposition has its own hint).
                    let by_descent = descents.is_some() && d.order_by.is_none();
                    if let Some(memo) = descents {
                        let ranked = if c.decomp_order.len == 0 { 0 } else { c.ranked };
                        let mut bindings = std::mem::take(&mut self.lanes.bindings);
                        let mut order = std::mem::take(&mut self.lanes.order);
                        ordered = self.load_ranked(
                            memo,
                            task,
                            m,
                            decomp,
                            ranked,
                            by_descent,
                            &mut bindings,
                            &mut order,
                        );
                        self.lanes.bindings = bindings;
                        self.lanes.order = order;
                    } else {
                        self.lanes.bindings.reset(d.variables);
                        (d.bindings)(&task.args, self.state, &mut self.lanes.bindings);
                    }
                    let bindings = &self.lanes.bindings;
                    if by_descent {
                        // Ordered above (an empty order: all of them, in their own).
                    } else if let Some(order_by) = d
                        .order_by
                        .filter(|_| bindings.len() > 1 && self.config.order.advice && assigned.is_none())
                    {
                        // (An assigned task's order is the allocation's, below: measuring
                        // every robot's distance to it would cost a request per robot.)
                        // Nearest first; a binding whose hint is unreachable is pruned.
                        // Minimising makespan, the bindings are then probed for when each
                        // would be done (nearest first breaks ties): the nearest robot may
                        // be the busiest.
                        c.probe_pending = self.timeline.is_some() && self.probing < super::probe::DEPTH;
                        let mut keyed: Vec<(f64, u32)> = Vec::with_capacity(bindings.len());
                        pruned = measure(
                            self.planner,
                            &mut self.stats,
                            &self.frames[top].geometry,
                            order_by,
                            bindings,
                            &mut keyed,
                        );
                        self.perturb(&mut keyed);
                        nearest_first(&mut keyed);
                        self.lanes.order.extend(keyed.into_iter().map(|(_, i)| i));
                        ordered = true;
                    } else if let Some(timeline) =
                        self.timeline.as_ref().filter(|_| bindings.len() > 1 && assigned.is_none())
                    {
                        // Minimising makespan: the least busy robot first (allocation), and,
                        // when the task heads the agenda, each binding probed for when it
                        // would be done before the first is tried.
                        c.probe_pending = self.probing < super::probe::DEPTH;
                        let mut keyed: Vec<(f64, u32)> = (0..bindings.len())
                            .map(|i| {
                                let busy = bindings.get(i).iter().map(|&s| timeline.robot_free(s));
                                (busy.fold(0.0, f64::max), i as u32)
                            })
                            .collect();
                        self.perturb(&mut keyed);
                        keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
                        self.lanes.order.extend(keyed.into_iter().map(|(_, i)| i));
                        ordered = true;
                    } else if self.restarts > 0 && bindings.len() > 1 {
                        // No advice to follow: after a restart, bindings in a random order.
                        let mut keyed: Vec<(f64, u32)> =
                            (0..bindings.len()).map(|i| (0.0, i as u32)).collect();
                        self.perturb(&mut keyed);
                        nearest_first(&mut keyed);
                        self.lanes.order.extend(keyed.into_iter().map(|(_, i)| i));
                        ordered = true;
                    }
                }
            }
        }
        if let Some(robot) = assigned
            && self.lanes.bindings.len() > 1
        {
            // The assigned robot's bindings first, the others after in their order.
            let start = c.order.start as usize;
            if !ordered {
                self.lanes.order.truncate(start);
                self.lanes.order.extend(0..self.lanes.bindings.len() as u32);
                ordered = true;
            }
            let bindings = &self.lanes.bindings;
            self.lanes.order[start..].sort_by_key(|&i| !bindings.get(i as usize).contains(&robot));
            c.probe_pending = false;
        }
        c.stride = self.lanes.bindings.stride() as u32;
        c.order = c.order.to(self.lanes.order.len());
        c.count = if ordered { c.order.len } else { self.lanes.bindings.len() as u32 };
        if c.count > 0 {
            c.applicable = true;
            return;
        }
        let plan_len = self.frames[top].plan_len();
        // The task, for the dead end's report (which takes the search mutably).
        let owned = || Some(agenda.task_at(&self.cells, self.lanes.candidates.get(cand)?)?.0.clone());
        if let Some(reason) = pruned
            && let Some(task) = owned()
        {
            let blocker = Blocker::Geometry { request: RequestKind::Information, reason };
            self.note_dead_end(top, &task, blocker, plan_len);
        } else if last_decomposition
            && !c.applicable
            && !looping
            && self.deeper(top)
            && let Some(task) = owned()
        {
            let decomposition = c.decomposition(&self.lanes);
            self.note_symbolic_dead_end(top, &task, decomposition, plan_len);
        }
    }
}

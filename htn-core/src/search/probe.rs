//! Allocation by probing, when minimising makespan: before the first binding of a
//! decomposition is tried (which robot takes a goal, which relay or view it uses), each
//! binding is asked of the timelines "when would this task be done?", by a short
//! depth-first descent that completes the task (first alternatives, backtracking within
//! a node budget), and the bindings are tried earliest finish first. Least busy first
//! ignores how far each robot must go; the probe counts the drive, the waits on shared
//! things and the robot's other work.

use super::Search;
use super::advice::nearest_first;
use super::cursor::{Alternative, Cursor};
use super::dfs::Frame;
use rustc_hash::FxHashMap;

use crate::network::{Agenda, Network, NetworkBuilder, Route};
use crate::path_planner::PathPlanner;
use crate::plan::Step;
use crate::state::{hash_syms, mix};
use crate::task::{Task, TaskBody, TaskDef};

/// How many probes may run one inside another: a robot's probe orders, within it, the
/// relays and views that robot would use; deeper ones follow least busy first.
pub(super) const DEPTH: u32 = 1;

/// Nodes a probe may create before giving up on its binding (which then goes last).
const NODES: u32 = 150;

impl<P: PathPlanner> Search<'_, P> {
    /// Orders the bindings of the (candidate, decomposition) that node `top`'s cursor
    /// just loaded, `first` being its first alternative, by probed finish time (ties and
    /// failed probes in the least busy order); returns the alternative to try first.
    pub(super) fn probe_order(&mut self, top: usize, first: Alternative) -> Alternative {
        self.frames[top].cursor.probe_pending = false;
        let cursor = &self.frames[top].cursor;
        let order = self.lanes.order(cursor);
        let loaded: Vec<u32> = if order.is_empty() { (0..cursor.count).collect() } else { order.to_vec() };
        self.probing += 1;
        let mut keyed = Vec::with_capacity(loaded.len());
        let mut best = f64::INFINITY;
        for (rank, &binding) in loaded.iter().enumerate() {
            let alt = Alternative { cand: first.cand, decomp: first.decomp, binding: binding as usize };
            // The rank breaks ties, so that equal finishes keep the least busy order.
            let finish = self.probe(top, &alt, self.cut_at(best));
            best = best.min(finish);
            keyed.push((finish, rank as u32));
        }
        self.probing -= 1;
        self.perturb(&mut keyed);
        nearest_first(&mut keyed);
        let mut cursor = self.frames[top].cursor;
        self.lanes.set_order(&mut cursor, keyed.iter().map(|&(_, rank)| loaded[rank as usize]));
        cursor.next = 1;
        let binding = self.lanes.order(&cursor).first().map_or(first.binding, |&b| b as usize);
        self.frames[top].cursor = cursor;
        Alternative { binding, ..first }
    }

    /// The bound a probe stops at, the best finish before it: none when improving, where
    /// perturbed orders rank every binding by its full finish.
    fn cut_at(&self, best: f64) -> f64 {
        if self.config.improvement.improves() { f64::INFINITY } else { best }
    }

    /// When the decomposition of `alt` at node `top` would be done: its subtasks alone
    /// completed from here (see [`Search::descend`]).
    fn probe(&mut self, top: usize, alt: &Alternative, bound: f64) -> f64 {
        let cursor = &self.frames[top].cursor;
        let agenda = self.frames[top].agenda;
        let Some((task, _)) = self.lanes.task(cursor, alt.cand, agenda, &self.cells) else {
            return f64::INFINITY;
        };
        let TaskBody::Method(m) = &task.def.body else { return f64::INFINITY };
        let Some(d) = m.decompositions.get(alt.decomp) else { return f64::INFINITY };
        let mut builder = NetworkBuilder::new();
        (d.subtasks)(self.lanes.binding(cursor, alt.binding), &mut builder);
        // The subtasks' cells go with the probe.
        let mark = self.cells.mark();
        let subtasks = builder.take_onto(&mut self.cells, Agenda::EMPTY);
        let finish = self.descend(top, subtasks, bound).unwrap_or(f64::INFINITY);
        self.cells.release(mark);
        finish
    }

    /// When `agenda` (tasks apart from node `top`'s) would be done from node `top`: the
    /// latest end of the steps it adds, completing it depth first within [`NODES`]
    /// (infinite if they did not suffice); `None` if every way of completing it failed
    /// (or ended no earlier than the best plan). A probe whose step ends at `bound` or
    /// later (the best finish among the probes before it) stops there and gives that end:
    /// it cannot come first, and the rest of its descent would be wasted. The node's
    /// state, timelines and stack are as they were afterwards.
    fn descend(&mut self, top: usize, agenda: Agenda, bound: f64) -> Option<f64> {
        let frame = &self.frames[top];
        // Remembered outcomes hold while nothing prunes by a plan found and orders are
        // not perturbed.
        let memo = !self.config.improvement.improves() && self.restarts == 0;
        let key = self.probe_memo.key(frame.plan_len(), agenda.fingerprint(&self.cells));
        if memo && let Some(known) = self.probe_memo.get(key) {
            return known;
        }
        let (start, geometry) = (frame.plan_len(), frame.geometry.clone());
        let cursor = self.new_cursor(agenda, &geometry);
        let cells = self.cells.mark();
        let frame = &self.frames[top];
        let probe = Frame {
            checkpoint: frame.checkpoint,
            clock: frame.clock,
            geometry,
            agenda,
            cells,
            value: frame.value,
            cursor,
            steps: frame.steps,
            // Probes complete tasks alone, off the path: no loop check there.
            loop_check: false,
            descents: None,
        };
        let base = self.frames.len();
        self.frames.push(probe);
        let mut finish = Some(f64::INFINITY);
        // Whether `finish` is what the probe gives whatever the bound: not cut short.
        let mut exact = true;
        for n in 0..NODES {
            // A limit reached during probes ends them; the search stops at its next node.
            if n % 64 == 63 && self.stop_reason().is_some() {
                self.probe_stopped = true;
            }
            if self.probe_stopped {
                exact = false;
                break;
            }
            let Some(t) = self.frames.len().checked_sub(1).filter(|&t| t >= base) else {
                finish = None;
                break;
            };
            let frame = &self.frames[t];
            if frame.agenda.is_empty() {
                let steps = &self.steps[start..frame.plan_len()];
                finish = Some(steps.iter().map(|s| s.end).fold(0.0, f64::max));
                if memo {
                    self.remember_path(base, t);
                }
                break;
            }
            if self.advance(t).is_some() {
                exact = false;
                break;
            }
            // Steps keep their times once placed: the end of the step just added is a
            // lower bound of every finish below it.
            if let [.., parent, pushed] = &self.frames[t..]
                && pushed.steps > parent.steps
                && let Some(step) = self.steps.get(pushed.plan_len() - 1)
                && step.end >= bound
            {
                finish = Some(step.end);
                exact = false;
                break;
            }
        }
        if memo && exact {
            self.probe_memo.insert(key, finish);
        }
        while self.frames.len() > base {
            self.pop();
        }
        let frame = &self.frames[top];
        self.state.undo_to(frame.checkpoint);
        if let Some(timeline) = &mut self.timeline {
            timeline.undo_to(frame.clock);
        }
        finish
    }

    /// A probe reached a plan at frame `leaf`: every frame of its path from `base` is
    /// known to complete its own tasks as the rest of the path does (the first completion
    /// below it, in depth-first order), finishing at the latest end of the steps after it.
    fn remember_path(&mut self, base: usize, leaf: usize) {
        let mut latest = 0.0_f64;
        let mut next_len = self.frames[leaf].plan_len();
        for f in (base..=leaf).rev() {
            let frame = &self.frames[f];
            for step in &self.steps[frame.plan_len()..next_len] {
                latest = latest.max(step.end);
            }
            next_len = frame.plan_len();
            let key = self.probe_memo.key(frame.plan_len(), frame.agenda.fingerprint(&self.cells));
            self.probe_memo.insert(key, Some(latest));
        }
    }

    /// Makespan allocation of goals ([`SearchOrder::rank_candidates`](super::SearchOrder::rank_candidates) under
    /// [`Objective::Makespan`](super::Objective::Makespan)): a task under way (not one
    /// of the problem's own) goes on before another is started, in list order; when
    /// only the problem's own tasks may go next, they are probed and tried earliest
    /// finish first (with [`NODES`] per probe), when the node's first alternative is
    /// taken; a task whose probe does not complete goes last.
    pub(super) fn rank_by_time(&mut self, c: &mut Cursor, agenda: Agenda) {
        // A first candidate outside any unordered group (an empty route) is the only one.
        if self.lanes.candidates(c).first().is_none_or(|route| route.is_empty()) {
            c.all_candidates = true;
            return;
        }
        self.lanes.fill_candidates(c, agenda, &self.cells);
        c.all_candidates = true;
        let candidates = &mut self.lanes.candidates[c.cands.range()];
        if candidates.len() < 2 {
            return;
        }
        let (roots, cells) = (&self.roots, &self.cells);
        let own = |route: &Route| {
            agenda
                .task_at(cells, route)
                .is_some_and(|(t, _)| roots.iter().any(|r| std::ptr::eq(r.def, t.def) && r.args == t.args))
        };
        if candidates.iter().all(own) {
            c.rank_pending = self.probing < DEPTH;
        } else {
            candidates.sort_by_key(own);
        }
    }

    /// Orders node `top`'s candidates by probed finish time (see [`Search::rank_by_time`]).
    pub(super) fn probe_rank(&mut self, top: usize) {
        self.frames[top].cursor.rank_pending = false;
        let frame = &self.frames[top];
        let tasks: Vec<Task> = self
            .lanes
            .candidates(&frame.cursor)
            .iter()
            .filter_map(|route| Some(frame.agenda.task_at(&self.cells, route)?.0.clone()))
            .collect();
        self.probing += 1;
        let mut keyed = Vec::with_capacity(tasks.len());
        let mut best = f64::INFINITY;
        for (i, task) in tasks.into_iter().enumerate() {
            let mark = self.cells.mark();
            let agenda = Agenda::from_network(&mut self.cells, &Network::Task(task), Agenda::EMPTY);
            // A task the probe cannot complete alone goes last, not out: the probe may
            // have run out of nodes, and the other tasks may give it what it lacks (a
            // fact they add, a recharge on their way). Cutting the node here made the
            // search report "no plan" for a problem with plans (Rovers temporal p20,
            // goals unordered).
            let finish = self.descend(top, agenda, self.cut_at(best)).unwrap_or(f64::INFINITY);
            self.cells.release(mark);
            best = best.min(finish);
            keyed.push((finish, i as u32));
        }
        self.probing -= 1;
        self.perturb(&mut keyed);
        nearest_first(&mut keyed);
        let mut cursor = self.frames[top].cursor;
        let candidates = self.lanes.candidates(&cursor);
        let ranked = keyed.iter().map(|&(_, i)| candidates[i as usize].clone()).collect();
        self.lanes.set_candidates(&mut cursor, ranked);
        self.frames[top].cursor = cursor;
    }
}

/// Probes already made, while the search looks for its first plan. A probe's outcome
/// depends on the node's state and timelines, both fixed by the steps from the root, and
/// on the tasks probed; so it is keyed by a hash of the steps so far and the tasks'
/// fingerprint. The rank of a goal probes it whole, and the node that then takes it
/// probes its bindings, the first of which the goal's probe has already completed.
#[derive(Default)]
pub(super) struct ProbeMemo {
    /// `prefixes[i]`: a hash of the plan's first `i` steps (the search's path).
    prefixes: Vec<u64>,
    known: FxHashMap<(u64, u64), Option<f64>>,
}

impl ProbeMemo {
    /// Step `step` becomes the plan's step at `index` (the steps after it are gone).
    pub(super) fn step<Path>(&mut self, index: usize, step: &Step<Path>) {
        self.prefixes.truncate(index + 1);
        let before = self.prefix(index);
        let def = std::ptr::from_ref::<TaskDef>(step.def) as usize as u64;
        let hash = mix(before ^ hash_syms(mix(def), &step.binding));
        self.prefixes.resize(index + 1, 0);
        self.prefixes.push(hash);
    }

    fn prefix(&self, len: usize) -> u64 {
        self.prefixes.get(len).copied().unwrap_or(0)
    }

    fn key(&self, plan_len: usize, fingerprint: u64) -> (u64, u64) {
        (self.prefix(plan_len), fingerprint)
    }

    fn get(&self, key: (u64, u64)) -> Option<Option<f64>> {
        self.known.get(&key).copied()
    }

    fn insert(&mut self, key: (u64, u64), finish: Option<f64>) {
        self.known.insert(key, finish);
    }

    /// Forgets every probe (the search starts again from its root).
    pub(super) fn clear(&mut self) {
        self.prefixes.clear();
        self.known.clear();
    }
}

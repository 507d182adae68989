//! Where a node stands among its alternatives: which candidate task, which
//! decomposition, which binding; bindings are loaded (and, with advice, ordered) only
//! when their (candidate, decomposition) is reached.

use smallvec::SmallVec;

use super::advice::{measure, nearest_first};
use super::dead_end::Blocker;
use super::dfs::Frame;
use super::{MethodSemantics, Search};
use crate::network::{Agenda, Route};
use crate::path_planner::{Impossible, PathPlanner};
use crate::request::RequestKind;
use crate::task::{Bindings, Task, TaskBody};

/// Where a node stands in the enumeration of its alternatives.
#[derive(Default)]
pub(super) struct Cursor {
    pub(super) candidates: Vec<(Task, Route)>,
    /// Whether `candidates` holds every candidate of the agenda (else only its first).
    pub(super) all_candidates: bool,
    pub(super) cand: usize,
    /// The position of the decomposition being tried, in `decomp_order` if that is set
    /// (see [`Cursor::decomposition`]).
    pub(super) decomp: usize,
    /// The order to try the current candidate's decompositions in, when descent
    /// ordering ranked them ([`SearchConfig::descent_order`]); empty: their own order.
    ///
    /// [`SearchConfig::descent_order`]: super::SearchConfig::descent_order
    decomp_order: SmallVec<[u16; 8]>,
    /// Which ordering of descent ordering made `decomp_order` (see
    /// [`Search::load_ranked`]).
    ranked: u64,
    pub(super) bindings: Bindings,
    /// The order to try the loaded bindings in, when advice measured them.
    pub(super) order: Vec<u32>,
    /// Alternatives to try among the loaded bindings (fewer than them when advice pruned
    /// some).
    pub(super) count: usize,
    pub(super) next: usize,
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
    pub(super) fn current(&self) -> Option<(usize, usize, usize)> {
        let last = self.next.checked_sub(1)?;
        let binding = self.order.get(last).map_or(last, |&i| i as usize);
        Some((self.cand, self.decomposition(), binding))
    }

    /// The index, in its method, of the decomposition being tried.
    pub(super) fn decomposition(&self) -> usize {
        self.decomp_order.get(self.decomp).map_or(self.decomp, |&d| usize::from(d))
    }

    fn reset(&mut self, agenda: &Agenda) {
        self.candidates.clear();
        if let Some(first) = agenda.first_candidate() {
            // Room for one, not the four `extend` would make: most nodes never look at
            // another candidate, and a deep search keeps a cursor per level.
            self.candidates.reserve_exact(1);
            self.candidates.push(first);
        }
        self.all_candidates = false;
        self.cand = 0;
        self.decomp = 0;
        self.decomp_order.clear();
        self.order.clear();
        self.count = 0;
        self.next = 0;
        self.loaded = false;
        self.applicable = false;
        self.probe_pending = false;
        self.rank_pending = false;
    }
}

/// One alternative of a node: candidate task, decomposition, binding.
pub(super) struct Alternative {
    pub(super) cand: usize,
    pub(super) decomp: usize,
    pub(super) binding: usize,
}

impl<P: PathPlanner> Search<'_, P> {
    /// A cursor at the first alternative of a node with `agenda` in `geometry` (a spare
    /// one, reused).
    pub(super) fn new_cursor(&mut self, agenda: &Agenda, geometry: &P::Geometry) -> Cursor {
        let mut c = self.spare.pop().unwrap_or_default();
        c.reset(agenda);
        if self.config.rank_candidates && self.timeline.is_some() {
            self.rank_by_time(&mut c, agenda);
        } else if self.config.rank_candidates && self.config.advice {
            self.rank(&mut c, agenda, geometry);
        }
        c
    }

    /// The next alternative of `frame`, loading bindings as candidates and
    /// decompositions are reached. The state must be the frame's.
    pub(super) fn next_alternative(
        &mut self,
        frame: &mut Frame<P::Geometry>,
        depth: usize,
    ) -> Option<Alternative> {
        loop {
            let c = &mut frame.cursor;
            if c.cand >= c.candidates.len() && c.all_candidates {
                return None; // none (a probe may have given the node up)
            }
            if c.loaded {
                if c.next < c.count {
                    let binding = c.order.get(c.next).map_or(c.next, |&i| i as usize);
                    c.next += 1;
                    return Some(Alternative { cand: c.cand, decomp: c.decomposition(), binding });
                }
                c.loaded = false;
                let more_decompositions = match &c.candidates[c.cand].0.def.body {
                    TaskBody::Method(m) => {
                        c.decomp + 1 < m.decompositions.len()
                            && !(self.config.methods == MethodSemantics::FirstApplicable && c.applicable)
                    }
                    TaskBody::Operator(_) => false,
                };
                if more_decompositions {
                    c.decomp += 1;
                } else if self.config.commit_candidate && c.applicable {
                    // Committed to a task that could progress: no other goes first here.
                    c.all_candidates = true;
                    c.cand = c.candidates.len();
                    return None;
                } else {
                    c.cand += 1;
                    c.decomp = 0;
                    c.decomp_order.clear();
                    c.applicable = false;
                    if c.cand >= c.candidates.len() && !c.all_candidates {
                        c.all_candidates = true;
                        c.candidates.clear();
                        frame.agenda.candidates(&mut c.candidates);
                    }
                    if c.cand >= c.candidates.len() {
                        return None;
                    }
                }
            }
            self.load(frame, depth);
        }
    }

    /// Loads the bindings of the cursor's (candidate, decomposition).
    fn load(&mut self, frame: &mut Frame<P::Geometry>, depth: usize) {
        let c = &mut frame.cursor;
        let Some((task, _)) = c.candidates.get(c.cand) else {
            c.loaded = true;
            c.bindings.reset(0);
            return;
        };
        c.order.clear();
        c.next = 0;
        c.loaded = true;
        c.probe_pending = false;
        let mut last_decomposition = true;
        let mut ordered = false;
        let mut pruned: Option<Impossible> = None;
        let mut looping = false;
        // The memo of this node's state, shared with the decompositions below it.
        let descents = match &task.def.body {
            TaskBody::Method(_) if self.config.descent_order => {
                Some(frame.descents.get_or_insert_with(Default::default).clone())
            }
            _ => None,
        };
        match &task.def.body {
            TaskBody::Operator(op) => {
                c.bindings.reset(op.variables);
                (op.bindings)(&task.args, &self.state, &mut c.bindings);
            }
            TaskBody::Method(_)
                if frame.loop_check
                    && self.repeats_ancestor(
                        &frame.agenda,
                        frame.plan_len,
                        task,
                        &c.candidates[c.cand].1,
                    ) =>
            {
                // A loop: no decomposition of it is tried (and it is no dead end). It
                // counts as able to progress, so that a node committed to it
                // (`commit_candidate`) fails instead of starting the other tasks.
                c.bindings.reset(0);
                c.applicable = true;
                looping = true;
            }
            TaskBody::Method(m) => {
                if let Some(memo) = &descents
                    && c.decomp == 0
                    && c.decomp_order.is_empty()
                    && m.decompositions.len() > 1
                {
                    c.ranked = self.decomposition_order(memo, task, m, &mut c.decomp_order);
                }
                let decomp = c.decomposition();
                match m.decompositions.get(decomp) {
                    None => c.bindings.reset(0),
                    Some(d) => {
                        last_decomposition = c.decomp + 1 >= m.decompositions.len();
                        // Nearest a first action first; one that can never start is not
                        // tried (unless the decomposition has its own hint).
                        let by_descent = descents.is_some() && d.order_by.is_none();
                        if let Some(memo) = &descents {
                            let ranked = if c.decomp_order.is_empty() { 0 } else { c.ranked };
                            ordered = self.load_ranked(
                                memo,
                                task,
                                m,
                                decomp,
                                ranked,
                                by_descent,
                                &mut c.bindings,
                                &mut c.order,
                            );
                        } else {
                            c.bindings.reset(d.variables);
                            (d.bindings)(&task.args, &self.state, &mut c.bindings);
                        }
                        if by_descent {
                            // Ordered above (an empty order: all of them, in their own).
                        } else if let Some(order_by) =
                            d.order_by.filter(|_| c.bindings.len() > 1 && self.config.advice)
                        {
                            // Nearest first; a binding whose hint is unreachable is pruned.
                            // Minimising makespan, the bindings are then probed for when each
                            // would be done (nearest first breaks ties): the nearest robot may
                            // be the busiest.
                            c.probe_pending = self.timeline.is_some() && self.probing < super::probe::DEPTH;
                            let mut keyed: Vec<(f64, u32)> = Vec::with_capacity(c.bindings.len());
                            pruned = measure(
                                self.planner,
                                &mut self.stats,
                                &frame.geometry,
                                order_by,
                                &c.bindings,
                                &mut keyed,
                            );
                            self.perturb(&mut keyed);
                            nearest_first(&mut keyed);
                            c.order.extend(keyed.into_iter().map(|(_, i)| i));
                            ordered = true;
                        } else if let Some(timeline) = self.timeline.as_ref().filter(|_| c.bindings.len() > 1)
                        {
                            // Minimising makespan: the least busy robot first (allocation), and,
                            // when the task heads the agenda, each binding probed for when it
                            // would be done before the first is tried.
                            c.probe_pending = self.probing < super::probe::DEPTH;
                            let mut keyed: Vec<(f64, u32)> = (0..c.bindings.len())
                                .map(|i| {
                                    let busy = c.bindings.get(i).iter().map(|&s| timeline.robot_free(s));
                                    (busy.fold(0.0, f64::max), i as u32)
                                })
                                .collect();
                            self.perturb(&mut keyed);
                            keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
                            c.order.extend(keyed.into_iter().map(|(_, i)| i));
                            ordered = true;
                        } else if self.restarts > 0 && c.bindings.len() > 1 {
                            // No advice to follow: after a restart, bindings in a random order.
                            let mut keyed: Vec<(f64, u32)> =
                                (0..c.bindings.len()).map(|i| (0.0, i as u32)).collect();
                            self.perturb(&mut keyed);
                            nearest_first(&mut keyed);
                            c.order.extend(keyed.into_iter().map(|(_, i)| i));
                            ordered = true;
                        }
                    }
                }
            }
        }
        c.count = if ordered { c.order.len() } else { c.bindings.len() };
        if c.count > 0 {
            c.applicable = true;
        } else if let Some(reason) = pruned {
            let (task, plan_len) = (task.clone(), frame.plan_len);
            let blocker = Blocker::Geometry { request: RequestKind::Information, reason };
            self.note_dead_end(depth, &task, blocker, plan_len);
        } else if last_decomposition && !c.applicable && !looping && self.deeper(depth) {
            self.note_symbolic_dead_end(depth, task, c.decomposition(), frame.plan_len);
        }
    }
}

//! The depth-first loop: one frame per search node on an explicit stack, limits checked
//! as it goes, and the interleaved coupling (with branch and bound when improving).

use std::sync::atomic::Ordering;

use super::cursor::Cursor;
use super::expand::Expansion;
use super::outcome::{Failure, FailureKind, Solution};
use super::{Coupling, Search};
use crate::network::{Agenda, Mark};
use crate::path_planner::PathPlanner;
use crate::plan::{Plan, Step};
use crate::request::{ActionRef, SystemRequest};
use crate::schedule::{TimelineCheckpoint, instantaneous, schedule};
use crate::state::Checkpoint;
use crate::task::Args;

/// A search node: the state (as a trail checkpoint), the geometry, the task list, the
/// partial plan's length and cost, and where its alternatives stand.
pub(super) struct Frame<G> {
    pub(super) checkpoint: Checkpoint,
    /// The timelines' point (when the search keeps them).
    pub(super) clock: TimelineCheckpoint,
    pub(super) geometry: G,
    pub(super) agenda: Agenda,
    /// Where the cells made since this node was reached start (its agenda's, and those
    /// of the nodes above it): they go when it is popped.
    pub(super) cells: Mark,
    /// What the objective measures of the partial plan: its cost, or its makespan when
    /// the search keeps the timelines (a search minimising makespan prunes by nothing
    /// else, and one minimising cost keeps no makespan).
    pub(super) value: f64,
    pub(super) cursor: Cursor,
    /// The partial plan's length (see [`Frame::plan_len`]).
    pub(super) steps: u32,
    /// Whether this node's compound tasks get the loop check
    /// ([`Pruning::loop_check`]): the agenda's tasks carry the depth of the node
    /// whose decomposition introduced each, or [`ROOT_ORIGIN`], which the check follows
    /// up. Probes, off the search's path, are not checked.
    ///
    /// [`Pruning::loop_check`]: super::Pruning::loop_check
    /// [`ROOT_ORIGIN`]: crate::network::ROOT_ORIGIN
    pub(super) loop_check: bool,
    /// The descents computed in this node's state ([`DescentOrder`]),
    /// shared with the decompositions below it; `None` until first needed.
    ///
    /// [`DescentOrder`]: super::DescentOrder
    pub(super) descents: Option<super::descent::MemoId>,
}

impl<G> Frame<G> {
    /// The number of steps of the partial plan.
    pub(super) fn plan_len(&self) -> usize {
        self.steps as usize
    }
}

/// A plan's length as a frame keeps it: a plan of 2^32 steps would not fit in memory.
pub(super) fn steps(len: usize) -> u32 {
    u32::try_from(len).unwrap_or(u32::MAX)
}

/// What the depth-first search stopped on.
pub(super) enum Next<Path> {
    /// A plan (its steps; motions filled in only under interleaved coupling).
    Plan(Vec<Step<Path>>, f64),
    /// The search space is exhausted.
    Exhausted,
    /// A limit was hit, or a request was unsupported.
    Stopped(FailureKind),
}

impl<P: PathPlanner> Search<'_, P> {
    /// Interleaved coupling: geometry checked during the search; with `improve`, branch
    /// and bound over the plans found.
    pub(super) fn interleaved(mut self) -> Result<Solution<P::Path>, Failure> {
        let mut best = None;
        loop {
            match self.next_plan() {
                Next::Plan(steps, cost) => {
                    best = Some(Plan { steps, tree: std::mem::take(&mut self.tree) });
                    if !self.config.improvement.improves() {
                        return self.finish(best, None);
                    }
                    self.best_cost = cost;
                    self.restart_at = self.stats.nodes;
                }
                Next::Exhausted => return self.finish(best, None),
                Next::Stopped(kind) => return self.finish(best, Some(kind)),
            }
        }
    }

    /// Continues the depth-first search to its next plan.
    pub(super) fn next_plan(&mut self) -> Next<P::Path> {
        while let Some(top) = self.frames.len().checked_sub(1) {
            self.iterations += 1;
            if (self.iterations % 256 == 1
                || self.stats.nodes >= self.config.limits.node_limit
                || self.probe_stopped)
                && let Some(stop) = self.stop_reason()
            {
                return Next::Stopped(stop);
            }
            if self.restart_due() {
                self.restart();
                continue;
            }
            if self.frames[top].agenda.is_empty() {
                if !crate::problem::goal_holds(self.goal, self.state) {
                    // Every task is done but the goal is not reached: a dead end.
                    self.stats.backtracks += 1;
                    self.remember_failure(top);
                    self.pop();
                    continue;
                }
                self.stats.plans_found += 1;
                let frame = &self.frames[top];
                let bound = frame.value;
                // Interleaved and without branch and bound, the search ends at its first
                // plan: the steps are moved out (a hierarchical search may go on).
                let last = !self.config.improvement.improves() && self.coupling == Coupling::Interleaved;
                let steps = if last {
                    let mut steps = std::mem::take(&mut self.steps);
                    steps.truncate(frame.plan_len());
                    steps
                } else {
                    self.steps[..frame.plan_len()].to_vec()
                };
                if self.config.output.record_tree {
                    self.tree = self.tree(top);
                }
                self.pop();
                return Next::Plan(steps, bound);
            }
            if let Some(kind) = self.advance(top) {
                return Next::Stopped(kind);
            }
        }
        Next::Exhausted
    }

    /// Whether the search should start again from the root
    /// ([`Restarts`](super::Restarts)): improving
    /// under interleaved coupling, a plan in hand, and no better one for the interval.
    fn restart_due(&self) -> bool {
        self.restart_interval > 0
            && self.config.improvement.improves()
            && self.coupling == Coupling::Interleaved
            && self.best_cost.is_finite()
            && self.stats.nodes >= self.restart_at.saturating_add(self.restart_interval)
    }

    /// Starts again from the root, the best plan's bound kept, with perturbed orderings
    /// from now on and a longer interval before the next restart.
    fn restart(&mut self) {
        while !self.frames.is_empty() {
            self.pop();
        }
        self.state.undo_to(self.root);
        if let Some(timeline) = &mut self.timeline {
            timeline.undo_to(TimelineCheckpoint::default());
        }
        self.steps.clear();
        self.requests.clear();
        self.probe_memo.clear();
        self.restarts += 1;
        self.restart_at = self.stats.nodes;
        self.restart_interval = self.restart_interval.saturating_add(self.restart_interval / 2);
        tracing::debug!(target: "htn", restarts = self.restarts, best = self.best_cost, "restart");
        let (agenda, geometry) = (self.root_agenda, self.root_geometry.clone());
        let cursor = self.new_cursor(agenda, &geometry);
        let cells = self.cells.mark();
        self.frames.push(Frame {
            checkpoint: self.root,
            clock: TimelineCheckpoint::default(),
            geometry,
            agenda,
            cells,
            value: 0.0,
            cursor,
            steps: 0,
            loop_check: self.config.pruning.loop_check,
            descents: None,
        });
    }

    /// A uniform number in [0, 1) from the perturbations' generator.
    pub(super) fn uniform(&mut self) -> f64 {
        let mut x = self.rng;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.rng = x;
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    /// After a restart, shuffles advice's keys (`(value, index)`, about to be sorted
    /// nearest first) so that near values trade places: each becomes
    /// `(value + 1) * (1 + u)`, `u` uniform in [0, 1), which keeps far ones far. Before
    /// the first restart it leaves them as they are.
    pub(super) fn perturb(&mut self, keyed: &mut [(f64, u32)]) {
        if self.restarts == 0 {
            return;
        }
        for k in keyed.iter_mut() {
            let u = self.uniform();
            k.0 = (k.0 + 1.0) * (1.0 + u);
        }
    }

    /// One move of the depth-first search at node `top` (the top of the stack): the child
    /// of its next alternative pushed (unless pruned), or the node popped when it has
    /// none left; `Some` when the search must stop.
    pub(super) fn advance(&mut self, top: usize) -> Option<FailureKind> {
        self.state.undo_to(self.frames[top].checkpoint);
        if let Some(timeline) = &mut self.timeline {
            timeline.undo_to(self.frames[top].clock);
        }
        if self.frames[top].cursor.rank_pending {
            self.probe_rank(top);
        }
        let Some(mut alt) = self.next_alternative(top) else {
            self.stats.backtracks += 1;
            tracing::debug!(target: "htn", depth = top, "backtrack: no alternative left");
            self.remember_failure(top);
            self.pop();
            return None;
        };
        if self.frames[top].cursor.probe_pending {
            alt = self.probe_order(top, alt);
        }
        match self.expand(top, &alt) {
            Expansion::Child if self.known_failure() => {
                self.stats.backtracks += 1;
                self.pop();
                None
            }
            Expansion::Child => {
                self.stats.nodes += 1;
                self.stats.max_depth = self.stats.max_depth.max(self.frames.len() - 1);
                self.stats.peak_stack = self.stats.peak_stack.max(self.frames.len());
                None
            }
            Expansion::Pruned => None,
            Expansion::Stop(kind) => Some(kind),
        }
    }

    /// Pops the top frame.
    pub(super) fn pop(&mut self) {
        if let Some(frame) = self.frames.pop() {
            self.forget(&frame);
        }
    }

    /// Forgets what `frame`, the top frame just popped, made: its cursor's runs of the
    /// lanes, its cells, and its memo unless it shares the one of the frame below it.
    fn forget(&mut self, frame: &Frame<P::Geometry>) {
        self.lanes.truncate(&frame.cursor);
        self.cells.release(frame.cells);
        if let Some(memo) = frame.descents
            && self.frames.last().and_then(|below| below.descents) != Some(memo)
        {
            self.memos.release(memo);
        }
    }

    pub(super) fn stop_reason(&self) -> Option<FailureKind> {
        if self.stats.nodes >= self.config.limits.node_limit {
            return Some(FailureKind::NodeLimit(self.config.limits.node_limit));
        }
        if self.started.elapsed() >= self.config.limits.time_limit {
            return Some(FailureKind::TimeLimit(self.config.limits.time_limit));
        }
        if self.config.limits.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Some(FailureKind::Cancelled);
        }
        None
    }

    /// Ends the search: system requests for the plan's steps and the end, then the
    /// solution (`best`) or the failure (`stop`, else no plan).
    pub(super) fn finish(
        mut self,
        mut best: Option<Plan<P::Path>>,
        stop: Option<FailureKind>,
    ) -> Result<Solution<P::Path>, Failure> {
        // Interleaved steps kept on the timelines were placed as they were applied, as the
        // schedule would place them again; otherwise the plan is scheduled now.
        let timed = self.timeline.is_some() && self.coupling == Coupling::Interleaved;
        let separation = self.config.output.separation;
        if let Some(plan) = best.as_mut().filter(|p| !timed && !instantaneous(&p.steps, separation)) {
            // The search is over: its state goes back to the start to replay the plan.
            self.state.undo_to(self.root);
            schedule(&mut plan.steps, self.state, self.config.output.separation);
        }
        self.stats.elapsed = self.started.elapsed();
        self.stats.descents_kept = self.kept.borrow().served;
        if let Some(plan) = &best {
            for (index, step) in plan.steps.iter().enumerate() {
                let action = ActionRef { name: step.name, args: Args::from_slice(&step.args) };
                self.planner.system(&SystemRequest::NextStep { index, action });
            }
        }
        self.planner.system(&SystemRequest::Finalise { solved: best.is_some() });
        match best {
            Some(plan) => Ok(Solution {
                plan,
                stats: self.stats,
                complete: stop.is_none(),
                objects: self.objects.clone(),
            }),
            None => {
                let kind = stop.unwrap_or(FailureKind::NoPlan);
                // An unsupported request is not a dead end: the deepest point says nothing.
                let dead_end = match kind {
                    FailureKind::Unsupported { .. } => None,
                    _ => self.dead_end.map(|d| Box::new(d.report(self.objects))),
                };
                Err(Failure { kind, stats: self.stats, dead_end })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_without_geometry_stays_small() {
        // One per depth of the search: a deep search's stack is mostly frames.
        assert!(std::mem::size_of::<Cursor>() <= 64, "cursor of {} bytes", std::mem::size_of::<Cursor>());
        assert!(
            std::mem::size_of::<Frame<()>>() <= 112,
            "frame of {} bytes",
            std::mem::size_of::<Frame<()>>()
        );
    }
}

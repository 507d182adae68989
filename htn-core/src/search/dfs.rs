//! The depth-first loop: one frame per search node on an explicit stack, limits checked
//! as it goes, and the interleaved coupling (with branch and bound when improving).

use std::sync::atomic::Ordering;

use super::Search;
use super::cursor::Cursor;
use super::expand::Expansion;
use super::outcome::{Failure, FailureKind, Solution};
use crate::network::Agenda;
use crate::path_planner::PathPlanner;
use crate::plan::{Plan, Step};
use crate::request::{ActionRef, SystemRequest};
use crate::schedule::{TimelineCheckpoint, schedule};
use crate::state::Checkpoint;

/// A search node: the state (as a trail checkpoint), the geometry, the task list, the
/// partial plan's length and cost, and where its alternatives stand.
pub(super) struct Frame<G> {
    pub(super) checkpoint: Checkpoint,
    /// The timelines' point (when the search keeps them).
    pub(super) clock: TimelineCheckpoint,
    pub(super) geometry: G,
    pub(super) agenda: Agenda,
    pub(super) plan_len: usize,
    pub(super) cost: f64,
    /// The partial plan's makespan (when the search keeps the timelines).
    pub(super) makespan: f64,
    pub(super) cursor: Cursor,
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
                    if !self.config.improve {
                        return self.finish(best, None);
                    }
                    self.best_cost = cost;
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
            if (self.iterations % 256 == 1 || self.stats.nodes >= self.config.node_limit)
                && let Some(stop) = self.stop_reason()
            {
                return Next::Stopped(stop);
            }
            if self.frames[top].agenda.is_empty() {
                self.stats.plans_found += 1;
                let frame = &self.frames[top];
                let bound = if self.timeline.is_some() { frame.makespan } else { frame.cost };
                let steps = self.steps[..frame.plan_len].to_vec();
                if self.tree_root.is_some() {
                    self.tree = self.tree(top);
                }
                self.pop();
                return Next::Plan(steps, bound);
            }
            self.state.undo_to(self.frames[top].checkpoint);
            if let Some(timeline) = &mut self.timeline {
                timeline.undo_to(self.frames[top].clock);
            }
            let depth = top;
            let mut frame = match self.frames.pop() {
                Some(frame) => frame,
                None => break,
            };
            let alternative = self.next_alternative(&mut frame, depth);
            self.frames.push(frame);
            let Some(alt) = alternative else {
                self.stats.backtracks += 1;
                tracing::debug!(target: "htn", depth, "backtrack: no alternative left");
                self.pop();
                continue;
            };
            match self.expand(top, &alt) {
                Expansion::Child(child) => {
                    self.frames.push(child);
                    self.stats.nodes += 1;
                    self.stats.max_depth = self.stats.max_depth.max(self.frames.len() - 1);
                    self.stats.peak_stack = self.stats.peak_stack.max(self.frames.len());
                }
                Expansion::Pruned => {}
                Expansion::Stop(kind) => return Next::Stopped(kind),
            }
        }
        Next::Exhausted
    }

    /// Pops the top frame, keeping its cursor for reuse.
    pub(super) fn pop(&mut self) {
        if let Some(frame) = self.frames.pop() {
            self.spare.push(frame.cursor);
        }
    }

    fn stop_reason(&self) -> Option<FailureKind> {
        if self.stats.nodes >= self.config.node_limit {
            return Some(FailureKind::NodeLimit(self.config.node_limit));
        }
        if self.started.elapsed() >= self.config.time_limit {
            return Some(FailureKind::TimeLimit(self.config.time_limit));
        }
        if self.config.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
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
        if let Some(plan) = &mut best {
            // The search is over: its state goes back to the start to replay the plan.
            self.state.undo_to(self.root);
            schedule(&mut plan.steps, &mut self.state, self.config.separation);
        }
        self.stats.elapsed = self.started.elapsed();
        if let Some(plan) = &best {
            for (index, step) in plan.steps.iter().enumerate() {
                let action = ActionRef { name: step.name, args: step.args.clone() };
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

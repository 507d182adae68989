//! The hierarchical couplings: a task plan with geometry unchecked, then refinement
//! from its first action; on a refusal, the next task plan (or, with feedback, the task
//! search resumed at the refused action).

use super::apply::Channel;
use super::dead_end::Blocker;
use super::dfs::Next;
use super::outcome::{Failure, FailureKind, Solution};
use super::{Coupling, Search};
use crate::path_planner::PathPlanner;
use crate::plan::{Plan, Step};

/// Why a task plan could not be refined.
enum Unrefined {
    /// The geometry of this step was refused.
    At(usize),
    /// A request was unsupported: the search stops.
    Stop(FailureKind),
}

impl<P: PathPlanner> Search<'_, P> {
    /// Hierarchical couplings: task plans with geometry unchecked, then refinement.
    pub(super) fn hierarchical(mut self, geometry: P::Geometry) -> Result<Solution<P::Path>, Failure> {
        loop {
            match self.next_plan() {
                Next::Plan(mut steps, _) => match self.refine(&mut steps, geometry.clone()) {
                    Ok(()) => {
                        let tree = std::mem::take(&mut self.tree);
                        return self.finish(Some(Plan { steps, tree }), None);
                    }
                    Err(Unrefined::At(failed)) => {
                        if self.coupling == Coupling::HierarchicalWithFeedback {
                            self.resume_at(failed);
                        }
                    }
                    Err(Unrefined::Stop(kind)) => return self.finish(None, Some(kind)),
                },
                Next::Exhausted => return self.finish(None, None),
                Next::Stopped(kind) => return self.finish(None, Some(kind)),
            }
        }
    }

    /// Sends the plan's geometric requests in order, from the first action, and fills in
    /// the motions; else says which step's geometry is impossible.
    fn refine(&mut self, steps: &mut [Step<P::Path>], mut geometry: P::Geometry) -> Result<(), Unrefined> {
        for (i, step) in steps.iter_mut().enumerate() {
            let mut channel = Channel { planner: &mut *self.planner, stats: &mut self.stats, refusals: None };
            match channel.send(&geometry, &self.requests[i]) {
                Ok(moved) => {
                    step.add_motions(moved.approach, moved.during);
                    if let Some(next) = moved.geometry {
                        geometry = next;
                    }
                }
                Err(blocker) => {
                    if let Some(stop) = self.requests[i].unsupported(&blocker, self.objects) {
                        return Err(Unrefined::Stop(stop));
                    }
                    self.refinement_failed(i, blocker);
                    return Err(Unrefined::At(i));
                }
            }
        }
        Ok(())
    }

    fn refinement_failed(&mut self, step: usize, blocker: Blocker) {
        let depth = self.frames.len();
        if let Some(s) = self.steps.get(step) {
            let (name, args) = (s.name, s.args.clone());
            self.note_dead_end_of(depth, name, &args, blocker, step);
        }
    }

    /// Backtracks the task search to the node that chose step `step`, so that its next
    /// alternative is tried (the seed's "resume at that operator").
    fn resume_at(&mut self, step: usize) {
        let chose_it = (0..self.frames.len().saturating_sub(1))
            .rev()
            .find(|&i| self.frames[i].plan_len() == step && self.frames[i + 1].plan_len() == step + 1);
        if let Some(i) = chose_it {
            while self.frames.len() > i + 1 {
                self.pop();
            }
        }
    }
}

//! Which steps wait for which: the schedule says when each step may start, not why, so
//! the executive asks it. Step `j` waits for step `i` when starting `i` later moves `j`
//! as much (through a fact `j` reads that `i` makes true, a thing both use, its robot,
//! or a step between them). Dispatch then waits for exactly those, not for every step
//! the schedule happens to end before `j` starts (a robot's zero-time photo at 0 s does
//! not hold up another robot's drive at 0 s).

use std::collections::HashMap;

use super::{Executive, StepId, UNNAMED};

/// How much later a step is started to see what moves with it (s).
const PROBE: f64 = 1000.0;

impl Executive<'_> {
    /// Computes, for every step of the plan, the steps it waits for.
    pub(super) fn depend(&mut self) {
        let steps = &self.ex.plan.steps;
        let separation = self.ex.config().output.separation;
        let base: Vec<f64> =
            (0..steps.len()).map(|k| self.slots[k].start.unwrap_or(steps[k].start)).collect();
        let mut state = self.ex.mission().problem.state.clone();
        let waiting = htn_core::dependents(steps, &mut state, separation, &base, PROBE);
        let mut preds: HashMap<StepId, Vec<StepId>> = HashMap::new();
        for (i, after) in waiting.iter().enumerate().filter(|&(i, _)| self.slots[i].id != UNNAMED) {
            for &j in after {
                preds.entry(self.slots[j].id).or_default().push(self.slots[i].id);
            }
        }
        self.preds = preds;
    }

    /// Whether every step that the step at `j` waits for is complete.
    pub(super) fn ready(&self, j: usize) -> bool {
        let Some(preds) = self.preds.get(&self.slots[j].id) else { return true };
        preds.iter().all(|p| match self.slots.iter().position(|s| s.id == *p) {
            Some(i) => self.complete(i),
            // It left the plan (failed): its retry, if any, is a step of its own.
            None => true,
        })
    }
}

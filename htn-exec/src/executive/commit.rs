//! The committed prefix: steps move into it when dispatched, and out of it (back to the
//! front of what is pending) when they fail without their effects.

use geo_planner::RobotState;
use htn_core::Sym;

use super::{Executive, Slot, Status, StepId, StepView, UNNAMED};
use crate::{Executed, Ran, apply_effects};

impl Executive<'_> {
    /// Moves step `from` to `to` in the plan, its slot and the tree with it.
    fn move_step(&mut self, from: usize, to: usize) {
        if from == to {
            return;
        }
        let step = self.ex.plan.steps.remove(from);
        self.ex.plan.steps.insert(to, step);
        let slot = self.slots.remove(from);
        self.slots.insert(to, slot);
        let map = |i: usize| {
            if i == from {
                to
            } else if from < to && i > from && i <= to {
                i - 1
            } else if to < from && i >= to && i < from {
                i + 1
            } else {
                i
            }
        };
        self.ex.plan.tree = self.ex.plan.tree.iter().map(|c| c.remapped(&map)).collect();
    }

    /// Step `j` (pending) is dispatched at `t`: it joins the committed prefix, its
    /// effects taken to happen and its robot to end where its motions do.
    pub(super) fn commit(&mut self, j: usize, t: f64) {
        let to = self.ex.done;
        self.move_step(j, to);
        let step = self.ex.plan.steps[to].clone();
        let robot = self.robot_of(&step).and_then(|r| self.ex.geo.robot_index(r));
        let before = robot.and_then(|i| self.ex.poses.get(i).copied());
        if let (Some(i), Some(end)) = (robot, end_pose(&step)) {
            self.ex.poses[i] = end;
        }
        apply_effects(&step, &mut self.ex.state);
        let due = Some(t + (step.end - step.start).max(step.duration()));
        self.slots[to] = Slot { status: Status::Dispatched, start: Some(t), due, before, ..self.slots[to] };
        self.ex.done += 1;
    }

    /// Committed step `k` failed (or was stopped) without its effects at the clock, its
    /// robot standing at `pose` (if it has one): it leaves the prefix as `ran`, and a copy of it, with a
    /// new id given by the revision that follows, comes first among the pending steps.
    /// Returns the old id and the robot.
    pub(super) fn uncommit(&mut self, k: usize, pose: Option<RobotState>, ran: Ran) -> (StepId, Option<Sym>) {
        let step = self.ex.plan.steps[k].clone();
        let slot = self.slots[k];
        let robot = self.robot_of(&step);
        let view = StepView { status: Status::Failed, end: self.time, ..self.view(&step, &slot) };
        self.dropped.push(view);
        let start = slot.start.unwrap_or(self.time);
        self.ex.failure_to_mend |= ran == Ran::Failed;
        self.ex.executed.push(Executed { action: self.ex.name(&step), start, end: self.time, ran });
        let last = self.ex.done - 1;
        self.move_step(k, last);
        self.ex.done -= 1;
        self.slots[last] =
            Slot { id: UNNAMED, status: Status::Pending, start: None, end: None, due: None, before: None };
        if let Some(i) = robot.and_then(|r| self.ex.geo.robot_index(r))
            && let Some(pose) = pose
        {
            self.ex.poses[i] = pose;
        }
        self.recompute_state();
        (slot.id, robot)
    }

    /// The state the committed prefix reaches from the mission's initial state.
    fn recompute_state(&mut self) {
        let mut state = self.ex.mission().problem.state.clone();
        for step in &self.ex.plan.steps[..self.ex.done] {
            apply_effects(step, &mut state);
        }
        self.ex.state = state;
    }

    /// Whether the step at `i` counts as complete for those that wait for it: done, or
    /// failed after its effects (still in the prefix).
    pub(super) fn complete(&self, i: usize) -> bool {
        i < self.ex.done && matches!(self.slots[i].status, Status::Done | Status::Failed)
    }
}

/// Where `step`'s motions leave its robot.
pub(super) fn end_pose(step: &htn_core::Step<htn_geo::geometric::Trajectory>) -> Option<RobotState> {
    step.behaviour.as_ref().or(step.approach.as_ref()).map(|m| m.path.end)
}

//! Dispatch: which steps start now, with their trajectories.

use serde::{Deserialize, Serialize};

use super::{EPS, Executive, ExecutiveError, Status, StepId};
use htn_core::Step;
use htn_geo::geometric::Trajectory;

/// A step sent to its robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dispatch {
    /// The revision it belongs to.
    pub revision: u64,
    /// Its id (reports name it).
    pub step: StepId,
    /// Its robot ("" for a step no robot acts in).
    pub robot: String,
    /// The action as plans print it, object names in: `(photo picker cam1 shelf_end)`.
    pub action: String,
    /// Its start: the time it was dispatched (s).
    pub start: f64,
    /// Its expected end: its start plus its planned duration.
    pub end: f64,
    /// The motion, `[t, x, y, heading]`, from its start: the approach to the pose its
    /// attitude asks, then the behaviour leg (a straight constant-heading drive, say).
    pub trajectory: Vec<[f64; 4]>,
    /// The behaviour leg alone, `[t, x, y, heading]` (empty when the step has none).
    pub behaviour: Vec<[f64; 4]>,
}

impl Executive<'_> {
    /// Moves the clock to `t` and dispatches every step that may start: its scheduled
    /// start has come, every step it waits for is done, and its robot is free. Several robots may each get a step; a robot gets one at a time.
    pub fn dispatch(&mut self, t: f64) -> Result<Vec<Dispatch>, ExecutiveError> {
        self.advance(t)?;
        let mut out = Vec::new();
        if self.stopped.is_some() {
            return Ok(out);
        }
        // Each pass dispatches one step or stops: at most one pass per step, plus one.
        for _ in 0..=self.ex.plan.steps.len() {
            let Some(j) = (self.ex.done..self.ex.plan.steps.len()).find(|&j| self.may_start(j, t)) else {
                break;
            };
            self.commit(j, t);
            let i = self.ex.done - 1;
            out.push(self.dispatch_of(i));
        }
        Ok(out)
    }

    /// Whether pending step `j` may start at `t`.
    fn may_start(&self, j: usize, t: f64) -> bool {
        let steps = &self.ex.plan.steps;
        let step = &steps[j];
        if step.start > t + EPS {
            return false;
        }
        let robot = self.robot_of(step);
        let busy = |i: usize| {
            robot.is_some() && self.robot_of(&steps[i]) == robot && {
                let status = self.slots[i].status;
                status.in_flight() || (i >= self.ex.done && i < j)
            }
        };
        self.ready(j) && !(0..j).any(busy)
    }

    /// The message for the committed step at `i`.
    fn dispatch_of(&self, i: usize) -> Dispatch {
        let step = &self.ex.plan.steps[i];
        let slot = &self.slots[i];
        debug_assert_eq!(slot.status, Status::Dispatched);
        let start = slot.start.unwrap_or(self.time);
        let view = self.view(step, slot);
        let (trajectory, behaviour) = trajectory(step, start);
        Dispatch {
            revision: self.revision,
            step: slot.id,
            robot: view.robot.unwrap_or_default(),
            action: view.action,
            start,
            end: view.end,
            trajectory,
            behaviour,
        }
    }
}

/// `step`'s motions sampled at their points, timed from `start` (uniform speed along
/// each motion); the second list is the behaviour leg's part.
pub(super) fn trajectory(step: &Step<Trajectory>, start: f64) -> (Vec<[f64; 4]>, Vec<[f64; 4]>) {
    let mut all = Vec::new();
    let mut leg = Vec::new();
    let mut t0 = start;
    for (is_leg, m) in [(false, &step.approach), (true, &step.behaviour)] {
        let Some(m) = m else { continue };
        let pts = &m.path.points;
        let total: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        let mut along = 0.0;
        for (k, p) in pts.iter().enumerate() {
            if k > 0 {
                along += (pts[k] - pts[k - 1]).norm();
            }
            let heading = match pts.get(k + 1) {
                Some(q) if (q - p).norm() > 1e-12 => (q.y - p.y).atan2(q.x - p.x),
                _ => m.path.end.pose.heading,
            };
            let t = if total > 0.0 { t0 + m.duration * along / total } else { t0 };
            let row = [t, p.x, p.y, heading];
            all.push(row);
            if is_leg {
                leg.push(row);
            }
        }
        t0 += m.duration;
    }
    (all, leg)
}

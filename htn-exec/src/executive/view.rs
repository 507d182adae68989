//! The plan in time and space, for a picture of it: every step with its motion, the
//! steps it waits for and the things it shares with them.

use serde::{Deserialize, Serialize};

use super::dispatch::trajectory;
use super::{Executive, StepId, StepView};

/// One step of the plan, drawn: its view, its motion, what it waits for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannedStep {
    /// The step as the protocol lists it (id, robot, action, status, start, end).
    #[serde(flatten)]
    pub view: StepView,
    /// Its motion, `[t, x, y, heading]`, timed from its start (as a dispatch sends it;
    /// empty for a step that does not move, or that left the plan).
    pub trajectory: Vec<[f64; 4]>,
    /// The steps it waits for (the schedule holds it until they are done).
    pub waits: Vec<StepId>,
    /// The objects it has in common with a step of another robot it waits for (a place,
    /// a tool): what makes it wait, by name.
    pub shared: Vec<String>,
}

impl Executive<'_> {
    /// Every step, as [`Executive::steps`] orders them, with its motion and its waits.
    pub fn planned(&self) -> Vec<PlannedStep> {
        let steps = &self.ex.plan.steps;
        let objects = &self.ex.mission().problem.objects;
        let mut out: Vec<PlannedStep> = steps
            .iter()
            .zip(&self.slots)
            .map(|(s, slot)| {
                let view = self.view(s, slot);
                let (trajectory, _) = trajectory(s, view.start);
                let waits = self.preds.get(&slot.id).cloned().unwrap_or_default();
                let robot = self.robot_of(s);
                let mut shared: Vec<String> = Vec::new();
                for w in &waits {
                    let Some(i) = self.slots.iter().position(|o| o.id == *w) else { continue };
                    let other = &steps[i];
                    if self.robot_of(other) == robot {
                        continue;
                    }
                    for a in s.args.iter().filter(|a| other.args.contains(a)) {
                        let name = objects.name(*a).to_owned();
                        if self.ex.geo.robot_index(*a).is_none() && !shared.contains(&name) {
                            shared.push(name);
                        }
                    }
                }
                PlannedStep { view, trajectory, waits, shared }
            })
            .collect();
        out.extend(self.dropped.iter().map(|v| PlannedStep {
            view: v.clone(),
            trajectory: Vec::new(),
            waits: Vec::new(),
            shared: Vec::new(),
        }));
        out
    }
}

//! Revisions: after each change the monitor checks the rest of the plan, the repair
//! mends it, and the new plan is numbered and told apart from the old one by step ids.

use serde::{Deserialize, Serialize};

use htn_core::{Step, Sym};
use htn_geo::geometric::Trajectory;

use super::{Executive, Slot, Status, StepId, UNNAMED};
use crate::{Strategy, monitor, planner_like, repair};

/// A new plan: which pending steps it kept, removed and added, and why.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Revision {
    /// Its number: 1 for the first repair, then one more each time.
    pub revision: u64,
    /// The pending steps it keeps (same action and arguments; their ids stay).
    pub kept: Vec<StepId>,
    /// The steps it drops: pending ones the repair replaced, and steps in flight that
    /// failed or that the change stopped.
    pub removed: Vec<StepId>,
    /// The new steps, with new ids.
    pub added: Vec<StepId>,
    /// Share of the pending steps kept (1 when none were pending).
    pub stability: f64,
    /// The robots whose steps it changes (removed, added, or kept with new motions),
    /// by name, sorted: the others' steps in flight and to come go on untouched.
    pub robots: Vec<String>,
    /// What broke and what was done, in words.
    pub explanation: String,
    /// The new tasks dropped because not all fit, the least worth first (as plans print
    /// tasks: `(photo_at D)`); they are no longer goals of the mission.
    pub goals_dropped: Vec<String>,
    /// Whether the new plan passed the independent check (every remaining step replayed
    /// from the committed state on a fresh path planner of the current world, its
    /// motions free, every goal covered), as [`repair::check`] says.
    pub valid: bool,
}

/// What a change led to.
#[derive(Clone, Debug, PartialEq)]
pub enum Revised {
    /// A new revision.
    Revision(Revision),
    /// Nothing mends the plan: the mission stops (what ran stays).
    Failed {
        /// Why, in words.
        reason: String,
    },
}

/// The mission is over: every step done.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Finished {
    /// The last revision.
    pub revision: u64,
    /// The clock.
    pub time: f64,
    /// When the last step ended (s).
    pub makespan: f64,
}

impl Executive<'_> {
    /// Monitors and mends the plan after `what` (the steps of `gone`, with their robots,
    /// left it), and publishes the result.
    pub(super) fn revise(&mut self, what: &str, gone: Vec<(StepId, Option<Sym>)>) -> Revised {
        if let Some(reason) = &self.stopped {
            return Revised::Failed { reason: reason.clone() };
        }
        let done = self.ex.done;
        // The pending steps that had ids (a failed step's retry has none yet).
        let old: Vec<(StepId, Step<Trajectory>)> = self.slots[done..]
            .iter()
            .map(|s| s.id)
            .zip(self.ex.plan.steps[done..].iter().cloned())
            .filter(|(id, _)| *id != UNNAMED)
            .collect();
        // When compared, replanning and the repair each get a fresh path planner of the
        // current world: neither is answered from the other's history.
        let compared = if self.ex.compare {
            let fresh = |ex: &crate::Executor<'_>| planner_like(&ex.geo, &ex.world, &ex.mission().problem);
            match fresh(&self.ex) {
                Ok(geo) => {
                    self.ex.geo = geo;
                    let steps = self.ex.remaining().to_vec();
                    let replan = repair::measure_replan(&mut self.ex, &steps);
                    if let Ok(geo) = fresh(&self.ex) {
                        self.ex.geo = geo;
                    }
                    Some(replan)
                }
                Err(_) => None,
            }
        } else {
            None
        };
        let watching = std::time::Instant::now();
        let watch = monitor::watch(&mut self.ex);
        // The monitor's replay already re-asked what the world changed: when the repair
        // keeps its result, that work is the repair's, so it is counted in.
        let watched = watching.elapsed();
        let mut mended = repair::repair(&mut self.ex, &watch);
        self.ex.failure_to_mend = false;
        mended.replan = compared;
        mended.elapsed += watched;
        self.ex.fresh.clear();
        if mended.strategy == Strategy::Impossible {
            let reason = format!("{what}: {}", mended.explanation);
            self.stopped = Some(reason.clone());
            self.repairs.push(mended);
            self.keep_latest_repairs();
            return Revised::Failed { reason };
        }
        // Ids: a new pending step takes the id of the first old one with its action and
        // arguments, once; the others are new.
        let mut left: Vec<Option<&(StepId, Step<Trajectory>)>> = old.iter().map(Some).collect();
        let (mut kept, mut added, mut robots) = (Vec::new(), Vec::new(), Vec::new());
        let mut slots = Vec::new();
        let fresh_from = self.next_id;
        let mut next = fresh_from;
        for step in &self.ex.plan.steps[done..] {
            let robot = self.robot_of(step);
            let found =
                left.iter_mut().find(|o| o.is_some_and(|(_, s)| s.name == step.name && s.args == step.args));
            let id = match found.and_then(Option::take) {
                Some((id, s)) => {
                    kept.push(*id);
                    if s.approach != step.approach || s.behaviour != step.behaviour {
                        robots.extend(robot);
                    }
                    *id
                }
                None => {
                    next += 1;
                    added.push(StepId(next - 1));
                    robots.extend(robot);
                    StepId(next - 1)
                }
            };
            slots.push(Slot { id, status: Status::Pending, start: None, end: None, due: None, before: None });
        }
        self.next_id = next;
        let stopped: Vec<String> = self
            .dropped
            .iter()
            .filter(|v| gone.iter().any(|(id, _)| *id == v.step))
            .map(|v| v.action.clone())
            .collect();
        let mut explanation = format!("{what}: ");
        if !stopped.is_empty() {
            explanation += &format!("stopped in flight: {}; ", stopped.join(", "));
        }
        explanation += &mended.explanation;
        let mut removed = Vec::new();
        for (id, robot) in gone {
            removed.push(id);
            robots.extend(robot);
        }
        for (id, s) in left.into_iter().flatten() {
            removed.push(*id);
            robots.extend(self.robot_of(s));
        }
        self.slots.truncate(done);
        self.slots.extend(slots);
        self.reschedule();
        self.depend();
        let objects = &self.ex.mission().problem.objects;
        let mut robots: Vec<String> = robots.into_iter().map(|r| objects.name(r).to_owned()).collect();
        robots.sort();
        robots.dedup();
        self.revision += 1;
        let revision = Revision {
            revision: self.revision,
            kept,
            removed,
            added,
            stability: mended.stability,
            robots,
            explanation,
            goals_dropped: mended.dropped.clone(),
            valid: mended.valid.is_ok(),
        };
        self.repairs.push(mended);
        self.keep_latest_repairs();
        Revised::Revision(revision)
    }

    /// Places the plan on the timelines again: committed steps from when they were
    /// dispatched, pending ones from now.
    fn reschedule(&mut self) {
        let separation = self.ex.config().output.separation;
        let not_before: Vec<f64> = self.slots.iter().map(|s| s.start.unwrap_or(self.time)).collect();
        let mut state = self.ex.mission().problem.state.clone();
        htn_core::schedule::schedule_after(&mut self.ex.plan.steps, &mut state, separation, &not_before);
    }

    /// Once every step is done (or failed after its effects) and no goal is left: the
    /// mission's end.
    pub fn finished(&self) -> Option<Finished> {
        let all = (0..self.slots.len()).all(|i| self.complete(i));
        if self.stopped.is_some() || !all || !self.ex.covers_goals() {
            return None;
        }
        let makespan = self.slots.iter().filter_map(|s| s.end).fold(0.0, f64::max);
        Some(Finished { revision: self.revision, time: self.time, makespan })
    }
}

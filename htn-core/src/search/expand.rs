//! The child of a node for one alternative: a method's decomposition replaces its task
//! by its subtasks; an operator's step (see [`apply`](super::apply)) moves the robot and
//! changes the state.

use std::fmt;

use smallvec::SmallVec;

use super::apply::{Channel, Refused, StepRequests, operator_step};
use super::cursor::{Alternative, Cursor};
use super::dfs::Frame;
use super::outcome::FailureKind;
use super::{Coupling, Search};
use crate::network::{Agenda, NetworkBuilder};
use crate::path_planner::PathPlanner;
use crate::schedule::Timeline;
use crate::symbol::{Objects, Sym};
use crate::task::TaskBody;

/// Object names of a binding, for traces.
struct DisplaySyms<'a>(&'a [Sym], &'a Objects);

impl fmt::Debug for DisplaySyms<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.0.iter().map(|&s| self.1.name(s))).finish()
    }
}

/// What expanding one alternative gave.
pub(super) enum Expansion {
    /// A child node, pushed onto the stack (made in place there, not moved).
    Child,
    /// None: the geometry was refused, or the step cannot beat the best plan.
    Pruned,
    /// The search must stop (an unsupported request).
    Stop(FailureKind),
}

impl<P: PathPlanner> Search<'_, P> {
    /// The child of node `top` for alternative `alt`, pushed.
    pub(super) fn expand(&mut self, top: usize, alt: &Alternative) -> Expansion {
        // The child's cells start here: they go when it is popped (or not pushed).
        let cells = self.cells.mark();
        let frame = &self.frames[top];
        let Some((task, route)) = self.lanes.task(&frame.cursor, alt.cand, frame.agenda, &self.cells) else {
            return Expansion::Pruned;
        };
        // Owned: the child's cells are made while the task is needed.
        let (task, route) = (task.clone(), route.clone());
        let sequential = self.config.pruning.sequential;
        let binding: SmallVec<[Sym; 16]> =
            SmallVec::from_slice(self.lanes.binding(&frame.cursor, alt.binding));
        let mut child = match &task.def.body {
            TaskBody::Method(m) => {
                let decomposition = &m.decompositions[alt.decomp];
                tracing::debug!(
                    target: "htn",
                    depth = top,
                    task = %task.display(self.objects),
                    decomposition = decomposition.label,
                    binding = ?DisplaySyms(&binding, self.objects),
                    "decompose"
                );
                let mut builder = NetworkBuilder::new();
                (decomposition.subtasks)(&binding, &mut builder);
                // The subtasks' cells are built onto the task's tail, with no copy, each
                // marked as introduced here (the loop check follows that up).
                let agenda = frame.agenda.replace_by(&mut self.cells, &route, sequential, |cells, tail| {
                    builder.take_onto_from(cells, tail, top as u32)
                });
                Frame {
                    checkpoint: frame.checkpoint,
                    clock: frame.clock,
                    geometry: frame.geometry.clone(),
                    agenda,
                    cells,
                    value: frame.value,
                    cursor: Cursor::default(),
                    steps: frame.steps,
                    loop_check: frame.loop_check,
                    // No step: the same state, so the same descents.
                    descents: frame.descents,
                }
            }
            TaskBody::Operator(op) => {
                let interleaved = self.coupling == Coupling::Interleaved;
                let mut channel = Channel {
                    planner: &mut *self.planner,
                    stats: &mut self.stats,
                    refusals: Some(&mut self.refusals),
                };
                let send = interleaved.then_some((&mut channel, &frame.geometry));
                let requests = StepRequests::of(op, task.def.name, &task.args, &binding);
                let applied = match operator_step(
                    task.def,
                    op,
                    &task.args,
                    &binding,
                    &requests,
                    send,
                    self.objects,
                ) {
                    Ok(applied) => applied,
                    Err(Refused::Unsupported(stop)) => {
                        tracing::debug!(target: "htn", depth = top, task = %task.display(self.objects), ?stop, "unsupported");
                        return Expansion::Stop(stop);
                    }
                    Err(Refused::Blocked(blocker)) => {
                        tracing::debug!(target: "htn", depth = top, task = %task.display(self.objects), ?blocker, "refused");
                        let plan_len = frame.plan_len();
                        self.note_dead_end(top, &task, blocker, plan_len);
                        return Expansion::Pruned;
                    }
                };
                let mut step = applied.step;
                // Minimising makespan, the frames keep it instead of the cost, which
                // nothing then reads.
                let total = self.frames[top].value + step.cost;
                if self.timeline.is_none() && self.config.improvement.improves() && total >= self.best_cost {
                    return Expansion::Pruned;
                }
                tracing::debug!(target: "htn", depth = top, action = %task.display(self.objects), cost = step.cost, "apply");
                if self.timeline.is_some() {
                    step.action_duration = op.duration.map_or(0.0, |d| d(&binding, self.state));
                }
                op.effects_of(&binding, self.state, &mut self.effects);
                let mut makespan = 0.0;
                if let Some(timeline) = &mut self.timeline {
                    // On the state before the step: what it uses held then.
                    self.scratch.place(timeline, &mut step, &self.effects, self.state);
                    makespan = timeline.makespan();
                }
                self.effects.apply(self.state);
                if self.timeline.is_some() {
                    // The state and timelines go back to the frame's on the next alternative.
                    if self.config.improvement.improves() && makespan >= self.best_cost {
                        return Expansion::Pruned;
                    }
                }
                let frame = &self.frames[top];
                let geometry = applied.geometry.unwrap_or_else(|| frame.geometry.clone());
                if let Some(bound) =
                    self.bound.filter(|_| self.config.improvement.improves() && self.best_cost.is_finite())
                    && total + bound.at(self.state, &geometry) >= self.best_cost
                {
                    // Every completion costs at least the best plan's: not worth trying.
                    return Expansion::Pruned;
                }
                self.steps.truncate(frame.plan_len());
                self.probe_memo.step(frame.plan_len(), &step);
                self.steps.push(step);
                // Interleaved steps are never refined: their requests need no keeping.
                if !interleaved {
                    self.requests.truncate(frame.plan_len());
                    self.requests.push(requests);
                }
                let agenda = frame.agenda.replace_with(&mut self.cells, &route, Agenda::EMPTY, sequential);
                Frame {
                    checkpoint: self.state.checkpoint(),
                    clock: self.timeline.as_ref().map(Timeline::checkpoint).unwrap_or_default(),
                    geometry,
                    agenda,
                    cells,
                    value: if self.timeline.is_some() { makespan } else { total },
                    cursor: Cursor::default(),
                    steps: super::dfs::steps(self.steps.len()),
                    loop_check: frame.loop_check,
                    descents: None,
                }
            }
        };
        child.cursor = self.new_cursor(child.agenda, &child.geometry);
        self.frames.push(child);
        Expansion::Child
    }
}

//! Plans and search statistics.

use std::fmt;
use std::time::Duration;

use crate::path_planner::Motion;
use crate::symbol::{Objects, Sym};
use crate::task::{Args, DisplayTask, Task, TaskDef};

/// One primitive action of a plan, with the motions its geometry required.
#[derive(Clone, Debug)]
pub struct Step<Path> {
    /// The operator's definition.
    pub def: &'static TaskDef,
    /// The operator's name.
    pub name: &'static str,
    /// Its arguments.
    pub args: Args,
    /// The binding the search chose: the operator's parameters (the arguments), then the
    /// variables its precondition binds, in order of appearance. Operators with free
    /// variables (a viewpoint, a tool) may have several bindings for the same
    /// arguments; this is the one whose requests and effects the step stands for, and
    /// the one a replay ([`optimise`](crate::optimise)) uses.
    pub binding: Args,
    /// The step's cost: the operator's cost plus its motions' costs.
    pub cost: f64,
    /// The motion to the pose satisfying the attitude preconditions, if any.
    pub approach: Option<Motion<Path>>,
    /// The motion while the action runs (behaviour preconditions), if any.
    pub behaviour: Option<Motion<Path>>,
    /// The operator's own duration (its `duration:`), seconds, beyond its motions'.
    pub action_duration: f64,
    /// When the step starts, seconds from the plan's start (see
    /// [`schedule`](mod@crate::schedule)): steps of different robots overlap.
    pub start: f64,
    /// When it ends: its start plus its motions' and its own duration.
    pub end: f64,
}

impl<Path: PartialEq> PartialEq for Step<Path> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.def, other.def)
            && self.args == other.args
            && self.binding == other.binding
            && self.cost == other.cost
            && self.approach == other.approach
            && self.behaviour == other.behaviour
            && self.action_duration == other.action_duration
            && self.start == other.start
            && self.end == other.end
    }
}

impl<Path> Step<Path> {
    /// `def(args)` under `binding`, costing `cost`, with no motion yet.
    pub(crate) fn unmoved(def: &'static TaskDef, args: Args, binding: &[Sym], cost: f64) -> Self {
        Self {
            def,
            name: def.name,
            args,
            binding: Args::from_slice(binding),
            cost,
            approach: None,
            behaviour: None,
            action_duration: 0.0,
            start: 0.0,
            end: 0.0,
        }
    }

    /// Adds the motions that satisfied the step's requests, and their costs.
    pub(crate) fn add_motions(&mut self, approach: Option<Motion<Path>>, behaviour: Option<Motion<Path>>) {
        // Summed in this order, so that a step's cost is the same float however it was
        // found (interleaved, refined or replayed).
        self.cost = self.cost
            + approach.as_ref().map_or(0.0, |m| m.cost)
            + behaviour.as_ref().map_or(0.0, |m| m.cost);
        self.approach = approach;
        self.behaviour = behaviour;
    }

    /// The step as `(name arg ...)`, with object names.
    pub fn display<'a>(&'a self, objects: &'a Objects) -> impl fmt::Display + 'a {
        DisplayTask { name: self.name, args: &self.args, objects }
    }

    /// Distance travelled during the step.
    pub fn length(&self) -> f64 {
        self.approach.iter().chain(&self.behaviour).map(|m| m.length).sum()
    }

    /// Duration of the step's motions.
    pub fn duration(&self) -> f64 {
        self.approach.iter().chain(&self.behaviour).map(|m| m.duration).sum()
    }
}

/// A plan: the primitive actions in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan<Path> {
    /// The actions.
    pub steps: Vec<Step<Path>>,
    /// Which decomposition produced which steps: the problem's tasks in the order the
    /// search took them, each a step (a primitive task) or the method's decomposition
    /// with its own children. Empty unless
    /// [`PlanOutput::record_tree`](crate::PlanOutput::record_tree) asked for it.
    pub tree: Vec<TreeChild>,
}

/// A child in a plan's decomposition tree.
#[derive(Clone, Debug, PartialEq)]
pub enum TreeChild {
    /// A primitive task: the index of its step in [`Plan::steps`].
    Step(usize),
    /// A compound task and the decomposition that refined it (boxed: a plan's tree has
    /// a step for most children, and a node is fourteen times a step's size).
    Node(Box<TreeNode>),
}

/// A compound task of a plan and the decomposition the search chose for it (what HDDL's
/// plan format writes `id task -> method children`).
#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    /// The task.
    pub task: Task,
    /// The label of the decomposition applied (`nearest_camera`).
    pub decomposition: &'static str,
    /// The decomposition's binding: the method's parameters, then its variables.
    pub binding: Args,
    /// Its subtasks, in the order the search took them.
    pub children: Vec<TreeChild>,
}

impl TreeChild {
    /// Appends the indices of the steps below (or at) this child, in tree order.
    pub fn steps_into(&self, out: &mut Vec<usize>) {
        match self {
            TreeChild::Step(i) => out.push(*i),
            TreeChild::Node(n) => n.children.iter().for_each(|c| c.steps_into(out)),
        }
    }

    /// The same child with every step index `i` replaced by `map(i)` (after the plan's
    /// steps were reordered).
    pub fn remapped(&self, map: &impl Fn(usize) -> usize) -> TreeChild {
        match self {
            TreeChild::Step(i) => TreeChild::Step(map(*i)),
            TreeChild::Node(n) => TreeChild::Node(Box::new(TreeNode {
                task: n.task.clone(),
                decomposition: n.decomposition,
                binding: n.binding.clone(),
                children: n.children.iter().map(|c| c.remapped(map)).collect(),
            })),
        }
    }
}

impl TreeNode {
    /// The indices of the steps below this node, in tree order.
    pub fn steps(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.children.iter().for_each(|c| c.steps_into(&mut out));
        out
    }
}

impl<Path> Plan<Path> {
    /// Number of actions.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether the plan has no action.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// Sum of the steps' costs.
    pub fn cost(&self) -> f64 {
        self.steps.iter().map(|s| s.cost).sum()
    }

    /// Total distance travelled.
    pub fn length(&self) -> f64 {
        self.steps.iter().map(Step::length).sum()
    }

    /// When the last step ends, seconds: the plan's duration with its robots acting in
    /// parallel (steps carry their [`Step::start`] and [`Step::end`]).
    pub fn makespan(&self) -> f64 {
        self.steps.iter().map(|s| s.end).fold(0.0, f64::max)
    }

    /// The sum of the steps' durations: the plan's duration were its steps done one
    /// after the other.
    pub fn sequential_duration(&self) -> f64 {
        self.steps.iter().map(|s| s.end - s.start).sum()
    }

    /// One `(name arg ...)` per line.
    pub fn display<'a>(&'a self, objects: &'a Objects) -> impl fmt::Display + 'a {
        DisplayPlan { plan: self, objects }
    }
}

struct DisplayPlan<'a, Path> {
    plan: &'a Plan<Path>,
    objects: &'a Objects,
}

impl<Path> fmt::Display for DisplayPlan<'_, Path> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for step in &self.plan.steps {
            writeln!(f, "{}", step.display(self.objects))?;
        }
        Ok(())
    }
}

/// What a search did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Search nodes created: (state, task list) pairs expanded.
    pub nodes: u64,
    /// Nodes abandoned after every alternative failed.
    pub backtracks: u64,
    /// Attitude requests sent to the path planner.
    pub attitude_requests: u64,
    /// Behaviour requests sent.
    pub behaviour_requests: u64,
    /// Information requests sent.
    pub information_requests: u64,
    /// Requests the path planner refused.
    pub impossible: u64,
    /// Plans found (more than one when improving).
    pub plans_found: u64,
    /// Deepest node reached.
    pub max_depth: usize,
    /// Most nodes held on the search stack at once.
    pub peak_stack: usize,
    /// Descents that descent ordering took from an exploration kept from an earlier
    /// state instead of exploring again
    /// ([`DescentOrder::Kept`](crate::search::DescentOrder::Kept)).
    pub descents_kept: u64,
    /// Wall time of the search.
    pub elapsed: Duration,
}

impl Stats {
    /// Planning requests sent (attitude and behaviour).
    pub fn planning_requests(&self) -> u64 {
        self.attitude_requests + self.behaviour_requests
    }
}

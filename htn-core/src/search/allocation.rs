//! An allocation to follow: which robot the search tries first for which task, as a
//! fleet allocator (`htn-fleet`) decided it. The task is still decomposed by the
//! domain's methods and its requests still asked; only the order of a method's
//! bindings changes (the assigned robot's first, the others after, in their own
//! order), so a task whose robot cannot do it goes to another rather than failing.

use std::collections::HashMap;

use crate::symbol::{Args, Sym};
use crate::task::Task;

/// Which robot to try first for which task (by the task's name and arguments).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Allocation {
    robots: HashMap<(&'static str, Args), Sym>,
}

impl Allocation {
    /// An allocation that assigns nothing.
    pub fn new() -> Self {
        Self::default()
    }

    /// `robot` first for `task` (a later call for the same task replaces it).
    pub fn assign(&mut self, task: &Task, robot: Sym) {
        self.robots.insert((task.def.name, task.args.clone()), robot);
    }

    /// The robot assigned to `task`, if any (its arguments copied inline, not on the
    /// heap: the search asks at every expansion of a method).
    pub fn robot_for(&self, task: &Task) -> Option<Sym> {
        self.robots.get(&(task.def.name, task.args.clone())).copied()
    }

    /// How many tasks are assigned.
    pub fn len(&self) -> usize {
        self.robots.len()
    }

    /// Whether no task is assigned.
    pub fn is_empty(&self) -> bool {
        self.robots.is_empty()
    }
}

//! The loop check ([`SearchConfig::loop_check`](super::SearchConfig::loop_check)): whether
//! a compound task repeats an ancestor of its own, in the same state.

use super::Search;
use crate::network::{Agenda, Cells, ROOT_ORIGIN, Route};
use crate::path_planner::PathPlanner;
use crate::task::Task;

/// The origin (the introducing node's depth) of the task at `route` in `agenda`.
fn origin(cells: &Cells, agenda: Agenda, route: &Route) -> Option<u32> {
    agenda.task_at(cells, route).map(|(_, origin)| origin)
}

fn same(a: &Task, b: &Task) -> bool {
    std::ptr::eq(a.def, b.def) && a.args == b.args
}

impl<P: PathPlanner> Search<'_, P> {
    /// Whether `task`, at `route` of `agenda`, at a node whose
    /// partial plan has `plan_len` steps, has an ancestor that is the same task and was
    /// decomposed after the last of those steps (so in the same state). Walks up the
    /// decomposition tree through the nodes that introduced each ancestor, and stops at
    /// the first one reached by a step.
    pub(super) fn repeats_ancestor(
        &self,
        agenda: Agenda,
        plan_len: usize,
        task: &Task,
        route: &Route,
    ) -> bool {
        let mut tag = origin(&self.cells, agenda, route);
        // Each move goes to a shallower node, so this ends within the stack's depth.
        while let Some(depth) = tag.filter(|&d| d != ROOT_ORIGIN).map(|d| d as usize) {
            let Some(frame) = self.frames.get(depth) else { return false };
            if frame.plan_len() != plan_len {
                return false;
            }
            let Some((cand, _, _)) = frame.cursor.current(&self.lanes) else { return false };
            let Some((parent, parent_route)) = self.lanes.candidate(&frame.cursor, cand) else {
                return false;
            };
            if same(parent, task) {
                return true;
            }
            if !frame.loop_check {
                return false;
            }
            tag = origin(&self.cells, frame.agenda, parent_route)
                .filter(|&d| (d as usize) < depth || d == ROOT_ORIGIN);
        }
        false
    }
}

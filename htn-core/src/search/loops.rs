//! The loop check ([`Pruning::loop_check`](super::Pruning::loop_check)): whether
//! a compound task repeats an ancestor of its own, in the same state.

use super::Search;
use crate::network::ROOT_ORIGIN;
use crate::path_planner::PathPlanner;
use crate::task::Task;

fn same(a: &Task, b: &Task) -> bool {
    std::ptr::eq(a.def, b.def) && a.args == b.args
}

impl<P: PathPlanner> Search<'_, P> {
    /// Whether `task`, of origin `origin` (see `Agenda::task_at`), at a node whose
    /// partial plan has `plan_len` steps, has an ancestor that is the same task and was
    /// decomposed after the last of those steps (so in the same state). Walks up the
    /// decomposition tree through the nodes that introduced each ancestor, and stops at
    /// the first one reached by a step.
    pub(super) fn repeats_ancestor(&self, origin: u32, plan_len: usize, task: &Task) -> bool {
        let mut tag = origin;
        // Each move goes to a shallower node, so this ends within the stack's depth.
        while tag != ROOT_ORIGIN {
            let depth = tag as usize;
            let Some(frame) = self.frames.get(depth) else { return false };
            if frame.plan_len() != plan_len {
                return false;
            }
            let Some((cand, _, _)) = frame.cursor.current(&self.lanes) else { return false };
            let Some(route) = self.lanes.candidate(&frame.cursor, cand) else { return false };
            let Some((parent, parent_origin)) = frame.agenda.task_at(&self.cells, route) else {
                return false;
            };
            if same(parent, task) {
                return true;
            }
            if !frame.loop_check || (parent_origin as usize >= depth && parent_origin != ROOT_ORIGIN) {
                return false;
            }
            tag = parent_origin;
        }
        false
    }
}

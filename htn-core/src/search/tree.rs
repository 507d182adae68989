//! The decomposition tree of a plan found, rebuilt from the search stack when the plan
//! is found (so a search that does not ask for it pays nothing, and backtracking needs
//! no undo: the stack holds exactly the alternatives the plan stands on).
//!
//! Each frame below the top chose one alternative, which made the frame above it. Each
//! task of an agenda carries the depth of the node whose decomposition introduced it
//! (`Agenda::task_at`), so a chosen task's parent is the tree node made at that depth.

use super::Search;
use crate::group::Groups;
use crate::path_planner::PathPlanner;
use crate::plan::{TreeChild, TreeNode};
use crate::task::{Args, TaskBody};

/// A child while the tree is rebuilt: a step, or a node of the arena.
#[derive(Clone, Copy)]
enum Kid {
    Step(u32),
    Node(u32),
}

impl Default for Kid {
    fn default() -> Self {
        Kid::Step(0)
    }
}

/// The parent of a kid that has none: the problem's own tasks.
const ROOT: u32 = u32::MAX;

impl<P: PathPlanner> Search<'_, P> {
    /// The decomposition tree of the plan whose last frame is `top` (its agenda empty).
    ///
    /// Built in two passes over flat arrays, each node allocated once where it ends up
    /// and each child list at its size (a deep plan has thousands: no clones, no copies,
    /// no growing lists).
    pub(super) fn tree(&self, top: usize) -> Vec<TreeChild> {
        if !self.config.output.record_tree {
            return Vec::new();
        }
        let mut nodes: Vec<Option<Box<TreeNode>>> = Vec::new();
        // Every chosen task, in the order the search took it, with its parent's node.
        let mut kids: Vec<(usize, Kid)> = Vec::with_capacity(top);
        // The arena index of the node each depth's decomposition made (ROOT: none).
        let mut node_at: Vec<u32> = Vec::with_capacity(top);
        for frame in &self.frames[..top] {
            let Some((cand, decomp, binding)) = frame.cursor.current(&self.lanes) else { return Vec::new() };
            let Some(route) = self.lanes.candidate(&frame.cursor, cand) else { return Vec::new() };
            let Some((task, origin)) = frame.agenda.task_at(&self.cells, route) else { return Vec::new() };
            let kid = match &task.def.body {
                TaskBody::Method(m) => {
                    let Some(d) = m.decompositions.get(decomp) else { return Vec::new() };
                    let id = nodes.len() as u32;
                    nodes.push(Some(Box::new(TreeNode {
                        task: task.clone(),
                        decomposition: d.label,
                        binding: Args::from_slice(self.lanes.binding(&frame.cursor, binding)),
                        children: Vec::new(),
                    })));
                    node_at.push(id);
                    Kid::Node(id)
                }
                TaskBody::Operator(_) => {
                    node_at.push(ROOT);
                    Kid::Step(frame.steps)
                }
            };
            // The problem's own tasks (ROOT_ORIGIN, beyond every depth) are roots.
            kids.push((node_at.get(origin as usize).copied().unwrap_or(ROOT) as usize, kid));
        }
        // Each node's kids, grouped by node in the order taken; the roots' after the last
        // node's.
        let roots_key = nodes.len();
        for (parent, _) in &mut kids {
            *parent = (*parent).min(roots_key);
        }
        let mut grouped = Groups::default();
        grouped.regroup(roots_key + 1, &kids);
        // A node's children come after it in the arena: complete them from the end.
        for i in (0..nodes.len()).rev() {
            let group = grouped.of(i);
            let mut children = Vec::with_capacity(group.len());
            children.extend(group.iter().filter_map(|&k| assemble(k, &mut nodes)));
            if let Some(node) = nodes[i].as_mut() {
                node.children = children;
            }
        }
        let roots = grouped.of(roots_key);
        let mut tree = Vec::with_capacity(roots.len());
        tree.extend(roots.iter().filter_map(|&k| assemble(k, &mut nodes)));
        tree
    }
}

fn assemble(kid: Kid, nodes: &mut [Option<Box<TreeNode>>]) -> Option<TreeChild> {
    match kid {
        Kid::Step(i) => Some(TreeChild::Step(i as usize)),
        Kid::Node(id) => nodes.get_mut(id as usize)?.take().map(TreeChild::Node),
    }
}

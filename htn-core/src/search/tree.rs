//! The decomposition tree of a plan found, rebuilt from the search stack when the plan
//! is found (so a search that does not ask for it pays nothing, and backtracking needs
//! no undo: the stack holds exactly the alternatives the plan stands on).
//!
//! Each frame below the top chose one alternative, which made the frame above it. Each
//! task of an agenda carries the depth of the node whose decomposition introduced it
//! (`Agenda::task_at`), so a chosen task's parent is the tree node made at that depth.

use super::Search;
use crate::path_planner::PathPlanner;
use crate::plan::{TreeChild, TreeNode};
use crate::task::{Args, TaskBody};

/// A node while the tree is rebuilt: its children as arena indices.
struct Building {
    node: TreeNode,
    children: Vec<Kid>,
}

enum Kid {
    Step(usize),
    Node(u32),
}

impl<P: PathPlanner> Search<'_, P> {
    /// The decomposition tree of the plan whose last frame is `top` (its agenda empty).
    pub(super) fn tree(&self, top: usize) -> Vec<TreeChild> {
        if !self.config.record_tree {
            return Vec::new();
        }
        let mut arena: Vec<Building> = Vec::new();
        let mut roots: Vec<Kid> = Vec::new();
        // The arena index of the node each depth's decomposition made.
        let mut node_at: Vec<Option<u32>> = Vec::with_capacity(top);
        for frame in &self.frames[..top] {
            let Some((cand, decomp, binding)) = frame.cursor.current() else { return Vec::new() };
            let Some((task, route)) = frame.cursor.candidates.get(cand) else { return Vec::new() };
            let Some((_, origin)) = frame.agenda.task_at(route) else { return Vec::new() };
            let kid = match &task.def.body {
                TaskBody::Method(m) => {
                    let Some(d) = m.decompositions.get(decomp) else { return Vec::new() };
                    let id = arena.len() as u32;
                    arena.push(Building {
                        node: TreeNode {
                            task: task.clone(),
                            decomposition: d.label,
                            binding: Args::from_slice(frame.cursor.bindings.get(binding)),
                            children: Vec::new(),
                        },
                        children: Vec::new(),
                    });
                    node_at.push(Some(id));
                    Kid::Node(id)
                }
                TaskBody::Operator(_) => {
                    node_at.push(None);
                    Kid::Step(frame.plan_len)
                }
            };
            // The problem's own tasks (ROOT_ORIGIN, beyond every depth) are roots.
            let parent = node_at.get(origin as usize).copied().flatten();
            match parent.and_then(|id| arena.get_mut(id as usize)) {
                Some(parent) => parent.children.push(kid),
                None => roots.push(kid),
            }
        }
        // Children always come after their parent in the arena: assemble from the end.
        let mut done: Vec<Option<TreeNode>> = vec![None; arena.len()];
        for i in (0..arena.len()).rev() {
            let b = &arena[i];
            let mut node = b.node.clone();
            node.children = b.children.iter().filter_map(|k| assemble(k, &mut done)).collect();
            done[i] = Some(node);
        }
        roots.iter().filter_map(|k| assemble(k, &mut done)).collect()
    }
}

fn assemble(kid: &Kid, done: &mut [Option<TreeNode>]) -> Option<TreeChild> {
    match kid {
        Kid::Step(i) => Some(TreeChild::Step(*i)),
        Kid::Node(id) => done.get_mut(*id as usize)?.take().map(TreeChild::Node),
    }
}

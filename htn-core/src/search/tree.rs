//! The decomposition tree of a plan found, rebuilt from the search stack when the plan
//! is found (so a search that does not ask for it pays nothing, and backtracking needs
//! no undo: the stack holds exactly the alternatives the plan stands on).
//!
//! Each frame below the top chose one alternative, which made the frame above it. To
//! know which tree node a task came from, the agenda's evolution is replayed on a shadow
//! agenda whose tasks carry their origin as one extra argument: the shadow has the same
//! shape as the real one, so the real candidates' routes address it.

use super::Search;
use crate::network::{Agenda, Network, NetworkBuilder};
use crate::path_planner::PathPlanner;
use crate::plan::{TreeChild, TreeNode};
use crate::symbol::Sym;
use crate::task::{Args, Task, TaskBody};

/// The origin of a task of the problem's own network.
pub(super) const ROOT: u32 = u32::MAX;

/// A node while the tree is rebuilt: its children as arena indices.
struct Building {
    node: TreeNode,
    children: Vec<Kid>,
}

enum Kid {
    Step(usize),
    Node(u32),
}

/// `network` with every task tagged by `origin` (an extra last argument).
pub(super) fn tagged(network: &Network, origin: u32) -> Network {
    match network {
        Network::Task(t) => {
            let mut args = t.args.clone();
            args.push(Sym(origin));
            Network::Task(Task { def: t.def, args })
        }
        Network::Ordered(c) => Network::Ordered(c.iter().map(|n| tagged(n, origin)).collect()),
        Network::Unordered(c) => Network::Unordered(c.iter().map(|n| tagged(n, origin)).collect()),
    }
}

impl<P: PathPlanner> Search<'_, P> {
    /// The decomposition tree of the plan whose last frame is `top` (its agenda empty).
    pub(super) fn tree(&self, top: usize) -> Vec<TreeChild> {
        let Some(root) = self.tree_root else { return Vec::new() };
        let mut shadow = Agenda::from_network(&tagged(root, ROOT), Agenda::default());
        let mut arena: Vec<Building> = Vec::new();
        let mut roots: Vec<Kid> = Vec::new();
        let mut found = Vec::new();
        for frame in &self.frames[..top] {
            let Some((cand, decomp, binding)) = frame.cursor.current() else { return Vec::new() };
            let Some((task, route)) = frame.cursor.candidates.get(cand) else { return Vec::new() };
            found.clear();
            shadow.candidates(&mut found);
            let origin = found.iter().find(|(_, r)| r == route).and_then(|(t, _)| t.args.last().copied());
            let Some(Sym(origin)) = origin else { return Vec::new() };
            let kid = match &task.def.body {
                TaskBody::Method(m) => {
                    let Some(d) = m.decompositions.get(decomp) else { return Vec::new() };
                    let binding = frame.cursor.bindings.get(binding);
                    let mut builder = NetworkBuilder::new();
                    (d.subtasks)(binding, &mut builder);
                    let id = arena.len() as u32;
                    let subtasks = Agenda::from_network(&tagged(&builder.take(), id), Agenda::default());
                    shadow = shadow.replace_with(route, &subtasks, self.config.sequential);
                    arena.push(Building {
                        node: TreeNode {
                            task: task.clone(),
                            decomposition: d.label,
                            binding: Args::from_slice(binding),
                            children: Vec::new(),
                        },
                        children: Vec::new(),
                    });
                    Kid::Node(id)
                }
                TaskBody::Operator(_) => {
                    shadow = shadow.replace_with(route, &Agenda::default(), self.config.sequential);
                    Kid::Step(frame.plan_len)
                }
            };
            match arena.get_mut(origin as usize) {
                Some(parent) if origin != ROOT => parent.children.push(kid),
                _ => roots.push(kid),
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

//! A path planner over named waypoints: each robot traverses its own directed graph
//! (the IPC Rovers `can_traverse`/`visible` facts), shortest paths by Dijkstra.
//!
//! It answers the same requests as the geometric planner, so a domain runs unchanged
//! on either: an attitude constraint `distance(r.pos, w.pos) == 0` brings robot `r` to
//! waypoint `w` by the fewest hops (or least total edge weight), and an information
//! request `distance(r.pos, w.pos)` measures it.

use std::collections::HashMap;
use std::rc::Rc;

use htn_core::{
    Answer, AttitudeRequest, BehaviourRequest, Constraint, ConstraintRefusal, Impossible, ImpossibleKind,
    InformationRequest, Motion, OperatorForm, PathPlanner, Property, Quantity, Rule, Satisfied, Section, Sym,
};
use rustc_hash::FxHashMap;

/// Shortest-path tree from one source: for each reached waypoint, its parent and cost.
type Tree = Rc<HashMap<Sym, (Sym, u64)>>;

/// Robots on waypoint graphs.
#[derive(Debug, Default)]
pub struct WaypointPlanner {
    robots: FxHashMap<Sym, usize>,
    edges: Vec<FxHashMap<Sym, Vec<(Sym, u64)>>>,
    trees: FxHashMap<(usize, Sym), Tree>,
    /// Shortest-path trees computed.
    pub trees_built: u64,
    /// Queries answered from an existing tree.
    pub tree_hits: u64,
}

/// The waypoint of each robot, in the order robots were added.
pub type Positions = Vec<Sym>;

impl WaypointPlanner {
    /// A planner with no robot.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a robot; returns its index in [`Positions`].
    pub fn add_robot(&mut self, robot: Sym) -> usize {
        let next = self.edges.len();
        *self.robots.entry(robot).or_insert_with(|| {
            self.edges.push(FxHashMap::default());
            next
        })
    }

    /// Lets `robot` drive from `from` to `to` at `weight` (1 for hop counts).
    pub fn add_edge(&mut self, robot: Sym, from: Sym, to: Sym, weight: u64) {
        let i = self.add_robot(robot);
        self.edges[i].entry(from).or_default().push((to, weight));
        self.trees.clear();
    }

    /// The index of `robot` in [`Positions`].
    pub fn robot_index(&self, robot: Sym) -> Option<usize> {
        self.robots.get(&robot).copied()
    }

    fn tree(&mut self, robot: usize, source: Sym) -> Tree {
        if let Some(tree) = self.trees.get(&(robot, source)) {
            self.tree_hits += 1;
            return tree.clone();
        }
        self.trees_built += 1;
        let edges = &self.edges[robot];
        let tree: Tree = Rc::new(pathfinding::directed::dijkstra::dijkstra_all(&source, |w| {
            edges.get(w).cloned().unwrap_or_default()
        }));
        self.trees.insert((robot, source), tree.clone());
        tree
    }

    /// The cost of the cheapest path of robot `robot` from `from` to `to`; `None` if
    /// unreachable. Cheaper than [`WaypointPlanner::shortest_path`]: no path is built.
    pub fn distance(&mut self, robot: usize, from: Sym, to: Sym) -> Option<u64> {
        if from == to {
            return Some(0);
        }
        self.tree(robot, from).get(&to).map(|&(_, cost)| cost)
    }

    /// The cheapest path of robot `robot` from `from` to `to`, waypoints included, and
    /// its cost; `None` if unreachable.
    pub fn shortest_path(&mut self, robot: usize, from: Sym, to: Sym) -> Option<(Vec<Sym>, u64)> {
        if from == to {
            return Some((vec![from], 0));
        }
        let tree = self.tree(robot, from);
        let &(_, cost) = tree.get(&to)?;
        let mut path = vec![to];
        let mut at = to;
        while at != from {
            at = tree.get(&at)?.0;
            path.push(at);
        }
        path.reverse();
        Some((path, cost))
    }

    fn reach_goal(&self, request: &AttitudeRequest) -> Result<Sym, Impossible> {
        let mut goal = None;
        for c in &request.constraints {
            let waypoint = reach(c, |s| s == request.agent).map_err(|reason| {
                Impossible::new(
                    ImpossibleKind::Unsupported,
                    format!("cannot plan for `{}`: {reason}", c.display_with(|s| format!("#{}", s.0))),
                )
            })?;
            if goal.is_some_and(|g| g != waypoint) {
                return Err(Impossible::new(
                    ImpossibleKind::EmptyRegion,
                    "a robot cannot stand at two waypoints at once",
                ));
            }
            goal = Some(waypoint);
        }
        goal.ok_or_else(|| Impossible::new(ImpossibleKind::Unsupported, "no waypoint to reach"))
    }
}

/// The waypoint an attitude constraint brings the robot to: the one reading of
/// constraints that the domain check and the requests share.
fn reach(c: &Constraint, is_agent: impl Fn(Sym) -> bool) -> Result<Sym, &'static str> {
    match (c.quantity, c.rule) {
        (Quantity::Distance(a, b), Rule::In(range))
            if a.property == Property::Position
                && b.property == Property::Position
                && range.contains(0.0) =>
        {
            match (is_agent(a.object), is_agent(b.object)) {
                (true, false) => Ok(b.object),
                (false, true) => Ok(a.object),
                _ => Err("a distance must relate the moving robot to a waypoint"),
            }
        }
        (Quantity::Distance(..), Rule::In(_)) => Err(
            "a waypoint planner puts robots on waypoints: only `reach(r, w)` (`distance(r.pos, w.pos) == 0`) is planned, not other distances",
        ),
        _ => Err(
            "a waypoint planner knows waypoints, not headings, speeds or bearings: only `reach(r, w)` is planned (use the geometric planner)",
        ),
    }
}

/// The duration of a behaviour: the waypoint planner lets an action last, nothing else.
fn wait(c: &Constraint) -> Result<f64, &'static str> {
    match (c.quantity, c.rule) {
        (Quantity::Duration, Rule::In(range)) if !range.is_empty() => Ok(range.min.max(0.0)),
        _ => Err(
            "on a waypoint graph an action can only last (`duration(..)`); it has no legs to drive (use the geometric planner)",
        ),
    }
}

impl PathPlanner for WaypointPlanner {
    type Geometry = Positions;
    type Path = Vec<Sym>;

    const NAME: &'static str = "the waypoint planner";

    fn check_operator(&self, form: &OperatorForm<'_>) -> Vec<ConstraintRefusal> {
        let attitude = form.attitude.iter().enumerate().filter_map(|(i, c)| {
            reach(c, |s| form.is_agent(s)).err().map(|r| ConstraintRefusal::new(Section::Attitude, i, r))
        });
        let behaviour = form
            .behaviour
            .iter()
            .enumerate()
            .filter_map(|(i, c)| wait(c).err().map(|r| ConstraintRefusal::new(Section::Behaviour, i, r)));
        attitude.chain(behaviour).collect()
    }

    fn attitude(&mut self, geometry: &Positions, request: &AttitudeRequest) -> Answer<Self> {
        let robot = self
            .robot_index(request.agent)
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unsupported, "unknown robot"))?;
        let goal = self.reach_goal(request)?;
        let from = *geometry
            .get(robot)
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unsupported, "robot without a position"))?;
        let (path, cost) = self
            .shortest_path(robot, from, goal)
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no traversable path"))?;
        let mut next = geometry.clone();
        next[robot] = goal;
        let hops = (path.len() - 1) as f64;
        Ok(Satisfied {
            motion: Motion { path, length: cost as f64, duration: hops, cost: hops },
            geometry: next,
        })
    }

    fn behaviour(&mut self, geometry: &Positions, request: &BehaviourRequest) -> Answer<Self> {
        let mut duration = 0.0_f64;
        for c in &request.constraints {
            duration = duration.max(wait(c).map_err(|r| Impossible::new(ImpossibleKind::Unsupported, r))?);
        }
        Ok(Satisfied {
            motion: Motion { path: Vec::new(), length: 0.0, duration, cost: 0.0 },
            geometry: geometry.clone(),
        })
    }

    fn information(&mut self, geometry: &Positions, request: &InformationRequest) -> Result<f64, Impossible> {
        let Quantity::Distance(a, b) = request.quantity else {
            return Err(Impossible::new(ImpossibleKind::Unsupported, "only distances are measured"));
        };
        let robot = self
            .robot_index(a.object)
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unsupported, "unknown robot"))?;
        let from = *geometry
            .get(robot)
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unsupported, "robot without a position"))?;
        self.distance(robot, from, b.object)
            .map(|cost| cost as f64)
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no traversable path"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Per-robot directed edges, weights summed, one tree per (robot, source) reused.
    #[test]
    fn per_robot_directed_weighted() {
        let (r1, r2, a, b, c) = (Sym(0), Sym(1), Sym(10), Sym(11), Sym(12));
        let mut g = WaypointPlanner::new();
        g.add_edge(r1, a, b, 5);
        g.add_edge(r1, b, c, 5);
        g.add_edge(r2, a, c, 6);
        let (i1, i2) = (g.robot_index(r1).unwrap(), g.robot_index(r2).unwrap());
        assert_eq!(g.shortest_path(i1, a, c), Some((vec![a, b, c], 10)));
        assert_eq!(g.distance(i2, a, c), Some(6));
        // Directed: no way back; another robot's edges are not this one's.
        assert_eq!(g.distance(i1, c, a), None);
        assert_eq!(g.distance(i2, a, b), None);
        assert_eq!(g.distance(i1, a, a), Some(0));
        assert_eq!(g.distance(i1, a, b), Some(5));
        assert!(g.tree_hits >= 1);
        assert_eq!(g.trees_built, 3);
    }
}

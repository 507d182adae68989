//! `htn-select`, goal selection: more goals than time, energy or distance allows. Each
//! goal is a task with a utility (and optionally a deadline); the mission has budgets (a
//! deadline, a distance, each robot's energy as a numeric fluent). [`select`] chooses the subset of
//! goals of highest total utility whose plan keeps every budget, and says for each goal
//! it dropped why, and what would make room for it.
//!
//! One rover, two spots one hop either side of home, a deadline that leaves time for one:
//!
//! ```
//! # extern crate htn_core as htn; // the macros name the runtime `::htn::__private`
//! use htn_core::prelude::*;
//! use htn_geo::WaypointPlanner;
//! use htn_select::{Budgets, Goal, Limits, select};
//!
//! htn_macros::domain! {
//!     name: "errands",
//!     types: { Rover: robot, Spot: place },
//!     predicates: { seen(Spot) },
//!     tasks: [look],
//! }
//!
//! htn_macros::operator! {
//!     pub look(r: Rover, s: Spot) { attitude: [reach(r, s)], add: [seen(s)] }
//! }
//!
//! let mut b = ProblemBuilder::new(&SCHEMA)?;
//! let r1 = b.add_object::<Rover>("r1")?;
//! let home = b.add_object::<Spot>("home")?;
//! let west = b.add_object::<Spot>("west")?;
//! let east = b.add_object::<Spot>("east")?;
//! let problem = b.build();
//! let mut roads = WaypointPlanner::new();
//! for spot in [west, east] {
//!     roads.add_edge(r1.sym(), home.sym(), spot.sym(), 1);
//!     roads.add_edge(r1.sym(), spot.sym(), home.sym(), 1);
//! }
//!
//! // A hop takes a second: by the 2 s deadline the rover sees one spot, the one worth more.
//! let goals = [
//!     Goal { task: look(r1, west).task(), utility: 2.0, deadline: None },
//!     Goal { task: look(r1, east).task(), utility: 3.0, deadline: None },
//! ];
//! let budgets = Budgets { deadline: Some(2.0), ..Budgets::default() };
//! let mut planner = Planner::for_domain(roads, &DOMAIN)?;
//! let start = vec![home.sym()];
//! let chosen = select(&mut planner, &problem, &start, &goals, &budgets, &Limits::default())?;
//! assert_eq!(chosen.chosen, [1]);
//! assert_eq!(chosen.solution.expect("a plan").to_string(), "(look r1 east)\n");
//! assert_eq!(chosen.dropped.len(), 1); // west, with why and what would make room for it
//! assert!(!planner.config.output.record_tree, "the caller's configuration is left as it was");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! How, anytime:
//! 1. every goal is planned alone (the real planner): what fails is *unreachable*, what
//!    breaks a budget alone is dropped at once;
//! 2. information requests to the path planner measure each goal's site from each robot's
//!    start and from every other site of the same robot (a cost model of routes);
//! 3. a first selection, fast: greedy by utility per marginal cost (cheapest insertion
//!    into the robots' routes), planned and checked;
//! 4. local improvement on real plans: a dropped goal that fits is added, one worth more
//!    than a chosen goal it can replace is swapped in, until neither helps (or the time
//!    limit);
//! 5. branch and bound on utility over the goals, from that incumbent, with an admissible
//!    bound (a fractional knapsack on each goal's relaxed cost: the cheapest way into its
//!    site), within [`Limits`]; each better subset the model finds is planned by the real
//!    planner and kept only if the plan keeps every budget. The best plan so far is
//!    returned when a limit stops it ([`Selection::stopped`]);
//! 6. local improvement again, from the branch and bound's best.
//!
//! A selection is planned as one route per robot (`Network::Ordered`, the robots'
//! routes unordered with each other), so the plan checked is the route the model
//! priced. [`plan_subset`] plans any subset the same way (the `oversubscribed` example
//! finds the exact optimum with it, over every subset).

#![warn(missing_docs)]

mod explain;
mod model;

use std::collections::HashMap;
use std::fmt;
use std::time::{Duration, Instant};

use htn_core::{
    Effects, Failure, FunId, Network, PathPlanner, Planner, Problem, Solution, State, Sym, Task, TaskBody,
    TreeChild,
};
use thiserror::Error;

pub use explain::{Dropped, Remedy, Why};
use model::Model;

/// A goal: a task worth `utility` if done, by `deadline` (seconds from the start) if one
/// is given.
#[derive(Clone, Debug)]
pub struct Goal {
    /// The task (an operator's, `photo r1 B`, or a method's).
    pub task: Task,
    /// What doing it is worth (finite, >= 0).
    pub utility: f64,
    /// When its last step must end, seconds from the mission's start.
    pub deadline: Option<f64>,
}

/// Energy per robot: the fluent holding each robot's charge (its initial value is the
/// budget), and what a metre of motion spends. A plan's energy for a robot is its
/// motions' metres times `per_metre` plus what its steps' `change:` effects take off the
/// fluent.
#[derive(Clone, Copy, Debug)]
pub struct Energy {
    /// The fluent, `energy(r)`, with one argument: the robot.
    pub fluent: FunId,
    /// Energy per metre driven.
    pub per_metre: f64,
}

/// The mission's budgets; `None` is no limit.
#[derive(Clone, Copy, Debug, Default)]
pub struct Budgets {
    /// When the last step must end (the plan's makespan), seconds.
    pub deadline: Option<f64>,
    /// The total distance every robot drives, metres.
    pub distance: Option<f64>,
    /// Each robot's energy.
    pub energy: Option<Energy>,
}

/// When the selection stops improving: the best plan found by then is returned.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Nodes of the branch and bound (one per goal taken or left).
    pub nodes: u64,
    /// Wall time of the whole selection (probes, greedy, branch and bound).
    pub time: Duration,
    /// Subsets planned by the real planner to check what the model proposes.
    pub checks: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Self { nodes: 200_000, time: Duration::from_secs(1), checks: 64 }
    }
}

/// Which limit stopped the branch and bound before it proved its selection best.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// [`Limits::nodes`].
    Nodes(u64),
    /// [`Limits::time`].
    Time(Duration),
    /// [`Limits::checks`].
    Checks(usize),
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Nodes(n) => write!(f, "the node limit ({n}) stopped the branch and bound"),
            Stop::Time(t) => write!(f, "the time limit ({t:?}) stopped the branch and bound"),
            Stop::Checks(n) => write!(f, "the limit of {n} planned checks stopped the branch and bound"),
        }
    }
}

/// What the selection did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SelectionStats {
    /// Information requests sent to the path planner for the cost model.
    pub information_requests: u64,
    /// Attitude requests sent to place a robot at a site (for the distances between sites).
    pub probe_requests: u64,
    /// Searches run by the planner (goals alone, checks, explanations).
    pub plans: u64,
    /// Branch and bound nodes.
    pub nodes: u64,
}

/// The chosen goals, their plan, and why the others were dropped.
#[derive(Debug)]
pub struct Selection<Path> {
    /// The chosen goals (indices into the goals given), in increasing order.
    pub chosen: Vec<usize>,
    /// Their total utility.
    pub utility: f64,
    /// Their plan (the empty selection has an empty plan).
    pub solution: Option<Solution<Path>>,
    /// The first selection (greedy), before branch and bound.
    pub greedy: Vec<usize>,
    /// Its utility.
    pub greedy_utility: f64,
    /// When the first selection was ready, from the start.
    pub greedy_time: Duration,
    /// Which limit stopped the branch and bound (`None`: it finished, so no subset is
    /// better under the cost model).
    pub stopped: Option<Stop>,
    /// Every goal not chosen, with why and what would make room for it.
    pub dropped: Vec<Dropped>,
    /// What it cost.
    pub stats: SelectionStats,
}

/// A selection refused before any search.
#[derive(Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum SelectionError {
    /// A utility is negative, infinite or NaN.
    #[error("goal {goal} has utility {value}: a utility is a finite number >= 0")]
    Utility {
        /// The goal's index.
        goal: usize,
        /// Its utility.
        value: f64,
    },
    /// A deadline or budget is negative or NaN.
    #[error("{what} is {value}: a deadline or budget is a number >= 0")]
    Budget {
        /// Which one.
        what: String,
        /// Its value.
        value: f64,
    },
}

/// What a plan of a subset spends, measured on the plan.
#[derive(Clone, Debug, Default)]
pub(crate) struct Spent {
    /// Metres driven, all robots.
    pub distance: f64,
    /// The plan's makespan.
    pub makespan: f64,
    /// Per robot: (robot, energy spent, energy available).
    pub energy: Vec<(Sym, f64, f64)>,
    /// When each goal of the subset ends (same order as the subset), if found in the plan.
    pub ends: Vec<Option<f64>>,
}

/// A budget or deadline a plan breaks, and by how much.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Breach {
    Distance(f64),
    Makespan(f64),
    Energy(Sym, f64),
    Deadline(usize, f64),
}

/// The planner and what every plan of a selection shares.
pub(crate) struct Context<'a, P: PathPlanner> {
    pub planner: &'a mut Planner<P>,
    pub problem: &'a Problem,
    pub geometry: &'a P::Geometry,
    pub goals: &'a [Goal],
    pub budgets: &'a Budgets,
    pub stats: SelectionStats,
    /// The problem's state, replayed to measure fluents (always undone).
    pub state: State,
    /// What each set of routes planned gave: the breaches, or why there is no plan.
    pub memo: HashMap<Vec<Vec<usize>>, Result<Vec<Breach>, String>>,
    /// The caller's `record_tree`, given back when the selection ends.
    record_tree: bool,
}

impl<P: PathPlanner> Drop for Context<'_, P> {
    fn drop(&mut self) {
        self.planner.config.output.record_tree = self.record_tree;
    }
}

impl<'a, P: PathPlanner> Context<'a, P> {
    /// Plans `network` from the problem's start.
    pub fn plan(&mut self, network: Network) -> Result<Solution<P::Path>, Failure> {
        let problem = Problem {
            schema: self.problem.schema,
            objects: self.problem.objects.clone(),
            state: self.problem.state.clone(),
            tasks: network,
            // A selection plans some of the goals' tasks: the whole goal cannot be asked.
            goal: Vec::new(),
        };
        self.stats.plans += 1;
        self.planner.plan(&problem, self.geometry.clone())
    }

    /// The network of `routes`: each route ordered, the routes in any order.
    pub fn network(&self, routes: &[Vec<usize>]) -> Network {
        Network::Unordered(
            routes
                .iter()
                .filter(|r| !r.is_empty())
                .map(|r| {
                    Network::Ordered(r.iter().map(|&g| Network::Task(self.goals[g].task.clone())).collect())
                })
                .collect(),
        )
    }

    /// What the plan of `subset` spends.
    pub fn spent(&mut self, solution: &Solution<P::Path>, subset: &[usize]) -> Spent {
        let steps = &solution.plan.steps;
        let mut spent = Spent {
            distance: solution.plan.length(),
            makespan: solution.plan.makespan(),
            ..Spent::default()
        };
        if let Some(energy) = self.budgets.energy {
            let start = self.state.checkpoint();
            let before: Vec<(Sym, f64)> = robots_with(&self.state, energy.fluent);
            let mut driven = vec![0.0; before.len()];
            for step in steps {
                let TaskBody::Operator(op) = &step.def.body else { continue };
                if let Some(robot) = op.agent.and_then(|i| step.binding.get(i).copied())
                    && let Some(k) = before.iter().position(|(r, _)| *r == robot)
                {
                    driven[k] += step.length();
                }
                let mut fx = Effects::default();
                (op.effects)(&step.binding, &mut fx);
                if let Some(numeric) = op.numeric {
                    numeric(&step.binding, &self.state, &mut fx);
                }
                fx.apply(&mut self.state);
            }
            for (k, &(robot, available)) in before.iter().enumerate() {
                let left =
                    self.state.value(energy.fluent, &[robot]).filter(|v| v.is_finite()).unwrap_or(available);
                spent.energy.push((robot, driven[k] * energy.per_metre + (available - left), available));
            }
            self.state.undo_to(start);
        }
        spent.ends =
            subset.iter().map(|&g| goal_end(&solution.plan.tree, steps, &self.goals[g].task)).collect();
        spent
    }

    /// The budgets and deadlines `spent` breaks (subset in the same order as its ends).
    pub fn breaches(&self, spent: &Spent, subset: &[usize]) -> Vec<Breach> {
        const EPS: f64 = 1e-9;
        let mut out = Vec::new();
        if let Some(d) = self.budgets.distance
            && spent.distance > d + EPS
        {
            out.push(Breach::Distance(spent.distance - d));
        }
        if let Some(t) = self.budgets.deadline
            && spent.makespan > t + EPS
        {
            out.push(Breach::Makespan(spent.makespan - t));
        }
        for &(robot, used, available) in &spent.energy {
            if used > available + EPS {
                out.push(Breach::Energy(robot, used - available));
            }
        }
        for (k, &g) in subset.iter().enumerate() {
            if let (Some(deadline), Some(Some(end))) = (self.goals[g].deadline, spent.ends.get(k))
                && *end > deadline + EPS
            {
                out.push(Breach::Deadline(g, end - deadline));
            }
        }
        out
    }

    /// Plans `routes` and checks the budgets: the solution and what it breaks, or why
    /// there is no plan.
    pub fn check(&mut self, routes: &[Vec<usize>]) -> Result<(Solution<P::Path>, Vec<Breach>), Failure> {
        let network = self.network(routes);
        let subset: Vec<usize> = routes.iter().flatten().copied().collect();
        let solution = match self.plan(network) {
            Ok(solution) => solution,
            Err(failure) => {
                self.memo.insert(routes.to_vec(), Err(failure.to_string()));
                return Err(failure);
            }
        };
        let spent = self.spent(&solution, &subset);
        let breaches = self.breaches(&spent, &subset);
        self.memo.insert(routes.to_vec(), Ok(breaches.clone()));
        Ok((solution, breaches))
    }

    /// What planning `routes` gives (as [`Context::check`], without the plan), planned
    /// once.
    pub fn verdict(&mut self, routes: &[Vec<usize>]) -> Result<Vec<Breach>, String> {
        if let Some(known) = self.memo.get(routes) {
            return known.clone();
        }
        match self.check(routes) {
            Ok((_, breaches)) => Ok(breaches),
            Err(failure) => Err(failure.to_string()),
        }
    }
}

/// The robots with a value of `fluent`, and the value.
fn robots_with(state: &State, fluent: FunId) -> Vec<(Sym, f64)> {
    state
        .values()
        .filter(|(f, _, v)| *f == fluent && v.is_finite())
        .map(|(_, fact, v)| (fact.arg(0), v))
        .collect()
}

/// When `task`'s last step ends in a plan, found in its decomposition tree (or, for an
/// operator's task without a tree, the step itself).
fn goal_end<Path>(tree: &[TreeChild], steps: &[htn_core::Step<Path>], task: &Task) -> Option<f64> {
    fn find<Path>(child: &TreeChild, steps: &[htn_core::Step<Path>], task: &Task) -> Option<f64> {
        match child {
            TreeChild::Step(i) => {
                let s = steps.get(*i)?;
                (std::ptr::eq(s.def, task.def) && s.args == task.args).then_some(s.end)
            }
            TreeChild::Node(node) if node.task == *task => {
                let mut below = Vec::new();
                child.steps_into(&mut below);
                Some(below.into_iter().filter_map(|i| steps.get(i).map(|s| s.end)).fold(0.0, f64::max))
            }
            TreeChild::Node(node) => node.children.iter().find_map(|c| find(c, steps, task)),
        }
    }
    let found = tree.iter().find_map(|c| find(c, steps, task));
    found.or_else(|| {
        steps
            .iter()
            .filter(|s| std::ptr::eq(s.def, task.def) && s.args == task.args)
            .map(|s| s.end)
            .reduce(f64::max)
    })
}

/// Checks the goals and budgets given.
fn validate(goals: &[Goal], budgets: &Budgets) -> Result<(), SelectionError> {
    for (i, g) in goals.iter().enumerate() {
        if !(g.utility.is_finite() && g.utility >= 0.0) {
            return Err(SelectionError::Utility { goal: i, value: g.utility });
        }
        if let Some(d) = g.deadline
            && (d.is_nan() || d < 0.0)
        {
            return Err(SelectionError::Budget { what: format!("the deadline of goal {i}"), value: d });
        }
    }
    let named = [
        ("the mission deadline", budgets.deadline),
        ("the distance budget", budgets.distance),
        ("the energy per metre", budgets.energy.map(|e| e.per_metre)),
    ];
    for (what, value) in named {
        if let Some(v) = value
            && (v.is_nan() || v < 0.0)
        {
            return Err(SelectionError::Budget { what: what.to_owned(), value: v });
        }
    }
    Ok(())
}

/// Chooses the goals to pursue and plans them: see the [module](self). The problem
/// gives the objects and the start state; its own task network is not planned (the
/// goals are). The planner's [`SearchConfig`](htn_core::SearchConfig) bounds each plan;
/// `record_tree` is on while it runs (a goal's end is read in the tree) and as the caller
/// set it after.
pub fn select<P: PathPlanner>(
    planner: &mut Planner<P>,
    problem: &Problem,
    geometry: &P::Geometry,
    goals: &[Goal],
    budgets: &Budgets,
    limits: &Limits,
) -> Result<Selection<P::Path>, SelectionError> {
    let started = Instant::now();
    let SubsetPlanner { mut cx, model } = SubsetPlanner::new(planner, problem, geometry, goals, budgets)?;
    let greedy = model.greedy(&mut cx);
    let greedy_time = started.elapsed();
    let greedy_utility = model.utility(&greedy.chosen);
    let greedy_chosen = greedy.chosen.clone();
    // Local improvement first gives the branch and bound a strong incumbent (and the
    // caller a good plan even if the branch and bound gets no time); again after it.
    let improved = model.improve(&mut cx, greedy, limits, started);
    let (best, stopped) = model.branch_and_bound(&mut cx, improved, limits, started);
    let best = model.improve(&mut cx, best, limits, started);
    let dropped = explain::dropped(&mut cx, &model, &best.chosen);
    let mut chosen = best.chosen;
    chosen.sort_unstable();
    Ok(Selection {
        utility: model.utility(&chosen),
        chosen,
        solution: best.solution,
        greedy: greedy_chosen,
        greedy_utility,
        greedy_time,
        stopped,
        dropped,
        stats: cx.stats,
    })
}

/// Plans subsets of the goals as [`select`] plans a selection (routes by cheapest
/// insertion, one per robot), and says whether each plan keeps every budget. The goals
/// are probed once, when it is made; then [`SubsetPlanner::plan`] any number of subsets
/// (exhaustive comparisons).
pub struct SubsetPlanner<'a, P: PathPlanner> {
    cx: Context<'a, P>,
    model: Model,
}

impl<'a, P: PathPlanner> SubsetPlanner<'a, P> {
    /// Probes the goals (as [`select`] does) once.
    pub fn new(
        planner: &'a mut Planner<P>,
        problem: &'a Problem,
        geometry: &'a P::Geometry,
        goals: &'a [Goal],
        budgets: &'a Budgets,
    ) -> Result<Self, SelectionError> {
        validate(goals, budgets)?;
        // The planner records decomposition trees while the context lives (a goal's end
        // is read there), and records them as the caller asked after.
        let record_tree = std::mem::replace(&mut planner.config.output.record_tree, true);
        let mut cx = Context {
            planner,
            problem,
            geometry,
            goals,
            budgets,
            stats: SelectionStats::default(),
            state: problem.state.clone(),
            memo: HashMap::new(),
            record_tree,
        };
        let model = Model::probe(&mut cx);
        Ok(Self { cx, model })
    }

    /// Whether goal `g` can be done at all, alone, within the budgets.
    pub fn possible(&self, g: usize) -> bool {
        self.model.possible(g)
    }

    /// The plan of `subset` if it keeps every budget.
    pub fn plan(&mut self, subset: &[usize]) -> Option<Solution<P::Path>> {
        if subset.iter().any(|&g| !self.model.possible(g)) {
            return None;
        }
        let routes = self.model.routes_of(subset);
        match self.cx.check(&routes) {
            Ok((solution, breaches)) if breaches.is_empty() => Some(solution),
            _ => None,
        }
    }

    /// Searches run so far.
    pub fn plans(&self) -> u64 {
        self.cx.stats.plans
    }
}

/// Plans `subset` of `goals` alone (see [`SubsetPlanner`]): its plan if it keeps every
/// budget.
pub fn plan_subset<P: PathPlanner>(
    planner: &mut Planner<P>,
    problem: &Problem,
    geometry: &P::Geometry,
    goals: &[Goal],
    budgets: &Budgets,
    subset: &[usize],
) -> Result<Option<Solution<P::Path>>, SelectionError> {
    Ok(SubsetPlanner::new(planner, problem, geometry, goals, budgets)?.plan(subset))
}

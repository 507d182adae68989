//! `htn-exec`, online execution: the live [`executive`] (the plan inside a robot
//! stack's control loop: dispatch at a time the caller gives, feedback, observations, a
//! numbered revision after each change), and a deterministic simulation, its client,
//! that runs a plan on the geometric planner's world with every robot on the schedule,
//! applies a [`Scenario`]'s events (obstacles, closed zones, slower robots, failed
//! actions, new tasks), watches the rest of the plan after each one ([`monitor`]) and
//! mends it ([`repair`]) from where the robots stand.
//!
//! The plan is kept with its decomposition tree ([`Plan::tree`]): a repair
//! re-decomposes the smallest subtree that holds the broken step and keeps the executed
//! prefix and the other subtrees (the stable plan repair of Goldman, Kuter and Freedman,
//! 2020), and replans the rest from scratch only when that fails.
//!
//! A rover visits two places; a rock falls on its way to the second one, and the plan is
//! mended from where the rover stands:
//!
//! ```
//! # extern crate htn_core as htn; // the macros name the runtime `::htn::__private`
//! use geo_planner::{Pose, Robot, World};
//! use htn_core::prelude::*;
//! use htn_exec::{Executor, Mission, Ran, Scenario};
//! use nalgebra::Point2;
//!
//! htn_macros::domain! {
//!     name: "rounds",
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
//! let a = b.add_object::<Spot>("A")?;
//! let c = b.add_object::<Spot>("B")?;
//! b.add_task(look(r1, a))?;
//! b.add_task(look(r1, c))?;
//! let problem = b.build();
//!
//! let p = Point2::new;
//! let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
//!     .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
//!     .objective("A", p(30.0, 50.0))
//!     .objective("B", p(90.0, 50.0))
//!     .build()?;
//!
//! let mission = Mission { domain: &DOMAIN, problem, world, config: SearchConfig::default() };
//! let scenario = Scenario::parse(
//!     r#"
//!     name = "a rock on the way to B"
//!     [[event]]
//!     kind = "obstacle"
//!     t = 12.0
//!     name = "rock"
//!     vertices = [[55, 45], [65, 45], [65, 55], [55, 55]]
//!     "#,
//!     "rock.toml",
//! )?;
//! let run = Executor::new(&mission)?.run(&scenario)?;
//! assert!(run.goals_reached);
//! assert_eq!(run.repairs.len(), 1);
//! assert!(run.repairs[0].valid.is_ok(), "{}", run.repairs[0].explanation);
//! // The drive to B was stopped by the rock, then driven again around it.
//! let done: Vec<(&str, &Ran)> = run.executed.iter().map(|e| (e.action.as_str(), &e.ran)).collect();
//! let b = "(look r1 B)";
//! assert_eq!(done, [("(look r1 A)", &Ran::Done), (b, &Ran::Interrupted), (b, &Ran::Done)]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod executive;
// The macros of the tests name the runtime `::htn::__private`.
#[cfg(test)]
extern crate htn_core as htn;
pub mod monitor;
mod pinned;
pub mod repair;
pub mod scenario;
mod simulate;

use geo_planner::{GeoPlanner, World};
use htn_core::{Domain, Plan, Planner, Problem, SearchConfig, State, Step, Task, TaskBody, TreeChild};
use nalgebra::Point2;

use htn_geo::geometric::{GeometricPlanner, Poses, Trajectory};
pub use monitor::{Finding, Watch};
pub use repair::{Repair, RepairError, Strategy};
pub use scenario::{Event, Scenario, ScenarioError};

/// What the executor works on: the domain, the mission as planned, its world, and the
/// search's options.
#[derive(Clone, Debug)]
pub struct Mission<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// The problem (its state is the initial one).
    pub problem: Problem,
    /// The world as the map says.
    pub world: World,
    /// The search's options (the decomposition tree is always recorded).
    pub config: SearchConfig,
}

/// How an executed step ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Ran {
    /// Its motions and effects happened.
    Done,
    /// It failed: motions done, effects missing (it stays in the plan, to redo).
    Failed,
    /// It failed after its effects: the robot never moved.
    FailedInPlace,
    /// An event stopped it halfway: the robot stopped there, no effects.
    Interrupted,
}

/// One line of the execution log.
#[derive(Clone, Debug)]
pub struct Executed {
    /// The action, with object names.
    pub action: String,
    /// When it started and ended (s).
    pub start: f64,
    /// When it ended.
    pub end: f64,
    /// How.
    pub ran: Ran,
}

/// Why an execution stopped before its goals.
#[derive(Clone, Debug)]
pub struct Stopped {
    /// The event after which no plan exists.
    pub event: String,
    /// What broke, in the author's words, and why neither repair nor replanning mends it.
    pub reason: String,
}

/// The end of a run: what was executed, every repair, and whether the goals were reached.
#[derive(Clone, Debug)]
pub struct Run {
    /// Every step executed, in order (failed and interrupted ones too).
    pub executed: Vec<Executed>,
    /// Every repair, in order.
    pub repairs: Vec<Repair>,
    /// Set when an event made the mission impossible: the executed prefix is kept above.
    pub stopped: Option<Stopped>,
    /// The plan at the end (executed steps first).
    pub plan: Plan<Trajectory>,
    /// Whether every task of the mission (and every task that arrived) was achieved:
    /// every step of the final decomposition tree ran and every task has its subtree.
    pub goals_reached: bool,
    /// The simulated time at the end (s).
    pub clock: f64,
}

/// The simulation: world, state, poses, clock and the plan being run.
pub struct Executor<'a> {
    mission: &'a Mission<'a>,
    /// The world as it is now (events applied).
    pub world: World,
    /// The path planner on [`Executor::world`].
    pub geo: GeometricPlanner,
    /// The symbolic state now.
    pub state: State,
    /// The robots' states now.
    pub poses: Poses,
    /// The simulated time (s).
    pub clock: f64,
    /// The plan: `plan.steps[..done]` ran (successfully), the rest is to come.
    pub plan: Plan<Trajectory>,
    /// How many steps of the plan ran.
    pub done: usize,
    /// The tasks to achieve: the mission's, then those that arrived.
    pub goals: Vec<Task>,
    /// Obstacles added by events since the world was last re-planned (names).
    pub fresh: Vec<String>,
    /// Also replan from scratch at each event, timed, for comparison ([`Repair::replan`]).
    pub compare: bool,
    executed: Vec<Executed>,
    /// A step failed without its effects and no revision has mended that yet: the
    /// monitor's next watch reports it (once: later watches look at the plan that
    /// redoes it).
    pub(crate) failure_to_mend: bool,
    /// The tasks that arrived during execution, with their utilities, in order: what
    /// may be dropped when not all fit (the mission's own tasks may not).
    pub(crate) arrived: Vec<(Task, f64)>,
    /// The time a repair's searches may take, when bounded ([`Executive::with_budget`]).
    budget: Option<std::time::Duration>,
}

/// Everything the executor can refuse before running.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExecuteError {
    /// The world, changed by an event, is no longer a valid map.
    #[error("event {event}: {source}")]
    World {
        /// The event.
        event: String,
        /// Why.
        source: geo_planner::WorldError,
    },
    /// The problem and the world disagree.
    #[error(transparent)]
    Interface(#[from] htn_geo::geometric::InterfaceError),
    /// The domain asks what the geometric planner cannot plan.
    #[error(transparent)]
    Contract(#[from] htn_core::ContractError),
    /// No initial plan.
    #[error("no initial plan: {0}")]
    NoPlan(Box<htn_core::Failure>),
    /// An event names an unknown robot, task or object.
    #[error("event {event}: {message}")]
    Unknown {
        /// The event.
        event: String,
        /// What is unknown, with a did-you-mean.
        message: String,
    },
}

/// A path planner on `world` for `problem`, its graphs built.
pub fn planner_on(world: &World, problem: &Problem) -> Result<GeometricPlanner, ExecuteError> {
    let geo = GeometricPlanner::new(GeoPlanner::new(world.clone()), problem)?;
    // A graph that cannot be built shows up as the requests' refusals, named there.
    let _ = geo.geo.prepare();
    Ok(geo)
}

/// A path planner on `world` for `problem`, sharing `like`'s graphs where `world` has the
/// same free space, its history fresh: what a new planner of a world that changed only
/// in its robots costs without building a graph again.
pub fn planner_like(
    like: &GeometricPlanner,
    world: &World,
    problem: &Problem,
) -> Result<GeometricPlanner, ExecuteError> {
    let geo = GeometricPlanner::new(like.geo.on_world(world.clone()), problem)?;
    // A graph that cannot be built shows up as the requests' refusals, named there.
    let _ = geo.geo.prepare();
    Ok(geo)
}

/// The tasks of a network, in order.
fn tasks_of(network: &htn_core::Network) -> Vec<Task> {
    network.tasks().into_iter().cloned().collect()
}

impl<'a> Executor<'a> {
    /// Plans `mission` (decomposition tree recorded) and stands at its start.
    pub fn new(mission: &'a Mission<'a>) -> Result<Self, ExecuteError> {
        let geo = planner_on(&mission.world, &mission.problem)?;
        let poses = geo.initial();
        let config = mission.config.clone().with_record_tree(true);
        let mut planner = Planner::for_domain(geo, mission.domain)?.with_config(config);
        let solution =
            planner.plan(&mission.problem, poses.clone()).map_err(|f| ExecuteError::NoPlan(Box::new(f)))?;
        Ok(Self {
            mission,
            world: mission.world.clone(),
            geo: planner.path_planner,
            state: mission.problem.state.clone(),
            poses,
            clock: 0.0,
            plan: solution.plan,
            done: 0,
            goals: tasks_of(&mission.problem.tasks),
            fresh: Vec::new(),
            failure_to_mend: false,
            arrived: Vec::new(),
            compare: false,
            executed: Vec::new(),
            budget: None,
        })
    }

    /// The mission.
    pub fn mission(&self) -> &Mission<'a> {
        self.mission
    }

    /// The search options of repairs.
    pub(crate) fn config(&self) -> SearchConfig {
        let mut config = self.mission.config.clone().with_record_tree(true);
        if let Some(budget) = self.budget {
            config.limits.time_limit = config.limits.time_limit.min(budget);
        }
        config
    }

    /// The steps still to run.
    pub fn remaining(&self) -> &[Step<Trajectory>] {
        &self.plan.steps[self.done..]
    }

    /// `step` with object names.
    pub fn name(&self, step: &Step<Trajectory>) -> String {
        step.display(&self.mission.problem.objects).to_string()
    }

    pub(crate) fn finish(self, repairs: Vec<Repair>, stopped: Option<Stopped>) -> Run {
        let goals_reached = stopped.is_none() && self.done == self.plan.steps.len() && self.covers_goals();
        Run { executed: self.executed, repairs, stopped, plan: self.plan, goals_reached, clock: self.clock }
    }

    /// Whether the tree has one root per goal (same task) and every step in it.
    pub(crate) fn covers_goals(&self) -> bool {
        let mut roots: Vec<Task> = self
            .plan
            .tree
            .iter()
            .map(|c| match c {
                TreeChild::Node(n) => n.task.clone(),
                TreeChild::Step(i) => {
                    let s = &self.plan.steps[*i];
                    Task { def: s.def, args: s.args.clone() }
                }
            })
            .collect();
        let all_goals = self.goals.iter().all(|g| match roots.iter().position(|r| r == g) {
            Some(i) => {
                roots.swap_remove(i);
                true
            }
            None => false,
        });
        let mut steps = Vec::new();
        self.plan.tree.iter().for_each(|c| c.steps_into(&mut steps));
        steps.sort_unstable();
        all_goals && steps.iter().copied().eq(0..self.plan.steps.len())
    }

    /// Changes the world (or the goals) as `event` says.
    pub(crate) fn apply(&mut self, event: &Event) -> Result<(), ExecuteError> {
        let mut spec = self.world.spec().clone();
        match event {
            Event::Obstacle { name, vertices, .. } | Event::Forbid { name, vertices, .. } => {
                spec.obstacles.push(geo_planner::world::Obstacle {
                    name: Some(name.clone()),
                    vertices: vertices.iter().map(|v| Point2::new(v[0], v[1])).collect(),
                });
                self.fresh.push(name.clone());
            }
            Event::Delay { robot, factor, .. } => {
                let known: Vec<String> = spec.robots.iter().map(|r| r.name.clone()).collect();
                let Some(r) = spec.robots.iter_mut().find(|r| r.name == *robot) else {
                    return Err(unknown(event, "robot", robot, &known));
                };
                r.max_speed /= factor;
            }
            Event::Goal { task, utility, .. } => {
                let task = self.goal_task(event, task)?;
                self.goals.push(task.clone());
                self.arrived.push((task, utility.unwrap_or(1.0)));
                return Ok(());
            }
            Event::Fail { .. } => return Ok(()),
        }
        self.world =
            World::new(spec).map_err(|source| ExecuteError::World { event: event.describe(), source })?;
        // The robots keep their poses, the world under them changes.
        self.geo = planner_like(&self.geo, &self.world, &self.mission.problem)?;
        Ok(())
    }

    pub(crate) fn goal_task(&self, event: &Event, words: &[String]) -> Result<Task, ExecuteError> {
        let domain = self.mission.domain;
        let objects = &self.mission.problem.objects;
        let (name, args) = words.split_first().ok_or_else(|| unknown(event, "task", "", &[]))?;
        let Some(def) = domain.task(name) else {
            let known: Vec<String> = domain.tasks.iter().map(|t| t.name.to_owned()).collect();
            return Err(unknown(event, "task", name, &known));
        };
        let known: Vec<String> = objects.iter().map(|s| objects.name(s).to_owned()).collect();
        let mut syms = Vec::new();
        for a in args {
            syms.push(objects.get(a).ok_or_else(|| unknown(event, "object", a, &known))?);
        }
        if syms.len() != def.params.len() {
            return Err(ExecuteError::Unknown {
                event: event.describe(),
                message: format!("`{name}` takes {} arguments, {} given", def.params.len(), syms.len()),
            });
        }
        Ok(Task::new(def, &syms))
    }

    pub(crate) fn executed_log(&self) -> &[Executed] {
        &self.executed
    }
}

/// Names the unknown `what` called `name`, with the known ones and a did-you-mean.
fn unknown(event: &Event, what: &str, name: &str, known: &[String]) -> ExecuteError {
    let list: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
    let list = list.join(", ");
    let hint = geo_planner::hint::did_you_mean(&format!("unknown variant `{name}`, expected {list}"))
        .map(|h| format!("; {h}"))
        .unwrap_or_default();
    ExecuteError::Unknown {
        event: event.describe(),
        message: format!("unknown {what} `{name}`: known are {list}{hint}"),
    }
}

/// Applies `step`'s effects to `state`.
pub(crate) fn apply_effects(step: &Step<Trajectory>, state: &mut State) {
    if let TaskBody::Operator(op) = &step.def.body {
        let mut effects = htn_core::Effects::default();
        // Numeric, conditional and universal effects too, read in the state before.
        op.effects_of(&step.binding, state, &mut effects);
        effects.apply(state);
    }
}

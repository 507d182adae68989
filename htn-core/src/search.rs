//! The search: the seed's depth-first HTN decomposition with geometric preconditions.
//!
//! A node is (state, task list). Expanding it takes a task with no predecessor; an
//! operator unifies its symbolic preconditions and, for each binding, sends the attitude
//! request, then the behaviour request, then applies its effects; a method, for each
//! decomposition in order and each binding of its precondition, replaces the task by
//! its subtasks. Backtracking restores the symbolic state (undo trail), the geometric
//! state (one per node) and the task list (persistent).
//!
//! The submodules follow the algorithm:
//! - `config`: what the search is asked to do ([`SearchConfig`] and its groups,
//!   [`MethodSemantics`], [`Coupling`]) and which options contradict each other;
//! - `dfs`: the depth-first loop over search nodes, its limits, and the interleaved
//!   coupling's branch and bound;
//! - `cursor`: where a node stands among its alternatives (candidate task,
//!   decomposition, binding);
//! - `expand`: the child of a node for one alternative (a decomposition, or one step);
//! - `apply`: one operator step under one binding, its requests, motions and cost (also
//!   what [`optimise`](crate::optimise) replays);
//! - `refusals`: the refusal memory, and which refusals hold from every pose;
//! - `advice`: ordering bindings and ranking candidate tasks by information requests;
//! - `descent`: ordering a compound task's alternatives by the nesting to a first action;
//! - `probe`: ordering bindings by when each would be done (minimising makespan);
//! - `hierarchical`: the hierarchical couplings' refinement and feedback;
//! - `dead_end`: the deepest point reached and what blocked it ([`DeadEnd`], [`Blocker`]);
//! - `outcome`: what a search returns ([`Solution`], [`Failure`], [`FailureKind`]).

mod advice;
mod allocation;
pub(crate) mod apply;
mod config;
mod cursor;
mod dead_end;
mod descent;
mod dfs;
mod expand;
mod hierarchical;
mod loops;
mod memo;
mod outcome;
mod probe;
mod refusals;
mod tree;

use std::time::Instant;

pub use allocation::Allocation;
pub use config::{
    ANYTIME_RESTART_NODES, ConfigError, Coupling, DescentOrder, Improvement, LowerBound, MethodSemantics,
    Objective, PlanOutput, Pruning, Restarts, SearchConfig, SearchLimits, SearchOrder,
};
pub use dead_end::{Blocker, DeadEnd};
pub use outcome::{Failure, FailureKind, Solution, UnsupportedRequest};

use crate::network::{Agenda, Cells, Network};
use crate::path_planner::PathPlanner;
use crate::plan::{Stats, Step};
use crate::problem::{Domain, Problem};
use crate::request::SystemRequest;
use crate::schedule::{Scratch, Timeline};
use crate::state::{Checkpoint, State};
use crate::symbol::Objects;
use crate::task::Effects;
use apply::StepRequests;
use cursor::Lanes;
use dead_end::Deepest;
use dfs::Frame;
use refusals::Refusals;

/// The depth (nodes on the stack, steps in the partial plan) the search's stacks are
/// reserved for at its start.
const RESERVED_DEPTH: usize = 4096;

/// The HTN planner, generic over its path planner (statically dispatched).
#[derive(Debug)]
pub struct Planner<P: PathPlanner> {
    /// The path planner answering geometric requests.
    pub path_planner: P,
    /// Limits and options.
    pub config: SearchConfig,
    /// How the two planners are coupled.
    pub coupling: Coupling,
    /// The domain's admissible bound on the cost still to pay, for branch and bound.
    pub lower_bound: Option<LowerBound<P::Geometry>>,
}

/// The mutable context of one search.
struct Search<'a, P: PathPlanner> {
    planner: &'a mut P,
    config: &'a SearchConfig,
    coupling: Coupling,
    objects: &'a Objects,
    /// What must hold when the agenda is empty ([`Problem::goal`](crate::Problem::goal)).
    goal: &'a [crate::GoalLiteral],
    /// The state the search applies its steps to and undoes them on.
    state: &'a mut State,
    stats: Stats,
    /// The steps of the current partial plan (and stale ones beyond it, overwritten).
    steps: Vec<Step<P::Path>>,
    /// The geometric requests of each step, kept for refinement (hierarchical couplings
    /// only).
    requests: Vec<StepRequests>,
    frames: Vec<Frame<P::Geometry>>,
    /// The frames' cursors' lists.
    lanes: Lanes,
    effects: Effects,
    refusals: Refusals<P::Geometry>,
    dead_end: Option<Deepest>,
    started: Instant,
    iterations: u64,
    /// The best plan's cost, or makespan ([`SearchConfig::objective`]).
    best_cost: f64,
    /// The partial plan's timelines, kept during the search when minimising makespan.
    timeline: Option<Timeline>,
    scratch: Scratch,
    /// The state the search started from (plans are scheduled from it).
    root: Checkpoint,
    /// The decomposition tree of the last plan found (empty unless recorded).
    tree: Vec<crate::plan::TreeChild>,
    /// The domain's lower bound on the cost still to pay (branch and bound on cost).
    bound: Option<&'a LowerBound<P::Geometry>>,
    /// Restarts ([`Restarts`]): the root's agenda and geometry.
    root_agenda: Agenda,
    /// The cells of every agenda of the search.
    cells: Cells,
    /// The memos of descent ordering, by node.
    memos: descent::Memos,
    /// Descent ordering's explorations, kept past their state.
    kept: std::cell::RefCell<descent::Kept>,
    root_geometry: P::Geometry,
    /// Restarts so far; after the first, the advice's orderings are perturbed.
    restarts: u32,
    /// Nodes at the last restart or better plan, and the nodes until the next restart.
    restart_at: u64,
    restart_interval: u64,
    /// The perturbations' generator (xorshift).
    rng: u64,
    /// How many probes ([`probe`]) are under way, one inside another.
    probing: u32,
    /// The problem's own tasks (makespan allocation tells them from tasks under way).
    roots: Vec<crate::task::Task>,
    /// A probe saw a limit reached: the search checks its limits at the next node.
    probe_stopped: bool,
    /// Probes already made (see `probe::ProbeMemo`).
    probe_memo: probe::ProbeMemo,
    /// The nodes known to fail ([`Pruning::memo_failures`]), when remembered.
    failures: Option<memo::Failures>,
}

impl<P: PathPlanner> Planner<P> {
    /// A planner with the default limits and interleaved coupling.
    ///
    /// Prefer [`Planner::for_domain`], which also checks that the path planner can plan
    /// for every geometric precondition of the domain before any search.
    pub fn new(path_planner: P) -> Self {
        Self {
            path_planner,
            config: SearchConfig::default(),
            coupling: Coupling::default(),
            lower_bound: None,
        }
    }

    /// A planner for `domain`: the path planner is first shown every operator's
    /// geometric preconditions ([`contract::check`](crate::contract::check)), and a
    /// constraint it cannot plan for is refused here, named as the author wrote it,
    /// rather than in the middle of a search.
    pub fn for_domain(path_planner: P, domain: &Domain) -> Result<Self, crate::contract::ContractError> {
        crate::contract::check(domain, &path_planner)?;
        Ok(Self::new(path_planner))
    }

    /// The same planner with `config`.
    pub fn with_config(mut self, config: SearchConfig) -> Self {
        self.config = config;
        self
    }

    /// The same planner with an admissible lower bound on the cost still to pay, which
    /// branch and bound prunes with (see [`LowerBound`]).
    pub fn with_lower_bound(mut self, bound: LowerBound<P::Geometry>) -> Self {
        self.lower_bound = Some(bound);
        self
    }

    /// The same planner with `coupling`.
    pub fn with_coupling(mut self, coupling: Coupling) -> Self {
        self.coupling = coupling;
        self
    }

    /// Plans `problem` from the geometric state `geometry`.
    ///
    /// A request the path planner refuses as
    /// [`Unsupported`](crate::path_planner::ImpossibleKind::Unsupported) stops the search
    /// with [`FailureKind::Unsupported`]: the domain asks for what the path planner cannot
    /// do, which no other binding or pose would mend.
    pub fn plan(&mut self, problem: &Problem, geometry: P::Geometry) -> Result<Solution<P::Path>, Failure> {
        let mut state = problem.state.clone();
        self.search(&problem.tasks, &problem.objects, &problem.goal, &mut state, geometry)
    }

    /// [`plan`](Self::plan), applying and undoing the search's steps on the problem's own
    /// state instead of on a copy: the state is as it was when this returns, whatever the
    /// outcome, so that the next search of the problem starts from it too. Copying a large
    /// initial state (and freeing the copy) is a measurable part of a short search.
    pub fn plan_in_place(
        &mut self,
        problem: &mut Problem,
        geometry: P::Geometry,
    ) -> Result<Solution<P::Path>, Failure> {
        let root = problem.state.checkpoint();
        let result =
            self.search(&problem.tasks, &problem.objects, &problem.goal, &mut problem.state, geometry);
        problem.state.undo_to(root);
        result
    }

    /// The search of [`plan`](Self::plan) and [`plan_in_place`](Self::plan_in_place) on
    /// `state`, where it leaves its last steps.
    fn search(
        &mut self,
        tasks: &Network,
        objects: &Objects,
        goal: &[crate::GoalLiteral],
        state: &mut State,
        geometry: P::Geometry,
    ) -> Result<Solution<P::Path>, Failure> {
        if let Err(e) = self.config.check(self.coupling) {
            return Err(Failure { kind: FailureKind::Config(e), stats: Stats::default(), dead_end: None });
        }
        let mut cells = Cells::with_capacity(2 * RESERVED_DEPTH);
        let agenda = Agenda::from_network(&mut cells, tasks, Agenda::EMPTY);
        let root = state.checkpoint();
        let mut search = Search {
            planner: &mut self.path_planner,
            config: &self.config,
            coupling: self.coupling,
            objects,
            goal,
            state,
            stats: Stats { nodes: 1, ..Stats::default() },
            // Reserved ahead: a deep search's stack would otherwise be copied each time it
            // doubles. Large reservations are mapped lazily, so pages it never reaches
            // cost nothing.
            steps: Vec::with_capacity(RESERVED_DEPTH),
            requests: if self.coupling == Coupling::Interleaved {
                Vec::new()
            } else {
                Vec::with_capacity(RESERVED_DEPTH)
            },
            frames: Vec::with_capacity(RESERVED_DEPTH),
            lanes: Lanes::with_depth(RESERVED_DEPTH),
            effects: Effects::default(),
            refusals: Refusals::new(self.config.order.advice),
            dead_end: None,
            started: Instant::now(),
            iterations: 0,
            best_cost: f64::INFINITY,
            timeline: (self.config.objective == Objective::Makespan)
                .then(|| Timeline::new(self.config.output.separation)),
            scratch: Scratch::default(),
            root,
            tree: Vec::new(),
            bound: self.lower_bound.as_ref().filter(|_| self.config.objective == Objective::Cost),
            root_agenda: agenda,
            // The root's cells are kept by every restart: the root frame's start after them.
            cells,
            memos: descent::Memos::default(),
            kept: Default::default(),
            root_geometry: geometry.clone(),
            restarts: 0,
            restart_at: 0,
            restart_interval: self.config.improvement.restart_nodes(),
            rng: self.config.improvement.seed().wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
            probing: 0,
            roots: tasks.tasks().into_iter().cloned().collect(),
            probe_stopped: false,
            probe_memo: probe::ProbeMemo::default(),
            failures: memo::Failures::for_search(&self.config),
        };
        // Descent ordering turns it on when keeping explorations pays (see `descent`); a
        // search before this one may have left it on.
        if search.config.order.descent_order == DescentOrder::Kept {
            let predicates = search.state.predicate_count();
            search.state.watch.prepare(predicates);
        } else {
            search.state.watch.disable();
        }
        search.planner.system(&SystemRequest::Init);
        let cursor = search.new_cursor(agenda, &geometry);
        let cells = search.cells.mark();
        let checkpoint = search.state.checkpoint();
        search.frames.push(Frame {
            checkpoint,
            clock: Default::default(),
            geometry: geometry.clone(),
            agenda,
            cells,
            value: 0.0,
            cursor,
            steps: 0,
            loop_check: search.config.pruning.loop_check,
            descents: None,
        });
        match self.coupling {
            Coupling::Interleaved => search.interleaved(),
            Coupling::Hierarchical | Coupling::HierarchicalWithFeedback => search.hierarchical(geometry),
        }
    }
}

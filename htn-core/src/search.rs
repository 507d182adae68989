//! The search: the seed's depth-first HTN decomposition with geometric preconditions.
//!
//! A node is (state, task list). Expanding it takes a task with no predecessor; an
//! operator unifies its symbolic preconditions and, for each binding, sends the attitude
//! request, then the behaviour request, then applies its effects; a method, for each
//! decomposition in order and each binding of its precondition, replaces the task by
//! its subtasks. Backtracking restores the symbolic state (undo trail), the geometric
//! state (one per node) and the task list (persistent).

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use smallvec::SmallVec;
use thiserror::Error;

use crate::network::{Agenda, NetworkBuilder, Route};
use crate::path_planner::{Impossible, ImpossibleKind, Motion, PathPlanner, Satisfied};
use crate::plan::{Plan, Stats, Step};
use crate::problem::{Domain, Problem};
use crate::request::{
    ActionRef, AttitudeRequest, BehaviourRequest, Constraints, InformationRequest, RequestKind, SystemRequest,
};
use crate::state::{Checkpoint, State};
use crate::symbol::{Objects, Sym};
use crate::task::{Args, DisplayTask};
use crate::task::{Bindings, Diagnosis, Effects, Task, TaskBody};
use crate::vocabulary::hash_constraints;

/// How the decompositions of a method are tried.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MethodSemantics {
    /// Every decomposition, in order, backtracking into the next when one fails below
    /// (the seed's algorithm).
    #[default]
    AllInOrder,
    /// Only the first decomposition whose precondition holds (SHOP2's if-then-else).
    FirstApplicable,
}

/// Limits and options of a search. Every search is bounded: the defaults stop it after
/// ten million nodes or one minute.
#[derive(Clone, Debug)]
pub struct SearchConfig {
    /// Stop after creating this many nodes.
    pub node_limit: u64,
    /// Stop after this much wall time.
    pub time_limit: Duration,
    /// Stop when this flag becomes true (checked every few hundred nodes).
    pub cancel: Option<Arc<AtomicBool>>,
    /// How method decompositions are tried.
    pub methods: MethodSemantics,
    /// After the first plan, keep searching for cheaper ones (depth-first branch and
    /// bound on plan cost) until the space is exhausted or a limit is hit; the best plan
    /// found is returned. Costs must be non-negative.
    pub improve: bool,
    /// Heuristic advice from the path planner: when several tasks may go next, try them
    /// by increasing "distance", the smallest `order_by` value of the first applicable
    /// decomposition (nearest objective first) instead of in list order; primitive tasks
    /// (steps of decompositions under way) first, and then nothing is measured. Costs one
    /// information request per binding of each ranked candidate.
    pub rank_candidates: bool,
    /// How many candidates, from the head of the list, [`SearchConfig::rank_candidates`]
    /// ranks at a node (the others follow in list order): bounds its cost per node.
    pub rank_limit: usize,
    /// Take the path planner's advice: heuristic (bindings tried in the order of the
    /// decompositions' `order_by` hints, measured by information requests) and repair
    /// (a request refused for a reason that does not depend on where the robot is, an
    /// empty or blocked goal region, is never sent again from any pose). Without it,
    /// bindings go in state order and refusals are remembered per pose only.
    pub advice: bool,
}

impl Default for SearchConfig {
    fn default() -> Self {
        Self {
            node_limit: 10_000_000,
            time_limit: Duration::from_secs(60),
            cancel: None,
            methods: MethodSemantics::default(),
            improve: false,
            rank_candidates: false,
            rank_limit: 64,
            advice: true,
        }
    }
}

/// A plan found by the search.
#[derive(Clone, Debug)]
pub struct Solution<Path> {
    /// The plan (the cheapest found, when improving).
    pub plan: Plan<Path>,
    /// What the search did.
    pub stats: Stats,
    /// When improving: whether the search space was exhausted, so no cheaper plan exists
    /// in the domain's decompositions. Always true without improvement.
    pub complete: bool,
}

/// Why a search stopped without a plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// Every decomposition was tried: the task network has no plan.
    NoPlan,
    /// The node limit was reached.
    NodeLimit(u64),
    /// The time limit was reached.
    TimeLimit(Duration),
    /// The cancel flag was raised.
    Cancelled,
}

/// What stopped the search at its deepest point.
#[derive(Clone, Debug, PartialEq)]
pub enum Blocker {
    /// No binding satisfied the operator's symbolic preconditions, or no decomposition's
    /// precondition held for the method (`decomposition`: the last one tried).
    Preconditions {
        /// The label of the last decomposition tried, for a method.
        decomposition: Option<&'static str>,
        /// The literal of that precondition that no partial binding satisfied, as the
        /// domain author wrote it (`"has_camera(r, c)"`), when the definition can say.
        literal: Option<&'static str>,
        /// The literal before it, the last that still held.
        after: Option<&'static str>,
    },
    /// The path planner refused a request.
    Geometry {
        /// Which request.
        request: RequestKind,
        /// Its reason.
        reason: Impossible,
    },
}

/// The deepest point the search reached and what blocked it there.
#[derive(Clone, Debug, PartialEq)]
pub struct DeadEnd {
    /// Depth of the node (number of decompositions and actions above it).
    pub depth: usize,
    /// The task that could not go on, with object names: `(photo r1 a)`.
    pub task: String,
    /// Why.
    pub blocker: Blocker,
    /// How many actions the partial plan had there.
    pub actions_done: usize,
}

impl fmt::Display for DeadEnd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "deepest point: task {} at depth {} after {} action(s): ",
            self.task, self.depth, self.actions_done
        )?;
        match &self.blocker {
            Blocker::Preconditions { decomposition: Some(d), literal: Some(literal), after } => {
                write!(f, "no decomposition applies: in `{d}`, ")?;
                write_blocking(f, literal, *after)
            }
            Blocker::Preconditions { decomposition: None, literal: Some(literal), after } => {
                f.write_str("its precondition ")?;
                write_blocking(f, literal, *after)
            }
            Blocker::Preconditions { decomposition: Some(d), literal: None, .. } => {
                write!(
                    f,
                    "no decomposition applies (preconditions of `{d}` and those before it never matched)"
                )
            }
            Blocker::Preconditions { decomposition: None, literal: None, .. } => {
                write!(f, "its preconditions never matched the state")
            }
            Blocker::Geometry { request, reason } => {
                write!(f, "the path planner refused the {request} request: {reason}")
            }
        }
    }
}

/// "`literal` matched no fact (after `after`)", worded for the literal's kind.
fn write_blocking(f: &mut fmt::Formatter<'_>, literal: &str, after: Option<&str>) -> fmt::Result {
    if literal.contains("==") || literal.contains("!=") {
        write!(f, "`{literal}` is false")?;
    } else if literal.starts_with('!') {
        write!(f, "`{literal}` failed: a matching fact holds")?;
    } else {
        write!(f, "`{literal}` matched no fact")?;
    }
    match after {
        Some(after) => write!(f, " (after `{after}`)"),
        None => Ok(()),
    }
}

/// A search that ended without a plan.
#[derive(Clone, Debug, Error)]
pub struct Failure {
    /// Why it stopped.
    pub kind: FailureKind,
    /// What it did.
    pub stats: Stats,
    /// The deepest point reached, and why it went no further.
    pub dead_end: Option<Box<DeadEnd>>,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            FailureKind::NoPlan => write!(f, "no plan exists for the task network")?,
            FailureKind::NodeLimit(n) => write!(
                f,
                "node limit reached ({n} nodes) before a plan was found; raise `SearchConfig::node_limit`"
            )?,
            FailureKind::TimeLimit(t) => write!(
                f,
                "time limit reached ({t:?}) before a plan was found; raise `SearchConfig::time_limit`"
            )?,
            FailureKind::Cancelled => write!(f, "search cancelled")?,
        }
        if let Some(d) = &self.dead_end {
            write!(f, "; {d}")?;
        }
        Ok(())
    }
}

/// How the task planner and the path planner are coupled (the seed's three ways).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Coupling {
    /// Geometric requests are preconditions, sent during the search; a refused request is
    /// remembered and never sent twice from the same geometric state.
    #[default]
    Interleaved,
    /// A complete task plan with geometry unchecked, then refinement from its first
    /// action; on a geometric failure the task planner is asked for its next plan.
    Hierarchical,
    /// Like [`Coupling::Hierarchical`], but the first action whose geometry is impossible
    /// is reported and the task search resumes at that action.
    HierarchicalWithFeedback,
}

/// Object names of a binding, for traces.
struct DisplaySyms<'a>(&'a [Sym], &'a Objects);

impl fmt::Debug for DisplaySyms<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.0.iter().map(|&s| self.1.name(s))).finish()
    }
}

/// Whether a refusal holds wherever the robot starts from (the goal region itself is
/// empty or blocked), so that the same request from another pose needs no asking.
fn pose_independent(reason: &Impossible) -> bool {
    matches!(
        reason.kind,
        ImpossibleKind::EmptyRegion | ImpossibleKind::RegionBlocked | ImpossibleKind::Unsupported
    )
}

/// The HTN planner, generic over its path planner (statically dispatched).
#[derive(Debug)]
pub struct Planner<P: PathPlanner> {
    /// The path planner answering geometric requests.
    pub path_planner: P,
    /// Limits and options.
    pub config: SearchConfig,
    /// How the two planners are coupled.
    pub coupling: Coupling,
}

/// Where a node stands in the enumeration of its alternatives.
#[derive(Default)]
struct Cursor {
    candidates: Vec<(Task, Route)>,
    all_candidates: bool,
    cand: usize,
    decomp: usize,
    bindings: Bindings,
    order: Vec<u32>,
    /// Alternatives to try among the loaded bindings (fewer than them when advice pruned
    /// some).
    count: usize,
    next: usize,
    loaded: bool,
    applicable: bool,
}

impl Cursor {
    fn reset(&mut self, agenda: &Agenda) {
        self.candidates.clear();
        self.candidates.extend(agenda.first_candidate());
        self.all_candidates = false;
        self.cand = 0;
        self.decomp = 0;
        self.order.clear();
        self.count = 0;
        self.next = 0;
        self.loaded = false;
        self.applicable = false;
    }
}

struct Frame<G> {
    checkpoint: Checkpoint,
    geometry: G,
    agenda: Agenda,
    plan_len: usize,
    cost: f64,
    cursor: Cursor,
}

/// One alternative of a node: candidate task, decomposition, binding.
struct Alternative {
    cand: usize,
    decomp: usize,
    binding: usize,
}

/// The geometric requests of one plan step, kept for refinement.
#[derive(Clone, Debug, Default)]
struct StepRequests {
    attitude: Option<AttitudeRequest>,
    behaviour: Option<BehaviourRequest>,
}

/// What the depth-first search stopped on.
enum Next<Path> {
    /// A plan (its steps; motions filled in only under interleaved coupling).
    Plan(Vec<Step<Path>>, f64),
    /// The search space is exhausted.
    Exhausted,
    /// A limit was hit.
    Stopped(FailureKind),
}

/// A geometric question already refused: same agent, constraints and start geometry.
struct Refusal<G> {
    agent: Sym,
    constraints: Constraints,
    then: Constraints,
    geometry: G,
    reason: Impossible,
}

/// The mutable context of one search.
struct Search<'a, P: PathPlanner> {
    planner: &'a mut P,
    config: &'a SearchConfig,
    coupling: Coupling,
    objects: &'a Objects,
    state: State,
    stats: Stats,
    steps: Vec<Step<P::Path>>,
    requests: Vec<StepRequests>,
    frames: Vec<Frame<P::Geometry>>,
    spare: Vec<Cursor>,
    effects: Effects,
    refused: rustc_hash::FxHashMap<u64, Vec<Refusal<P::Geometry>>>,
    dead_end: Option<(usize, &'static str, Args, Blocker, usize)>,
    started: Instant,
    iterations: u64,
    best_cost: f64,
}

impl<P: PathPlanner> Planner<P> {
    /// A planner with the default limits and interleaved coupling.
    ///
    /// Prefer [`Planner::for_domain`], which also checks that the path planner can plan
    /// for every geometric precondition of the domain before any search.
    pub fn new(path_planner: P) -> Self {
        Self { path_planner, config: SearchConfig::default(), coupling: Coupling::default() }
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

    /// The same planner with `coupling`.
    pub fn with_coupling(mut self, coupling: Coupling) -> Self {
        self.coupling = coupling;
        self
    }

    /// Plans `problem` from the geometric state `geometry`.
    pub fn plan(&mut self, problem: &Problem, geometry: P::Geometry) -> Result<Solution<P::Path>, Failure> {
        let agenda = Agenda::from_network(&problem.tasks, Agenda::default());
        let mut search = Search {
            planner: &mut self.path_planner,
            config: &self.config,
            coupling: self.coupling,
            objects: &problem.objects,
            state: problem.state.clone(),
            stats: Stats { nodes: 1, ..Stats::default() },
            steps: Vec::new(),
            requests: Vec::new(),
            frames: Vec::new(),
            spare: Vec::new(),
            effects: Effects::default(),
            refused: Default::default(),
            dead_end: None,
            started: Instant::now(),
            iterations: 0,
            best_cost: f64::INFINITY,
        };
        search.planner.system(&SystemRequest::Init);
        let cursor = search.new_cursor(&agenda, &geometry);
        let checkpoint = search.state.checkpoint();
        search.frames.push(Frame {
            checkpoint,
            geometry: geometry.clone(),
            agenda,
            plan_len: 0,
            cost: 0.0,
            cursor,
        });
        match self.coupling {
            Coupling::Interleaved => search.interleaved(),
            Coupling::Hierarchical | Coupling::HierarchicalWithFeedback => search.hierarchical(geometry),
        }
    }
}

impl<P: PathPlanner> Search<'_, P> {
    fn new_cursor(&mut self, agenda: &Agenda, geometry: &P::Geometry) -> Cursor {
        let mut c = self.spare.pop().unwrap_or_default();
        c.reset(agenda);
        if self.config.rank_candidates && self.config.advice {
            self.rank(&mut c, agenda, geometry);
        }
        c
    }

    /// Orders the cursor's candidates nearest first (see [`SearchConfig::rank_candidates`]).
    fn rank(&mut self, c: &mut Cursor, agenda: &Agenda, geometry: &P::Geometry) {
        c.candidates.clear();
        agenda.candidates(&mut c.candidates);
        c.all_candidates = true;
        if c.candidates.len() < 2 {
            return;
        }
        // Primitive candidates go first, in list order; they continue decompositions
        // under way, and starting another task between two of their steps could take a
        // resource they rely on (a calibration, an empty store). The methods' keys only
        // matter once every primitive failed, so they are not measured then.
        if c.candidates.iter().any(|(t, _)| t.def.is_primitive()) {
            c.candidates.sort_by_key(|(t, _)| !t.def.is_primitive());
            return;
        }
        // Nearest first among the first `rank_limit` candidates (a window over the list,
        // bounding the information requests per node); the others follow in list order.
        let window = c.candidates.len().min(self.config.rank_limit);
        let mut keyed: Vec<(f64, usize)> = Vec::with_capacity(c.candidates.len());
        for (i, (task, _)) in c.candidates.iter().enumerate().take(window) {
            let mut key = 0.0;
            if let TaskBody::Method(m) = &task.def.body {
                for d in m.decompositions {
                    c.bindings.reset(d.variables);
                    (d.bindings)(&task.args, &self.state, &mut c.bindings);
                    if c.bindings.is_empty() {
                        continue;
                    }
                    if let Some(order_by) = d.order_by {
                        key = f64::INFINITY;
                        for b in 0..c.bindings.len() {
                            let request = InformationRequest { quantity: order_by(c.bindings.get(b)) };
                            self.stats.information_requests += 1;
                            if let Ok(v) = self.planner.information(geometry, &request) {
                                key = f64::min(key, v);
                            }
                        }
                    }
                    break;
                }
            }
            keyed.push((key, i));
        }
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        keyed.extend((window..c.candidates.len()).map(|i| (f64::INFINITY, i)));
        let mut ranked = Vec::with_capacity(c.candidates.len());
        for (_, i) in keyed {
            ranked.push(c.candidates[i].clone());
        }
        c.candidates = ranked;
    }

    fn note_dead_end(&mut self, depth: usize, task: &Task, blocker: Blocker, actions: usize) {
        self.note_dead_end_of(depth, task.def.name, &task.args, blocker, actions);
    }

    fn note_dead_end_of(
        &mut self,
        depth: usize,
        name: &'static str,
        args: &[Sym],
        blocker: Blocker,
        actions: usize,
    ) {
        if self.deeper(depth) {
            self.dead_end = Some((depth, name, Args::from_slice(args), blocker, actions));
        }
    }

    /// Whether a dead end at `depth` would be the deepest so far.
    fn deeper(&self, depth: usize) -> bool {
        self.dead_end.as_ref().is_none_or(|d| depth > d.0)
    }

    fn stop_reason(&self) -> Option<FailureKind> {
        if self.stats.nodes >= self.config.node_limit {
            return Some(FailureKind::NodeLimit(self.config.node_limit));
        }
        if self.started.elapsed() >= self.config.time_limit {
            return Some(FailureKind::TimeLimit(self.config.time_limit));
        }
        if self.config.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Some(FailureKind::Cancelled);
        }
        None
    }

    fn finish(
        mut self,
        best: Option<Plan<P::Path>>,
        stop: Option<FailureKind>,
    ) -> Result<Solution<P::Path>, Failure> {
        self.stats.elapsed = self.started.elapsed();
        if let Some(plan) = &best {
            for (index, step) in plan.steps.iter().enumerate() {
                let action = ActionRef { name: step.name, args: step.args.clone() };
                self.planner.system(&SystemRequest::NextStep { index, action });
            }
        }
        self.planner.system(&SystemRequest::Finalise { solved: best.is_some() });
        match best {
            Some(plan) => Ok(Solution { plan, stats: self.stats, complete: stop.is_none() }),
            None => Err(Failure {
                kind: stop.unwrap_or(FailureKind::NoPlan),
                stats: self.stats,
                dead_end: self.dead_end.map(|(depth, name, args, blocker, actions_done)| {
                    Box::new(DeadEnd {
                        depth,
                        task: DisplayTask { name, args: &args, objects: self.objects }.to_string(),
                        blocker,
                        actions_done,
                    })
                }),
            }),
        }
    }

    /// Interleaved coupling: geometry checked during the search; with `improve`, branch
    /// and bound over the plans found.
    fn interleaved(mut self) -> Result<Solution<P::Path>, Failure> {
        let mut best = None;
        loop {
            match self.next_plan() {
                Next::Plan(steps, cost) => {
                    best = Some(Plan { steps });
                    if !self.config.improve {
                        return self.finish(best, None);
                    }
                    self.best_cost = cost;
                }
                Next::Exhausted => return self.finish(best, None),
                Next::Stopped(kind) => return self.finish(best, Some(kind)),
            }
        }
    }

    /// Hierarchical couplings: task plans with geometry unchecked, then refinement.
    fn hierarchical(mut self, geometry: P::Geometry) -> Result<Solution<P::Path>, Failure> {
        loop {
            match self.next_plan() {
                Next::Plan(mut steps, _) => match self.refine(&mut steps, geometry.clone()) {
                    Ok(()) => return self.finish(Some(Plan { steps }), None),
                    Err(failed) => {
                        if self.coupling == Coupling::HierarchicalWithFeedback {
                            self.resume_at(failed);
                        }
                    }
                },
                Next::Exhausted => return self.finish(None, None),
                Next::Stopped(kind) => return self.finish(None, Some(kind)),
            }
        }
    }

    /// Sends the plan's geometric requests in order, from the first action; fills in the
    /// motions, or returns the index of the first step whose geometry is impossible.
    fn refine(&mut self, steps: &mut [Step<P::Path>], mut geometry: P::Geometry) -> Result<(), usize> {
        for (i, step) in steps.iter_mut().enumerate() {
            let requests = &self.requests[i];
            if let Some(request) = &requests.attitude {
                self.stats.attitude_requests += 1;
                match self.planner.attitude(&geometry, request) {
                    Ok(done) => {
                        step.cost += done.motion.cost;
                        step.approach = Some(done.motion);
                        geometry = done.geometry;
                    }
                    Err(reason) => return Err(self.refinement_failed(i, RequestKind::Attitude, reason)),
                }
            }
            if let Some(request) = &self.requests[i].behaviour {
                self.stats.behaviour_requests += 1;
                match self.planner.behaviour(&geometry, request) {
                    Ok(done) => {
                        step.cost += done.motion.cost;
                        step.behaviour = Some(done.motion);
                        geometry = done.geometry;
                    }
                    Err(reason) => return Err(self.refinement_failed(i, RequestKind::Behaviour, reason)),
                }
            }
        }
        Ok(())
    }

    fn refinement_failed(&mut self, step: usize, request: RequestKind, reason: Impossible) -> usize {
        self.stats.impossible += 1;
        let depth = self.frames.len();
        if let Some(s) = self.steps.get(step) {
            let (name, args) = (s.name, s.args.clone());
            self.note_dead_end_of(depth, name, &args, Blocker::Geometry { request, reason }, step);
        }
        step
    }

    /// Backtracks the task search to the node that chose step `step`, so that its next
    /// alternative is tried (the seed's "resume at that operator").
    fn resume_at(&mut self, step: usize) {
        let chose_it = (0..self.frames.len().saturating_sub(1))
            .rev()
            .find(|&i| self.frames[i].plan_len == step && self.frames[i + 1].plan_len == step + 1);
        if let Some(i) = chose_it {
            while self.frames.len() > i + 1 {
                self.pop();
            }
        }
    }

    fn was_refused(&self, key: u64, request: &AttitudeRequest, geometry: &P::Geometry) -> Option<Impossible> {
        self.refused
            .get(&key)?
            .iter()
            .find(|r| {
                r.agent == request.agent
                    && r.constraints == request.constraints
                    && r.then == request.then
                    && (&r.geometry == geometry || (self.config.advice && pose_independent(&r.reason)))
            })
            .map(|r| r.reason.clone())
    }

    /// Continues the depth-first search to its next plan.
    fn next_plan(&mut self) -> Next<P::Path> {
        while let Some(top) = self.frames.len().checked_sub(1) {
            self.iterations += 1;
            if (self.iterations % 256 == 1 || self.stats.nodes >= self.config.node_limit)
                && let Some(stop) = self.stop_reason()
            {
                return Next::Stopped(stop);
            }
            if self.frames[top].agenda.is_empty() {
                self.stats.plans_found += 1;
                let (plan_len, cost) = (self.frames[top].plan_len, self.frames[top].cost);
                let steps = self.steps[..plan_len].to_vec();
                self.pop();
                return Next::Plan(steps, cost);
            }
            self.state.undo_to(self.frames[top].checkpoint);
            let depth = top;
            let mut frame = match self.frames.pop() {
                Some(frame) => frame,
                None => break,
            };
            let alternative = self.next_alternative(&mut frame, depth);
            self.frames.push(frame);
            let Some(alt) = alternative else {
                self.stats.backtracks += 1;
                tracing::debug!(target: "htn", depth, "backtrack: no alternative left");
                self.pop();
                continue;
            };
            if let Some(child) = self.expand(top, &alt) {
                self.frames.push(child);
                self.stats.nodes += 1;
                self.stats.max_depth = self.stats.max_depth.max(self.frames.len() - 1);
                self.stats.peak_stack = self.stats.peak_stack.max(self.frames.len());
            }
        }
        Next::Exhausted
    }

    /// The child of node `top` for alternative `alt`, or `None` if its geometry is refused
    /// or it cannot beat the best plan.
    fn expand(&mut self, top: usize, alt: &Alternative) -> Option<Frame<P::Geometry>> {
        let frame = &self.frames[top];
        let (task, route) = frame.cursor.candidates[alt.cand].clone();
        let binding: SmallVec<[Sym; 16]> = SmallVec::from_slice(frame.cursor.bindings.get(alt.binding));
        let mut child = match &task.def.body {
            TaskBody::Method(m) => {
                let decomposition = &m.decompositions[alt.decomp];
                tracing::debug!(
                    target: "htn",
                    depth = top,
                    task = %task.display(self.objects),
                    decomposition = decomposition.label,
                    binding = ?DisplaySyms(&binding, self.objects),
                    "decompose"
                );
                let mut builder = NetworkBuilder::new();
                (decomposition.subtasks)(&binding, &mut builder);
                let subtasks = Agenda::from_network(&builder.take(), Agenda::default());
                Frame {
                    checkpoint: frame.checkpoint,
                    geometry: frame.geometry.clone(),
                    agenda: frame.agenda.replace(&route, &subtasks),
                    plan_len: frame.plan_len,
                    cost: frame.cost,
                    cursor: Cursor::default(),
                }
            }
            TaskBody::Operator(op) => {
                let action = ActionRef { name: task.def.name, args: task.args.clone() };
                let agent = op.agent.and_then(|i| binding.get(i).copied()).unwrap_or(Sym::NONE);
                let attitude = op.attitude.map(|write| {
                    let mut constraints = Constraints::new();
                    write(&binding, &mut constraints);
                    let mut then = Constraints::new();
                    if let Some(behaviour) = op.behaviour {
                        behaviour(&binding, &mut then);
                    }
                    AttitudeRequest { agent, action: action.clone(), constraints, then }
                });
                let behaviour = op.behaviour.map(|write| {
                    let mut constraints = Constraints::new();
                    write(&binding, &mut constraints);
                    BehaviourRequest { agent, action, constraints }
                });
                let mut approach: Option<Motion<P::Path>> = None;
                let mut during: Option<Motion<P::Path>> = None;
                let mut moved: Option<P::Geometry> = None;
                if self.coupling == Coupling::Interleaved {
                    let mut blocked = None;
                    if let Some(request) = &attitude {
                        match self.send_attitude(top, request) {
                            Ok(done) => {
                                approach = Some(done.motion);
                                moved = Some(done.geometry);
                            }
                            Err(reason) => {
                                blocked = Some(Blocker::Geometry { request: RequestKind::Attitude, reason })
                            }
                        }
                    }
                    if let (None, Some(request)) = (&blocked, &behaviour) {
                        self.stats.behaviour_requests += 1;
                        let frame = &self.frames[top];
                        match self.planner.behaviour(moved.as_ref().unwrap_or(&frame.geometry), request) {
                            Ok(done) => {
                                during = Some(done.motion);
                                moved = Some(done.geometry);
                            }
                            Err(reason) => {
                                blocked = Some(Blocker::Geometry { request: RequestKind::Behaviour, reason })
                            }
                        }
                    }
                    if let Some(blocker) = blocked {
                        tracing::debug!(target: "htn", depth = top, task = %task.display(self.objects), ?blocker, "refused");
                        self.stats.impossible += 1;
                        let plan_len = self.frames[top].plan_len;
                        self.note_dead_end(top, &task, blocker, plan_len);
                        return None;
                    }
                }
                let frame = &self.frames[top];
                let cost = (op.cost)(&binding)
                    + approach.as_ref().map_or(0.0, |m| m.cost)
                    + during.as_ref().map_or(0.0, |m| m.cost);
                let total = frame.cost + cost;
                if self.config.improve && total >= self.best_cost {
                    return None;
                }
                tracing::debug!(target: "htn", depth = top, action = %task.display(self.objects), cost, "apply");
                self.effects.clear();
                (op.effects)(&binding, &mut self.effects);
                self.effects.apply(&mut self.state);
                self.steps.truncate(frame.plan_len);
                self.requests.truncate(frame.plan_len);
                self.steps.push(Step {
                    def: task.def,
                    name: task.def.name,
                    args: task.args.clone(),
                    cost,
                    approach,
                    behaviour: during,
                });
                self.requests.push(if self.coupling == Coupling::Interleaved {
                    StepRequests::default()
                } else {
                    StepRequests { attitude, behaviour }
                });
                Frame {
                    checkpoint: self.state.checkpoint(),
                    geometry: moved.unwrap_or_else(|| frame.geometry.clone()),
                    agenda: frame.agenda.replace(&route, &Agenda::default()),
                    plan_len: self.steps.len(),
                    cost: total,
                    cursor: Cursor::default(),
                }
            }
        };
        child.cursor = self.new_cursor(&child.agenda, &child.geometry);
        Some(child)
    }

    /// Sends an attitude request, unless the same question was refused before.
    fn send_attitude(
        &mut self,
        top: usize,
        request: &AttitudeRequest,
    ) -> Result<Satisfied<P::Geometry, P::Path>, Impossible> {
        let geometry = &self.frames[top].geometry;
        let key = {
            use std::hash::{Hash, Hasher};
            let mut h = rustc_hash::FxHasher::default();
            request.agent.hash(&mut h);
            hash_constraints(&request.constraints, &mut h);
            hash_constraints(&request.then, &mut h);
            h.finish()
        };
        if let Some(reason) = self.was_refused(key, request, geometry) {
            return Err(reason);
        }
        self.stats.attitude_requests += 1;
        tracing::trace!(target: "htn", agent = request.agent.0, action = request.action.name, constraints = ?request.constraints, "attitude request");
        self.planner.attitude(geometry, request).inspect_err(|reason| {
            self.refused.entry(key).or_default().push(Refusal {
                agent: request.agent,
                constraints: request.constraints.clone(),
                then: request.then.clone(),
                geometry: geometry.clone(),
                reason: reason.clone(),
            });
        })
    }

    fn pop(&mut self) {
        if let Some(frame) = self.frames.pop() {
            self.spare.push(frame.cursor);
        }
    }

    /// The next alternative of `frame`, loading bindings as candidates and
    /// decompositions are reached. The state must be the frame's.
    fn next_alternative(&mut self, frame: &mut Frame<P::Geometry>, depth: usize) -> Option<Alternative> {
        loop {
            let c = &mut frame.cursor;
            if c.loaded {
                if c.next < c.count {
                    let binding = c.order.get(c.next).map_or(c.next, |&i| i as usize);
                    c.next += 1;
                    return Some(Alternative { cand: c.cand, decomp: c.decomp, binding });
                }
                c.loaded = false;
                let more_decompositions = match &c.candidates[c.cand].0.def.body {
                    TaskBody::Method(m) => {
                        c.decomp + 1 < m.decompositions.len()
                            && !(self.config.methods == MethodSemantics::FirstApplicable && c.applicable)
                    }
                    TaskBody::Operator(_) => false,
                };
                if more_decompositions {
                    c.decomp += 1;
                } else {
                    c.cand += 1;
                    c.decomp = 0;
                    c.applicable = false;
                    if c.cand >= c.candidates.len() && !c.all_candidates {
                        c.all_candidates = true;
                        c.candidates.clear();
                        frame.agenda.candidates(&mut c.candidates);
                    }
                    if c.cand >= c.candidates.len() {
                        return None;
                    }
                }
            }
            self.load(frame, depth);
        }
    }

    /// Loads the bindings of the cursor's (candidate, decomposition).
    fn load(&mut self, frame: &mut Frame<P::Geometry>, depth: usize) {
        let c = &mut frame.cursor;
        let Some((task, _)) = c.candidates.get(c.cand) else {
            c.loaded = true;
            c.bindings.reset(0);
            return;
        };
        c.order.clear();
        c.next = 0;
        c.loaded = true;
        let mut last_decomposition = true;
        let mut ordered = false;
        let mut pruned: Option<Impossible> = None;
        match &task.def.body {
            TaskBody::Operator(op) => {
                c.bindings.reset(op.variables);
                (op.bindings)(&task.args, &self.state, &mut c.bindings);
            }
            TaskBody::Method(m) => match m.decompositions.get(c.decomp) {
                None => c.bindings.reset(0),
                Some(d) => {
                    last_decomposition = c.decomp + 1 >= m.decompositions.len();
                    c.bindings.reset(d.variables);
                    (d.bindings)(&task.args, &self.state, &mut c.bindings);
                    if let Some(order_by) = d.order_by.filter(|_| c.bindings.len() > 1 && self.config.advice)
                    {
                        // A binding whose hint the path planner finds unreachable from here
                        // is pruned: in a static world what is unreachable from the
                        // current pose stays so from every pose reachable from it.
                        let mut keyed: Vec<(f64, u32)> = Vec::with_capacity(c.bindings.len());
                        for i in 0..c.bindings.len() {
                            let request = InformationRequest { quantity: order_by(c.bindings.get(i)) };
                            self.stats.information_requests += 1;
                            match self.planner.information(&frame.geometry, &request) {
                                Ok(key) => keyed.push((key, i as u32)),
                                Err(reason) if reason.kind == ImpossibleKind::Unreachable => {
                                    pruned = Some(reason);
                                }
                                Err(_) => keyed.push((f64::INFINITY, i as u32)),
                            }
                        }
                        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                        c.order.extend(keyed.into_iter().map(|(_, i)| i));
                        ordered = true;
                    }
                }
            },
        }
        c.count = if ordered { c.order.len() } else { c.bindings.len() };
        if c.count > 0 {
            c.applicable = true;
        } else if let Some(reason) = pruned {
            let (task, plan_len) = (task.clone(), frame.plan_len);
            let blocker = Blocker::Geometry { request: RequestKind::Information, reason };
            self.note_dead_end(depth, &task, blocker, plan_len);
        } else if last_decomposition && !c.applicable && self.deeper(depth) {
            self.note_symbolic_dead_end(depth, task, c.decomp, frame.plan_len);
        }
    }

    /// Records a new deepest point where `task` (at decomposition `decomp`, for a method)
    /// has no binding; only now asks which literal blocked, off the matching path.
    #[cold]
    #[inline(never)]
    fn note_symbolic_dead_end(&mut self, depth: usize, task: &Task, decomp: usize, actions: usize) {
        let (decomposition, literals, diagnose) = match &task.def.body {
            TaskBody::Operator(op) => (None, op.literals, op.diagnose),
            TaskBody::Method(m) => match m.decompositions.get(decomp) {
                Some(d) => (Some(d.label), d.literals, d.diagnose),
                None => (None, &[][..], None),
            },
        };
        let Diagnosis { literal, after } = Diagnosis::of(literals, diagnose, &task.args, &self.state);
        self.note_dead_end(depth, task, Blocker::Preconditions { decomposition, literal, after }, actions);
    }
}

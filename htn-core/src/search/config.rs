//! What a search is asked to do: its limits and options, grouped by what they act on,
//! with presets for the usual searches and a check that refuses options that contradict
//! each other; how methods are tried; and how the task planner and the path planner are
//! coupled.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use thiserror::Error;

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

/// What branch and bound ([`SearchConfig::improvement`]) minimises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Objective {
    /// The sum of the steps' costs (operators' costs plus motions').
    #[default]
    Cost,
    /// When the last step ends, with the robots acting in parallel (see
    /// [`schedule`](mod@crate::schedule)): the search keeps the timelines of its partial plan
    /// (their time is known as each step is applied) and prunes a step ending no earlier
    /// than the best plan's makespan. A method's bindings are ordered for allocation: by
    /// their `order_by` hint (nearest first), else least busy robot first (the binding
    /// whose robots are free earliest); then, when the task heads the agenda, each binding
    /// is probed for when it would be done (a short depth-first descent completing the
    /// task on the timelines) and they are tried earliest finish first, the first order
    /// breaking ties (the nearest robot may be the busiest). Under the hierarchical
    /// couplings, motions are known only after refinement, so the bound counts the
    /// operators' own durations only.
    Makespan,
}

/// Limits and options of a search, in groups. Every search is bounded: the defaults stop
/// it after ten million nodes or one minute.
///
/// Start from [`SearchConfig::default`] or a preset ([`first_plan`](Self::first_plan),
/// [`anytime`](Self::anytime), [`makespan`](Self::makespan), [`hddl`](Self::hddl)) and
/// change it with the `with_*` methods or through the groups' fields. The planner
/// [checks](Self::check) the configuration before it searches: options that contradict
/// each other end the search at once with [`FailureKind::Config`](crate::FailureKind::Config).
///
/// ```
/// use htn_core::{Objective, SearchConfig};
///
/// let config = SearchConfig::makespan().with_node_limit(20_000);
/// assert_eq!(config.objective, Objective::Makespan);
/// assert!(config.order.rank_candidates);
/// assert!(config.check(htn_core::Coupling::Interleaved).is_ok());
/// ```
#[derive(Clone, Debug, Default)]
#[non_exhaustive]
pub struct SearchConfig {
    /// When the search stops.
    pub limits: SearchLimits,
    /// What a plan is measured by, for improvement and for allocating tasks to robots.
    pub objective: Objective,
    /// Whether the search goes on after its first plan, and how.
    pub improvement: Improvement,
    /// The order in which alternatives are tried.
    pub order: SearchOrder,
    /// What the search does not try.
    pub pruning: Pruning,
    /// What the plan found carries besides its steps.
    pub output: PlanOutput,
    /// An allocation to follow ([`Allocation`](super::Allocation)): a method's bindings
    /// with a task's assigned robot are tried first, the others after in the order the
    /// rest of this configuration gives them, and such a task is not probed (its robot
    /// is decided). `None`: none.
    pub allocation: Option<std::sync::Arc<super::Allocation>>,
}

/// When a search stops ([`SearchConfig::limits`]).
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct SearchLimits {
    /// Stop after creating this many nodes.
    pub node_limit: u64,
    /// Stop after this much wall time.
    pub time_limit: Duration,
    /// Stop when this flag becomes true (checked every few hundred nodes).
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Default for SearchLimits {
    fn default() -> Self {
        Self { node_limit: 10_000_000, time_limit: Duration::from_secs(60), cancel: None }
    }
}

/// Whether a search goes on after its first plan ([`SearchConfig::improvement`]):
/// depth-first branch and bound on the [`Objective`], until the space is exhausted or a
/// limit is hit, the best plan found being returned. Costs must be non-negative.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Improvement {
    /// The first plan found is returned.
    #[default]
    FirstPlan,
    /// Branch and bound from the first plan on (one descent, never restarted).
    BranchAndBound,
    /// Branch and bound that restarts from the root (see [`Restarts`]).
    Restarting(Restarts),
}

impl Improvement {
    /// Branch and bound restarting after `nodes` nodes without a better plan, from seed 0.
    pub fn restarting(nodes: u64) -> Self {
        Self::Restarting(Restarts::every(nodes))
    }

    /// Whether the search goes on after its first plan.
    #[inline]
    pub fn improves(self) -> bool {
        self != Self::FirstPlan
    }

    /// The nodes between restarts (0: never).
    pub fn restart_nodes(self) -> u64 {
        match self {
            Self::Restarting(r) => r.nodes,
            Self::FirstPlan | Self::BranchAndBound => 0,
        }
    }

    /// The seed of the restarts' perturbations (0 without restarts).
    pub fn seed(self) -> u64 {
        match self {
            Self::Restarting(r) => r.seed,
            Self::FirstPlan | Self::BranchAndBound => 0,
        }
    }
}

/// When improving: the search restarts from the root once [`nodes`](Self::nodes) nodes
/// have been created without a better plan, keeping the best plan and its bound, with the
/// advice's orderings perturbed (seeded by [`seed`](Self::seed)) so that the next descent
/// explores other top-level choices instead of the leaves under the first one; the
/// interval grows by half at each restart. A restart that exhausts its space still proves
/// the best plan optimal. Restarts apply under the interleaved coupling only.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Restarts {
    /// The nodes before the first restart (0: never, as
    /// [`Improvement::BranchAndBound`]).
    pub nodes: u64,
    /// Seed of the perturbations (the first descent is never perturbed, so the first plan
    /// does not depend on it).
    pub seed: u64,
}

impl Restarts {
    /// Restarts after `nodes` nodes, perturbed from seed 0.
    pub fn every(nodes: u64) -> Self {
        Self { nodes, seed: 0 }
    }

    /// The same restarts perturbed from `seed`.
    #[must_use]
    pub fn with_seed(self, seed: u64) -> Self {
        Self { seed, ..self }
    }
}

/// The order in which a search tries alternatives ([`SearchConfig::order`]).
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub struct SearchOrder {
    /// How method decompositions are tried.
    pub methods: MethodSemantics,
    /// Heuristic advice from the path planner: when several tasks may go next, try them
    /// by increasing "distance", the smallest `order_by` value of the first applicable
    /// decomposition (nearest objective first) instead of in list order; primitive tasks
    /// (steps of decompositions under way) first, and then nothing is measured. Costs one
    /// information request per binding of each ranked candidate; needs
    /// [`advice`](Self::advice). Under [`Objective::Makespan`], instead: a task under way
    /// goes on before another starts, and when only the problem's own tasks may go next,
    /// each is probed (completed alone, depth first, from the node) and they are tried
    /// earliest finish first.
    pub rank_candidates: bool,
    /// How many candidates, from the head of the list,
    /// [`rank_candidates`](Self::rank_candidates) ranks at a node (the others follow in
    /// list order): bounds its cost per node.
    pub rank_limit: usize,
    /// Take the path planner's advice: heuristic (bindings tried in the order of the
    /// decompositions' `order_by` hints, measured by information requests) and repair
    /// (a request refused for a reason that does not depend on where the robot is, an
    /// empty or blocked goal region, is never sent again from any pose). Without it,
    /// bindings go in state order and refusals are remembered per pose only.
    pub advice: bool,
    /// Whether a compound task's alternatives are ordered by their descent to a first
    /// action (see [`DescentOrder`]).
    pub descent_order: DescentOrder,
}

impl Default for SearchOrder {
    fn default() -> Self {
        Self {
            methods: MethodSemantics::default(),
            rank_candidates: false,
            rank_limit: 64,
            advice: true,
            descent_order: DescentOrder::Off,
        }
    }
}

/// Descent ordering ([`SearchOrder::descent_order`]): a compound task's decompositions
/// and bindings are tried by how many compound tasks would be decomposed, each the first
/// subtask of the one before, until an action that applies in the node's state (computed
/// breadth first over those chains, once per state, where no step changes it); an
/// alternative whose chain never reaches an applicable action is not tried (it could not
/// start). Ties keep the domain's order. A recursive navigation task
/// (`get_to(v, l) -> get_to(v, m) drive(v, m, l)`) then takes the road towards the
/// vehicle (a shortest path, not the first road's whole subtree), a delivery the vehicle
/// nearest its package, and a vehicle already there stays. Changes which plan is found
/// first, not which exist; does not apply to a decomposition with an `order_by` hint (the
/// path planner's advice orders those).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum DescentOrder {
    /// Alternatives are tried in the domain's order.
    #[default]
    Off,
    /// Descent ordering, explored afresh in every state.
    Fresh,
    /// Descent ordering, an exploration kept past its state with what it read of the
    /// state: a later state that asks for a task it settled takes that descent when none
    /// of the facts it read has changed since (after a truck drives, the other trucks'
    /// distances stand). The orders are the same as [`Fresh`](Self::Fresh)'s, and so are
    /// the plans; only the time differs. The search starts keeping after a few
    /// explorations, and stops when several in a row find nothing to take
    /// ([`Stats::descents_kept`](crate::plan::Stats::descents_kept) tells how many were
    /// taken).
    Kept,
}

impl DescentOrder {
    /// Whether alternatives are ordered by descent.
    #[inline]
    pub fn on(self) -> bool {
        self != Self::Off
    }
}

/// What a search does not try ([`SearchConfig::pruning`]).
#[derive(Clone, Copy, Debug, Default)]
#[non_exhaustive]
pub struct Pruning {
    /// Loop check (HyperTensioN's "dejavu", SHOP's practice): a compound task is not
    /// decomposed when the same task, with the same arguments, is its ancestor in the
    /// decomposition tree and no step was applied since the ancestor was decomposed (so
    /// the state is the same). This ends left recursions such as `get_to(v, l) ->
    /// get_to(v, m) drive(v, m, l)`, which a depth-first search would otherwise descend
    /// without end. What it cuts has a twin, with the inner task's subtree in the
    /// ancestor's place, that is shorter by the tasks the repetition was nested among; the
    /// twin is a plan when those tasks leave the state as the inner task left it (true of
    /// navigation recursions), not in general (a recursion whose repetitions count
    /// something the rest needs): hence off by default. Costs a second, tagged agenda per
    /// node while on.
    pub loop_check: bool,
    /// At a node where several unordered tasks may go next, commit to the first (in list
    /// order, or the ranking's) that has an applicable alternative: when its alternatives
    /// fail, the node fails instead of trying the others first. Unordered tasks are then
    /// interleaved only where the first cannot progress, as a linearising planner would
    /// order them, not in every interleaving (which is what makes a depth-first search of
    /// a partial order exponential). Incomplete: a problem whose only plans start another
    /// task first is missed, so a caller that gets no plan may search again without it.
    pub commit_candidate: bool,
    /// Unordered tasks are not interleaved: a task taken from an unordered group is
    /// finished (its whole decomposition) before a sibling starts, so the search orders
    /// the group's tasks one after another, as a linearising planner does, instead of
    /// interleaving their subtasks. Without it, a task whose next subtask cannot progress
    /// yet (a navigation out of reach) lets the others start in its middle, and a
    /// depth-first search wanders among those interleavings. Incomplete: a problem whose
    /// only plans interleave is missed, so a caller that gets no plan may search again
    /// without it.
    pub sequential: bool,
    /// Remember the nodes whose every alternative failed, by symbolic state and tasks
    /// left (two 64-bit fingerprints), and do not search such a node again when another
    /// path reaches it: one move written by two methods, or steps that commute, lead to
    /// the same node, and depth-first backtracking would otherwise search its subtree
    /// once per path, which compounds with every such choice above a dead end. A node's
    /// outcome must be a function of those two, so the check refuses it when improving,
    /// minimising makespan or under the hierarchical couplings (a bound or geometry
    /// checked later decides it too); the geometry is not part of the key, so it is meant
    /// for symbolic problems (a pose-dependent refusal would be remembered as if it held
    /// from every pose). With [`loop_check`](Self::loop_check), what a node's subtree cut
    /// depends on its ancestors: a node failing under one path is taken to fail under
    /// all. Costs 16 bytes per failed node, up to four million of them.
    pub memo_failures: bool,
}

/// What the plan a search finds carries besides its steps ([`SearchConfig::output`]).
#[derive(Clone, Copy, Debug, Default)]
#[non_exhaustive]
pub struct PlanOutput {
    /// Record the plan's decomposition tree ([`Plan::tree`](crate::Plan::tree)): which
    /// method and decomposition produced which steps. Rebuilt from the search stack only
    /// when a plan is found, so a search without it costs nothing more.
    pub record_tree: bool,
    /// The least gap, seconds, between a step and a step it waits for on the timelines
    /// (0: it may start when the other ends; a plan validator's epsilon, e.g. 0.01, for
    /// plans it checks). Finite and not negative.
    pub separation: f64,
}

/// Options of a [`SearchConfig`] that contradict each other, as
/// [`SearchConfig::check`] finds them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The failure memory with improvement: a bound makes a node's outcome depend on the
    /// path to it.
    #[error(
        "`pruning.memo_failures` cannot be used with improvement (a bound makes a node's outcome \
         depend on the path to it): turn one of them off"
    )]
    MemoWhileImproving,
    /// The failure memory when minimising makespan: the timelines make a node's outcome
    /// depend on the path to it.
    #[error(
        "`pruning.memo_failures` cannot be used with `Objective::Makespan` (the timelines make a \
         node's outcome depend on the path to it): turn it off"
    )]
    MemoUnderMakespan,
    /// The failure memory under a hierarchical coupling: geometry checked after the
    /// search decides whether a node fails.
    #[error(
        "`pruning.memo_failures` cannot be used with the {0:?} coupling (geometry checked after \
         the search decides whether a node fails): turn it off"
    )]
    MemoUnderHierarchy(Coupling),
    /// Restarts under a hierarchical coupling, which never restarts.
    #[error(
        "restarts (`Improvement::Restarting`) apply under the interleaved coupling only, not \
         {0:?}: use `Improvement::BranchAndBound`"
    )]
    RestartsUnderHierarchy(Coupling),
    /// Candidates ranked by distance without the path planner's advice that measures it.
    #[error(
        "`order.rank_candidates` ranks by the path planner's advice, which `order.advice` \
         turns off: turn both on or both off"
    )]
    RankingWithoutAdvice,
    /// A negative or non-finite separation.
    #[error("`output.separation` must be a finite number of seconds, 0 or more")]
    BadSeparation,
}

/// The nodes between the restarts of [`SearchConfig::anytime`], the interval the examples
/// and their measurements use.
pub const ANYTIME_RESTART_NODES: u64 = 2_000;

impl SearchConfig {
    /// A hybrid planner's first plan: the path planner's advice ranks the tasks that may
    /// go next, nearest objective first ([`SearchOrder::rank_candidates`]).
    pub fn first_plan() -> Self {
        Self::default().with_rank_candidates(true)
    }

    /// [`first_plan`](Self::first_plan), then branch and bound restarting every
    /// [`ANYTIME_RESTART_NODES`] nodes without a better plan, until a limit is hit (give it
    /// a time limit).
    pub fn anytime() -> Self {
        Self::first_plan().with_improvement(Improvement::restarting(ANYTIME_RESTART_NODES))
    }

    /// [`first_plan`](Self::first_plan) minimising the makespan: tasks allocated to the
    /// robots that finish them earliest ([`Objective::Makespan`]).
    pub fn makespan() -> Self {
        Self::first_plan().with_objective(Objective::Makespan)
    }

    /// An HDDL problem's search (symbolic, often left-recursive): the loop check, the
    /// failure memory, descent ordering with explorations kept, and the decomposition
    /// tree recorded (an HDDL plan lists it).
    pub fn hddl() -> Self {
        let mut config = Self::default().with_record_tree(true).with_descent_order(DescentOrder::Kept);
        config.pruning.loop_check = true;
        config.pruning.memo_failures = true;
        config
    }

    /// Whether these options may be searched with under `coupling`: the first pair of
    /// options that contradict each other, else `Ok`. The planner checks before every
    /// search.
    pub fn check(&self, coupling: Coupling) -> Result<(), ConfigError> {
        let hierarchical = coupling != Coupling::Interleaved;
        if self.pruning.memo_failures {
            if self.improvement.improves() {
                return Err(ConfigError::MemoWhileImproving);
            }
            if self.objective == Objective::Makespan {
                return Err(ConfigError::MemoUnderMakespan);
            }
            if hierarchical {
                return Err(ConfigError::MemoUnderHierarchy(coupling));
            }
        }
        if hierarchical && self.improvement.restart_nodes() > 0 {
            return Err(ConfigError::RestartsUnderHierarchy(coupling));
        }
        if self.order.rank_candidates && !self.order.advice && self.objective == Objective::Cost {
            return Err(ConfigError::RankingWithoutAdvice);
        }
        let separation = self.output.separation;
        if !(separation.is_finite() && separation >= 0.0) {
            return Err(ConfigError::BadSeparation);
        }
        Ok(())
    }

    /// The same options with `limits`.
    #[must_use]
    pub fn with_limits(mut self, limits: SearchLimits) -> Self {
        self.limits = limits;
        self
    }

    /// The same options stopping after `nodes` nodes.
    #[must_use]
    pub fn with_node_limit(mut self, nodes: u64) -> Self {
        self.limits.node_limit = nodes;
        self
    }

    /// The same options stopping after `time`.
    #[must_use]
    pub fn with_time_limit(mut self, time: Duration) -> Self {
        self.limits.time_limit = time;
        self
    }

    /// The same options stopping when `cancel` becomes true.
    #[must_use]
    pub fn with_cancel(mut self, cancel: Arc<AtomicBool>) -> Self {
        self.limits.cancel = Some(cancel);
        self
    }

    /// The same options minimising `objective`.
    #[must_use]
    pub fn with_objective(mut self, objective: Objective) -> Self {
        self.objective = objective;
        self
    }

    /// The same options following `allocation` ([`SearchConfig::allocation`]).
    #[must_use]
    pub fn with_allocation(mut self, allocation: super::Allocation) -> Self {
        self.allocation = Some(std::sync::Arc::new(allocation));
        self
    }

    /// The same options improving as `improvement` says.
    #[must_use]
    pub fn with_improvement(mut self, improvement: Improvement) -> Self {
        self.improvement = improvement;
        self
    }

    /// The same options trying decompositions as `methods` says.
    #[must_use]
    pub fn with_methods(mut self, methods: MethodSemantics) -> Self {
        self.order.methods = methods;
        self
    }

    /// The same options with candidates ranked ([`SearchOrder::rank_candidates`]) or not.
    #[must_use]
    pub fn with_rank_candidates(mut self, on: bool) -> Self {
        self.order.rank_candidates = on;
        self
    }

    /// The same options ranking at most `limit` candidates a node.
    #[must_use]
    pub fn with_rank_limit(mut self, limit: usize) -> Self {
        self.order.rank_limit = limit;
        self
    }

    /// The same options with the path planner's advice ([`SearchOrder::advice`]) or
    /// without.
    #[must_use]
    pub fn with_advice(mut self, on: bool) -> Self {
        self.order.advice = on;
        self
    }

    /// The same options with `descent` ordering.
    #[must_use]
    pub fn with_descent_order(mut self, descent: DescentOrder) -> Self {
        self.order.descent_order = descent;
        self
    }

    /// The same options with the loop check ([`Pruning::loop_check`]) or without.
    #[must_use]
    pub fn with_loop_check(mut self, on: bool) -> Self {
        self.pruning.loop_check = on;
        self
    }

    /// The same options committing to a candidate ([`Pruning::commit_candidate`]) or not.
    #[must_use]
    pub fn with_commit_candidate(mut self, on: bool) -> Self {
        self.pruning.commit_candidate = on;
        self
    }

    /// The same options with unordered tasks finished one at a time
    /// ([`Pruning::sequential`]) or interleaved.
    #[must_use]
    pub fn with_sequential(mut self, on: bool) -> Self {
        self.pruning.sequential = on;
        self
    }

    /// The same options with the failure memory ([`Pruning::memo_failures`]) or without.
    #[must_use]
    pub fn with_memo_failures(mut self, on: bool) -> Self {
        self.pruning.memo_failures = on;
        self
    }

    /// The same options recording the plan's decomposition tree
    /// ([`PlanOutput::record_tree`]) or not.
    #[must_use]
    pub fn with_record_tree(mut self, on: bool) -> Self {
        self.output.record_tree = on;
        self
    }

    /// The same options with `separation` seconds between a step and one it waits for
    /// ([`PlanOutput::separation`]).
    #[must_use]
    pub fn with_separation(mut self, separation: f64) -> Self {
        self.output.separation = separation;
        self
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

/// An admissible lower bound on the cost still to pay from a search node, given its
/// state and geometric state: no completion of the partial plan may cost less (e.g. the
/// actions each unachieved goal still needs, and the shortest drive of the farthest
/// one). With [`SearchConfig::improvement`] under [`Objective::Cost`], a step is pruned when
/// the partial plan's cost plus this bound reaches the best plan's cost, which cuts
/// branch and bound far below the plain "cost so far" test. A bound that overestimates
/// loses optimality, never validity. Set with
/// [`Planner::with_lower_bound`](super::Planner::with_lower_bound).
#[derive(Clone)]
pub struct LowerBound<G>(pub(super) Arc<BoundFn<G>>);

/// The function of a [`LowerBound`].
type BoundFn<G> = dyn Fn(&crate::state::State, &G) -> f64 + Send + Sync;

impl<G> LowerBound<G> {
    /// The bound computed by `f(state, geometry)`.
    pub fn new(f: impl Fn(&crate::state::State, &G) -> f64 + Send + Sync + 'static) -> Self {
        Self(Arc::new(f))
    }

    /// The bound at `state` and `geometry`.
    pub fn at(&self, state: &crate::state::State, geometry: &G) -> f64 {
        (self.0)(state, geometry)
    }
}

impl<G> std::fmt::Debug for LowerBound<G> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("LowerBound(..)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(config: &SearchConfig) -> Result<(), ConfigError> {
        config.check(Coupling::Interleaved)
    }

    #[test]
    fn the_defaults_and_presets_pass_the_check() {
        for config in [
            SearchConfig::default(),
            SearchConfig::first_plan(),
            SearchConfig::anytime(),
            SearchConfig::makespan(),
            SearchConfig::hddl(),
        ] {
            assert_eq!(check(&config), Ok(()), "{config:?}");
        }
        assert_eq!(SearchConfig::anytime().improvement.restart_nodes(), ANYTIME_RESTART_NODES);
        assert_eq!(SearchConfig::hddl().order.descent_order, DescentOrder::Kept);
    }

    #[test]
    fn contradictions_are_refused_by_name() {
        let memo = SearchConfig::default().with_memo_failures(true);
        let improving = memo.clone().with_improvement(Improvement::BranchAndBound);
        assert_eq!(check(&improving), Err(ConfigError::MemoWhileImproving));
        let makespan = memo.clone().with_objective(Objective::Makespan);
        assert_eq!(check(&makespan), Err(ConfigError::MemoUnderMakespan));
        let hierarchy = Coupling::HierarchicalWithFeedback;
        assert_eq!(memo.check(hierarchy), Err(ConfigError::MemoUnderHierarchy(hierarchy)));
        let restarting = SearchConfig::anytime();
        assert_eq!(restarting.check(hierarchy), Err(ConfigError::RestartsUnderHierarchy(hierarchy)));
        let blind = SearchConfig::first_plan().with_advice(false);
        assert_eq!(check(&blind), Err(ConfigError::RankingWithoutAdvice));
        // Under makespan, ranking probes finish times, which needs no advice.
        assert_eq!(check(&blind.with_objective(Objective::Makespan)), Ok(()));
        for bad in [-0.01, f64::NAN, f64::INFINITY] {
            assert_eq!(check(&SearchConfig::default().with_separation(bad)), Err(ConfigError::BadSeparation));
        }
    }
}

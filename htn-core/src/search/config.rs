//! What a search is asked to do: its limits and options, how methods are tried, and
//! how the task planner and the path planner are coupled.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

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

/// What branch and bound ([`SearchConfig::improve`]) minimises.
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
    /// information request per binding of each ranked candidate. Under
    /// [`Objective::Makespan`], instead: a task under way goes on before another starts,
    /// and when only the problem's own tasks may go next, each is probed (completed
    /// alone, depth first, from the node) and they are tried earliest finish first.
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
    /// What [`SearchConfig::improve`] minimises.
    pub objective: Objective,
    /// The least gap, seconds, between a step and a step it waits for on the timelines
    /// (0: it may start when the other ends; a plan validator's epsilon, e.g. 0.01, for
    /// plans it checks).
    pub separation: f64,
    /// Record the plan's decomposition tree ([`Plan::tree`](crate::Plan::tree)): which
    /// method and decomposition produced which steps. Rebuilt from the search stack only
    /// when a plan is found, so a search without it costs nothing more.
    pub record_tree: bool,
    /// When improving: restart the search from the root once this many nodes have been
    /// created without a better plan, keeping the best plan and its bound, with the
    /// advice's orderings perturbed (seeded by [`SearchConfig::seed`]) so that the next
    /// descent explores other top-level choices instead of the leaves under the first
    /// one; the interval grows by half at each restart. 0: never (plain depth-first branch
    /// and bound). A restart that exhausts its space still proves the best plan optimal.
    pub restart_nodes: u64,
    /// Seed of the perturbations of [`SearchConfig::restart_nodes`] (the first descent is
    /// never perturbed, so the first plan does not depend on it).
    pub seed: u64,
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
    /// Descent ordering: a compound task's decompositions and bindings are tried by how
    /// many compound tasks would be decomposed, each the first subtask of the one
    /// before, until an action that applies in the node's state (computed breadth first
    /// over those chains, once per state, where no step changes it); an alternative
    /// whose chain never reaches an applicable action is not tried (it could not start).
    /// Ties keep the domain's order. A recursive navigation task
    /// (`get_to(v, l) -> get_to(v, m) drive(v, m, l)`) then takes the road towards the
    /// vehicle (a shortest path, not the first road's whole subtree), a delivery the
    /// vehicle nearest its package, and a vehicle already there stays. Changes which
    /// plan is found first, not which exist; does not apply to a decomposition with an
    /// `order_by` hint (the path planner's advice orders those).
    pub descent_order: bool,
    /// With [`SearchConfig::descent_order`]: an exploration is kept past its state, with
    /// what it read of the state, and a later state that asks for a task it settled
    /// takes that descent when none of the facts it read has changed since (after a
    /// truck drives, the other trucks' distances stand). The orders are the same either
    /// way, and so are the plans; only the time differs. The search starts keeping after
    /// a few explorations, and stops when several in a row find nothing to take
    /// ([`Stats::descents_kept`](crate::plan::Stats::descents_kept) tells how many were
    /// taken). False explores afresh in every state.
    pub keep_explorations: bool,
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
    /// once per path, which compounds with every such choice above a dead end. Applies
    /// only where a node's outcome is a function of those two (not when improving, nor
    /// minimising makespan, nor under the hierarchical couplings) and the geometry is
    /// not part of the key, so it is meant for symbolic problems (a pose-dependent
    /// refusal would be remembered as if it held from every pose). With
    /// [`SearchConfig::loop_check`], what a node's subtree cut depends on its ancestors:
    /// a node failing under one path is taken to fail under all. Costs 16 bytes per
    /// failed node, up to four million of them.
    pub memo_failures: bool,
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
            objective: Objective::Cost,
            separation: 0.0,
            record_tree: false,
            restart_nodes: 0,
            seed: 0,
            loop_check: false,
            commit_candidate: false,
            descent_order: false,
            keep_explorations: true,
            sequential: false,
            memo_failures: false,
        }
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
/// one). With [`SearchConfig::improve`] under [`Objective::Cost`], a step is pruned when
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

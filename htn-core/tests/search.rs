//! The search's own guarantees, on a hand-written yard domain and a yard path planner
//! that refuses chosen requests: which refusals are remembered across poses, that a
//! deleted fact is gone, that an unsupported request stops the search, and that a step
//! keeps the binding the search chose (optimise replays it).

use htn_core::optimise::swap_adjacent;
use htn_core::prelude::*;
use htn_core::{
    Answer, AttitudeRequest, BehaviourRequest, Coupling, FailureKind, Impossible, ImpossibleKind,
    InformationRequest, Motion, Problem, RequestKind, Satisfied, Step, UnsupportedRequest,
};

const ROBOT: ObjectType = ObjectType(0);
const PLACE: ObjectType = ObjectType(1);
const KEY: ObjectType = ObjectType(2);
/// `standpoint(p)`: a place to look from.
const STANDPOINT: PredId = PredId(0);
/// `has(k)`: the key is in hand.
const HAS: PredId = PredId(1);
/// `view(o, v)`: `o` can be photographed from `v`.
const VIEW: PredId = PredId(2);
/// `seen(o)`.
const SEEN: PredId = PredId(3);

static SCHEMA: Schema = Schema {
    constants: &[],
    name: "yard",
    types: &[
        TypeDecl { name: "robot", parent: None, concept: Some(Concept::Robot) },
        TypeDecl { name: "place", parent: None, concept: Some(Concept::Place) },
        TypeDecl { name: "key", parent: None, concept: None },
    ],
    predicates: &[
        PredicateDecl { name: "standpoint", params: &[PLACE] },
        PredicateDecl { name: "has", params: &[KEY] },
        PredicateDecl { name: "view", params: &[PLACE, PLACE] },
        PredicateDecl { name: "seen", params: &[PLACE] },
    ],
};

/// `(!goto r p)`: reach `p` (the same request from wherever the robot stands).
struct Goto;
impl Operator for Goto {
    const NAME: &'static str = "!goto";
    const PARAMS: &'static [ObjectType] = &[ROBOT, PLACE];
    const VARIABLES: usize = 2;
    const AGENT: Option<usize> = Some(0);
    const ATTITUDE: Option<ConstraintsFn> = Some(|b, out| out.push(Constraint::reach(b[0], b[1])));
    fn bindings(args: &[Sym], _: &State, out: &mut Bindings) {
        out.push(args);
    }
    fn effects(_: &[Sym], _: &mut Effects) {}
}
static GOTO: TaskDef = TaskDef::operator::<Goto>();

/// `(survey r g)`: go to some standpoint `p` (state order), then to `g`.
struct Survey;
impl Method for Survey {
    const NAME: &'static str = "survey";
    const PARAMS: &'static [ObjectType] = &[ROBOT, PLACE];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[DecompositionDef {
        label: "from_a_standpoint",
        variables: 3,
        bindings: |args, state, out| {
            for f in state.facts(STANDPOINT) {
                out.push(&[args[0], args[1], f.arg(0)]);
            }
        },
        subtasks: |b, net| {
            net.task(&GOTO, &[b[0], b[2]]).task(&GOTO, &[b[0], b[1]]);
        },
        order_by: None,
        literals: &[],
        diagnose: None,
    }];
}
static SURVEY: TaskDef = TaskDef::method::<Survey>();

/// `(!dwell r)`: stay 3 s where the robot stands (a behaviour request, no attitude).
struct Dwell;
impl Operator for Dwell {
    const NAME: &'static str = "!dwell";
    const PARAMS: &'static [ObjectType] = &[ROBOT];
    const VARIABLES: usize = 1;
    const AGENT: Option<usize> = Some(0);
    const BEHAVIOUR: Option<ConstraintsFn> = Some(|_, out| out.push(Constraint::duration(3.0)));
    fn bindings(args: &[Sym], _: &State, out: &mut Bindings) {
        out.push(args);
    }
    fn effects(_: &[Sym], _: &mut Effects) {}
}
static DWELL: TaskDef = TaskDef::operator::<Dwell>();

/// `(!spend k)`: needs the key, and gives it away.
struct Spend;
impl Operator for Spend {
    const NAME: &'static str = "!spend";
    const PARAMS: &'static [ObjectType] = &[KEY];
    const VARIABLES: usize = 1;
    fn bindings(args: &[Sym], state: &State, out: &mut Bindings) {
        if state.holds(HAS, args) {
            out.push(args);
        }
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.delete(HAS, &[b[0]]);
    }
}
static SPEND: TaskDef = TaskDef::operator::<Spend>();

/// `(!show k)`: needs the key.
struct Show;
impl Operator for Show {
    const NAME: &'static str = "!show";
    const PARAMS: &'static [ObjectType] = &[KEY];
    const VARIABLES: usize = 1;
    fn bindings(args: &[Sym], state: &State, out: &mut Bindings) {
        if state.holds(HAS, args) {
            out.push(args);
        }
    }
    fn effects(_: &[Sym], _: &mut Effects) {}
}
static SHOW: TaskDef = TaskDef::operator::<Show>();

/// `(!photo r o)`: from some viewpoint `v` of `o` (a free variable: binding `[r, o, v]`,
/// viewpoints in state order).
struct Photo;
impl Operator for Photo {
    const NAME: &'static str = "!photo";
    const PARAMS: &'static [ObjectType] = &[ROBOT, PLACE];
    const VARIABLES: usize = 3;
    const AGENT: Option<usize> = Some(0);
    const ATTITUDE: Option<ConstraintsFn> = Some(|b, out| out.push(Constraint::reach(b[0], b[2])));
    fn bindings(args: &[Sym], state: &State, out: &mut Bindings) {
        for f in state.facts(VIEW).filter(|f| f.arg(0) == args[1]) {
            out.push(&[args[0], args[1], f.arg(1)]);
        }
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.add(SEEN, &[b[1]]);
    }
}
static PHOTO: TaskDef = TaskDef::operator::<Photo>();

/// A decomposition of a one-key task into the subtasks `subtasks` writes, for any key.
const fn on_the_key(label: &'static str, subtasks: fn(&[Sym], &mut NetworkBuilder)) -> DecompositionDef {
    DecompositionDef {
        label,
        variables: 1,
        bindings: |args, _, out| out.push(args),
        subtasks,
        order_by: None,
        literals: &[],
        diagnose: None,
    }
}

/// `(again k)`: itself again (in the same state: a loop), or else show `k`.
struct Again;
impl Method for Again {
    const NAME: &'static str = "again";
    const PARAMS: &'static [ObjectType] = &[KEY];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[
        on_the_key("itself", |b, net| {
            net.task(&AGAIN, &[b[0]]);
        }),
        on_the_key("show", |b, net| {
            net.task(&SHOW, &[b[0]]);
        }),
    ];
}
static AGAIN: TaskDef = TaskDef::method::<Again>();

/// `(around k)`: `(again k)`, one level down (another task on the same arguments).
struct Around;
impl Method for Around {
    const NAME: &'static str = "around";
    const PARAMS: &'static [ObjectType] = &[KEY];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[on_the_key("again", |b, net| {
        net.task(&AGAIN, &[b[0]]);
    })];
}
static AROUND: TaskDef = TaskDef::method::<Around>();

/// `(ping k)`: `(pong k)` (back to `(ping k)` in the same state, two levels down: a
/// loop through another task), or else show `k`.
struct Ping;
impl Method for Ping {
    const NAME: &'static str = "ping";
    const PARAMS: &'static [ObjectType] = &[KEY];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[
        on_the_key("pong", |b, net| {
            net.task(&PONG, &[b[0]]);
        }),
        on_the_key("show", |b, net| {
            net.task(&SHOW, &[b[0]]);
        }),
    ];
}
static PING: TaskDef = TaskDef::method::<Ping>();

/// `(pong k)`: `(ping k)`.
struct Pong;
impl Method for Pong {
    const NAME: &'static str = "pong";
    const PARAMS: &'static [ObjectType] = &[KEY];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[on_the_key("ping", |b, net| {
        net.task(&PING, &[b[0]]);
    })];
}
static PONG: TaskDef = TaskDef::method::<Pong>();

/// Places on a line; the robot jumps to the goal of a reach, at a cost of the distance.
/// Geometry: the place the robot stands at. `refuse` lists `(from, goal, kind)`: a
/// request for `goal` from `from` (`None`: anywhere) is refused with `kind`.
struct Yard {
    x: Vec<f64>,
    refuse: Vec<(Option<Sym>, Sym, ImpossibleKind)>,
    /// Every attitude request received, as `(from, goal)`.
    asked: Vec<(Sym, Sym)>,
}

impl Yard {
    fn new(x: Vec<f64>) -> Self {
        Self { x, refuse: Vec::new(), asked: Vec::new() }
    }

    fn asked_for(&self, goal: Sym) -> Vec<Sym> {
        self.asked.iter().filter(|(_, g)| *g == goal).map(|(from, _)| *from).collect()
    }
}

impl PathPlanner for Yard {
    type Geometry = Sym;
    type Path = (Sym, Sym);

    fn attitude(&mut self, from: &Sym, request: &AttitudeRequest) -> Answer<Self> {
        let Some(Quantity::Distance(_, to)) = request.constraints.first().map(|c| c.quantity) else {
            return Err(Impossible::new(ImpossibleKind::Unsupported, "reach only"));
        };
        let goal = to.object;
        self.asked.push((*from, goal));
        if let Some(&(_, _, kind)) =
            self.refuse.iter().find(|(f, g, _)| *g == goal && f.is_none_or(|f| f == *from))
        {
            return Err(Impossible::new(kind, "refused by the yard"));
        }
        let length = (self.x[goal.index()] - self.x[from.index()]).abs();
        Ok(Satisfied {
            motion: Motion { path: (*from, goal), length, duration: length, cost: length },
            geometry: goal,
        })
    }

    fn behaviour(&mut self, at: &Sym, _: &BehaviourRequest) -> Answer<Self> {
        Ok(Satisfied {
            motion: Motion { path: (*at, *at), length: 0.0, duration: 0.0, cost: 0.0 },
            geometry: *at,
        })
    }

    fn information(&mut self, _: &Sym, _: &InformationRequest) -> Result<f64, Impossible> {
        Ok(0.0)
    }
}

/// The robot `r` at `home`, standpoints `a` then `b`, and `g` to survey from one of them.
struct Surveyed {
    problem: Problem,
    home: Sym,
    a: Sym,
    b: Sym,
    g: Sym,
}

fn surveyed() -> Surveyed {
    surveyed_then(&[])
}

/// [`surveyed`], with the robot's tasks `then` after the survey.
fn surveyed_then(then: &[&'static TaskDef]) -> Surveyed {
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = p.object("r", ROBOT).unwrap();
    let home = p.object("home", PLACE).unwrap();
    let a = p.object("a", PLACE).unwrap();
    let b = p.object("b", PLACE).unwrap();
    let g = p.object("g", PLACE).unwrap();
    p.fact(STANDPOINT, &[a]).unwrap();
    p.fact(STANDPOINT, &[b]).unwrap();
    p.task(&SURVEY, &[r, g]).unwrap();
    for task in then {
        p.task(task, &[r]).unwrap();
    }
    Surveyed { problem: p.build(), home, a, b, g }
}

fn yard(s: &Surveyed) -> Yard {
    let mut x = vec![0.0; s.problem.objects.len()];
    x[s.a.index()] = 1.0;
    x[s.b.index()] = 2.0;
    x[s.g.index()] = 5.0;
    Yard::new(x)
}

#[test]
fn a_refusal_of_the_start_pose_is_asked_again_from_another_pose() {
    let s = surveyed();
    let mut planner = yard(&s);
    planner.refuse.push((Some(s.a), s.g, ImpossibleKind::StartBlocked));
    let mut planner = Planner::new(planner);
    let solution = planner.plan(&s.problem, s.home).expect("going to g from b is fine");
    assert_eq!(solution.plan.display(&s.problem.objects).to_string(), "(!goto r b)\n(!goto r g)\n");
    assert_eq!(planner.path_planner.asked_for(s.g), [s.a, s.b], "asked from a, refused, then from b");
    assert_eq!((solution.stats.attitude_requests, solution.stats.impossible), (4, 1), "{:?}", solution.stats);
}

#[test]
fn a_refusal_is_remembered_across_poses_only_if_its_kind_says_so() {
    use ImpossibleKind::*;
    for (kind, independent) in [
        (EmptyRegion, true),
        (RegionBlocked, true),
        (StartBlocked, false),
        (Unreachable, false),
        (BehaviourBlocked, false),
    ] {
        let s = surveyed();
        let mut planner = yard(&s);
        planner.refuse.push((None, s.g, kind));
        let mut planner = Planner::new(planner);
        let failure = planner.plan(&s.problem, s.home).expect_err("g is refused from everywhere");
        assert_eq!(failure.kind, FailureKind::NoPlan, "{kind:?}");
        let asked = planner.path_planner.asked_for(s.g);
        let expected = if independent { vec![s.a] } else { vec![s.a, s.b] };
        assert_eq!(asked, expected, "{kind:?}: pose-independent = {independent}");
        // Without advice, every refusal is remembered for its own pose only.
        let mut naive = yard(&s);
        naive.refuse.push((None, s.g, kind));
        let config = SearchConfig::default().with_advice(false);
        let mut naive = Planner::new(naive).with_config(config);
        naive.plan(&s.problem, s.home).expect_err("refused");
        assert_eq!(naive.path_planner.asked_for(s.g), [s.a, s.b], "{kind:?} without advice");
    }
}

#[test]
fn an_unsupported_request_stops_the_search_and_names_the_operator_and_constraint() {
    for coupling in [Coupling::Interleaved, Coupling::Hierarchical, Coupling::HierarchicalWithFeedback] {
        let s = surveyed();
        let mut planner = yard(&s);
        planner.refuse.push((None, s.g, ImpossibleKind::Unsupported));
        let mut planner = Planner::new(planner).with_coupling(coupling);
        let failure = planner.plan(&s.problem, s.home).expect_err("unsupported");
        assert_eq!(
            failure.kind,
            FailureKind::Unsupported(Box::new(UnsupportedRequest {
                operator: "(!goto r g)".into(),
                request: RequestKind::Attitude,
                constraints: vec!["distance(r.pos, g.pos) == 0 m".into()],
                reason: "refused by the yard".into(),
            })),
            "{coupling:?}"
        );
        // Never tried from b: the other standpoint cannot mend what the planner cannot do.
        assert_eq!(planner.path_planner.asked_for(s.g), [s.a], "{coupling:?}");
        assert!(failure.dead_end.is_none());
        let text = failure.to_string();
        assert!(
            text.contains(
                "attitude request of (!goto r g) (`distance(r.pos, g.pos) == 0 m`): refused by the yard"
            ),
            "{text}"
        );
    }
}

#[test]
fn contradictory_options_are_a_failure_before_any_search() {
    let s = surveyed();
    let memo_improving = SearchConfig::default()
        .with_memo_failures(true)
        .with_improvement(htn_core::Improvement::BranchAndBound);
    let mut planner = Planner::new(yard(&s)).with_config(memo_improving);
    let failure = planner.plan(&s.problem, s.home).expect_err("refused");
    assert_eq!(failure.kind, FailureKind::Config(htn_core::ConfigError::MemoWhileImproving));
    assert_eq!(failure.stats.nodes, 0, "no node searched");
    assert!(failure.to_string().contains("memo_failures"), "{failure}");
    // The memory alone is fine under the interleaved coupling, not under the hierarchical.
    planner.config.improvement = htn_core::Improvement::FirstPlan;
    planner.plan(&s.problem, s.home).expect("a plan");
    let mut planner = planner.with_coupling(Coupling::Hierarchical);
    let failure = planner.plan(&s.problem, s.home).expect_err("refused");
    assert_eq!(
        failure.kind,
        FailureKind::Config(htn_core::ConfigError::MemoUnderHierarchy(Coupling::Hierarchical))
    );
}

#[test]
fn a_deleted_fact_is_gone_for_the_tasks_after_it() {
    let build = |unordered: bool| {
        let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
        let k = p.object("k", KEY).unwrap();
        p.fact(HAS, &[k]).unwrap();
        p.task(&SPEND, &[k]).unwrap();
        p.task(&SHOW, &[k]).unwrap();
        p.unordered(unordered);
        (p.build(), k)
    };
    // Unordered: spending first leaves nothing to show, so the key is shown first.
    let (problem, k) = build(true);
    let solution = Planner::new(NoGeometry).plan(&problem, ()).expect("show, then spend");
    assert_eq!(solution.plan.display(&problem.objects).to_string(), "(!show k)\n(!spend k)\n");
    assert!(solution.stats.backtracks > 0, "spend first was tried and undone");
    let mut state = problem.state.clone();
    assert!(state.holds(HAS, &[k]));
    for step in &solution.plan.steps {
        let htn_core::TaskBody::Operator(op) = &step.def.body else { panic!("a step is an operator") };
        let mut fx = Effects::default();
        (op.effects)(&step.binding, &mut fx);
        fx.apply(&mut state);
    }
    assert!(!state.holds(HAS, &[k]), "the key is spent after the plan");
    // Ordered: no plan.
    let (problem, _) = build(false);
    let failure =
        Planner::new(NoGeometry).plan(&problem, ()).expect_err("the key is spent before it is shown");
    assert_eq!(failure.kind, FailureKind::NoPlan);
}

#[test]
fn a_step_keeps_the_binding_the_search_chose_and_optimise_replays_it() {
    // r at home (x = 0); far at x = 10; the objective o is seen from v1 (refused) or v2
    // (x = 1). The search goes far (10), then photographs o from v2, its second binding
    // (9): 19. Photographing first (1) and then going far (9) costs 10, but only from v2.
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = p.object("r", ROBOT).unwrap();
    let home = p.object("home", PLACE).unwrap();
    let far = p.object("far", PLACE).unwrap();
    let o = p.object("o", PLACE).unwrap();
    let v1 = p.object("v1", PLACE).unwrap();
    let v2 = p.object("v2", PLACE).unwrap();
    p.fact(VIEW, &[o, v1]).unwrap();
    p.fact(VIEW, &[o, v2]).unwrap();
    p.task(&GOTO, &[r, far]).unwrap();
    p.task(&PHOTO, &[r, o]).unwrap();
    let problem = p.build();
    let mut x = vec![0.0; problem.objects.len()];
    x[far.index()] = 10.0;
    x[v1.index()] = 3.0;
    x[v2.index()] = 1.0;
    let mut line = Yard::new(x);
    line.refuse.push((None, v1, ImpossibleKind::RegionBlocked));
    let mut planner = Planner::new(line);
    let plan = planner.plan(&problem, home).expect("a plan").plan;
    let photo =
        |steps: &[Step<(Sym, Sym)>]| steps.iter().find(|s| std::ptr::eq(s.def, &PHOTO)).cloned().unwrap();
    assert_eq!(photo(&plan.steps).binding.as_slice(), [r, o, v2], "the second binding");
    assert_eq!(plan.length(), 19.0);
    let optimised = swap_adjacent(&mut planner.path_planner, &problem, &plan, &home, (4, 0.0));
    assert_eq!(optimised.plan.display(&problem.objects).to_string(), "(!photo r o)\n(!goto r far)\n");
    assert_eq!(photo(&optimised.plan.steps).binding.as_slice(), [r, o, v2]);
    assert_eq!(optimised.plan.length(), 10.0);
    assert_eq!(optimised.advice.len(), 1);
}

#[test]
fn every_request_sent_is_counted_once_under_the_interleaved_and_the_hierarchical_coupling() {
    for coupling in [Coupling::Interleaved, Coupling::Hierarchical] {
        let s = surveyed_then(&[&DWELL]);
        let mut planner = Planner::new(yard(&s)).with_coupling(coupling);
        let solution = planner.plan(&s.problem, s.home).expect("a plan");
        assert_eq!(
            solution.plan.display(&s.problem.objects).to_string(),
            "(!goto r a)\n(!goto r g)\n(!dwell r)\n"
        );
        // home to a, then a to g: two attitude requests; the dwell: one behaviour request.
        assert_eq!(planner.path_planner.asked, [(s.home, s.a), (s.a, s.g)], "{coupling:?}");
        assert_eq!(
            (solution.stats.attitude_requests, solution.stats.behaviour_requests),
            (2, 1),
            "{coupling:?}"
        );
    }
}

#[test]
fn the_loop_check_cuts_a_task_that_repeats_its_ancestor_in_the_same_state_and_nothing_else() {
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let k = p.object("k", KEY).unwrap();
    p.fact(HAS, &[k]).unwrap();
    p.task(&AROUND, &[k]).unwrap();
    let problem = p.build();
    // (around k) -> (again k) -> (again k): the same task in the same state, cut; then
    // (again k) shows k.
    let checked = SearchConfig::default().with_loop_check(true).with_node_limit(1000);
    let solution = Planner::new(NoGeometry).with_config(checked).plan(&problem, ()).expect("a plan");
    assert_eq!(solution.plan.display(&problem.objects).to_string(), "(!show k)\n");
    // Without the check, (again k) descends into itself until the node limit.
    let unchecked = SearchConfig::default().with_loop_check(false).with_node_limit(1000);
    let failure = Planner::new(NoGeometry).with_config(unchecked).plan(&problem, ()).expect_err("a loop");
    assert_eq!(failure.kind, FailureKind::NodeLimit(1000));
}

#[test]
fn the_loop_check_walks_up_through_other_tasks_to_the_repeated_ancestor() {
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let k = p.object("k", KEY).unwrap();
    p.fact(HAS, &[k]).unwrap();
    p.task(&PING, &[k]).unwrap();
    let problem = p.build();
    // (ping k) -> (pong k) -> (ping k): cut, two levels up, so (pong k) fails and
    // (ping k) shows k.
    let checked = SearchConfig::default().with_loop_check(true).with_node_limit(1000).with_record_tree(true);
    let solution = Planner::new(NoGeometry).with_config(checked).plan(&problem, ()).expect("a plan");
    assert_eq!(
        htn_core::pddl::hddl::write_plan(&solution.plan, &problem.objects),
        "==>\n0 !show k\nroot 1\n1 ping k -> show 0\n<==\n"
    );
    // Nodes: ping, pong, the cut ping, then ping again and its show; backtracks: from
    // the cut ping to pong, from pong to ping.
    assert_eq!((solution.stats.nodes, solution.stats.backtracks), (5, 2), "{:?}", solution.stats);
    let unchecked = SearchConfig::default().with_loop_check(false).with_node_limit(1000);
    let failure = Planner::new(NoGeometry).with_config(unchecked).plan(&problem, ()).expect_err("a loop");
    assert_eq!(failure.kind, FailureKind::NodeLimit(1000));
}

#[test]
fn a_replayed_plan_applies_each_step_s_effects_and_refuses_a_step_whose_precondition_fails() {
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let k = p.object("k", KEY).unwrap();
    p.fact(HAS, &[k]).unwrap();
    p.task(&SHOW, &[k]).unwrap();
    p.task(&SPEND, &[k]).unwrap();
    let problem = p.build();
    let plan = Planner::new(NoGeometry).plan(&problem, ()).expect("show, then spend").plan;
    let mut state = problem.state.clone();
    htn_core::replay::replay(
        &mut NoGeometry,
        &problem.objects,
        &mut state,
        &mut (),
        &plan.steps,
        |_, _, _| None,
    )
    .expect("it replays");
    assert!(!state.holds(HAS, &[k]), "spent");
    // Spent first, the key can no longer be shown: the second step is refused.
    let backwards: Vec<_> = plan.steps.iter().rev().cloned().collect();
    let mut state = problem.state.clone();
    let e = htn_core::replay::replay(
        &mut NoGeometry,
        &problem.objects,
        &mut state,
        &mut (),
        &backwards,
        |_, _, _| None,
    )
    .expect_err("show after spend");
    assert_eq!(e.index, 1);
}

#[test]
fn a_plan_is_written_in_the_ipc_format_with_its_decompositions_numbered_after_its_steps() {
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let k = p.object("k", KEY).unwrap();
    p.fact(HAS, &[k]).unwrap();
    p.task(&AROUND, &[k]).unwrap();
    p.task(&SHOW, &[k]).unwrap();
    let problem = p.build();
    let config = SearchConfig::default().with_loop_check(true).with_record_tree(true);
    let plan = Planner::new(NoGeometry).with_config(config).plan(&problem, ()).expect("a plan").plan;
    // Steps 0 and 1; (around k) is 2, the (again k) under it 3; the second root is a step.
    assert_eq!(
        htn_core::pddl::hddl::write_plan(&plan, &problem.objects),
        "==>\n0 !show k\n1 !show k\nroot 2 1\n2 around k -> again 3\n3 again k -> show 0\n<==\n"
    );
}

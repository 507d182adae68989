//! Optimisation advice (exchanging neighbouring actions when the path planner's metrics
//! say it is cheaper and the plan stays valid) and system requests in the message log.

use htn::SearchConfig;
use htn::optimise::swap_adjacent;
use htn::prelude::*;
use htn::{
    Answer, AttitudeRequest, BehaviourRequest, Impossible, ImpossibleKind, InformationRequest, Logged,
    Motion, Problem, RequestKind, Satisfied,
};

htn::domain! {
    name: "line",
    types: { Rover: robot, Spot: place, Key },
    predicates: { visited(Spot), holds(Rover, Key), locked(Spot, Key), candidate(Spot) },
    tasks: [visit, pick, visit_a_candidate, go],
}

htn::operator! {
    /// Visit `p`, unless it is locked.
    pub visit(r: Rover, p: Spot) {
        pre: [!visited(p), !locked(p, _)],
        attitude: [reach(r, p)],
        add: [visited(p)],
        cost: 0,
    }

    /// Unlock `p` with `k`, from the console at `at`.
    pub pick(r: Rover, k: Key, p: Spot, at: Spot) {
        pre: [locked(p, k), holds(r, k)],
        attitude: [reach(r, at)],
        del: [locked(p, k)],
        cost: 0,
    }
}

htn::method! {
    /// Visit `p` (the order hint lets advice rank these tasks).
    pub go(r: Rover, p: Spot) {
        drive: { order_by: distance(r.pos, p.pos), tasks: [visit(r, p)] },
    }

    /// Visit one candidate spot, nearest first.
    pub visit_a_candidate(r: Rover) {
        nearest: { pre: [candidate(p)], order_by: distance(r.pos, p.pos), tasks: [visit(r, p)] },
    }
}

/// Spots on a line: spot `s` sits at x = `positions[s]`; the cost of a move is its length.
struct Line {
    positions: Vec<f64>,
}

impl PathPlanner for Line {
    type Geometry = f64;
    type Path = (f64, f64);

    fn attitude(&mut self, x: &f64, request: &AttitudeRequest) -> Answer<Self> {
        let Some(Quantity::Distance(_, to)) = request.constraints.first().map(|c| c.quantity) else {
            return Err(Impossible::new(ImpossibleKind::Unsupported, "reach only"));
        };
        let goal = self.positions[to.object.index()];
        let length = (goal - x).abs();
        Ok(Satisfied {
            motion: Motion { path: (*x, goal), length, duration: length, cost: length },
            geometry: goal,
        })
    }

    fn behaviour(&mut self, x: &f64, _: &BehaviourRequest) -> Answer<Self> {
        Ok(Satisfied {
            motion: Motion { path: (*x, *x), length: 0.0, duration: 0.0, cost: 0.0 },
            geometry: *x,
        })
    }

    fn information(&mut self, x: &f64, request: &InformationRequest) -> Result<f64, Impossible> {
        // Spots at negative x are across a chasm: unreachable.
        let Quantity::Distance(_, to) = request.quantity else { return Ok(0.0) };
        let goal = self.positions[to.object.index()];
        if goal < 0.0 {
            Err(Impossible::new(ImpossibleKind::Unreachable, "across the chasm"))
        } else {
            Ok((goal - x).abs())
        }
    }
}

/// r at 0; spots at 10, 1, 9, visited in that (task) order.
fn problem() -> (Problem, Line) {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let spots: Vec<Spot> = ["ten", "one", "nine"].iter().map(|n| b.add_object::<Spot>(n).unwrap()).collect();
    for &s in &spots {
        b.add_task(visit(r, s)).unwrap();
    }
    let mut positions = vec![0.0; 4];
    positions[spots[0].sym().index()] = 10.0;
    positions[spots[1].sym().index()] = 1.0;
    positions[spots[2].sym().index()] = 9.0;
    (b.build(), Line { positions })
}

#[test]
fn swapping_neighbours_shortens_the_tour_and_says_why() {
    let (problem, mut line) = problem();
    let solution = Planner::new(Line { positions: line.positions.clone() }).plan(&problem, 0.0).unwrap();
    assert_eq!(solution.plan.length(), 10.0 + 9.0 + 8.0);
    let optimised = swap_adjacent(&mut line, &problem, &solution.plan, &0.0, (10, 0.0));
    let order: Vec<String> =
        optimised.plan.steps.iter().map(|s| s.display(&problem.objects).to_string()).collect();
    assert_eq!(order, ["(visit r one)", "(visit r nine)", "(visit r ten)"]);
    assert_eq!(optimised.plan.length(), 10.0);
    let saved: f64 = optimised.advice.iter().map(|a| a.saves).sum();
    assert!((saved - 17.0).abs() < 1e-9, "{:?}", optimised.advice);
    assert_eq!(optimised.advice[0].actions, ["(visit r ten)".to_owned(), "(visit r one)".to_owned()]);
}

#[test]
fn a_cheaper_swap_that_breaks_a_precondition_is_not_taken() {
    // `near` is locked; its console is far. Visiting `near` first would be cheaper
    // (1 + 9 instead of 10 + 9), but `near` is still locked then.
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let console = b.add_object::<Spot>("console").unwrap();
    let near = b.add_object::<Spot>("near").unwrap();
    let k = b.add_object::<Key>("k").unwrap();
    b.add_fact(holds(r, k)).unwrap();
    b.add_fact(locked(near, k)).unwrap();
    b.add_task(pick(r, k, near, console)).unwrap();
    b.add_task(visit(r, near)).unwrap();
    let problem = b.build();
    let mut positions = vec![0.0; 4];
    positions[console.sym().index()] = 10.0;
    positions[near.sym().index()] = 1.0;
    let plan = Planner::new(Line { positions: positions.clone() }).plan(&problem, 0.0).unwrap().plan;
    assert_eq!(plan.length(), 19.0);
    let optimised = swap_adjacent(&mut Line { positions }, &problem, &plan, &0.0, (10, 0.0));
    assert!(optimised.advice.is_empty(), "{:?}", optimised.advice);
    assert_eq!(optimised.plan, plan);
}

#[test]
fn system_requests_frame_every_search_in_the_log() {
    let (problem, line) = problem();
    let mut planner = Planner::new(Logged::new(line, &problem.objects));
    let solution = planner.plan(&problem, 0.0).unwrap();
    let log = &planner.path_planner.log;
    let system: Vec<_> = log.messages.iter().filter(|m| m.kind == RequestKind::System).collect();
    assert_eq!(system.len(), 1 + solution.plan.len() + 1, "init, one per step, finalise");
    assert_eq!(log.messages.first().map(|m| m.kind), Some(RequestKind::System));
    assert_eq!(system[1].action.as_deref(), Some("(visit r ten)"));
    assert_eq!(log.counts().system, 5);
    assert_eq!(log.counts().planning(), 3);
}

#[test]
fn bindings_the_path_planner_finds_unreachable_are_never_tried() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let across = b.add_object::<Spot>("across").unwrap();
    let far = b.add_object::<Spot>("far").unwrap();
    let near = b.add_object::<Spot>("near").unwrap();
    for s in [across, far, near] {
        b.add_fact(candidate(s)).unwrap();
    }
    b.add_task(visit_a_candidate(r)).unwrap();
    let problem = b.build();
    let mut positions = vec![0.0; 4];
    positions[across.sym().index()] = -1.0;
    positions[far.sym().index()] = 8.0;
    positions[near.sym().index()] = 2.0;
    let mut planner = Planner::new(Logged::new(Line { positions: positions.clone() }, &problem.objects));
    let plan = planner.plan(&problem, 0.0).unwrap().plan;
    assert_eq!(plan.steps[0].display(&problem.objects).to_string(), "(visit r near)");
    // Without advice, state order: `across` first (refused by the attitude request, but the
    // line planner here says yes to any reach, so the plan goes across).
    let config = SearchConfig::default().with_advice(false);
    let naive =
        Planner::new(Line { positions: positions.clone() }).with_config(config).plan(&problem, 0.0).unwrap();
    assert_eq!(naive.plan.steps[0].display(&problem.objects).to_string(), "(visit r across)");
    // Only `across` left: every binding pruned, and the explanation says why.
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let a1 = b.add_object::<Spot>("a1").unwrap();
    let a2 = b.add_object::<Spot>("a2").unwrap();
    b.add_fact(candidate(a1)).unwrap();
    b.add_fact(candidate(a2)).unwrap();
    b.add_task(visit_a_candidate(r)).unwrap();
    let problem = b.build();
    let failure = Planner::new(Line { positions: vec![0.0, -1.0, -2.0] }).plan(&problem, 0.0).unwrap_err();
    let text = failure.to_string();
    assert!(
        text.contains("(visit_a_candidate r)")
            && text.contains("information request")
            && text.contains("across the chasm"),
        "{text}"
    );
}

#[test]
fn ranking_orders_unordered_tasks_nearest_first_within_its_window() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let spots: Vec<Spot> = ["far", "near", "mid"].iter().map(|n| b.add_object::<Spot>(n).unwrap()).collect();
    for &s in &spots {
        b.add_task(go(r, s)).unwrap();
    }
    b.unordered(true);
    let problem = b.build();
    let mut positions = vec![0.0; 4];
    for (s, x) in spots.iter().zip([9.0, 1.0, 5.0]) {
        positions[s.sym().index()] = x;
    }
    let order = |limit: usize| {
        let config = SearchConfig::first_plan().with_rank_limit(limit);
        let plan = Planner::new(Line { positions: positions.clone() })
            .with_config(config)
            .plan(&problem, 0.0)
            .unwrap()
            .plan;
        plan.steps.iter().map(|s| problem.objects.name(s.args[1]).to_owned()).collect::<Vec<_>>()
    };
    assert_eq!(order(64), ["near", "mid", "far"]);
    // A window of two: `near` beats `far`; then `far` and `mid` compete from `near`.
    assert_eq!(order(2), ["near", "mid", "far"]);
    // A window of one ranks nothing: list order.
    assert_eq!(order(1), ["far", "near", "mid"]);
}

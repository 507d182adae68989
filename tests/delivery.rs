//! The hand-written delivery domain: unordered tasks, decompositions tried in order,
//! backtracking over geometric refusals, limits and explanations.

use htn_support::delivery::hand as delivery_hand;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use delivery_hand::*;
use htn::prelude::*;
use htn::{
    Blocker, Coupling, FailureKind, ImpossibleKind, Improvement, MethodSemantics, ProblemError, RequestKind,
};
use htn_support::delivery::jumps::Jumps;

fn refusing_r1_at_c(w: &Scenario) -> Jumps {
    Jumps { refused: [(w.r1, w.c)].into_iter().collect(), ..Jumps::default() }
}

fn plan_text(w: &Scenario, solution: &htn::Solution<(Sym, Sym)>) -> String {
    solution.plan.display(&w.problem.objects).to_string()
}

#[test]
fn backtracks_from_a_refused_drop_into_the_next_decomposition() {
    let w = scenario(true, false);
    let mut planner = Planner::new(refusing_r1_at_c(&w));
    let solution = planner.plan(&w.problem, w.geometry.clone()).expect("a plan");
    assert_eq!(plan_text(&w, &solution), "(pick r1 p1 a)\n(drop r1 p1 b)\n(pick r2 p2 a)\n(drop r2 p2 c)\n");
    // express r1 and carry r1 were both refused at c before carry r2 succeeded; the
    // second refusal came from memory (same robot, constraints and poses), not sent.
    assert_eq!(solution.stats.impossible, 2);
    assert!(solution.stats.backtracks >= 2);
    assert_eq!(solution.stats.attitude_requests, 7);
    assert_eq!(planner.path_planner.requests.iter().filter(|&&r| r == (w.r1, w.c)).count(), 1);
    // 4 actions, 4 unit moves.
    assert_eq!(solution.plan.cost(), 8.0);
    assert_eq!(solution.plan.length(), 4.0);
}

#[test]
fn symbolic_only_planning_takes_the_first_decomposition() {
    let w = scenario(true, false);
    let solution = Planner::new(NoGeometry).plan(&w.problem, ()).expect("a plan");
    assert_eq!(
        solution.plan.display(&w.problem.objects).to_string(),
        "(pick r1 p1 a)\n(drop r1 p1 b)\n(pick r1 p2 a)\n(drop r1 p2 c)\n"
    );
    assert_eq!(solution.stats.backtracks, 0);
}

#[test]
fn ordered_tasks_keep_their_order() {
    let mut w = scenario(false, false);
    // Reverse the two deliveries.
    if let Network::Ordered(tasks) = &mut w.problem.tasks {
        tasks.reverse();
    }
    let solution = Planner::new(refusing_r1_at_c(&w)).plan(&w.problem, w.geometry.clone()).unwrap();
    assert_eq!(plan_text(&w, &solution), "(pick r2 p2 a)\n(drop r2 p2 c)\n(pick r1 p1 a)\n(drop r1 p1 b)\n");
}

#[test]
fn first_applicable_semantics_commits_to_express_and_explains_the_failure() {
    // Ordered: p1 then p2 (unordered, SHOP2 would interleave and let r2 take p2 while r1
    // is busy, a valid plan).
    let w = scenario(false, false);
    let config = SearchConfig::default().with_methods(MethodSemantics::FirstApplicable);
    let failure = Planner::new(refusing_r1_at_c(&w))
        .with_config(config)
        .plan(&w.problem, w.geometry.clone())
        .unwrap_err();
    assert_eq!(failure.kind, FailureKind::NoPlan);
    let dead_end = failure.dead_end.clone().expect("an explanation");
    assert_eq!(dead_end.task, "(drop r1 p2 c)");
    assert!(matches!(
        &dead_end.blocker,
        Blocker::Geometry { request: RequestKind::Attitude, reason } if reason.kind == ImpossibleKind::Unreachable
    ));
    let message = failure.to_string();
    assert!(message.contains("no plan exists"), "{message}");
    assert!(message.contains("(drop r1 p2 c)") && message.contains("refused"), "{message}");
}

#[test]
fn a_symbolic_dead_end_names_the_task_and_decomposition() {
    let mut w = scenario(true, false);
    // Nobody is free: no decomposition of deliver applies.
    let mut state = w.problem.state.clone();
    state.remove(FREE, &[w.r1]);
    state.remove(FREE, &[w.r2]);
    w.problem.state = state;
    let failure = Planner::new(NoGeometry).plan(&w.problem, ()).unwrap_err();
    let dead_end = failure.dead_end.expect("an explanation");
    assert_eq!(dead_end.task, "(deliver p1 b)");
    assert_eq!(
        dead_end.blocker,
        Blocker::Preconditions {
            decomposition: Some("carry"),
            literal: Some("free(r)"),
            after: Some("package_at(p, l)"),
        }
    );
    assert_eq!(
        dead_end.to_string(),
        "deepest point: task (deliver p1 b) at depth 0 after 0 action(s): no decomposition applies: \
         in `carry`, `free(r)` matched no fact (after `package_at(p, l)`)"
    );
}

#[test]
fn node_limit_stops_the_search() {
    let w = scenario(true, false);
    let config = SearchConfig::default().with_node_limit(3);
    let failure = Planner::new(refusing_r1_at_c(&w))
        .with_config(config)
        .plan(&w.problem, w.geometry.clone())
        .unwrap_err();
    assert_eq!(failure.kind, FailureKind::NodeLimit(3));
    assert!(failure.stats.nodes <= 3);
    assert!(failure.to_string().contains("node_limit"));
}

#[test]
fn a_raised_cancel_flag_stops_the_search() {
    let w = scenario(true, false);
    let config = SearchConfig::default().with_cancel(Arc::new(AtomicBool::new(true)));
    let failure = Planner::new(refusing_r1_at_c(&w))
        .with_config(config)
        .plan(&w.problem, w.geometry.clone())
        .unwrap_err();
    assert_eq!(failure.kind, FailureKind::Cancelled);
}

#[test]
fn branch_and_bound_finds_a_cheaper_plan() {
    // r2 starts at `a`: the first plan sends express r1 from the depot twice (cost 8);
    // r2 picking p1 where it stands saves a move.
    let w = scenario(true, true);
    let first = Planner::new(Jumps::default()).plan(&w.problem, w.geometry.clone()).unwrap();
    assert_eq!(first.plan.cost(), 8.0);
    let config = SearchConfig::default().with_improvement(Improvement::BranchAndBound);
    let best =
        Planner::new(Jumps::default()).with_config(config).plan(&w.problem, w.geometry.clone()).unwrap();
    assert_eq!(best.plan.cost(), 7.0);
    assert!(best.complete, "the space is small enough to exhaust");
    assert!(best.plan.cost() < first.plan.cost(), "{} !< {}", best.plan.cost(), first.plan.cost());
    assert!(best.stats.plans_found >= 2);
    assert!(best.plan.steps.iter().any(|s| s.args[0] == w.r2), "{}", best.plan.display(&w.problem.objects));
}

#[test]
fn tasks_of_the_wrong_type_are_refused_when_the_problem_is_built() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.object("r1", ROBOT).unwrap();
    let a = b.object("a", PLACE).unwrap();
    let err = b.task(&DELIVER, &[r1, a]).unwrap_err();
    assert_eq!(err.to_string(), "argument 1 of `deliver` must be a `package`, but `r1` is a `robot`");
    assert!(matches!(b.task(&DELIVER, &[a]), Err(ProblemError::Arity { expected: 2, found: 1, .. })));
    assert!(matches!(b.fact_named("flying", &["r1"]), Err(ProblemError::UnknownPredicate { .. })));
    assert!(matches!(b.fact_named("free", &["r9"]), Err(ProblemError::UnknownObject { .. })));
    assert!(matches!(b.object("r1", ROBOT), Err(ProblemError::DuplicateObject { .. })));
    assert!(matches!(b.task_named(&DOMAIN, "fly", &[]), Err(ProblemError::UnknownTask { .. })));
}

#[test]
fn the_three_couplings_agree_on_the_plan_and_differ_in_requests() {
    let w = scenario(true, false);
    let mut requests = Vec::new();
    for coupling in [Coupling::Interleaved, Coupling::HierarchicalWithFeedback, Coupling::Hierarchical] {
        let mut planner = Planner::new(refusing_r1_at_c(&w)).with_coupling(coupling);
        let solution = planner.plan(&w.problem, w.geometry.clone()).expect("a plan");
        assert_eq!(
            plan_text(&w, &solution),
            "(pick r1 p1 a)\n(drop r1 p1 b)\n(pick r2 p2 a)\n(drop r2 p2 c)\n",
            "{coupling:?}"
        );
        // Refinement filled in every motion.
        assert!(solution.plan.steps.iter().all(|s| s.approach.is_some()), "{coupling:?}");
        assert_eq!(solution.plan.cost(), 8.0, "{coupling:?}");
        requests.push(solution.stats.attitude_requests);
    }
    // The first task plan (express r1 twice) fails at its 4th action.
    assert!(requests[0] <= requests[1] && requests[1] <= requests[2], "{requests:?}");
}

#[test]
fn hierarchical_coupling_reports_the_refinement_failure_when_no_plan_refines() {
    let w = scenario(true, false);
    let mut planner = Jumps::default();
    planner.refused.extend([(w.r1, w.c), (w.r2, w.c)]);
    for coupling in [Coupling::Hierarchical, Coupling::HierarchicalWithFeedback, Coupling::Interleaved] {
        let failure = Planner::new(Jumps { refused: planner.refused.clone(), ..Jumps::default() })
            .with_coupling(coupling)
            .plan(&w.problem, w.geometry.clone())
            .unwrap_err();
        assert_eq!(failure.kind, FailureKind::NoPlan, "{coupling:?}");
        let dead_end = failure.dead_end.expect("an explanation");
        assert!(
            dead_end.task.starts_with("(drop r") && dead_end.task.ends_with(" p2 c)"),
            "{coupling:?}: {dead_end}"
        );
    }
}

#[test]
fn every_message_is_logged_counted_and_serialisable() {
    let w = scenario(true, false);
    let logged = htn::Logged::new(refusing_r1_at_c(&w), &w.problem.objects);
    let mut planner = Planner::new(logged);
    let solution = planner.plan(&w.problem, w.geometry.clone()).unwrap();
    let log = &planner.path_planner.log;
    let counts = log.counts();
    assert_eq!(counts.attitude, solution.stats.attitude_requests);
    assert_eq!(counts.impossible, 1, "the second refusal came from the search's memory");
    let refused = log.messages.iter().find(|m| matches!(m.reply, htn::Reply::Impossible(_))).unwrap();
    assert_eq!(refused.agent.as_deref(), Some("r1"));
    assert_eq!(refused.action.as_deref(), Some("(drop r1 p2 c)"));
    let json = serde_json::to_string(log).unwrap();
    let back: htn::MessageLog = serde_json::from_str(&json).unwrap();
    assert_eq!(&back, log);
}

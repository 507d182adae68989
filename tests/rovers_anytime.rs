//! The anytime search on IPC-2002 Rovers (`rover --anytime MS`): branch and bound with the
//! Rovers lower bound (`support/src/rovers/bound.rs`) and restarts. Node limits, not time,
//! so that the results do not depend on the machine; every plan is checked by the
//! independent STRIPS checker.

use htn_support::check as common;

use htn_support::rovers::bound;
use htn_support::rovers::hybrid;
use htn_support::rovers::ipc;
use htn_support::rovers::load;
use htn_support::rovers::temporal;

use std::path::{Path, PathBuf};

use common::strips::check_plan_files;
use htn::{FailureKind, Improvement, Planner, SearchConfig, Solution};

fn data() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data/rovers-ipc2002"))
}

/// Plans problem `pNN` hybrid with `config`, the Rovers bound when `bounded`; returns the
/// solution and its IPC plan's length, after checking the plan.
fn plan(n: u32, config: SearchConfig, bounded: bool) -> (Solution<Vec<htn::Sym>>, usize) {
    let dir = data();
    let domain = load::domain(&dir.join("domain.pddl")).unwrap();
    let path = dir.join(format!("p{n:02}.pddl"));
    let loaded = load::load(&domain, &path, load::Variant::Hybrid, hybrid::goal_task).unwrap();
    let lower = bound::lower_bound(&loaded.problem, &loaded.planner);
    let mut planner = Planner::new(loaded.planner).with_config(config);
    if bounded {
        planner = planner.with_lower_bound(lower);
    }
    let solution =
        planner.plan(&loaded.problem, loaded.positions.clone()).unwrap_or_else(|e| panic!("p{n:02}: {e}"));
    let (text, len) = ipc::format(&solution.plan, &loaded.problem.objects, &domain);
    let report = check_plan_files(dir.join("domain.pddl"), &path, &text)
        .unwrap_or_else(|e| panic!("p{n:02}: invalid plan: {e}\n{text}"));
    assert_eq!(report.steps, len);
    (solution, len)
}

fn first() -> SearchConfig {
    SearchConfig::first_plan()
}

fn anytime(nodes: u64) -> SearchConfig {
    first().with_improvement(Improvement::restarting(2_000)).with_node_limit(nodes)
}

#[test]
fn anytime_plans_validate_and_are_never_worse_than_the_first_plan() {
    let (mut first_total, mut total) = (0, 0);
    for n in 1..=20 {
        let (_, first_len) = plan(n, first(), false);
        let (solution, len) = plan(n, anytime(5_000), true);
        assert!(len <= first_len, "p{n:02}: {len} steps after improving, {first_len} first");
        // The search's cost is the plan's length: one per action, one per hop.
        assert_eq!(solution.plan.cost(), len as f64, "p{n:02}");
        first_total += first_len;
        total += len;
    }
    assert!(total < first_total, "improving lowered nothing: {total} steps, {first_total} first");
}

#[test]
fn a_node_limit_stops_the_anytime_search_with_the_best_plan_so_far() {
    // p12's first plan (23 steps) takes 37 nodes; 300 nodes cannot prove anything optimal.
    let (first_solution, first_len) = plan(12, first(), false);
    let (solution, len) = plan(12, anytime(300), true);
    assert!(!solution.complete, "300 nodes cannot exhaust p12's space");
    assert_eq!(solution.stats.nodes, 300, "the node limit stopped it");
    assert!(len <= first_len && solution.plan.cost() <= first_solution.plan.cost());
    // A limit reached before any plan is a failure, not an empty plan.
    let dir = data();
    let domain = load::domain(&dir.join("domain.pddl")).unwrap();
    let path = dir.join("p12.pddl");
    let loaded = load::load(&domain, &path, load::Variant::Hybrid, hybrid::goal_task).unwrap();
    let err = Planner::new(loaded.planner)
        .with_config(anytime(5))
        .plan(&loaded.problem, loaded.positions.clone())
        .expect_err("5 nodes are too few for a first plan");
    assert_eq!(err.kind, FailureKind::NodeLimit(5));
}

#[test]
fn the_anytime_search_reaches_the_known_optima_of_p03_and_p12() {
    // Today's first plans: p03 13 steps, p12 23; the optima are 11 and 19.
    assert_eq!(plan(3, first(), false).1, 13);
    assert_eq!(plan(3, anytime(60_000), true).1, 11);
    assert_eq!(plan(12, first(), false).1, 23);
    assert_eq!(plan(12, anytime(60_000), true).1, 19);
}

#[test]
fn branch_and_bound_with_the_bound_proves_p04_optimal() {
    // Without restarts the depth-first branch and bound exhausts p04's space: 8 steps is
    // the optimum of the domain's decompositions (and of the PDDL problem).
    let config = anytime(2_000_000).with_improvement(Improvement::BranchAndBound);
    let (solution, len) = plan(4, config, true);
    assert!(solution.complete, "the space was not exhausted in {} nodes", solution.stats.nodes);
    assert_eq!(len, 8);
}

/// Plans the temporal problem `pNN` with `temporal::solve` (both ways of giving the
/// goals); returns its makespan, checked by the independent temporal checker, and
/// whether the search was complete.
fn temporal_plan(n: u32, base: &SearchConfig) -> Option<(f64, bool)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/rovers-time-ipc2002");
    if !dir.join("domain.pddl").exists() {
        eprintln!("skipped: ../shared/benchmarks/rovers-time-ipc2002 is absent");
        return None;
    }
    let domain = common::temporal::domain(&std::fs::read_to_string(dir.join("domain.pddl")).unwrap());
    let path = dir.join(format!("p{n:02}.pddl"));
    let (loaded, solved) = temporal::solve(&path, base).unwrap();
    let solution = solved.unwrap_or_else(|e| panic!("p{n:02}: {e}"));
    let text = temporal::format(&solution.plan, &loaded.problem.objects);
    let src = std::fs::read_to_string(&path).unwrap();
    let makespan =
        common::temporal::check(&domain, &src, &text).unwrap_or_else(|e| panic!("p{n:02}: {e}\n{text}"));
    assert!((makespan - solution.plan.makespan()).abs() < 0.01, "p{n:02}: the checker's makespan");
    Some((makespan, solution.complete))
}

#[test]
fn anytime_on_makespan_improves_temporal_plans_and_they_stay_valid() {
    for n in [1, 3, 4, 7] {
        let Some((first, _)) = temporal_plan(n, &SearchConfig::default()) else { return };
        let anytime =
            SearchConfig::default().with_improvement(Improvement::restarting(2_000)).with_node_limit(20_000);
        let (best, complete) = temporal_plan(n, &anytime).unwrap();
        assert!(best <= first + 1e-9, "p{n:02}: makespan {best} after improving, {first} first");
        if n == 3 {
            assert!(!complete, "20,000 nodes do not exhaust p03");
            assert!(best < first - 1.0, "p03: branch and bound lowers the makespan ({first} -> {best})");
        }
    }
}

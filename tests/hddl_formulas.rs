//! HDDL method preconditions with `forall`, `exists`, `or` and `not` over them, lowered
//! onto the DSL's compound conditions and planned. Blocks are marked red ones first,
//! then any block once some other is marked; reading `or` as `and`, `exists` as
//! `forall`, or the final `forall` as `exists` changes the plan.

use htn::pddl::hddl::load_problem;
use htn::{NoGeometry, Planner};

mod quantified {
    htn::hddl_domain!("tests/hddl/quantified.hddl");
}

const PROBLEM: &str = "(define (problem p) (:domain quantified)
  (:objects a b c - block)
  (:htn :parameters () :ordered-subtasks (and (t1 (do-all))))
  (:init (red b)))";

#[test]
fn compound_method_preconditions_plan() {
    let loaded = load_problem(&quantified::HDDL, PROBLEM).expect("the problem reads");
    let solution = Planner::new(NoGeometry).plan(&loaded.problem, ()).expect("a plan");
    assert_eq!(solution.plan.display(&loaded.problem.objects).to_string(), "(mark b)\n(mark a)\n(mark c)\n");
}

//! An HDDL domain whose actions, tasks and methods have capitals: the plan spells them
//! as the domain does (pandaPIparser compares names case-sensitively), while the
//! problem, read case-insensitively as PDDL is, names the task in lowercase; objects are
//! written as the problem declares them.

use htn::pddl::hddl::{load_problem, write_plan, write_plan_as_written};
use htn::{NoGeometry, Planner, SearchConfig};

mod spelling {
    htn::hddl_domain!("tests/hddl/spelling.hddl");
}

const PROBLEM: &str = "(define (problem p) (:domain spelling)
  (:objects a b - place)
  (:htn :parameters () :ordered-subtasks (and (t1 (go-to b))))
  (:init (at a)))";

#[test]
fn plans_spell_names_as_the_domain_does() {
    let loaded = load_problem(&spelling::HDDL, PROBLEM).expect("the problem reads");
    let config = SearchConfig::default().with_record_tree(true);
    let solution = Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).expect("a plan");
    assert_eq!(
        write_plan(&solution.plan, &solution.objects),
        "==>\n0 Drive a b\nroot 1\n1 Go-To b -> m-Go-Drive 0\n<==\n"
    );
}

#[test]
fn plans_spell_objects_as_the_problem_does() {
    // Declared `Hall-A`, used as `HALL-A`: the declaration's spelling, the first in the
    // text; `b` has no capital and stays as read.
    let problem = "(define (problem p) (:domain spelling)
  (:objects Hall-A b - place)
  (:htn :parameters () :ordered-subtasks (and (t1 (go-to HALL-A))))
  (:init (at b)))";
    let loaded = load_problem(&spelling::HDDL, problem).expect("the problem reads");
    let config = SearchConfig::default().with_record_tree(true);
    let solution = Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).expect("a plan");
    assert_eq!(
        write_plan_as_written(&solution.plan, &solution.objects, &[spelling::HDDL.source, problem]),
        "==>\n0 Drive b Hall-A\nroot 1\n1 Go-To Hall-A -> m-Go-Drive 0\n<==\n"
    );
    // As read, without the sources.
    assert_eq!(
        write_plan(&solution.plan, &solution.objects),
        "==>\n0 Drive b hall-a\nroot 1\n1 Go-To hall-a -> m-Go-Drive 0\n<==\n"
    );
}

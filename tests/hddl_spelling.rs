//! An HDDL domain whose actions, tasks and methods have capitals: the plan spells them
//! as the domain does (pandaPIparser compares names case-sensitively), while the
//! problem, read case-insensitively as PDDL is, names the task in lowercase.

use htn::pddl::hddl::{load_problem, write_plan};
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

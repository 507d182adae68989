//! The figures of the hddl example's summary line (`P: N actions, M nodes, T s`), pinned
//! on problems of the roads domain small enough to follow the search by hand, with the
//! example's first stage's configuration.

use htn::pddl::hddl::load_problem;
use htn::{NoGeometry, Planner, SearchConfig};

mod roads {
    htn::hddl_domain!("tests/hddl/roads.hddl");
}

/// The plan's actions and the nodes the search counted, as the example's first stage
/// searches (`SearchConfig::hddl()`, unordered tasks one after another, committed to).
fn plan(src: &str) -> (Vec<String>, u64) {
    let loaded = load_problem(&roads::HDDL, src).expect("a problem");
    let mut config = SearchConfig::hddl().with_node_limit(10_000);
    config.pruning.sequential = true;
    config.pruning.commit_candidate = true;
    let s = Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).expect("a plan");
    let actions = s.plan.steps.iter().map(|st| st.display(&s.objects).to_string()).collect();
    (actions, s.stats.nodes)
}

/// One road a -> b: `m-drive-to` binds the start to where the truck is and drives: the
/// root, the decomposition and the drive, 3 nodes, 1 action.
#[test]
fn one_road_is_one_action_in_three_nodes() {
    let src = "(define (problem one-road) (:domain roads)
      (:objects a b - location truck - vehicle)
      (:htn :parameters () :ordered-subtasks (and (t1 (get_to truck b))))
      (:init (at truck a) (road a b)))";
    assert_eq!(plan(src), (vec!["(drive truck a b)".to_owned()], 3));
}

/// Roads a -> b -> c, to c: no road reaches c from a, so the descent order
/// (`SearchConfig::hddl()` keeps only alternatives whose first action can start) skips
/// `m-drive-to` and takes `m-drive-to-via` through b (the only location with a road to
/// c), whose get_to(b) is the one-road case: the root, the two decompositions and the
/// two drives, 5 nodes, nothing undone.
#[test]
fn two_roads_are_two_actions_in_five_nodes() {
    let src = "(define (problem two-roads) (:domain roads)
      (:objects a b c - location truck - vehicle)
      (:htn :parameters () :ordered-subtasks (and (t1 (get_to truck c))))
      (:init (at truck a) (road a b) (road b c)))";
    assert_eq!(plan(src), (vec!["(drive truck a b)".to_owned(), "(drive truck b c)".to_owned()], 5));
}

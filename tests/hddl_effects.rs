//! HDDL actions beyond STRIPS, lowered onto the DSL's compound conditions and effect
//! blocks and planned for real (`tests/hddl/house.hddl`): a `forall` of `when` effects
//! over a subtype, `when` effects read in the state before the step, `or`, `exists`,
//! `forall` and `imply` in actions' preconditions, equality and inequality in actions
//! and in a method's `:constraints`, constants in actions, methods and problems. Each
//! step the plan shows depends on one of them: applying the `when` unconditionally (every
//! lamp off), dropping the type of the `forall` (the fan off too), reading a `when`
//! condition after the step's effects, `or` as `and`, `exists` as `forall`, `imply` as
//! `and`, dropping an inequality, or a method's `either` parameter taking the heater
//! changes the plan or loses it.

use htn::pddl::hddl::{load_problem, write_plan};
use htn::{NoGeometry, Planner, SearchConfig};

mod house {
    htn::hddl_domain!("tests/hddl/house.hddl");
}

const P1: &str = include_str!("hddl/house-p1.hddl");

fn actions(src: &str) -> String {
    let loaded = load_problem(&house::HDDL, src).expect("the problem reads");
    let config = SearchConfig::default().with_node_limit(10_000);
    let solution = Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).expect("a plan");
    let plan = write_plan(&solution.plan, &solution.objects);
    plan.lines()
        .take_while(|l| *l != "root" && !l.starts_with("root "))
        .skip(1)
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn conditional_and_universal_effects_plan() {
    let expected = "\
0 walk hall kitchen
1 stay kitchen
2 lights-out kitchen
3 sweep kitchen
4 report-quiet hall
5 sweep kitchen
6 report-noted hall
7 sweep bedroom
8 report-unswept bedroom
9 report-swept kitchen
10 report-off l1
11 report-on l2
12 report-on f1
13 report-on f1
14 leave kitchen";
    assert_eq!(actions(P1), expected);
}

#[test]
fn a_lamp_left_on_keeps_the_robot_in() {
    // Without the lights out, `leave`'s `forall .. imply` fails for l1: no plan.
    assert!(!plans(&P1.replace("(lights-out kitchen)", "")));
}

#[test]
fn sweeping_needs_dust_or_a_device_on() {
    // The fan and the heater off from the start: the second sweep's `or` (not dusty)
    // and `exists` (no device on) both fail.
    assert!(!plans(&P1.replace("(on h1) (on l1) (on l2) (on f1)", "(on l1) (on l2)")));
}

/// Whether the problem `src`, a variant of [`P1`], has a plan.
fn plans(src: &str) -> bool {
    assert_ne!(src, P1, "the variant differs");
    let loaded = load_problem(&house::HDDL, src).expect("the problem reads");
    let config = SearchConfig::default().with_node_limit(10_000);
    Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).is_ok()
}

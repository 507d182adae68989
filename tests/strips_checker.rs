//! Tests of the independent STRIPS plan checker (`support/src/check/strips.rs`)
//! on the IPC-2002 Rovers set, and of the Rovers problem generator's witness
//! plans (`support/src/rovers/generate.rs`) against it.

use htn_support::check as common;

// The generator is a module of the rover example; its witness plans are
// checked here by the independent checker.
use htn_support::rovers::generate;

use std::path::PathBuf;

use common::strips::{CheckError, PlanReport, check_plan, check_plan_files};
use generate::{GeneratorParams, PRESET_LADDER, ROVERS_DOMAIN, generate_with_witness, preset};

/// The repository's own copy of the IPC-2002 Rovers set (`data/rovers-ipc2002/`).
fn rovers() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data/rovers-ipc2002"))
}

/// An optimal (10-step) plan for p01, derived by hand: rover0 starts at
/// waypoint3 (rock sample there), the lander is at waypoint0, visible from
/// every waypoint; soil is sampled at waypoint2 via waypoint1.
const P01_PLAN: &str = "\
; hand-written plan for p01
(sample_rock rover0 rover0store waypoint3)
(calibrate rover0 camera0 objective1 waypoint3)
(take_image rover0 waypoint3 objective1 camera0 high_res)
(communicate_rock_data rover0 general waypoint3 waypoint3 waypoint0)
(communicate_image_data rover0 general objective1 high_res waypoint3 waypoint0)
(drop rover0 rover0store)
(NAVIGATE rover0 waypoint3 waypoint1)   ; case-insensitive
(navigate rover0 waypoint1 waypoint2)
(sample_soil rover0 rover0store waypoint2)
(communicate_soil_data rover0 general waypoint2 waypoint2 waypoint0)
; cost = 10 (unit cost)
";

fn check_p01(plan: &str) -> Result<PlanReport, CheckError> {
    let dir = rovers();
    check_plan_files(dir.join("domain.pddl"), dir.join("p01.pddl"), plan)
}

fn p01_err(plan: &str) -> CheckError {
    check_p01(plan).expect_err("the plan should be rejected")
}

#[test]
fn accepts_the_hand_written_p01_plan() {
    let r = check_p01(P01_PLAN);
    assert_eq!(r, Ok(PlanReport { steps: 10 }));
}

#[test]
fn rejects_a_missing_navigate() {
    let plan = P01_PLAN.replace("(navigate rover0 waypoint1 waypoint2)\n", "");
    let e = p01_err(&plan);
    assert_eq!(e.step, Some(8));
    assert_eq!(e.line, Some(9));
    assert_eq!(
        e.message,
        "step 8 `(sample_soil rover0 rover0store waypoint2)`: precondition `(at rover0 waypoint2)` does not hold"
    );
}

#[test]
fn rejects_a_wrong_argument_type() {
    let plan = P01_PLAN.replace("(drop rover0 rover0store)", "(drop rover0 waypoint1)");
    let e = p01_err(&plan);
    assert_eq!(e.step, Some(6));
    assert_eq!(
        e.message,
        "step 6 `(drop rover0 waypoint1)`: argument 2 `waypoint1` is of type `waypoint`, but parameter `?y` of `drop` is of type `store`"
    );
}

#[test]
fn rejects_an_unreached_goal() {
    let plan = P01_PLAN.replace("(communicate_soil_data rover0 general waypoint2 waypoint2 waypoint0)", "");
    let e = p01_err(&plan);
    assert_eq!(e.step, None);
    assert_eq!(e.message, "after step 9: goal `(communicated_soil_data waypoint2)` does not hold");
}

#[test]
fn rejects_an_unknown_action_object_and_arity() {
    let plan = P01_PLAN.replace("(drop rover0 rover0store)", "(empty_store rover0 rover0store)");
    let e = p01_err(&plan);
    assert_eq!(e.message, "step 6 `(empty_store rover0 rover0store)`: unknown action `empty_store`");
    let e = p01_err("(navigate rover0 waypoint3 waypoint9)");
    assert_eq!(e.message, "step 1 `(navigate rover0 waypoint3 waypoint9)`: unknown object `waypoint9`");
    let e = p01_err("(navigate rover0 waypoint3)");
    assert!(e.message.ends_with("`navigate` takes 3 argument(s), found 2"), "{e}");
}

#[test]
fn rejects_a_navigate_without_can_traverse() {
    // waypoint3 -> waypoint2 is visible but not traversable for rover0.
    let e = p01_err("(navigate rover0 waypoint3 waypoint2)");
    assert_eq!(
        e.message,
        "step 1 `(navigate rover0 waypoint3 waypoint2)`: precondition `(can_traverse rover0 waypoint3 waypoint2)` does not hold"
    );
    assert_eq!(e.to_string(), format!("line 1: {}", e.message));
}

const MINI_DOMAIN: &str = "(define (domain d) (:requirements :strips :typing :negative-preconditions)
  (:types thing)
  (:predicates (on ?x - thing) (locked))
  (:action flip :parameters (?x - thing)
    :precondition (and (not (on ?x)) (not (locked)))
    :effect (and (on ?x) (locked) (not (locked)))))";

#[test]
fn negative_preconditions_and_delete_before_add() {
    let problem = "(define (problem p) (:domain d) (:objects a b - thing) (:init)
      (:goal (and (on a) (on b) (locked))))";
    // Delete-then-add: (locked) is both deleted and added, so it holds.
    let e = check_plan(MINI_DOMAIN, problem, "(flip a)\n(flip b)").unwrap_err();
    assert_eq!(e.message, "step 2 `(flip b)`: negative precondition `(not (locked))` does not hold");
    assert_eq!(e.line, Some(2));
    let problem = problem.replace("(on b) ", "");
    assert_eq!(check_plan(MINI_DOMAIN, &problem, "(flip a)"), Ok(PlanReport { steps: 1 }));
}

#[test]
fn malformed_texts_are_errors_not_panics() {
    let e = check_plan(MINI_DOMAIN, "(define (problem p)", "").unwrap_err();
    assert_eq!(e.message, "problem: `(` never closed");
    let e = check_plan(MINI_DOMAIN, "(define (problem p) (:goal (and)))", "flip a").unwrap_err();
    assert_eq!(e.message, "step 1 `flip`: expected `(action arg ...)`");
    assert!(check_plan("", "", "").is_err());
}

#[test]
fn generated_witness_plans_are_valid() {
    // The compiled-in copy, the repository's file and, when present, the shared original.
    let ours = std::fs::read_to_string(rovers().join("domain.pddl")).expect("data/rovers-ipc2002");
    let shared_dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/benchmarks/rovers-ipc2002/domain.pddl");
    let shared = std::fs::read_to_string(shared_dir).ok();
    if shared.is_none() {
        eprintln!(
            "note: {shared_dir} not found: the shared original is skipped (the repository's copy is checked)"
        );
    }
    let mut all: Vec<GeneratorParams> = PRESET_LADDER.iter().map(|&s| preset(s)).collect();
    all.extend((0..20).map(|seed| GeneratorParams { seed, ..preset(1) }));
    all.push(GeneratorParams {
        seed: 3,
        rovers: 1,
        waypoints: 3,
        cameras: 1,
        objectives: 1,
        soil_goals: 9,
        rock_goals: 9,
        image_goals: 9,
    });
    for params in all {
        let g = generate_with_witness(&params);
        for domain in [ROVERS_DOMAIN, ours.as_str()].into_iter().chain(shared.as_deref()) {
            let r =
                check_plan(domain, &g.problem, &g.witness_plan).unwrap_or_else(|e| panic!("{params:?}: {e}"));
            assert!(r.steps >= 2 * g.goals);
        }
    }
}

#[test]
fn a_broken_witness_plan_is_rejected() {
    let g = generate_with_witness(&preset(1));
    let plan: Vec<&str> = g.witness_plan.lines().collect();
    // Dropping the first navigate breaks the plan at or after that step.
    let i = plan.iter().position(|l| l.starts_with("(navigate")).unwrap();
    let broken: String =
        plan.iter().enumerate().filter(|&(k, _)| k != i).map(|(_, l)| format!("{l}\n")).collect();
    let e = check_plan(ROVERS_DOMAIN, &g.problem, &broken).unwrap_err();
    assert!(e.step.is_some_and(|s| s > i), "{e}");
}

/// FNV-1a, 64 bits: a stable fingerprint of a text (std's hasher may change between
/// releases).
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

#[test]
fn generated_problems_are_the_same_as_before_the_shared_prng() {
    // Fingerprints of the texts written by the generator's own SplitMix64, before it moved
    // to geo-planner's: every generated problem (and witness plan) must stay identical.
    let mut got = Vec::new();
    for scale in [1, 2, 4, 8, 16] {
        let g = generate_with_witness(&preset(scale));
        got.push((scale, g.problem.len(), fnv1a(&g.problem), fnv1a(&g.witness_plan)));
    }
    let expected = [
        (1, 29631, 0xcfa2_d4bc_ffde_a7d5, 0x2a6e_1ddd_659b_5af8),
        (2, 98933, 0x7a14_7313_afdf_25ab, 0xdf27_de61_e9a0_fee9),
        (4, 409722, 0x295f_9af9_a345_aca8, 0xf569_1016_2c38_fa37),
        (8, 1593363, 0xb6cb_b2db_f607_4b85, 0x46c9_8729_8e89_7b5f),
        (16, 6094507, 0x8e18_385a_7653_6b8f, 0xb84e_d9dc_2ca9_5d85),
    ];
    assert_eq!(got, expected);
}

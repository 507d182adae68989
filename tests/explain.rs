//! Failed searches name the blocking literal: the precondition literal no partial binding
//! satisfied, in the domain author's words, and the one before it that still held; a
//! geometric refusal is still reported as such.

use htn_support::mission::domain as mission;

use htn::prelude::*;
use htn::{Blocker, Failure, FailureKind, Problem};

mod explain {
    htn::domain! {
        name: "explain",
        types: { Rover: robot, Waypoint: place, Camera },
        predicates: {
            at(Rover, Waypoint),
            visited(Rover, Waypoint),
            has_camera(Rover, Camera),
            calibrated(Camera),
            at_soil_sample(Waypoint),
            equipped_for_soil_analysis(Rover),
            have_soil_analysis(Rover, Waypoint),
            photographed(Waypoint),
        },
        tasks: [photo, goto, sample_soil, get_soil_data, survey],
    }

    htn::operator! {
        /// A photograph of `w` with a calibrated camera, from `w`.
        pub photo(r: Rover, w: Waypoint) {
            pre: [has_camera(r, c), calibrated(c)],
            attitude: [reach(r, w)],
            add: [photographed(w)],
        }

        /// A move to a waypoint not visited yet.
        pub goto(r: Rover, to: Waypoint) {
            pre: [at(r, from), from != to, !visited(r, to)],
            del: [at(r, from)],
            add: [at(r, to), visited(r, to)],
        }

        pub sample_soil(r: Rover, w: Waypoint) {
            pre: [at(r, w)],
            add: [have_soil_analysis(r, w)],
        }
    }

    htn::method! {
        /// Soil data of the rover's waypoint.
        pub get_soil_data(r: Rover) {
            already: { pre: [at(r, w), have_soil_analysis(r, w)], tasks: [] },
            sample_and_send: {
                pre: [at(r, w), at_soil_sample(w), equipped_for_soil_analysis(r)],
                tasks: [sample_soil(r, w)],
            },
        }

        /// Go to `w`, then get soil data there.
        pub survey(r: Rover, w: Waypoint) {
            go: { tasks: [goto(r, w), get_soil_data(r)] },
        }
    }
}

use explain::*;

#[derive(Clone, Copy)]
struct Ids {
    r1: Rover,
    w1: Waypoint,
    w2: Waypoint,
    cam: Camera,
}

struct World {
    problem: Problem,
    ids: Ids,
}

/// Rover `r1` at `w1` with an uncalibrated camera; soil samples at `w1` and `w2`; the
/// rover has no soil analysis equipment and has visited `w1`.
fn world(extra: impl FnOnce(&mut ProblemBuilder, Ids)) -> World {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Rover>("r1").unwrap();
    let w1 = b.add_object::<Waypoint>("w1").unwrap();
    let w2 = b.add_object::<Waypoint>("w2").unwrap();
    let cam = b.add_object::<Camera>("cam").unwrap();
    b.add_fact(at(r1, w1)).unwrap();
    b.add_fact(visited(r1, w1)).unwrap();
    b.add_fact(has_camera(r1, cam)).unwrap();
    b.add_fact(at_soil_sample(w1)).unwrap();
    b.add_fact(at_soil_sample(w2)).unwrap();
    let ids = Ids { r1, w1, w2, cam };
    extra(&mut b, ids);
    World { problem: b.build(), ids }
}

fn fail(w: &World) -> Failure {
    let failure = Planner::new(NoGeometry).plan(&w.problem, ()).unwrap_err();
    assert_eq!(failure.kind, FailureKind::NoPlan);
    failure
}

fn explanation(failure: &Failure) -> String {
    failure.dead_end.as_ref().expect("an explanation").to_string()
}

#[test]
fn an_operator_names_its_blocking_literal_and_the_one_before() {
    let w = world(|b, w| b.add_task(photo(w.r1, w.w2)).unwrap());
    let failure = fail(&w);
    assert_eq!(
        failure.dead_end.as_ref().unwrap().blocker,
        Blocker::Preconditions {
            decomposition: None,
            literal: Some("calibrated(c)"),
            after: Some("has_camera(r, c)"),
        }
    );
    assert_eq!(
        explanation(&failure),
        "deepest point: task (photo r1 w2) at depth 0 after 0 action(s): its precondition \
         `calibrated(c)` matched no fact (after `has_camera(r, c)`)"
    );
    assert_eq!(
        failure.to_string(),
        "no plan exists for the task network; deepest point: task (photo r1 w2) at depth 0 after 0 \
         action(s): its precondition `calibrated(c)` matched no fact (after `has_camera(r, c)`)"
    );
}

#[test]
fn the_first_literal_blocking_has_nothing_before_it() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r2 = b.add_object::<Rover>("r2").unwrap();
    let w1 = b.add_object::<Waypoint>("w1").unwrap();
    b.add_task(photo(r2, w1)).unwrap();
    let failure = Planner::new(NoGeometry).plan(&b.build(), ()).unwrap_err();
    assert_eq!(
        explanation(&failure),
        "deepest point: task (photo r2 w1) at depth 0 after 0 action(s): its precondition \
         `has_camera(r, c)` matched no fact"
    );
}

#[test]
fn a_method_names_the_blocking_literal_of_its_last_decomposition() {
    // Deeper than the task itself: the dead end is below a decomposition and an action.
    let w = world(|b, w| b.add_task(survey(w.r1, w.w2)).unwrap());
    let failure = fail(&w);
    assert_eq!(
        failure.dead_end.as_ref().unwrap().blocker,
        Blocker::Preconditions {
            decomposition: Some("sample_and_send"),
            literal: Some("equipped_for_soil_analysis(r)"),
            after: Some("at_soil_sample(w)"),
        }
    );
    assert_eq!(
        explanation(&failure),
        "deepest point: task (get_soil_data r1) at depth 2 after 1 action(s): no decomposition \
         applies: in `sample_and_send`, `equipped_for_soil_analysis(r)` matched no fact (after \
         `at_soil_sample(w)`)"
    );
}

#[test]
fn a_negated_literal_that_blocks_says_a_fact_holds() {
    // `r1` has visited `w1` and is at `w2`: going back to `w1` is refused by `!visited`.
    let w = world(|b, w| {
        b.add_task(goto(w.r1, w.w2)).unwrap();
        b.add_task(goto(w.r1, w.w1)).unwrap();
    });
    let failure = fail(&w);
    assert_eq!(
        explanation(&failure),
        "deepest point: task (goto r1 w1) at depth 1 after 1 action(s): its precondition \
         `!visited(r, to)` failed: a matching fact holds (after `from != to`)"
    );
}

#[test]
fn a_comparison_that_blocks_is_false() {
    let w = world(|b, w| b.add_task(goto(w.r1, w.w1)).unwrap());
    let failure = fail(&w);
    assert_eq!(
        explanation(&failure),
        "deepest point: task (goto r1 w1) at depth 0 after 0 action(s): its precondition \
         `from != to` is false (after `at(r, from)`)"
    );
}

#[test]
fn the_diagnosis_keeps_the_deepest_partial_binding() {
    // Two positions: at `w1` (a sample, no equipment) and at `w3` (no sample); the
    // diagnosis is the furthest either got, not the last tried.
    let w = world(|b, w| {
        let w3 = b.add_object::<Waypoint>("w3").unwrap();
        b.add_fact(at(w.r1, w3)).unwrap();
        b.add_task(get_soil_data(w.r1)).unwrap();
    });
    let failure = fail(&w);
    assert!(
        explanation(&failure).ends_with(
            "in `sample_and_send`, `equipped_for_soil_analysis(r)` matched no fact (after `at_soil_sample(w)`)"
        ),
        "{failure}"
    );
}

#[test]
fn the_literals_are_the_authors_text() {
    let TaskBody::Operator(op) = &goto::DEF.body else { panic!("an operator") };
    assert_eq!(op.literals, ["at(r, from)", "from != to", "!visited(r, to)"]);
    let TaskBody::Method(m) = &get_soil_data::DEF.body else { panic!("a method") };
    assert_eq!(m.decompositions[0].literals, ["at(r, w)", "have_soil_analysis(r, w)"]);
    let TaskBody::Method(m) = &survey::DEF.body else { panic!("a method") };
    assert!(m.decompositions[0].literals.is_empty());
    let TaskBody::Method(m) = &mission::photo_at::DEF.body else { panic!("a method") };
    assert_eq!(m.decompositions[1].literals, ["has_camera(r, _)"]);
}

#[test]
fn the_geometric_blocker_is_still_reported() {
    // A calibrated camera, but the path planner refuses `w2`.
    let w = world(|b, w| {
        b.add_fact(calibrated(w.cam)).unwrap();
        b.add_task(photo(w.r1, w.w2)).unwrap();
    });
    let Ids { r1, w1, w2, .. } = w.ids;
    let mut planner = htn_support::delivery::jumps::Jumps::default();
    planner.refused.insert((r1.sym(), w2.sym()));
    let geometry = vec![(r1.sym(), w1.sym())];
    let failure = Planner::new(planner).plan(&w.problem, geometry).unwrap_err();
    let dead_end = failure.dead_end.as_ref().expect("an explanation");
    assert!(matches!(dead_end.blocker, Blocker::Geometry { .. }), "{dead_end:?}");
    assert_eq!(
        dead_end.to_string(),
        "deepest point: task (photo r1 w2) at depth 0 after 0 action(s): the path planner refused \
         the attitude request: unreachable: refused by the test planner"
    );
}

#[test]
fn a_mission_rover_without_a_camera() {
    use mission::*;
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Rover>("r1").unwrap();
    let a = b.add_object::<Objective>("A").unwrap();
    let drill = b.add_object::<Drill>("d1").unwrap();
    b.add_fact(has_drill(r1, drill)).unwrap();
    b.add_task(sample_at(a)).unwrap();
    b.add_task(photo_at(a)).unwrap();
    let failure = Planner::new(NoGeometry).plan(&b.build(), ()).unwrap_err();
    assert_eq!(
        explanation(&failure),
        "deepest point: task (photo_at A) at depth 2 after 1 action(s): no decomposition applies: \
         in `nearest_camera`, `has_camera(r, _)` matched no fact"
    );
}

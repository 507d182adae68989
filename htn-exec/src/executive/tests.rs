//! Two robots on an open field, each with two places to look at in a row, all along
//! straight lines at 2 m/s (no turns): r1 from (10, 50) to A (40, 50) in 15 s, then to
//! B (90, 50) in 25 s; r2 from (10, 10) to C (30, 10) in 10 s, then to D (50, 10) in
//! 10 s. Step ids follow the plan: 0 (look r1 A), 1 (look r1 B), 2 (look r2 C),
//! 3 (look r2 D).

use geo_planner::{Pose, Robot, World};
use htn_core::prelude::*;
use nalgebra::Point2;

use super::*;
use crate::Mission;

mod rounds {
    #![allow(missing_docs)]
    extern crate htn_core as htn;
    htn_macros::domain! {
        name: "rounds",
        types: { Rover: robot, Spot: place },
        predicates: { seen(Spot) },
        tasks: [look],
    }

    htn_macros::operator! {
        pub look(r: Rover, s: Spot) { attitude: [reach(r, s)], add: [seen(s)] }
    }
}

fn mission() -> Mission<'static> {
    mission_with(&[])
}

/// The mission with more spots (name, x, y) on the map, in no task.
fn mission_with(extra: &[(&str, f64, f64)]) -> Mission<'static> {
    let mut b = ProblemBuilder::new(&rounds::SCHEMA).unwrap();
    let r1 = b.add_object::<rounds::Rover>("r1").unwrap();
    let r2 = b.add_object::<rounds::Rover>("r2").unwrap();
    let spots: Vec<rounds::Spot> =
        ["A", "B", "C", "D"].iter().map(|n| b.add_object::<rounds::Spot>(n).unwrap()).collect();
    for (r, s) in [(r1, spots[0]), (r1, spots[1]), (r2, spots[2]), (r2, spots[3])] {
        b.add_task(rounds::look(r, s)).unwrap();
    }
    let p = Point2::new;
    let mut world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
        .robot(Robot::new("r2", 1.0, 2.0, Pose::new(p(10.0, 10.0), 0.0)))
        .objective("A", p(40.0, 50.0))
        .objective("B", p(90.0, 50.0))
        .objective("C", p(30.0, 10.0))
        .objective("D", p(50.0, 10.0));
    for &(name, x, y) in extra {
        b.add_object::<rounds::Spot>(name).unwrap();
        world = world.objective(name, p(x, y));
    }
    Mission {
        domain: &rounds::DOMAIN,
        problem: b.build(),
        world: world.build().unwrap(),
        config: SearchConfig::default(),
    }
}

fn report(robot: &str, step: u64, status: Reported, time: f64) -> Report {
    Report { robot: robot.to_owned(), step: StepId(step), status, effects: false, time, pose: None }
}

/// (step, robot, action, start, end) of each dispatch.
fn summary(d: &[Dispatch]) -> Vec<(u64, &str, &str, f64, f64)> {
    d.iter().map(|d| (d.step.0, d.robot.as_str(), d.action.as_str(), d.start, d.end)).collect()
}

/// A `goal` observation of `task` worth `utility`.
fn goal(task: &[&str], utility: f64) -> Observation {
    Observation::Goal { task: task.iter().map(|w| w.to_string()).collect(), utility: Some(utility) }
}

fn statuses(exec: &Executive<'_>) -> Vec<(u64, Status)> {
    let mut v: Vec<(u64, Status)> = exec.steps().iter().map(|s| (s.step.0, s.status)).collect();
    v.sort_by_key(|s| s.0);
    v
}

#[test]
fn the_plan_is_scheduled_on_two_robots_at_once() {
    let m = mission();
    let exec = Executive::new(&m).unwrap();
    let steps: Vec<(u64, Option<String>, String, f64, f64)> =
        exec.steps().into_iter().map(|s| (s.step.0, s.robot, s.action, s.start, s.end)).collect();
    let r = |n: &str| Some(n.to_owned());
    assert_eq!(
        steps,
        [
            (0, r("r1"), "(look r1 A)".to_owned(), 0.0, 15.0),
            (1, r("r1"), "(look r1 B)".to_owned(), 15.0, 40.0),
            (2, r("r2"), "(look r2 C)".to_owned(), 0.0, 10.0),
            (3, r("r2"), "(look r2 D)".to_owned(), 10.0, 20.0),
        ]
    );
}

#[test]
fn a_robot_gets_its_next_step_while_the_other_robots_step_is_in_flight() {
    let m = mission();
    let mut exec = Executive::new(&m).unwrap();
    let go = exec.dispatch(0.0).unwrap();
    assert_eq!(summary(&go), [(0, "r1", "(look r1 A)", 0.0, 15.0), (2, "r2", "(look r2 C)", 0.0, 10.0)]);
    assert_eq!(go[0].trajectory, [[0.0, 10.0, 50.0, 0.0], [15.0, 40.0, 50.0, 0.0]]);
    assert_eq!(go[0].revision, 0);
    exec.report(&report("r1", 0, Reported::Started, 0.0)).unwrap();
    exec.report(&report("r2", 2, Reported::Started, 0.0)).unwrap();
    assert!(exec.dispatch(5.0).unwrap().is_empty(), "each robot does one thing at a time");
    assert_eq!(exec.report(&report("r2", 2, Reported::Done, 10.0)).unwrap(), None);
    let go = exec.dispatch(10.0).unwrap();
    assert_eq!(summary(&go), [(3, "r2", "(look r2 D)", 10.0, 20.0)]);
    assert_eq!(
        statuses(&exec),
        [(0, Status::Started), (1, Status::Pending), (2, Status::Done), (3, Status::Dispatched)]
    );
    assert!(exec.dispatch(12.0).unwrap().is_empty(), "r1's second look waits for its first");
    exec.report(&report("r1", 0, Reported::Done, 16.0)).unwrap();
    let go = exec.dispatch(16.0).unwrap();
    assert_eq!(summary(&go), [(1, "r1", "(look r1 B)", 16.0, 41.0)]);
    exec.report(&report("r2", 3, Reported::Started, 16.0)).unwrap();
    exec.report(&report("r1", 1, Reported::Started, 16.0)).unwrap();
    exec.report(&report("r2", 3, Reported::Done, 20.0)).unwrap();
    assert_eq!(exec.finished(), None);
    exec.report(&report("r1", 1, Reported::Done, 41.0)).unwrap();
    assert_eq!(exec.finished(), Some(Finished { revision: 0, time: 41.0, makespan: 41.0 }));
}

#[test]
fn a_rock_on_one_robots_next_step_gives_revision_1_and_leaves_the_other_robot_alone() {
    let m = mission();
    let mut exec = Executive::new(&m).unwrap();
    exec.dispatch(0.0).unwrap();
    let rock = Observation::Obstacle {
        name: "rock".to_owned(),
        vertices: vec![[60.0, 45.0], [66.0, 45.0], [66.0, 55.0], [60.0, 55.0]],
    };
    let Revised::Revision(rev) = exec.observe(5.0, &rock).unwrap() else { panic!("mended") };
    assert_eq!(rev.revision, 1);
    assert_eq!((rev.kept, rev.removed, rev.added), (vec![StepId(1), StepId(3)], vec![], vec![]));
    assert_eq!(rev.stability, 1.0);
    assert_eq!(rev.robots, ["r1"], "only r1's drive to B goes round the rock");
    assert_eq!(rev.explanation, "obstacle `rock` at 5 s: no step broken: every remaining step kept");
    assert!(rev.valid);
    // Both first steps are still in flight, untouched.
    assert_eq!(
        statuses(&exec),
        [(0, Status::Dispatched), (1, Status::Pending), (2, Status::Dispatched), (3, Status::Pending)]
    );
    let b = &exec.executor().plan.steps[2];
    let points = &b.approach.as_ref().unwrap().path.points;
    assert!(points.len() > 2, "around the rock: {points:?}");
}

#[test]
fn a_failed_step_leaves_the_plan_and_comes_back_with_a_new_id() {
    let m = mission();
    let mut exec = Executive::new(&m).unwrap();
    exec.dispatch(0.0).unwrap();
    exec.report(&report("r2", 2, Reported::Started, 1.0)).unwrap();
    let failed = Report { pose: Some([20.0, 10.0, 0.0]), ..report("r2", 2, Reported::Failed, 5.0) };
    let Some(Revised::Revision(rev)) = exec.report(&failed).unwrap() else { panic!("mended") };
    assert_eq!(rev.revision, 1);
    assert_eq!(
        (rev.kept, rev.removed, rev.added),
        (vec![StepId(1), StepId(3)], vec![StepId(2)], vec![StepId(4)])
    );
    assert_eq!(rev.robots, ["r2"]);
    assert!(rev.explanation.starts_with("(look r2 C) failed: "), "{}", rev.explanation);
    assert_eq!(
        statuses(&exec),
        [
            (0, Status::Dispatched),
            (1, Status::Pending),
            (2, Status::Failed),
            (3, Status::Pending),
            (4, Status::Pending)
        ]
    );
    // The retry drives the 10 m left, from where r2 stopped, at once.
    let go = exec.dispatch(5.0).unwrap();
    assert_eq!(summary(&go), [(4, "r2", "(look r2 C)", 5.0, 10.0)]);
}

#[test]
fn reports_out_of_order_and_times_going_back_are_refused_and_change_nothing() {
    let m = mission();
    let mut exec = Executive::new(&m).unwrap();
    let e = exec.report(&report("r1", 0, Reported::Started, 0.0)).unwrap_err();
    assert!(matches!(e, ExecutiveError::OutOfOrder { was: Status::Pending, .. }), "{e}");
    exec.dispatch(2.0).unwrap();
    let e = exec.report(&report("r1", 0, Reported::Done, 3.0)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "step 0 is dispatched: it cannot be reported done (expected started, or failed)"
    );
    let e = exec.report(&report("r2", 0, Reported::Started, 3.0)).unwrap_err();
    assert_eq!(e.to_string(), "step 0 is r1's, not r2's");
    let e = exec.report(&report("r3", 0, Reported::Started, 3.0)).unwrap_err();
    assert_eq!(e.to_string(), "unknown robot `r3`: known are `r1`, `r2`; did you mean `r1`?");
    let e = exec.report(&report("r1", 9, Reported::Started, 3.0)).unwrap_err();
    assert_eq!(e, ExecutiveError::UnknownStep(StepId(9)));
    let e = exec.dispatch(1.0).unwrap_err();
    assert_eq!(e, ExecutiveError::TimeBack { got: 1.0, now: 2.0 });
    assert_eq!(exec.time(), 2.0);
    let e = exec.observe(3.0, &Observation::Cancel { task: vec!["look".into(), "r1".into(), "Z".into()] });
    assert!(e.unwrap_err().to_string().contains("unknown object `Z`"));
    assert_eq!(
        statuses(&exec),
        [(0, Status::Dispatched), (1, Status::Pending), (2, Status::Dispatched), (3, Status::Pending)]
    );
}

#[test]
fn a_cancelled_goal_loses_its_pending_steps() {
    let m = mission();
    let mut exec = Executive::new(&m).unwrap();
    exec.dispatch(0.0).unwrap();
    let cancel = Observation::Cancel { task: vec!["look".into(), "r2".into(), "D".into()] };
    let Revised::Revision(rev) = exec.observe(1.0, &cancel).unwrap() else { panic!("mended") };
    assert_eq!((rev.kept, rev.removed, rev.added), (vec![StepId(1)], vec![StepId(3)], vec![]));
    assert_eq!(rev.robots, ["r2"]);
    assert_eq!(statuses(&exec), [(0, Status::Dispatched), (1, Status::Pending), (2, Status::Dispatched)]);
}

#[test]
fn a_server_keeps_the_latest_repairs_only_and_a_slower_robot_builds_no_graph() {
    let m = mission();
    let mut exec = Executive::new(&m).unwrap().with_repairs_kept(2);
    exec.dispatch(0.0).unwrap();
    assert_eq!(exec.executor().geo.geo.stats().graph_builds, 1, "one radius, one graph");
    // Revision 1 mends a failure; 2 and 3 follow r1 slowed down twice.
    exec.report(&report("r2", 2, Reported::Started, 1.0)).unwrap();
    let failed = Report { pose: Some([20.0, 10.0, 0.0]), ..report("r2", 2, Reported::Failed, 5.0) };
    let Some(Revised::Revision(_)) = exec.report(&failed).unwrap() else { panic!("mended") };
    let failure = exec.repairs()[0].explanation.clone();
    for (i, factor) in [1.5, 2.0].into_iter().enumerate() {
        let slower = Observation::Delay { robot: "r1".to_owned(), factor };
        let Revised::Revision(rev) = exec.observe(6.0 + i as f64, &slower).unwrap() else { panic!("mended") };
        assert_eq!(rev.revision, i as u64 + 2, "{rev:?}");
    }
    let kept: Vec<&str> = exec.repairs().iter().map(|r| r.explanation.as_str()).collect();
    assert_ne!(failure, kept[0], "{kept:?}");
    assert_eq!(kept, ["no step broken: every remaining step kept"; 2], "the failure's record is gone");
    assert_eq!(exec.executor().geo.geo.world().robot("r1").map(|r| r.max_speed), Some(2.0 / 1.5 / 2.0));
    // The planners of the slower worlds (each with a fresh history) share the first
    // one's graph: they built none.
    assert_eq!(exec.executor().geo.geo.stats().graph_builds, 0);
}

/// Two new tasks planned, then a zone closed round E: the plan holds only without the
/// look at E. Dropped the least worth first: when E is worth less than F, E alone goes;
/// worth more, F goes first (and does not help), then E.
#[test]
fn new_tasks_that_no_longer_fit_are_dropped_the_least_worth_first() {
    for (e, f, dropped) in [(2.0, 3.0, vec!["(look r2 E)"]), (4.0, 3.0, vec!["(look r1 F)", "(look r2 E)"])] {
        let m = mission_with(&[("E", 95.0, 95.0), ("F", 70.0, 80.0)]);
        let mut exec = Executive::new(&m).unwrap();
        exec.dispatch(0.0).unwrap();
        for (t, g) in [(1.0, goal(&["look", "r2", "E"], e)), (2.0, goal(&["look", "r1", "F"], f))] {
            let Revised::Revision(rev) = exec.observe(t, &g).unwrap() else { panic!("planned") };
            assert!(rev.goals_dropped.is_empty() && rev.added.len() == 1, "{rev:?}");
        }
        let zone = Observation::Forbid {
            name: "corner".to_owned(),
            vertices: vec![[85.0, 85.0], [100.0, 85.0], [100.0, 100.0], [85.0, 100.0]],
        };
        let Revised::Revision(rev) = exec.observe(3.0, &zone).unwrap() else { panic!("mended") };
        assert_eq!(rev.goals_dropped, dropped, "{}", rev.explanation);
        assert!(rev.valid);
        let actions: Vec<String> = exec.steps().into_iter().map(|s| s.action).collect();
        assert!(!actions.contains(&"(look r2 E)".to_owned()), "{actions:?}");
        assert_eq!(actions.contains(&"(look r1 F)".to_owned()), dropped.len() == 1, "{actions:?}");
        assert_eq!(exec.repairs().last().map(|r| r.dropped.clone()), Some(rev.goals_dropped.clone()));
    }
}

/// A new task whose step already ran is not dropped, however little it is worth: E
/// (worth 1) is looked at by r1 after B; then a zone closes round F (worth 5), which
/// then no longer fits: F alone is dropped, E's look stays done.
#[test]
fn a_new_task_that_ran_is_never_dropped() {
    let m = mission_with(&[("E", 95.0, 55.0), ("F", 95.0, 95.0)]);
    let mut exec = Executive::new(&m).unwrap();
    exec.dispatch(0.0).unwrap();
    for (t, g) in [(1.0, goal(&["look", "r1", "E"], 1.0)), (2.0, goal(&["look", "r2", "F"], 5.0))] {
        let Revised::Revision(rev) = exec.observe(t, &g).unwrap() else { panic!("planned") };
        assert!(rev.goals_dropped.is_empty() && rev.added.len() == 1, "{rev:?}");
    }
    let e = exec.steps().into_iter().find(|s| s.action == "(look r1 E)").expect("E planned").step;
    // r1: A until 15 s, B until 40 s, E (7.1 m from B) until 43.5 s.
    // A's start is told at 2 s, the clock having moved on with the goals.
    for (step, start, end) in [(StepId(0), 2.0, 15.0), (StepId(1), 15.0, 40.0), (e, 40.0, 43.6)] {
        exec.dispatch(start).unwrap();
        exec.report(&report("r1", step.0, Reported::Started, start)).unwrap();
        exec.report(&report("r1", step.0, Reported::Done, end)).unwrap();
    }
    let zone = Observation::Forbid {
        name: "corner".to_owned(),
        vertices: vec![[85.0, 85.0], [100.0, 85.0], [100.0, 100.0], [85.0, 100.0]],
    };
    let Revised::Revision(rev) = exec.observe(44.0, &zone).unwrap() else { panic!("mended") };
    assert_eq!(rev.goals_dropped, ["(look r2 F)"], "{}", rev.explanation);
    let told = &rev.explanation;
    assert!(told.starts_with("zone `corner` closed at 44 s: (look r2 F): "), "{told}");
    assert!(
        told.ends_with(
            "; the rest re-planned from scratch without the new task (look r2 F), which did not fit"
        ),
        "{told}"
    );
    assert!(rev.valid);
    let e_status = exec.steps().into_iter().find(|s| s.step == e).map(|s| s.status);
    assert_eq!(e_status, Some(Status::Done));
}

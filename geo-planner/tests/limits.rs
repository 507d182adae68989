//! The limits of geometric work: a [`Budget`] stops graph building and every request
//! with a typed [`Stopped`] error (never an `Impossible`), nothing stopped is cached, and
//! the progress counter tells how far the build got.

use geo_planner::generate::random_squares;
use geo_planner::{
    AttitudeGoal, Behaviour, Budget, BuildError, GeoPlanner, Limit, Pose, QueryError, Robot, Target,
    VisibilityGraph, World,
};
use nalgebra::Point2;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn small() -> GeoPlanner {
    let w = World::builder(p(0., 0.), p(20., 20.))
        .rectangle("box", p(8., 8.), p(12., 12.))
        .robot(Robot::new("r", 0.5, 1.0, Pose::new(p(2., 10.), 0.0)))
        .objective("o", p(18., 10.))
        .build()
        .unwrap();
    GeoPlanner::new(w)
}

/// The issue's map: 20,000 random squares (about 280,000 graph vertices for the robot)
/// would take hours to prepare; with a 1 s time limit `prepare` returns the limit error
/// (the example `limits` prints how long after the limit: about 30 ms in release).
#[test]
fn twenty_thousand_squares_stop_at_a_one_second_limit() {
    // The visibility graph explicitly: by default a map this size gets the navigation mesh.
    let config =
        geo_planner::PlannerConfig { backend: geo_planner::Backend::Visibility, ..Default::default() };
    let planner = GeoPlanner::with_config(random_squares(2024, 20_000), config);
    let budget = Budget::with_time_limit(Duration::from_secs(1));
    let e = planner.within(&budget).prepare().unwrap_err();
    let QueryError::Stopped(s) = e else { panic!("expected the limit error, got {e:?}") };
    assert_eq!(s.limit, Limit::TimeLimit(Duration::from_secs(1)));
    let msg = s.to_string();
    for part in ["time limit of 1 s", "raise the limit"] {
        assert!(msg.contains(part), "{part:?} missing from: {msg}");
    }
    // Where the second runs out depends on the machine: on a loaded one, still inflating
    // the 20,000 squares (a fifth of a second alone); else building the graph.
    let progress = budget.progress();
    if msg.contains("while inflating the obstacles") {
        assert_eq!(progress.vertices_total(), 0, "{msg}");
    } else {
        assert!(msg.contains("building the visibility graph for radius 0.3 m"), "{msg}");
        assert!(progress.vertices_total() > 200_000, "{}", progress.vertices_total());
        assert!(progress.vertices_done() < progress.vertices_total());
    }
    assert_eq!(progress.graphs_built(), 0);
    // Nothing half-built was kept.
    assert_eq!(planner.stats().graph_builds, 0);
}

#[test]
fn a_cancel_flag_stops_a_build_from_another_thread() {
    let world = random_squares(7, 20_000);
    let flag = Arc::new(AtomicBool::new(false));
    let budget = Budget::unlimited().cancelled_by(flag.clone());
    let progress = budget.progress().clone();
    let canceller = std::thread::spawn(move || {
        // Cancel once the build is seen running: the counter is readable meanwhile.
        let until = Instant::now() + Duration::from_secs(60);
        while progress.vertices_total() == 0 && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(5));
        }
        flag.store(true, Ordering::Relaxed);
    });
    let e = VisibilityGraph::build_within(&world, 0.3, 16, &budget).unwrap_err();
    canceller.join().unwrap();
    let BuildError::Stopped(s) = e else { panic!("{e:?}") };
    assert_eq!(s.limit, Limit::Cancelled);
    assert!(s.to_string().contains("cancel flag"), "{s}");
}

#[test]
fn every_request_stops_at_a_past_deadline_and_nothing_is_cached() {
    let pl = small();
    let s = pl.world().robot("r").unwrap().start;
    let spent = Budget::with_deadline(Instant::now());
    let w = pl.within(&spent);
    let goal = AttitudeGoal::around("o", 1.0, 3.0);
    let o = Target::from("o");
    let stopped = |r: Result<(), QueryError>| matches!(r, Err(QueryError::Stopped(ref s)) if s.limit == Limit::Deadline);
    assert!(stopped(w.prepare()));
    assert!(stopped(w.graph_for("r").map(drop)));
    assert!(stopped(w.shortest_path("r", &s.pose.position, &p(18., 10.)).map(drop)));
    assert!(stopped(w.distances("r", &s.pose.position, std::slice::from_ref(&o)).map(drop)));
    assert!(stopped(w.distance("r", &s.pose.position, &o).map(drop)));
    assert!(stopped(w.nearest("r", &s.pose.position, std::slice::from_ref(&o)).map(drop)));
    assert!(stopped(w.attitude("r", &s, &goal).map(drop)));
    assert!(stopped(w.attitude_then_behaviour("r", &s, &goal, &Behaviour::straight(1.0)).map(drop)));
    assert!(stopped(w.behaviour("r", &s, &Behaviour::straight(1.0)).map(drop)));
    assert!(pl.impossible_requests().is_empty(), "a stop is not a refusal");
    // With the graph and the tree ready, the region search itself checks the deadline.
    let goal = AttitudeGoal::around("o", 1.0, 3.0);
    pl.distance("r", &s.pose.position, &o).unwrap();
    assert!(stopped(w.attitude("r", &s, &goal).map(drop)));
    // The same requests with time to spare answer as the unbudgeted planner does.
    let ample = Budget::with_time_limit(Duration::from_secs(3600));
    let m = pl.within(&ample).attitude("r", &s, &goal).unwrap();
    assert_eq!(m, small().attitude("r", &s, &goal).unwrap());
    assert_eq!(
        pl.within(&ample).graph_for("r").unwrap().node_count(),
        pl.graph_for("r").unwrap().node_count()
    );
}

#[test]
fn refusals_stay_refusals_under_a_budget() {
    let pl = small();
    let s = pl.world().robot("r").unwrap().start;
    let ample = Budget::with_time_limit(Duration::from_secs(3600));
    let e = pl.within(&ample).attitude("nobody", &s, &AttitudeGoal::reach("o")).unwrap_err();
    assert!(matches!(e, QueryError::Impossible(ref i) if i.reason.contains("nobody")), "{e:?}");
    let e = pl.within(&ample).shortest_path("r", &s.pose.position, &p(10., 10.)).unwrap_err();
    assert!(matches!(e, QueryError::Impossible(_)), "{e:?}");
    assert_eq!(pl.impossible_requests().len(), 2, "refusals are cached as without a budget");
}

#[test]
fn progress_reaches_the_total_when_the_build_finishes() {
    let pl = small();
    let budget = Budget::unlimited();
    pl.within(&budget).prepare().unwrap();
    let pr = budget.progress();
    assert_eq!(pr.graphs_built(), 1);
    assert_eq!(pr.vertices_done(), pr.vertices_total());
    assert_eq!(pr.fraction(), Some(1.0));
}

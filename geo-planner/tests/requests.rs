//! Attitude, behaviour and information requests, every `Impossible` kind, the history.

use geo_planner::{
    AngleGoal, AttitudeGoal, Behaviour, GeoPlanner, ImpossibleKind, Pose, Robot, RobotState, SpeedGoal,
    Target, World,
};
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn planner() -> GeoPlanner {
    let w = World::builder(p(0., 0.), p(100., 100.))
        .rectangle("box", p(40., 40.), p(60., 60.))
        // A wall across the top band: the strip y > 90 is closed off.
        .rectangle("wall", p(0., 88.), p(100., 90.))
        .robot(Robot::new("r", 1.0, 2.0, Pose::new(p(10., 50.), 0.0)).with_turn_rate(1.0))
        .objective("east", p(90., 50.))
        .objective("north", p(50., 80.))
        .objective("sealed", p(50., 95.))
        .objective("in_box", p(50., 50.))
        .build()
        .unwrap();
    GeoPlanner::new(w)
}

fn start(pl: &GeoPlanner) -> RobotState {
    pl.world().robot("r").unwrap().start
}

#[test]
fn reach_point_equals_shortest_path() {
    let pl = planner();
    let s = start(&pl);
    let m = pl.attitude("r", &s, &AttitudeGoal::reach("east")).unwrap();
    let path = pl.shortest_path("r", &s.pose.position, &p(90., 50.)).unwrap();
    assert!((m.length - path.length).abs() < 1e-9);
    assert!((m.end.pose.position - p(90., 50.)).norm() < 1e-9);
    assert!(m.length > 80.0);
    // Duration: driving at 2 m/s plus turning at 1 rad/s.
    assert!((m.duration - (m.length / 2.0 + m.turning)).abs() < 1e-9);
    assert_eq!(m.end.speed, 0.0);
}

#[test]
fn annulus_bearing_heading_speed() {
    let pl = planner();
    let s = start(&pl);
    let goal = AttitudeGoal::around("east", 5.0, 8.0)
        .with_bearing(AngleGoal::degrees(-90.0, 0.0))
        .with_heading(AngleGoal::degrees(90.0, 0.0))
        .with_speed(SpeedGoal::Max);
    let m = pl.attitude("r", &s, &goal).unwrap();
    let e = m.end.pose;
    let d = (e.position - p(90., 50.)).norm();
    assert!((5.0 - 1e-6..=8.0 + 1e-6).contains(&d), "{d}");
    assert!((e.heading - FRAC_PI_2).abs() < 1e-9);
    // Target on the right: heading - 90 deg points at it.
    let to_t = p(90., 50.) - e.position;
    let bearing = to_t.y.atan2(to_t.x) - e.heading;
    assert!((bearing.sin() + 1.0).abs() < 1e-9, "{bearing}");
    assert_eq!(m.end.speed, 2.0);
    // The region is the segment from (82, 50) to (85, 50); coming around the box from
    // the west, its closest point is its far end, 8 m from the target.
    assert!((e.position - p(82., 50.)).norm() < 1e-6, "{e:?}");
}

#[test]
fn already_satisfied_costs_nothing() {
    let pl = planner();
    let s = start(&pl);
    let m = pl.attitude("r", &s, &AttitudeGoal::around(Target::Point(p(12., 50.)), 0.0, 5.0)).unwrap();
    assert_eq!(m.length, 0.0);
    assert_eq!(m.path.waypoints.len(), 1);
    let m =
        pl.attitude("r", &s, &AttitudeGoal::anywhere().with_heading(AngleGoal::degrees(180.0, 0.0))).unwrap();
    assert_eq!(m.length, 0.0);
    assert!((m.turning - PI).abs() < 1e-9);
    assert!((m.duration - PI).abs() < 1e-9);
}

#[test]
fn impossible_kinds() {
    let pl = planner();
    let s = start(&pl);
    let kind = |g: AttitudeGoal| pl.attitude("r", &s, &g).unwrap_err().kind;
    assert_eq!(kind(AttitudeGoal::around("east", 8.0, 5.0)), ImpossibleKind::EmptyRegion);
    assert_eq!(
        kind(AttitudeGoal::anywhere().with_speed(SpeedGoal::Exactly(9.0))),
        ImpossibleKind::EmptyRegion
    );
    assert_eq!(kind(AttitudeGoal::reach("in_box")), ImpossibleKind::RegionBlocked);
    assert_eq!(kind(AttitudeGoal::around("in_box", 0.0, 5.0)), ImpossibleKind::RegionBlocked);
    assert_eq!(kind(AttitudeGoal::reach("sealed")), ImpossibleKind::Unreachable);
    assert_eq!(kind(AttitudeGoal::reach("nowhere")), ImpossibleKind::Unsupported);
    assert_eq!(kind(AttitudeGoal::reach(p(f64::NAN, 1.0))), ImpossibleKind::Unsupported);
    assert_eq!(
        pl.attitude("ghost", &s, &AttitudeGoal::reach("east")).unwrap_err().kind,
        ImpossibleKind::Unsupported
    );
    let inside = RobotState::at(p(50., 50.), 0.0);
    assert_eq!(
        pl.attitude("r", &inside, &AttitudeGoal::reach("east")).unwrap_err().kind,
        ImpossibleKind::StartBlocked
    );
    // A 200 m leg fits nowhere in a 100 m map.
    let e = pl
        .attitude_then_behaviour(
            "r",
            &s,
            &AttitudeGoal::reach("east").with_speed(SpeedGoal::Max),
            &Behaviour::straight(100.0),
        )
        .unwrap_err();
    assert_eq!(e.kind, ImpossibleKind::BehaviourBlocked);
    assert!(pl.stats().impossible_stored >= 8);
    assert!(!pl.impossible_requests().is_empty());
}

#[test]
fn attitude_then_behaviour_chooses_a_free_leg() {
    let pl = planner();
    let s = start(&pl);
    // 10 to 15 m from "north" (just below the wall), target on the left, 10 s at 2 m/s.
    let goal = AttitudeGoal::around("north", 10.0, 15.0)
        .with_bearing(AngleGoal::degrees(90.0, 0.0))
        .with_speed(SpeedGoal::Max);
    let m = pl.attitude_then_behaviour("r", &s, &goal, &Behaviour::straight(10.0)).unwrap();
    assert_eq!(m.leg.length, 20.0);
    assert_eq!(m.leg.duration, 10.0);
    assert_eq!(m.leg.start, m.approach.end);
    let g = pl.graph_for("r").unwrap();
    assert!(g.segment_free(&m.leg.start.pose.position, &m.leg.end.pose.position));
    assert_eq!(m.leg.end.pose.heading, m.leg.start.pose.heading);
    let d = (m.approach.end.pose.position - p(50., 80.)).norm();
    assert!((10.0 - 1e-6..=15.0 + 1e-6).contains(&d));
}

#[test]
fn standalone_behaviour() {
    let pl = planner();
    let s = RobotState { speed: 2.0, ..start(&pl) };
    // Heading east from (10, 50): the box starts at x = 40 - 1 (radius).
    let ok = pl.behaviour("r", &s, &Behaviour::straight(10.0)).unwrap();
    assert!((ok.end.pose.position - p(30., 50.)).norm() < 1e-9);
    let e = pl.behaviour("r", &s, &Behaviour::straight(20.0)).unwrap_err();
    assert_eq!(e.kind, ImpossibleKind::BehaviourBlocked);
    let e = pl.behaviour("r", &s, &Behaviour::straight(-1.0)).unwrap_err();
    assert_eq!(e.kind, ImpossibleKind::Unsupported);
    let e = pl.behaviour("r", &s, &Behaviour::straight_at(1.0, 5.0)).unwrap_err();
    assert_eq!(e.kind, ImpossibleKind::EmptyRegion);
}

#[test]
fn information_and_history() {
    let pl = planner();
    let s = start(&pl).pose.position;
    let cands = [Target::from("east"), Target::from("north"), Target::from("sealed")];
    let d = pl.distances("r", &s, &cands).unwrap();
    assert!(d[0].is_some() && d[1].is_some() && d[2].is_none());
    let n = pl.nearest("r", &s, &cands).unwrap();
    assert_eq!(n.index, 1);
    assert_eq!(pl.distance("r", &s, &cands[1]).unwrap(), n.distance);
    let st = pl.stats();
    assert_eq!(st.tree_misses, 1, "one Dijkstra answers all: {st:?}");
    assert!(st.tree_hits >= 1);
    // Repeat: cache hits.
    let before = pl.stats().hits;
    pl.distances("r", &s, &cands).unwrap();
    let _ = pl.attitude("r", &start(&pl), &AttitudeGoal::reach("sealed"));
    let _ = pl.attitude("r", &start(&pl), &AttitudeGoal::reach("sealed"));
    let st = pl.stats();
    assert_eq!(st.hits, before + 2);
    assert_eq!(st.impossible_hits, 1);
    assert_eq!(st.graph_builds, 1);
    pl.clear_history();
    assert_eq!(pl.stats().hits, 0);
}

#[test]
fn behaviour_anywhere_moves_to_a_free_leg() {
    // The robot faces a wall 3 m ahead; it must drive 20 m east: it has to move.
    let w = World::builder(p(0., 0.), p(100., 100.))
        .rectangle("wall", p(13., 0.), p(15., 60.))
        .robot(Robot::new("r", 1.0, 2.0, Pose::new(p(10., 30.), 0.0)))
        .build()
        .unwrap();
    let pl = GeoPlanner::new(w);
    let s = RobotState { speed: 2.0, ..pl.world().robot("r").unwrap().start };
    assert_eq!(
        pl.behaviour("r", &s, &Behaviour::straight(10.0)).unwrap_err().kind,
        ImpossibleKind::BehaviourBlocked
    );
    let goal = AttitudeGoal::anywhere().with_heading(AngleGoal::degrees(0.0, 0.0)).with_speed(SpeedGoal::Max);
    let m = pl.attitude_then_behaviour("r", &s, &goal, &Behaviour::straight(10.0)).unwrap();
    assert!(m.approach.length > 0.0);
    assert_eq!(m.leg.end.pose.heading, 0.0);
    let g = pl.graph_for("r").unwrap();
    assert!(g.segment_free(&m.leg.start.pose.position, &m.leg.end.pose.position));
    assert!((m.leg.end.pose.position - m.leg.start.pose.position).norm() - 20.0 < 1e-9);
}

#[test]
fn isometry_and_json_requests() {
    use nalgebra::Isometry2;
    let pl = planner();
    let iso = Isometry2::new(nalgebra::Vector2::new(10.0, 50.0), 0.3);
    let s = RobotState { pose: Pose::from(iso), speed: 0.0 };
    // Requests are serde types: an adapter may log or load them.
    let goal: AttitudeGoal = serde_json::from_str(
        r#"{"target": {"place": "east"}, "distance": {"min": 2.0, "max": 3.0},
            "bearing": {"angle": 1.5707963267948966, "tolerance": 0.1}, "speed": "max"}"#,
    )
    .unwrap();
    let m = pl.attitude("r", &s, &goal).unwrap();
    let d = (m.end.pose.position - p(90., 50.)).norm();
    assert!((2.0 - 1e-9..=3.0 + 1e-9).contains(&d));
    let back: Isometry2<f64> = m.end.pose.into();
    assert!((back.translation.vector - m.end.pose.position.coords).norm() < 1e-12);
}

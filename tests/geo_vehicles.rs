//! Vehicles with a minimum turning radius (Dubins, Reeds-Shepp). Every returned path is
//! checked independently of the planner: its segments are sampled densely, the heading
//! change between consecutive samples over their distance must stay within 1/R, the
//! samples must join up (G1: no jump in position or heading), and every sample's clearance
//! to the *raw* obstacles, measured with parry, must be at least the robot radius.

use htn_support::path_check;

use geo_planner::generate::{random_free_points, random_map};
use geo_planner::vehicle::{Segment, dubins, samples};
use geo_planner::{
    AngleGoal, AttitudeGoal, Behaviour, Budget, GeoPlanner, ImpossibleKind, Pose, QueryError, Robot,
    RobotState, SpeedGoal, Target, VehicleModel, World, WorldError,
};
use nalgebra::Point2;
use path_check::{Checker, ang};
use proptest::prelude::*;
use std::time::Duration;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// A 100 m field with a wall and a rock, the seed's zone east of the wall.
fn field(robot: Robot) -> World {
    World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .rectangle("wall", p(40.0, 10.0), p(45.0, 90.0))
        .obstacle("rock", vec![p(60.0, 60.0), p(70.0, 62.0), p(64.0, 70.0)])
        .robot(robot)
        .zone("field", vec![p(75.0, 20.0), p(90.0, 20.0), p(90.0, 35.0), p(75.0, 35.0)])
        .objective("east", p(80.0, 50.0))
        .build()
        .unwrap()
}

fn start_of(pl: &GeoPlanner, r: &str) -> RobotState {
    pl.world().robot(r).unwrap().start
}

#[test]
fn holonomic_default_is_unchanged() {
    let r = Robot::new("r", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0));
    assert_eq!(r.model(), VehicleModel::Holonomic);
    let pl = GeoPlanner::new(field(r));
    let m = pl.attitude("r", &start_of(&pl, "r"), &AttitudeGoal::reach("east")).unwrap();
    assert!(m.segments.is_empty(), "holonomic paths stay polylines");
    assert!(!m.path.waypoints.is_empty());
    let j = serde_json::to_string(&m).unwrap();
    assert!(!j.contains("segments"), "the JSON of holonomic motions is as before");
}

#[test]
fn dubins_reaches_a_pose_behind_a_wall() {
    let r = Robot::new("uav", 1.0, 10.0, Pose::new(p(10.0, 50.0), 0.0)).with_dubins(5.0);
    let pl = GeoPlanner::new(field(r));
    let s = start_of(&pl, "uav");
    let goal = AttitudeGoal::reach("east").with_heading(AngleGoal::degrees(180.0, 0.0));
    let m = pl.attitude("uav", &s, &goal).unwrap();
    Checker::new(pl.world()).check(&m, &s.pose, 1.0, 5.0, false);
    assert!(ang(m.end.pose.heading.to_degrees() - 180.0) < 1e-6);
    let holo = pl.shortest_path("uav", &s.pose.position, &p(80.0, 50.0)).unwrap();
    assert!(m.length > holo.length, "turning costs length: {} vs {}", m.length, holo.length);
    assert!((m.duration - m.length / 10.0).abs() < 1e-9);
}

#[test]
fn seed_sweep_lines_the_vehicle_up() {
    // 10 to 20 m from the zone, zone on the left, full speed, then 10 s straight.
    let r = Robot::new("uav", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)).with_dubins(5.0);
    let pl = GeoPlanner::new(field(r));
    let s = start_of(&pl, "uav");
    let goal = AttitudeGoal::around("field", 10.0, 20.0)
        .with_bearing(AngleGoal::degrees(90.0, 0.0))
        .with_speed(SpeedGoal::Max);
    let m = pl.attitude_then_behaviour("uav", &s, &goal, &Behaviour::straight(10.0)).unwrap();
    let ck = Checker::new(pl.world());
    ck.check(&m.approach, &s.pose, 1.0, 5.0, false);
    assert_eq!(m.leg.start.pose, m.approach.end.pose, "the leg starts at the arrival pose");
    let c = p(82.5, 27.5);
    let e = m.approach.end.pose;
    let d = (e.position - c).norm();
    assert!((10.0 - 1e-6..=20.0 + 1e-6).contains(&d), "{d}");
    let bearing = ((c - e.position).y.atan2((c - e.position).x) - e.heading).to_degrees();
    assert!(ang(bearing - 90.0) < 1e-6, "zone on the left: {bearing}");
    assert!((m.leg.length - 20.0).abs() < 1e-9);
    for k in 0..=100 {
        let q = m.leg.start.pose.position
            + (m.leg.end.pose.position - m.leg.start.pose.position) * (k as f64 / 100.0);
        assert!(ck.clearance(q.x, q.y) >= 1.0 - 1e-6);
    }
}

#[test]
fn reeds_shepp_reverses_when_it_pays() {
    let open = |r: Robot| World::builder(p(0.0, 0.0), p(60.0, 60.0)).robot(r).build().unwrap();
    let rs = GeoPlanner::new(open(
        Robot::new("car", 0.5, 1.0, Pose::new(p(30.0, 30.0), 0.0)).with_reeds_shepp(4.0),
    ));
    let du =
        GeoPlanner::new(open(Robot::new("car", 0.5, 1.0, Pose::new(p(30.0, 30.0), 0.0)).with_dubins(4.0)));
    // 6 m straight behind, same heading.
    let goal = AttitudeGoal::reach(p(24.0, 30.0)).with_heading(AngleGoal::degrees(0.0, 0.0));
    let s = start_of(&rs, "car");
    let a = rs.attitude("car", &s, &goal).unwrap();
    let b = du.attitude("car", &s, &goal).unwrap();
    Checker::new(rs.world()).check(&a, &s.pose, 0.5, 4.0, true);
    Checker::new(du.world()).check(&b, &s.pose, 0.5, 4.0, false);
    assert!((a.length - 6.0).abs() < 1e-6, "straight back: {}", a.length);
    assert!(a.segments.iter().all(Segment::is_reverse));
    assert!(b.length > 6.0 + 8.0, "forward only must loop: {}", b.length);
}

#[test]
fn information_requests_honour_the_heading() {
    // Facing east: a target 10 m behind is farther to drive than one 14 m ahead.
    let r = Robot::new("uav", 0.5, 5.0, Pose::new(p(50.0, 50.0), 0.0)).with_dubins(8.0);
    let w = World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .robot(r)
        .objective("behind", p(40.0, 50.0))
        .objective("ahead", p(64.0, 50.0))
        .build()
        .unwrap();
    let pl = GeoPlanner::new(w);
    let s = start_of(&pl, "uav");
    let ts = [Target::from("behind"), Target::from("ahead")];
    let d = pl.distances_from("uav", &s, &ts).unwrap();
    let (behind, ahead) = (d[0].unwrap(), d[1].unwrap());
    assert!((ahead - 14.0).abs() < 1e-6, "{ahead}");
    let free = dubins::shortest((50.0, 50.0, 0.0), (40.0, 50.0, std::f64::consts::PI), 8.0).unwrap();
    assert!(behind > 10.0 + 8.0 && behind <= free.length() * 8.0 + 1e-6, "{behind}");
    assert_eq!(pl.nearest_from("uav", &s, &ts).unwrap().index, 1);
    // The point-based request keeps the holonomic answer (a lower bound).
    assert_eq!(pl.nearest("uav", &s.pose.position, &ts).unwrap().index, 0);
}

#[test]
fn world_files_set_the_model() {
    let t = |extra: &str| {
        format!(
            r#"
            [bounds]
            min = [0.0, 0.0]
            max = [50.0, 50.0]
            [[robots]]
            name = "r"
            radius = 0.5
            max_speed = 1.0
            start = {{ pose = {{ position = [5.0, 5.0], heading = 0.0 }} }}
            {extra}
        "#
        )
    };
    let m = |extra: &str| World::from_toml(&t(extra)).map(|w| w.robot("r").unwrap().model());
    assert_eq!(m("").unwrap(), VehicleModel::Holonomic);
    assert_eq!(m("min_turn_radius = 5.0").unwrap(), VehicleModel::Dubins { min_turn_radius: 5.0 });
    assert_eq!(
        m("min_turn_radius = 5.0\nreverse = true").unwrap(),
        VehicleModel::ReedsShepp { min_turn_radius: 5.0 }
    );
    assert_eq!(
        m("vehicle = \"reeds_shepp\"\nmin_turn_radius = 2.0").unwrap(),
        VehicleModel::ReedsShepp { min_turn_radius: 2.0 }
    );
    for bad in [
        "reverse = true",
        "vehicle = \"dubins\"",
        "min_turn_radius = -1.0",
        "vehicle = \"holonomic\"\nmin_turn_radius = 3.0",
    ] {
        let e = m(bad).unwrap_err();
        assert!(matches!(e, WorldError::BadVehicle { .. } | WorldError::NonPositive { .. }), "{bad}: {e}");
        assert!(e.to_string().contains("robot \"r\""), "{e}");
    }
    let e = m("turn_radius = 5.0").unwrap_err();
    assert!(e.to_string().contains("min_turn_radius"), "did-you-mean: {e}");
    // Round trip keeps the fields; a holonomic robot's JSON has none of them.
    let w = World::from_toml(&t("min_turn_radius = 5.0\nreverse = true")).unwrap();
    assert_eq!(World::from_json(&w.to_json()).unwrap(), w);
    assert!(!World::from_toml(&t("")).unwrap().to_json().contains("reverse"));
}

#[test]
fn mission_json_shape_and_samples() {
    let r = Robot::new("uav", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)).with_dubins(5.0);
    let pl = GeoPlanner::new(field(r));
    let s = start_of(&pl, "uav");
    let m = pl.attitude("uav", &s, &AttitudeGoal::reach("east")).unwrap();
    let j = serde_json::to_value(&m.segments).unwrap();
    for seg in j.as_array().unwrap() {
        let o = seg.as_object().unwrap();
        assert!(o.contains_key("line") || o.contains_key("arc"), "{seg}");
        if let Some(a) = o.get("arc") {
            for k in ["center", "radius", "start_deg", "sweep_deg"] {
                assert!(a.get(k).is_some(), "{a}");
            }
        }
    }
    let back: Vec<Segment> = serde_json::from_value(j).unwrap();
    assert_eq!(back, m.segments);
    let smp = samples(&m.segments, 0.1);
    assert!(smp.windows(2).all(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) <= 0.1 + 1e-9));
}

#[test]
fn searches_stop_at_the_budget() {
    let w = geo_planner::generate::random_squares(3, 400);
    let mut spec = w.spec().clone();
    let start = random_free_points(&w, 1, 2, 2.0);
    spec.robots.push(Robot::new("v", 0.3, 1.0, Pose::new(start[0], 0.0)).with_dubins(3.0));
    let pl = GeoPlanner::new(World::new(spec).unwrap());
    pl.prepare().unwrap();
    let budget = Budget::with_time_limit(Duration::ZERO);
    let s = start_of(&pl, "v");
    let goal = AttitudeGoal::reach(Target::Point(start[1])).with_heading(AngleGoal::degrees(90.0, 0.0));
    match pl.within(&budget).attitude("v", &s, &goal) {
        Err(QueryError::Stopped(_)) => {}
        other => panic!("a spent budget stops the search: {other:?}"),
    }
}

fn vehicle_world(seed: u64, r: f64, reverse: bool) -> Option<(World, Point2<f64>)> {
    let w = random_map(seed, 30);
    let pts = random_free_points(&w, seed, 2, 1.0);
    if pts.len() < 2 {
        return None;
    }
    let mut spec = w.spec().clone();
    let robot = Robot::new("v", 0.5, 1.0, Pose::new(pts[0], (seed % 7) as f64));
    spec.robots = vec![if reverse { robot.with_reeds_shepp(r) } else { robot.with_dubins(r) }];
    Some((World::new(spec).ok()?, pts[1]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn random_maps_and_poses_pass_the_checker(seed in 0u64..10_000, r in 0.5..4.0f64, h in -3.1..3.1f64,
                                              reverse in any::<bool>()) {
        let Some((w, goal)) = vehicle_world(seed, r, reverse) else { return Ok(()) };
        let pl = GeoPlanner::new(w);
        let s = start_of(&pl, "v");
        let g = AttitudeGoal::reach(Target::Point(goal)).with_heading(AngleGoal { angle: h, tolerance: 0.0 });
        match pl.attitude("v", &s, &g) {
            Ok(m) => {
                Checker::new(pl.world()).check(&m, &s.pose, 0.5, r, reverse);
                prop_assert!(ang(m.end.pose.heading.to_degrees() - h.to_degrees()) < 1e-6);
                prop_assert!((m.end.pose.position - goal).norm() < 1e-9);
                let free = if reverse {
                    geo_planner::vehicle::reeds_shepp::shortest((s.pose.position.x, s.pose.position.y, s.pose.heading), (goal.x, goal.y, h), r)
                } else {
                    dubins::shortest((s.pose.position.x, s.pose.position.y, s.pose.heading), (goal.x, goal.y, h), r)
                };
                prop_assert!(m.length >= free.unwrap().length() * r - 1e-6, "never shorter than in free space");
            }
            Err(e) => prop_assert!(matches!(e.kind, ImpossibleKind::Unreachable | ImpossibleKind::StartBlocked | ImpossibleKind::RegionBlocked), "{e}"),
        }
    }

    #[test]
    fn random_sweeps_line_up(seed in 0u64..10_000, b in prop::sample::select(vec![90.0, -90.0])) {
        let Some((w, target)) = vehicle_world(seed, 2.0, false) else { return Ok(()) };
        let pl = GeoPlanner::new(w);
        let s = start_of(&pl, "v");
        let g = AttitudeGoal::around(Target::Point(target), 3.0, 6.0).with_bearing(AngleGoal::degrees(b, 5.0));
        if let Ok(m) = pl.attitude_then_behaviour("v", &s, &g, &Behaviour::straight_at(3.0, 1.0)) {
            let ck = Checker::new(pl.world());
            ck.check(&m.approach, &s.pose, 0.5, 2.0, false);
            prop_assert_eq!(m.leg.start.pose, m.approach.end.pose);
            let e = m.approach.end.pose;
            let d = (target - e.position).norm();
            prop_assert!((3.0 - 1e-6..=6.0 + 1e-6).contains(&d));
            let bear = ((target - e.position).y.atan2((target - e.position).x) - e.heading).to_degrees();
            prop_assert!(ang(bear - b) <= 5.0 + 1e-6);
        }
    }
}

#[test]
fn a_start_that_already_meets_the_attitude_drives_nothing() {
    // Found by `random_sweeps_line_up` (seed 4210): the start is 5.9 m from the target
    // with it at 90 degrees, so the approach is empty and the leg starts where the robot is.
    let Some((w, target)) = vehicle_world(4210, 2.0, false) else { panic!("seed 4210 builds a world") };
    let pl = GeoPlanner::new(w);
    let s = start_of(&pl, "v");
    let g = AttitudeGoal::around(Target::Point(target), 3.0, 6.0).with_bearing(AngleGoal::degrees(90.0, 5.0));
    let m = pl.attitude_then_behaviour("v", &s, &g, &Behaviour::straight_at(3.0, 1.0)).unwrap();
    assert!(m.approach.segments.is_empty());
    assert_eq!(m.approach.length, 0.0);
    assert_eq!(m.approach.end.pose, s.pose);
    Checker::new(pl.world()).check(&m.approach, &s.pose, 0.5, 2.0, false);
}

#[test]
fn most_random_queries_are_answered() {
    // The property test accepts refusals; this keeps it from passing on refusals alone.
    let mut ok = 0;
    for seed in 0..12u64 {
        let Some((w, goal)) = vehicle_world(seed, 2.0, seed % 2 == 0) else { continue };
        let pl = GeoPlanner::new(w);
        let s = start_of(&pl, "v");
        let g = AttitudeGoal::reach(Target::Point(goal)).with_heading(AngleGoal::degrees(45.0, 0.0));
        if let Ok(m) = pl.attitude("v", &s, &g) {
            Checker::new(pl.world()).check(&m, &s.pose, 0.5, 2.0, seed % 2 == 0);
            ok += 1;
        }
    }
    assert!(ok >= 9, "only {ok} of 12 random queries answered");
}

#[test]
fn pictures_draw_arcs_as_arcs() {
    let r = Robot::new("uav", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)).with_dubins(5.0);
    let pl = GeoPlanner::new(field(r));
    let s = start_of(&pl, "uav");
    let m = pl
        .attitude("uav", &s, &AttitudeGoal::reach("east").with_heading(AngleGoal::degrees(180.0, 0.0)))
        .unwrap();
    let arcs = m.segments.iter().filter(|g| matches!(g, Segment::Arc { .. })).count();
    assert!(arcs > 0);
    let svg = geo_planner::to_svg(
        pl.world(),
        &geo_planner::SvgOptions { curves: vec![m.segments.clone()], ..Default::default() },
    );
    assert!(svg.matches(" A").count() >= arcs, "one SVG arc command per arc at least");
}

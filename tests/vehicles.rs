//! Vehicles that cannot turn on the spot, through the whole stack: the seed's mission
//! domain (the DSL), the HTN search and the real geometric planner, with a Dubins robot
//! (R = 5 m). Paths are checked by an independent sampler (curvature, G1, clearance with
//! parry against the raw obstacles), shared with geo-planner's tests but not the planner's
//! code.

use htn_support::mission::domain;
use htn_support::path_check;

use domain::*;
use geo_planner::vehicle::{Segment, samples};
use geo_planner::{GeoPlanner, Pose, Robot, World};
use htn::Planner;
use htn::geometric::{GeometricPlanner, Trajectory};
use htn::prelude::*;
use nalgebra::Point2;
use path_check::{Checker, Vehicle, ang};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// The seed's sweep field: a wall between the robot and zone C.
fn field(robot: Robot) -> World {
    World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .rectangle("wall", p(40.0, 10.0), p(45.0, 90.0))
        .robot(robot)
        .zone("C", vec![p(75.0, 20.0), p(90.0, 20.0), p(90.0, 35.0), p(75.0, 35.0)])
        .build()
        .expect("a valid world")
}

fn plan(world: World, problem: &htn::Problem) -> htn::Solution<Trajectory> {
    let geo = GeometricPlanner::new(GeoPlanner::new(world), problem).expect("coherent");
    let start = geo.initial();
    let mut planner = Planner::for_domain(geo, &DOMAIN).expect("the domain is plannable");
    planner.plan(problem, start).expect("a plan")
}

#[test]
fn the_seed_sweep_lines_a_dubins_robot_up_and_its_leg_starts_at_the_arrival_pose() {
    let robot = Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)).with_dubins(5.0);
    let world = field(robot);
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r1").unwrap();
    let z = b.add_object::<Zone>("C").unwrap();
    let s = b.add_object::<SideSensor>("side").unwrap();
    b.add_fact(has_side_sensor(r, s)).unwrap();
    b.add_task(sweep_zone(z)).unwrap();
    let problem = b.build();
    let solution = plan(world.clone(), &problem);
    let names: Vec<&str> = solution.plan.steps.iter().map(|s| s.name).collect();
    assert_eq!(names, ["calibrate", "sweep"]);
    let step = &solution.plan.steps[1];
    let approach = step.approach.as_ref().expect("an approach");
    let leg = step.behaviour.as_ref().expect("the straight leg");
    let t = &approach.path;
    assert!(t.segments.iter().any(|s| matches!(s, Segment::Arc { .. })), "a Dubins approach turns on arcs");
    let start = Pose::new(p(10.0, 50.0), 0.0);
    let arrival = t.end.pose;
    let ck = Checker::new(&world);
    let uav = Vehicle { radius: 1.0, turn: 5.0, reverse: false };
    ck.check_segments(&t.segments, &start, &arrival, approach.length, uav);
    // The attitude region: 10 to 20 m from the zone's centre, the zone at 90 degrees on
    // the left of the heading (the seed's side sensor), at full speed.
    let centre = p(82.5, 27.5);
    let to = centre - arrival.position;
    assert!((10.0 - 1e-6..=20.0 + 1e-6).contains(&to.norm()), "distance {}", to.norm());
    let bearing = (to.y.atan2(to.x) - arrival.heading).to_degrees();
    assert!(ang(bearing - 90.0) < 1e-6, "zone abeam on the left: {bearing}");
    assert!((t.end.speed - 2.0).abs() < 1e-9, "full speed");
    // The leg: from the arrival pose, straight ahead, 10 s at 2 m/s, also clear.
    let l = &leg.path;
    assert_eq!(l.segments.len(), 1);
    let (from, heading) = l.segments[0].at(0.0);
    assert!((from - arrival.position).norm() < 1e-9 && ang((heading - arrival.heading).to_degrees()) < 1e-9);
    ck.check_segments(&l.segments, &arrival, &l.end.pose, leg.length, uav);
    assert!((leg.length - 20.0).abs() < 1e-9);
    // The points still sample the curve, for polyline readers.
    assert_eq!(t.points.first(), Some(&start.position));
    assert!((t.points.last().unwrap() - arrival.position).norm() < 1e-9);
    let smp = samples(&t.segments, 0.1);
    assert!(smp.windows(2).all(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) <= 0.1 + 1e-9));
}

/// Two camera robots and one photo: `photo_at` orders the robots by the distance the
/// geometric planner gives, so with Dubins robots the one facing the objective wins over
/// the nearer one that faces away.
fn photographer(dubins: bool) -> String {
    let robot = |name: &str, x: f64, heading: f64| {
        let r = Robot::new(name, 0.5, 2.0, Pose::new(p(x, 50.0), heading));
        if dubins { r.with_dubins(5.0) } else { r }
    };
    let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .robot(robot("behind", 45.0, std::f64::consts::PI))
        .robot(robot("facing", 35.0, 0.0))
        .objective("A", p(50.0, 50.0))
        .build()
        .unwrap();
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let behind = b.add_object::<Rover>("behind").unwrap();
    let facing = b.add_object::<Rover>("facing").unwrap();
    let a = b.add_object::<Objective>("A").unwrap();
    let cam = b.add_object::<Camera>("cam").unwrap();
    let cam2 = b.add_object::<Camera>("cam2").unwrap();
    b.add_fact(has_camera(behind, cam)).unwrap();
    b.add_fact(has_camera(facing, cam2)).unwrap();
    b.add_task(photo_at(a)).unwrap();
    let problem = b.build();
    let solution = plan(world, &problem);
    let step = &solution.plan.steps[0];
    assert_eq!(step.name, "photo");
    problem.objects.name(step.args[0]).to_owned()
}

#[test]
fn the_ordering_sees_the_vehicles_real_distances() {
    assert_eq!(photographer(false), "behind", "turning on the spot, the nearer robot is nearer");
    assert_eq!(photographer(true), "facing", "a Dubins robot 5 m past the objective must loop back");
}

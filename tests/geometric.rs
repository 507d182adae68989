//! The seed's sweep operator planned end to end: the DSL domain, the HTN search and the
//! geometric path planner (visibility graph, attitude region, straight behaviour leg).

use geo_planner::{GeoPlanner, Pose, Robot, World};
use htn::geometric::{GeometricPlanner, InterfaceError};
use htn::prelude::*;
use htn::{Coupling, Logged};
use nalgebra::Point2;

mod survey {
    htn::domain! {
        name: "survey",
        types: { Rover: robot, Zone: zone, Sensor },
        predicates: {
            has(Rover, Sensor),
            side_sensor(Sensor),
            calibrated(Sensor),
            synthetic_image(Rover, Zone),
        },
        tasks: [sweep],
    }

    htn::operator! {
        /// The seed's `!Balayer`.
        pub sweep(r: Rover, o: Zone) {
            pre: [has(r, c), side_sensor(c), calibrated(c)],
            attitude: [
                distance(r.pos, o.pos) in 10.0..=20.0,
                angle(r.pos, o.pos, r.heading) == 90 deg,
                r.speed == r.max_speed,
            ],
            behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
            add: [synthetic_image(r, o)],
        }
    }
}

use survey::*;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn world() -> World {
    World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .rectangle("wall", p(40.0, 10.0), p(45.0, 90.0))
        .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
        .zone("field", vec![p(75.0, 20.0), p(90.0, 20.0), p(90.0, 35.0), p(75.0, 35.0)])
        .build()
        .expect("a valid world")
}

fn problem(zone: &str) -> htn::Problem {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r1").unwrap();
    let z = b.add_object::<Zone>(zone).unwrap();
    let c = b.add_object::<Sensor>("side").unwrap();
    b.add_fact(has(r, c)).unwrap();
    b.add_fact(side_sensor(c)).unwrap();
    b.add_fact(calibrated(c)).unwrap();
    b.add_task(sweep(r, z)).unwrap();
    b.build()
}

#[test]
fn the_sweep_reaches_its_attitude_region_then_drives_its_leg() {
    let problem = problem("field");
    let planner = GeometricPlanner::new(GeoPlanner::new(world()), &problem).expect("coherent");
    let start = planner.initial();
    let mut htn = Planner::new(Logged::new(planner, &problem.objects));
    let solution = htn.plan(&problem, start).expect("a plan");
    let step = &solution.plan.steps[0];
    let approach = step.approach.as_ref().expect("an approach");
    let leg = step.behaviour.as_ref().expect("a leg");
    let pose = approach.path.end.pose;
    let centre = p(82.5, 27.5);
    let d = (pose.position - centre).norm();
    assert!((10.0 - 1e-6..=20.0 + 1e-6).contains(&d), "distance {d}");
    // The zone is on the robot's left: its bearing from the heading is +90 degrees.
    let to = centre - pose.position;
    let bearing = (to.y.atan2(to.x) - pose.heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    assert!((bearing - std::f64::consts::FRAC_PI_2).abs() < 1e-3, "bearing {bearing}");
    assert!((approach.path.end.speed - 2.0).abs() < 1e-9, "full speed");
    // 10 s at 2 m/s, straight, same heading.
    assert!((leg.length - 20.0).abs() < 1e-9);
    assert!((leg.path.end.pose.heading - pose.heading).abs() < 1e-9);
    // The wall is in the way: the path bends, so it is longer than the straight line.
    let straight = (pose.position - p(10.0, 50.0)).norm();
    assert!(approach.length > straight + 1.0, "{} vs {straight}", approach.length);
    let counts = htn.path_planner.log.counts();
    assert_eq!((counts.attitude, counts.behaviour, counts.impossible), (1, 1, 0));
}

#[test]
fn the_same_plan_under_each_coupling() {
    let problem = problem("field");
    let mut lengths = Vec::new();
    for coupling in [Coupling::Interleaved, Coupling::Hierarchical, Coupling::HierarchicalWithFeedback] {
        let planner = GeometricPlanner::new(GeoPlanner::new(world()), &problem).unwrap();
        let start = planner.initial();
        let solution = Planner::new(planner).with_coupling(coupling).plan(&problem, start).unwrap();
        lengths.push(solution.plan.length());
    }
    assert!(lengths.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-9), "{lengths:?}");
}

#[test]
fn a_zone_the_world_does_not_have_fails_at_initialisation() {
    let problem = problem("meadow");
    let err = GeometricPlanner::new(GeoPlanner::new(world()), &problem).unwrap_err();
    assert_eq!(err, InterfaceError::UnknownConcept { object: "meadow".into(), concept: "zone" });
    assert!(err.to_string().contains("the world has no zone called `meadow`"));
}

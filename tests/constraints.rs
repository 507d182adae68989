//! The constraint table of `docs/dsl.md`, row by row: each form the macros accept is
//! planned by the real geometric planner on a small world (the end pose and the leg
//! are measured), or refused when the planner is initialised with the domain, naming
//! the operator and the constraint as written. The waypoint planner's column likewise.

use std::f64::consts::PI;

use geo_planner::{GeoPlanner, Pose, Robot, RobotState, World};
use htn::geometric::{GeometricPlanner, Trajectory};
use htn::prelude::*;
use htn::waypoints::WaypointPlanner;
use htn::{ContractError, Failure, Section, Solution};
use nalgebra::Point2;

/// Every form the geometric planner plans: one operator per row of the table.
mod supported {
    htn::domain! {
        name: "rows",
        types: { Rover: robot, Spot: place, Field: zone },
        predicates: { ready(Rover) },
        tasks: [
            annulus, bounds_pair, at_most, exactly, around, reach_spot, reversed, bearing,
            bearing_tolerance, bearing_range, heading_east, heading_range, heading_at_least,
            heading_at_most, speed_exactly, speed_at_most, speed_at_least, speed_range, speed_kmh,
            full_speed, near_full_speed, max_speed_fact, leg, leg_slow, leg_speed_range,
            leg_heading, leg_full_speed, wait, sweep,
        ],
    }

    htn::operator! {
        pub annulus(r: Rover, s: Spot) { pre: [ready(r)], attitude: [distance(r.pos, s.pos) in 5.0..=10.0] }
        pub bounds_pair(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [distance(r.pos, s.pos) >= 5.0, distance(r.pos, s.pos) <= 10.0],
        }
        pub at_most(r: Rover, s: Spot) { pre: [ready(r)], attitude: [distance(r.pos, s.pos) <= 3 m] }
        pub exactly(r: Rover, s: Spot) { pre: [ready(r)], attitude: [distance(r.pos, s.pos) == 4 m] }
        pub around(r: Rover, s: Spot) { pre: [ready(r)], attitude: [distance(r.pos, s.pos) == 400 cm +- 1 m] }
        pub reach_spot(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s)] }
        pub reversed(r: Rover, s: Spot) {
            pre: [ready(r)],
            agent: r,
            attitude: [distance(s.pos, r.pos) in 5.0..=10.0],
        }
        pub bearing(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [distance(r.pos, s.pos) in 5.0..=10.0, angle(r.pos, s.pos, r.heading) == 90 deg],
        }
        pub bearing_tolerance(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [distance(r.pos, s.pos) <= 10.0, angle(r.pos, s.pos, r.heading) == -90 deg +- 10 deg],
        }
        pub bearing_range(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [distance(r.pos, s.pos) <= 10.0, angle(r.pos, s.pos, r.heading) in 170 deg..=190 deg],
        }
        pub heading_east(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.heading == 0 deg +- 5 deg] }
        pub heading_range(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, s), r.heading in 80 deg..=100 deg],
        }
        pub heading_at_least(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.heading >= 135 deg] }
        pub heading_at_most(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.heading <= -135 deg] }
        pub speed_exactly(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.speed == 1.0 m/s] }
        pub speed_at_most(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.speed <= 0.5] }
        pub speed_at_least(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.speed >= 1.5] }
        pub speed_range(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.speed in 1.0..=1.5] }
        pub speed_kmh(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.speed in ..=10 km/h] }
        pub full_speed(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.speed == r.max_speed] }
        pub near_full_speed(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, s), r.speed == r.max_speed +- 0.5 m/s],
        }
        pub max_speed_fact(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s), r.max_speed >= 5.0] }
        pub leg(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, s), r.speed == r.max_speed],
            behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
        }
        pub leg_slow(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, s), r.speed == r.max_speed],
            behaviour: [duration(5 s), constant(r.heading), r.speed <= 1.0],
        }
        pub leg_speed_range(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, s)],
            behaviour: [duration(4 s), r.speed in 0.5..=1.0],
        }
        pub leg_heading(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, s), r.speed == r.max_speed],
            behaviour: [duration(5 s), constant(r.heading), r.heading in 80 deg..=100 deg],
        }
        pub leg_full_speed(r: Rover, s: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, s)],
            behaviour: [duration(5 s), r.speed == r.max_speed],
        }
        pub wait(r: Rover, s: Spot) { pre: [ready(r)], attitude: [reach(r, s)], behaviour: [duration(3 s)] }
        /// The seed's sweep, on a zone.
        pub sweep(r: Rover, f: Field) {
            pre: [ready(r)],
            attitude: [
                distance(r.pos, f.pos) in 10.0..=20.0,
                angle(r.pos, f.pos, r.heading) == 90 deg,
                r.speed == r.max_speed,
            ],
            behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
        }
    }
}

/// Forms the macros accept but the geometric planner refuses at initialisation.
mod refused {
    htn::domain! {
        name: "refused",
        types: { Rover: robot, Spot: place },
        predicates: { ready(Rover), with(Rover, Rover) },
        tasks: [follow, between, two_targets, faster_than],
    }

    htn::operator! {
        pub follow(r: Rover, other: Rover) { pre: [with(r, other)], attitude: [distance(r.pos, other.pos) <= 5 m] }
        pub between(r: Rover, a: Spot, b: Spot) {
            pre: [ready(r)],
            attitude: [reach(r, a), distance(a.pos, b.pos) <= 5 m],
        }
        pub two_targets(r: Rover, a: Spot, b: Spot) {
            pre: [ready(r)],
            attitude: [distance(r.pos, a.pos) <= 5 m, distance(r.pos, b.pos) <= 5 m],
        }
        pub faster_than(r: Rover, other: Rover) {
            pre: [with(r, other)],
            agent: r,
            attitude: [r.speed == other.speed],
        }
    }
}

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// 100 m square, a wall between the robot and `A`; `r1` at (10, 50) heading east,
/// stopped, 2 m/s at most.
fn world() -> World {
    World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .rectangle("wall", p(30.0, 40.0), p(32.0, 60.0))
        .robot(Robot::new("r1", 0.5, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
        .objective("A", p(50.0, 50.0))
        .zone("F", vec![p(70.0, 70.0), p(80.0, 70.0), p(80.0, 80.0), p(70.0, 80.0)])
        .build()
        .expect("a valid world")
}

/// Plans one task of the supported domain on the geometric planner, checked against
/// the domain first.
fn plan(task: fn(supported::Rover, supported::Spot) -> Task) -> Result<Solution<Trajectory>, Failure> {
    use supported::*;
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r1").unwrap();
    let a = b.add_object::<Spot>("A").unwrap();
    b.add_fact(ready(r)).unwrap();
    let t = task(r, a);
    b.task(t.def, &t.args).unwrap();
    let problem = b.build();
    let geo = GeometricPlanner::new(GeoPlanner::new(world()), &problem).expect("coherent");
    let start = geo.initial();
    Planner::for_domain(geo, &DOMAIN).expect("every row is supported").plan(&problem, start)
}

/// The robot's state once the approach is done, and the behaviour leg if any.
fn arrival(solution: &Solution<Trajectory>) -> (RobotState, Option<&htn::Motion<Trajectory>>) {
    let step = &solution.plan.steps[0];
    (step.approach.as_ref().expect("an approach").path.end, step.behaviour.as_ref())
}

fn to_a(state: &RobotState) -> f64 {
    (state.pose.position - p(50.0, 50.0)).norm()
}

/// The bearing of `A` seen from the robot, relative to its heading, in (-180, 180] degrees.
fn bearing_of_a(state: &RobotState) -> f64 {
    let to = p(50.0, 50.0) - state.pose.position;
    let b = (to.y.atan2(to.x) - state.pose.heading + PI).rem_euclid(2.0 * PI) - PI;
    b.to_degrees()
}

fn heading_deg(state: &RobotState) -> f64 {
    ((state.pose.heading + PI).rem_euclid(2.0 * PI) - PI).to_degrees()
}

const EPS: f64 = 1e-6;

fn task<T: TypedTask>(t: T) -> Task {
    t.task()
}

macro_rules! row {
    ($op:ident) => {
        plan(|r, s| task(supported::$op(r, s))).expect(concat!("`", stringify!($op), "` plans"))
    };
}

#[test]
fn distance_forms() {
    let (end, _) = arrival(&row!(annulus));
    assert!((5.0 - EPS..=10.0 + EPS).contains(&to_a(&end)), "{}", to_a(&end));
    // The wall is in the way: the robot drives around it, to the near side of the annulus.
    assert!((to_a(&end) - 10.0).abs() < 1e-6, "the nearest point of the annulus: {}", to_a(&end));
    let (end, _) = arrival(&row!(at_most));
    assert!(to_a(&end) <= 3.0 + EPS);
    let (end, _) = arrival(&row!(exactly));
    assert!((to_a(&end) - 4.0).abs() < EPS, "{}", to_a(&end));
    let (end, _) = arrival(&row!(around));
    assert!((3.0 - EPS..=5.0 + EPS).contains(&to_a(&end)));
    let (end, _) = arrival(&row!(reach_spot));
    assert!(to_a(&end) < EPS);
}

#[test]
fn a_pair_of_bounds_plans_exactly_like_the_range() {
    let range = row!(annulus);
    let pair = row!(bounds_pair);
    assert_eq!(arrival(&range).0, arrival(&pair).0);
    assert_eq!(range.plan.length(), pair.plan.length());
    // The distance is symmetric: `distance(s.pos, r.pos)` is the same constraint.
    assert_eq!(arrival(&row!(reversed)).0, arrival(&range).0);
}

#[test]
fn bearing_forms() {
    let (end, _) = arrival(&row!(bearing));
    assert!((bearing_of_a(&end) - 90.0).abs() < 1e-3, "{}", bearing_of_a(&end));
    assert!((5.0 - EPS..=10.0 + EPS).contains(&to_a(&end)));
    let (end, _) = arrival(&row!(bearing_tolerance));
    assert!((bearing_of_a(&end) + 90.0).abs() <= 10.0 + 1e-3, "{}", bearing_of_a(&end));
    let (end, _) = arrival(&row!(bearing_range));
    assert!(bearing_of_a(&end).abs() >= 170.0 - 1e-3, "A behind the robot: {}", bearing_of_a(&end));
}

#[test]
fn heading_forms() {
    let (end, _) = arrival(&row!(heading_east));
    assert!(heading_deg(&end).abs() <= 5.0 + 1e-6, "{}", heading_deg(&end));
    let (end, _) = arrival(&row!(heading_range));
    assert!((80.0 - 1e-6..=100.0 + 1e-6).contains(&heading_deg(&end)), "{}", heading_deg(&end));
    let (end, _) = arrival(&row!(heading_at_least));
    assert!(heading_deg(&end) >= 135.0 - 1e-6, "{}", heading_deg(&end));
    let (end, _) = arrival(&row!(heading_at_most));
    assert!(heading_deg(&end) <= -135.0 + 1e-6, "{}", heading_deg(&end));
}

#[test]
fn speed_forms() {
    let speed = |s: &Solution<Trajectory>| arrival(s).0.speed;
    assert_eq!(speed(&row!(speed_exactly)), 1.0);
    assert_eq!(speed(&row!(speed_at_most)), 0.0, "as slow as allowed: stopped");
    assert_eq!(speed(&row!(speed_at_least)), 1.5);
    assert_eq!(speed(&row!(speed_range)), 1.0);
    assert_eq!(speed(&row!(speed_kmh)), 0.0);
    assert_eq!(speed(&row!(full_speed)), 2.0);
    assert_eq!(speed(&row!(near_full_speed)), 2.0);
}

#[test]
fn a_fact_of_the_robot_is_checked_not_planned() {
    let failure = plan(|r, s| task(supported::max_speed_fact(r, s))).expect_err("r1 does 2 m/s at most");
    let message = failure.to_string();
    assert!(message.contains("r1's max_speed is 2 m/s"), "{message}");
}

#[test]
fn behaviour_forms() {
    let leg_of = |s: &Solution<Trajectory>| {
        let (end, leg) = arrival(s);
        let leg = leg.expect("a leg");
        (end, leg.length, leg.duration, leg.path.end)
    };
    let (start, length, duration, end) = leg_of(&row!(leg));
    assert_eq!((length, duration), (20.0, 10.0));
    assert_eq!(end.pose.heading, start.pose.heading);
    let (_, length, _, end) = leg_of(&row!(leg_slow));
    assert_eq!((length, end.speed), (5.0, 1.0), "from full speed, the fastest speed allowed");
    let (_, length, _, end) = leg_of(&row!(leg_speed_range));
    assert_eq!((length, end.speed), (2.0, 0.5), "from a stop, the slowest speed allowed");
    let (start, _, _, end) = leg_of(&row!(leg_heading));
    assert!((80.0 - 1e-6..=100.0 + 1e-6).contains(&heading_deg(&start)), "{}", heading_deg(&start));
    assert_eq!(end.pose.heading, start.pose.heading);
    let (_, length, _, _) = leg_of(&row!(leg_full_speed));
    assert_eq!(length, 10.0);
    let (_, length, duration, _) = leg_of(&row!(wait));
    assert_eq!((length, duration), (0.0, 3.0), "stopped for 3 s");
}

#[test]
fn the_seed_sweep_on_a_zone() {
    use supported::*;
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r1").unwrap();
    let f = b.add_object::<Field>("F").unwrap();
    b.add_fact(ready(r)).unwrap();
    b.add_task(sweep(r, f)).unwrap();
    let problem = b.build();
    let geo = GeometricPlanner::new(GeoPlanner::new(world()), &problem).unwrap();
    let start = geo.initial();
    let solution = Planner::for_domain(geo, &DOMAIN).unwrap().plan(&problem, start).expect("a plan");
    let (end, straight) = arrival(&solution);
    let d = (end.pose.position - p(75.0, 75.0)).norm();
    assert!((10.0 - EPS..=20.0 + EPS).contains(&d), "{d}");
    assert_eq!(straight.expect("a leg").length, 20.0);
}

fn refused_by<P: PathPlanner>(planner: P, domain: &'static htn::Domain) -> ContractError {
    match Planner::for_domain(planner, domain) {
        Ok(_) => panic!("the domain should be refused"),
        Err(e) => e,
    }
}

#[test]
fn the_geometric_planner_refuses_at_initialisation_naming_operator_and_constraint() {
    let mut b = ProblemBuilder::new(&refused::SCHEMA).unwrap();
    b.add_object::<refused::Rover>("r1").unwrap();
    let geo = GeometricPlanner::new(GeoPlanner::new(world()), &b.build()).unwrap();
    let e = refused_by(geo, &refused::DOMAIN);
    let found: Vec<(&str, Section, &str)> =
        e.unsupported.iter().map(|u| (u.operator, u.section, u.constraint.as_str())).collect();
    assert_eq!(
        found,
        [
            ("follow", Section::Attitude, "distance(r.pos, other.pos) <= 5 m"),
            ("between", Section::Attitude, "distance(a.pos, b.pos) <= 5 m"),
            ("two_targets", Section::Attitude, "distance(r.pos, b.pos) <= 5 m"),
            ("faster_than", Section::Attitude, "r.speed == other.speed"),
        ]
    );
    let message = e.to_string();
    assert!(
        message.starts_with("4 constraints of domain `refused` cannot be planned by the geometric planner"),
        "{message}"
    );
    assert!(message.contains("not to another robot"), "{message}");
    assert!(!message.contains("Sym("), "no debug dump: {message}");
}

#[test]
fn the_waypoint_planner_plans_reach_and_waits_only() {
    let e = refused_by(WaypointPlanner::new(), &supported::DOMAIN);
    let refused: Vec<&str> = e.unsupported.iter().map(|u| u.operator).collect();
    for accepted in ["reach_spot", "wait"] {
        assert!(!refused.contains(&accepted), "{accepted} is planned on waypoints");
    }
    for op in ["annulus", "heading_east", "leg", "sweep"] {
        assert!(refused.contains(&op), "{op} is refused: {e}");
    }
    let leg = e.unsupported.iter().find(|u| u.operator == "leg" && u.section == Section::Behaviour).unwrap();
    assert_eq!(leg.constraint, "constant(r.heading)");
    assert!(e.to_string().contains("the waypoint planner"), "{e}");
}

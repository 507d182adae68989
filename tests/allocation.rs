//! Allocation when minimising makespan: a method whose `order_by` hint ranks robots
//! nearest first still gives a goal to the robot that would finish it first (probed on the
//! timelines), planned on the real geometric planner; and an allocation given to the
//! search (`SearchConfig::with_allocation`) is followed, whatever the objective.

use geo_planner::{GeoPlanner, Pose, Robot, World};
use htn::geometric::GeometricPlanner;
use htn::prelude::*;
use htn::{Objective, SearchConfig};
use nalgebra::Point2;

mod photos {
    htn::domain! {
        name: "allocation",
        types: { Rover: robot, Spot: place },
        predicates: { photographed(Spot), camera(Rover) },
        tasks: [photo, photo_at],
    }

    htn::operator! {
        /// Stand near `s` and take 10 s over its photograph.
        pub photo(r: Rover, s: Spot) {
            pre: [!photographed(s)],
            attitude: [distance(r.pos, s.pos) <= 0.5 m],
            add: [photographed(s)],
            duration: 10.0,
        }
    }

    htn::method! {
        /// Photograph `s` with a robot that has a camera, nearest first.
        pub photo_at(s: Spot) {
            any_camera: { pre: [camera(r)], order_by: distance(r.pos, s.pos), tasks: [photo(r, s)] },
        }
    }
}

use photos::*;

/// `near` at x = 0 and `far` at x = 40 on a 60 x 10 m field, both at 1 m/s; spots at
/// x = 5, 10, 15. `near` is the nearest robot to each spot: done by it alone, the three
/// photographs end at 5 + 10 + 5 + 10 + 5 + 10 = 45 s, while `far` could have the last
/// one by 25 + 10 = 35 s.
fn planned(objective: Objective) -> (htn::Plan<htn::geometric::Trajectory>, htn::Problem) {
    planned_following(objective, &[])
}

/// [`planned`] following an allocation: each (spot, robot) assigns `photo_at(spot)`.
fn planned_following(
    objective: Objective,
    assigned: &[(&str, &str)],
) -> (htn::Plan<htn::geometric::Trajectory>, htn::Problem) {
    let p = |x: f64| Point2::new(x, 5.0);
    let mut world = World::builder(Point2::new(-5.0, 0.0), Point2::new(55.0, 10.0))
        .robot(Robot::new("near", 0.4, 1.0, Pose::new(p(0.0), 0.0)))
        .robot(Robot::new("far", 0.4, 1.0, Pose::new(p(40.0), 0.0)))
        // No camera: never bound, out of the others' way.
        .robot(Robot::new("blind", 0.4, 1.0, Pose::new(p(50.0), 0.0)));
    for (name, x) in [("a", 5.0), ("b", 10.0), ("c", 15.0)] {
        world = world.objective(name, p(x));
    }
    let world = world.build().expect("a valid world");
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    for name in ["near", "far"] {
        let r = b.add_object::<Rover>(name).unwrap();
        b.add_fact(camera(r)).unwrap();
    }
    b.add_object::<Rover>("blind").unwrap();
    for name in ["a", "b", "c"] {
        let s = b.add_object::<Spot>(name).unwrap();
        b.add_task(photo_at(s)).unwrap();
    }
    let problem = b.build();
    let geo = GeometricPlanner::new(GeoPlanner::new(world), &problem).expect("coherent");
    let start = geo.initial();
    let mut config = SearchConfig::default().with_objective(objective);
    if !assigned.is_empty() {
        let mut allocation = htn::Allocation::new();
        for &(spot, robot) in assigned {
            let (s, r) = (problem.objects.get(spot).unwrap(), problem.objects.get(robot).unwrap());
            allocation.assign(&photo_at(Spot::from_sym(s)).task(), r);
        }
        config = config.with_allocation(allocation);
    }
    let mut planner = Planner::for_domain(geo, &DOMAIN).expect("a plannable domain").with_config(config);
    let solution = planner.plan(&problem, start).expect("a plan");
    (solution.plan, problem)
}

fn robots(plan: &htn::Plan<htn::geometric::Trajectory>, problem: &htn::Problem) -> Vec<String> {
    plan.steps.iter().map(|s| problem.objects.name(s.args[0]).to_owned()).collect()
}

#[test]
fn minimising_cost_the_nearest_robot_takes_every_photograph() {
    let (mut plan, problem) = planned(Objective::Cost);
    assert_eq!(robots(&plan, &problem), ["near", "near", "near"]);
    let mut state = problem.state.clone();
    let makespan = htn::schedule::schedule(&mut plan.steps, &mut state, 0.0);
    assert!((makespan - 45.0).abs() < 1.0, "{makespan}");
}

#[test]
fn minimising_makespan_the_robot_that_finishes_first_takes_it() {
    let (plan, problem) = planned(Objective::Makespan);
    let robots = robots(&plan, &problem);
    assert!(robots.contains(&"far".to_owned()), "{robots:?}");
    // `far` takes `c` (done by 35 s) while `near` does `a` and `b` (by 30 s).
    assert!(plan.makespan() < 36.0, "{}", plan.makespan());
}

/// (spot, robot) of each photograph, by spot.
fn by_spot(plan: &htn::Plan<htn::geometric::Trajectory>, problem: &htn::Problem) -> Vec<(String, String)> {
    let name = |s| problem.objects.name(s).to_owned();
    let mut v: Vec<(String, String)> =
        plan.steps.iter().map(|s| (name(s.args[1]), name(s.args[0]))).collect();
    v.sort();
    v
}

#[test]
fn an_allocation_is_followed_whatever_the_objective() {
    let pairs =
        |v: &[(&str, &str)]| v.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect::<Vec<_>>();
    // Minimising cost the nearest robot would take all three; assigned `b`, `far` does it,
    // and then stands nearest `c` (5 m, `near` at `a` is 10 m away), which it takes too.
    let (plan, problem) = planned_following(Objective::Cost, &[("b", "far")]);
    assert_eq!(by_spot(&plan, &problem), pairs(&[("a", "near"), ("b", "far"), ("c", "far")]));
    // Minimising makespan `far` would take `c`; assigned all three, `near` does them.
    let all_near = [("a", "near"), ("b", "near"), ("c", "near")];
    let (plan, problem) = planned_following(Objective::Makespan, &all_near);
    assert_eq!(by_spot(&plan, &problem), pairs(&all_near));
}

#[test]
fn a_task_assigned_to_a_robot_that_cannot_do_it_goes_to_another() {
    // `b` assigned to the robot without a camera: no binding has it, so the others go
    // in their own order (nearest first), as with no allocation.
    let pairs =
        |v: &[(&str, &str)]| v.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect::<Vec<_>>();
    let (plan, problem) = planned_following(Objective::Cost, &[("b", "blind")]);
    assert_eq!(by_spot(&plan, &problem), pairs(&[("a", "near"), ("b", "near"), ("c", "near")]));
}

//! The tests' mission: two robots on an open field, each with two places to look at in
//! a row (r1: A then B; r2: C then D), straight lines at 2 m/s. Step ids: 0 (look r1 A,
//! 0..15 s), 1 (look r1 B, 15..40), 2 (look r2 C, 0..10), 3 (look r2 D, 10..20).

use geo_planner::{Pose, Robot, World};
use htn_core::prelude::*;
use htn_exec::Mission;
use nalgebra::Point2;
use serde_json::Value;

htn_macros::domain! {
    name: "rounds",
    types: { Rover: robot, Spot: place },
    predicates: { seen(Spot) },
    tasks: [look],
}

htn_macros::operator! {
    pub look(r: Rover, s: Spot) { attitude: [reach(r, s)], add: [seen(s)] }
}

pub fn mission() -> Mission<'static> {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Rover>("r1").unwrap();
    let r2 = b.add_object::<Rover>("r2").unwrap();
    let spots: Vec<Spot> = ["A", "B", "C", "D"].iter().map(|n| b.add_object::<Spot>(n).unwrap()).collect();
    for (r, s) in [(r1, spots[0]), (r1, spots[1]), (r2, spots[2]), (r2, spots[3])] {
        b.add_task(look(r, s)).unwrap();
    }
    let p = Point2::new;
    let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
        .robot(Robot::new("r2", 1.0, 2.0, Pose::new(p(10.0, 10.0), 0.0)))
        .objective("A", p(40.0, 50.0))
        .objective("B", p(90.0, 50.0))
        .objective("C", p(30.0, 10.0))
        .objective("D", p(50.0, 10.0))
        .build()
        .unwrap();
    Mission { domain: &DOMAIN, problem: b.build(), world, config: SearchConfig::default() }
}

/// The JSON texts of `out`, read back.
pub fn values(out: &[(u64, String)]) -> Vec<Value> {
    out.iter().map(|(_, t)| serde_json::from_str(t).unwrap()).collect()
}

//! A type hierarchy planned for real: `Rover` and `Drone` refine `Vehicle`; a predicate
//! over `Vehicle` takes either (checked by rustc), `forall(v: Vehicle, ..)` ranges over
//! both, and problems name subtype objects where a `Vehicle` is declared. Refusing
//! subtypes, or a quantifier over the objects of exactly its type, changes the plans.

use htn::prelude::*;

htn::domain! {
    name: "fleet",
    types: { Vehicle: robot, Rover: Vehicle, Drone: Vehicle, Place: place },
    predicates: {
        at(Vehicle, Place),
        can_fly(Drone),
    },
    tasks: [fly, report, gather],
}

htn::operator! {
    /// A drone (a vehicle) flies to `to`.
    pub fly(d: Drone, to: Place) {
        pre: [can_fly(d), at(d, from), from != to],
        del: [at(d, from)],
        add: [at(d, to)],
    }

    /// Every vehicle, rovers and drones, is at `p`.
    pub report(p: Place) {
        pre: [forall(v: Vehicle, at(v, p))],
    }
}

htn::method! {
    /// Brings every vehicle to `p`: drones fly; rovers must already be there.
    pub gather(p: Place) {
        done: { tasks: [report(p)] },
        one_more: { pre: [can_fly(d), !at(d, p)], tasks: [fly(d, p), gather(p)] },
    }
}

fn plan_of(problem: &htn::Problem) -> Option<String> {
    let solution = Planner::new(NoGeometry).plan(problem, ()).ok()?;
    Some(solution.plan.display(&problem.objects).to_string())
}

/// Rover `r1` at `rover_at`; drones `d1` at p2 and `d2` at p1; gather at p1.
fn fleet(rover_at: &str) -> htn::Problem {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let p1 = b.add_object::<Place>("p1").unwrap();
    let p2 = b.add_object::<Place>("p2").unwrap();
    // By name, as a problem file does: a `rover` where `at` declares a `vehicle`.
    b.object_named("r1", "rover").unwrap();
    b.fact_named("at", &["r1", rover_at]).unwrap();
    let d1 = b.add_object::<Drone>("d1").unwrap();
    let d2 = b.add_object::<Drone>("d2").unwrap();
    for d in [d1, d2] {
        b.add_fact(can_fly(d)).unwrap();
    }
    // Typed: a drone converts into the vehicle `at` takes.
    b.add_fact(at(d1.into(), p2)).unwrap();
    b.add_fact(at(d2.into(), p1)).unwrap();
    b.add_task(gather(p1)).unwrap();
    b.build()
}

#[test]
fn a_quantifier_over_a_supertype_ranges_over_its_subtypes() {
    // `d1` must fly before the report: the quantifier sees the drones.
    assert_eq!(plan_of(&fleet("p1")).as_deref(), Some("(fly d1 p1)\n(report p1)\n"));
    // The rover is elsewhere and cannot fly: no plan, since the quantifier sees rovers too.
    assert_eq!(plan_of(&fleet("p2")), None);
}

#[test]
fn subtypes_are_known_to_the_schema() {
    assert!(SCHEMA.is_subtype(Rover::TYPE, Vehicle::TYPE));
    assert!(!SCHEMA.is_subtype(Vehicle::TYPE, Drone::TYPE));
    // The concept is inherited: a drone is a robot.
    assert_eq!(SCHEMA.concept_of(Drone::TYPE), Some(htn::Concept::Robot));
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    b.object_named("p", "place").unwrap();
    b.object_named("v", "vehicle").unwrap();
    // A vehicle is not a drone.
    assert!(b.fact_named("can_fly", &["v"]).is_err());
}

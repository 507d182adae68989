// A predicate of 7 arguments: one error at its declaration; its uses still compile.
mod domain {
    htn::domain! {
        name: "ui",
        types: { Rover: robot, Waypoint: place },
        predicates: {
            at(Rover, Waypoint),
            big(Rover, Waypoint, Waypoint, Waypoint, Waypoint, Waypoint, Waypoint),
        },
        tasks: [super::ops::go],
    }
}

mod ops {
    use super::domain::{Rover, Waypoint, at, big};

    htn::operator! {
        pub go(r: Rover, w: Waypoint) {
            pre: [at(r, w), big(r, w, w, w, w, w, w)],
            del: [big(r, w, w, w, w, w, w)],
            add: [at(r, w)],
        }
    }
}

fn main() {
    use domain::*;
    use htn::prelude::*;
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = p.add_object::<Rover>("r").unwrap();
    let w = p.add_object::<Waypoint>("w").unwrap();
    p.add_fact(big(r, w, w, w, w, w, w)).unwrap();
}

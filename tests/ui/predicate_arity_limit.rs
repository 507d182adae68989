// A predicate of 7 arguments: one error at its declaration; its uses (binding a
// variable or `_` at the seventh position, in effects, in problems) add none.
mod domain {
    htn::domain! {
        name: "ui",
        types: { Rover: robot, Waypoint: place },
        predicates: {
            at(Rover, Waypoint),
            big(Rover, Waypoint, Waypoint, Waypoint, Waypoint, Waypoint, Waypoint),
        },
        tasks: [super::ops::go, super::ops::stay, super::ops::visit],
    }
}

mod ops {
    use super::domain::{Rover, Waypoint, at, big};

    htn::operator! {
        pub go(r: Rover, w: Waypoint) {
            pre: [at(r, w), big(r, w, w, w, w, w, x)],
            del: [big(r, w, w, w, w, w, x)],
            add: [at(r, w)],
        }

        pub stay(r: Rover, w: Waypoint) {
            pre: [or(at(r, w), big(r, w, w, w, w, w, _))],
            when(at(r, w)) { add: [big(r, w, w, w, w, w, w)] },
        }
    }

    htn::method! {
        pub visit(r: Rover, w: Waypoint) {
            near: { pre: [big(r, w, w, w, w, w, x)], tasks: [go(r, x)] },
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

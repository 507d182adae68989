// Common syntax mistakes, one error each: the parse resumes at the next entry or
// definition, the other definitions compile, and no import turns unused.
mod domain {
    htn::domain! {
        name: "ui",
        types: { Rover: robot, Waypoint: place, Zone: zone, Sensor },
        predicates: { at(Rover, Waypoint), has(Rover, Sensor), seen(Rover, Zone) },
        tasks: [super::ops::go, super::ops::look, super::ops::scan, super::m::tour],
    }
}

mod ops {
    use super::domain::{Rover, Waypoint, Zone, at, has, seen};

    htn::operator! {
        // The body's braces are missing.
        pub go(r: Rover, w: Waypoint)
            pre: [at(r, from)],
            del: [at(r, from)],
            add: [at(r, w)],

        pub look(r: Rover, z: Zone) {
            pre: has(r, c), // the list's brackets are missing
            add: [seen(r, z)],
        }
    }

    htn::operator! {
        pub scan(r: Rover, z: Zone) {
            pre: [has(r, c)],
            add: [seen(r, z)],
        }, // a comma between definitions
    }
}

mod m {
    use super::domain::{Rover, Waypoint, Zone, at};
    use super::ops::{go, look, scan};

    htn::method! {
        pub tour(r: Rover, a: Waypoint, z: Zone) {
            first: { pre: [at(r, here)], tasks: [go(r, a) then, look(r, z)] }, // a stray token
            done: tasks: [scan(r, z)], // the decomposition's braces are missing
        }
    }
}

fn main() {}

// A missing comma inside `pre: [..]`: one error, and the rest of the `operator!` (both
// operators, and the imports they use) still compiles.
mod domain {
    htn::domain! {
        name: "ui",
        types: { Rover: robot, Waypoint: place, Zone: zone, Sensor },
        predicates: {
            at(Rover, Waypoint),
            has(Rover, Sensor),
            calibrated(Sensor),
            seen(Rover, Zone),
        },
        tasks: [super::ops::look, super::ops::other],
    }
}

mod ops {
    use super::domain::{Rover, Zone, at, calibrated, has, seen};

    htn::operator! {
        pub look(r: Rover, z: Zone) {
            pre: [has(r, c) calibrated(c)],
            add: [seen(r, z)],
        }

        pub other(r: Rover, z: Zone) {
            pre: [at(r, w)],
            add: [seen(r, z)],
        }
    }
}

htn::method! {
    pub survey(r: domain::Rover, z: domain::Zone) {
        once: { tasks: [ops::look(r, z), ops::other(r, z)] },
    }
}

fn main() {}

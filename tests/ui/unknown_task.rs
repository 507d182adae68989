htn::domain! {
    name: "ui",
    types: { Rover: robot, Waypoint: place, Zone: zone, Sensor },
    predicates: {
        at(Rover, Waypoint),
        has(Rover, Sensor),
        calibrated(Sensor),
        seen(Rover, Zone),
    },
    tasks: [],
}

mod ops {
    use super::*;

    htn::operator! {
        pub look(r: Rover, z: Zone) {
            add: [seen(r, z)],
        }
    }
}

htn::method! {
    pub survey(r: Rover, z: Zone) {
        once: { tasks: [ops::lok(r, z)] },
    }
}

fn main() {}

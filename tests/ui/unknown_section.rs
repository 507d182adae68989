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
htn::operator! {
    pub look(r: Rover, z: Zone) {
        pree: [at(r, w)],
        add: [seen(r, z)],
    }
}

// `look` still exists: no second error here.
htn::method! {
    pub survey(r: Rover, z: Zone) {
        once: { tasks: [look(r, z)] },
    }
}

fn main() {}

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
    pub look(r: Rover, r: Zone) {
        add: [seen(r, r)],
    }
}

htn::method! {
    pub survey(r: Rover, z: Zone) {
        direct: { tasks: [look(r, z)] },
        direct: { tasks: [] },
    }
}

fn main() {}

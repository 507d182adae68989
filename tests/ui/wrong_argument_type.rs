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
        pre: [at(r, w), has(w, c)],
        add: [seen(r, z)],
    }
}

htn::method! {
    pub survey(r: Rover, z: Zone) {
        once: { tasks: [look(z, r)] },
    }
}

fn main() {}

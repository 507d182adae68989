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
        pre: [at(r)],
        add: [seen(r, z)],
    }
}

htn::operator! {
    // A new variable in a literal of the wrong arity: still one error.
    pub scan(z: Zone) {
        pre: [has(x)],
        add: [seen(x, z)],
    }
}

htn::method! {
    pub survey(r: Rover, z: Zone) {
        once: { tasks: [look(r)] },
    }
}

fn main() {}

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
        attitude: [distance(r.pos, z.pos) in 10.0..=20.0],
        behaviour: [duration(10.0 s), constant(z.heading)],
        add: [seen(r, z)],
    }

    // The agent is the first object of the first `distance`: not a robot here.
    pub survey(w: Waypoint, z: Zone) {
        attitude: [distance(w.pos, z.pos) <= 10.0],
    }
}

fn main() {}

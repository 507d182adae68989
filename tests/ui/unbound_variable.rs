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
        add: [seen(r, zz)],
    }

    pub go(r: Rover, w: Waypoint) {
        attitude: [distance(r.pos, x.pos) <= 2.0],
    }
}

htn::method! {
    pub survey(r: Rover) {
        once: { pre: [has(r, c)], tasks: [look(r, z)] },
    }
}

fn main() {}

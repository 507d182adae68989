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
        attitude: [distance(r.poss, z.pos) <= 10.0],
        add: [seen(r, z)],
    }
}

fn main() {}

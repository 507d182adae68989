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
        attitude: [
            distance(r.pos, 10.0) <= 20.0,
            angle(r.pos, z.pos, r.heading) == 90,
            distance(r.pos, z.pos) in 20.0..=10.0,
            angle(r.pos, z.pos, z.heading) == 90 deg,
        ],
        add: [seen(r, z)],
    }
}

fn main() {}

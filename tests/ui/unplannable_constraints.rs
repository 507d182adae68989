// Constraint forms no path planner could ever plan: one error each.
htn::domain! {
    name: "ui",
    types: { Rover: robot, Zone: zone },
    predicates: { seen(Rover, Zone), near(Rover, Rover) },
    tasks: [],
}

htn::operator! {
    pub hold_position(r: Rover, z: Zone) {
        behaviour: [duration(2 s), constant(r.pos)],
        add: [seen(r, z)],
    }

    pub hold_distance(r: Rover, z: Zone) {
        attitude: [distance(r.pos, z.pos) <= 3.0],
        behaviour: [duration(2 s), constant(distance(r.pos, z.pos))],
        add: [seen(r, z)],
    }

    pub hold_other(r: Rover, z: Zone) {
        agent: r,
        pre: [near(r, o)],
        behaviour: [duration(2 s), constant(o.heading)],
        add: [seen(r, z)],
    }

    pub compare_max_speed(r: Rover, z: Zone) {
        behaviour: [duration(2 s), r.max_speed <= 1.0],
        add: [seen(r, z)],
    }

    pub compare_other(r: Rover, z: Zone) {
        agent: r,
        pre: [near(r, o)],
        behaviour: [duration(2 s), o.speed <= 1.0],
        add: [seen(r, z)],
    }

    pub two_durations(r: Rover, z: Zone) {
        behaviour: [duration(2 s), constant(r.heading), duration(3 s)],
        add: [seen(r, z)],
    }

    pub negative_duration(r: Rover, z: Zone) {
        behaviour: [duration(-2 s), constant(r.heading)],
        add: [seen(r, z)],
    }

    pub negative_speed(r: Rover, z: Zone) {
        attitude: [r.speed in -1.0..=2.0],
        add: [seen(r, z)],
    }

    pub self_distance(r: Rover, z: Zone) {
        attitude: [distance(r.pos, r.pos) <= 3.0],
        add: [seen(r, z)],
    }

    pub wide_heading(r: Rover, z: Zone) {
        attitude: [r.heading in -200 deg..=200 deg],
        add: [seen(r, z)],
    }

    pub wide_bearing(r: Rover, z: Zone) {
        attitude: [angle(r.pos, z.pos, r.heading) == 0 deg +- 190 deg],
        add: [seen(r, z)],
    }
}

fn main() {}

// A misspelt concept: one error; the type is emitted as the concept meant, so its
// properties raise no second error.
htn::domain! {
    name: "ui",
    types: { Rover: robt, Zone: zone },
    predicates: { seen(Rover, Zone) },
    tasks: [look],
}

htn::operator! {
    pub look(r: Rover, z: Zone) {
        attitude: [distance(r.pos, z.pos) <= 3.0, angle(r.pos, z.pos, r.heading) == 90 deg],
        behaviour: [duration(2 s), constant(r.heading)],
        add: [seen(r, z)],
    }
}

fn main() {}

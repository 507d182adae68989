htn::domain! {
    name: "ui",
    types: { Robot: robot, Zone: zone },
    predicates: {
        docked(Robot),
        in_zone(Robot, Zone),
    },
    tasks: [],
}

htn::operator! {
    // A type that does not exist.
    pub close(z: Zone) {
        pre: [forall(r: Robot2, docked(r))],
    }

    // A predicate of the wrong arity inside a disjunction.
    pub open(r: Robot, z: Zone) {
        pre: [or(docked(r), in_zone(z))],
    }

    // An argument of the wrong type inside an implication.
    pub enter(r: Robot, z: Zone) {
        pre: [imply(in_zone(r, z), docked(z))],
    }
}

fn main() {}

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
    // A quantifier's variable used after it.
    pub leave(z: Zone) {
        pre: [exists(r: Robot, in_zone(r, z))],
        add: [docked(r)],
    }

    // A variable bound by one disjunct, used after the disjunction.
    pub pick(z: Zone) {
        pre: [or(in_zone(r, z), docked(r))],
        add: [docked(r)],
    }

    // A quantifier naming a variable already bound.
    pub check(r: Robot) {
        pre: [forall(r: Robot, docked(r))],
    }

    // A geometric constraint inside a quantifier.
    pub near(z: Zone) {
        pre: [forall(r: Robot, distance(r.pos, z.pos) <= 2.0)],
    }

    // A property of a pose inside a disjunction.
    pub slow(r: Robot) {
        pre: [or(docked(r), r.speed <= 1.0)],
    }
}

fn main() {}

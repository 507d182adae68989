htn::domain! {
    name: "ui",
    types: { Robot, Zone },
    predicates: {
        out(Robot),
        in_zone(Robot, Zone),
    },
    tasks: [],
}

htn::operator! {
    // A type that does not exist.
    pub recall(z: Zone) {
        forall(r: Robot2) { add: [out(r)] },
    }

    // A predicate of the wrong arity in a condition.
    pub sweep(r: Robot, z: Zone) {
        when(in_zone(z)) { add: [out(r)] },
    }
}

fn main() {}

htn::domain! {
    name: "ui",
    types: { Robot, Zone },
    predicates: {
        out(Robot),
        in_zone(Robot, Zone),
        closed(Zone),
    },
    tasks: [],
}

htn::operator! {
    // A variable of a `when` condition used outside the block.
    pub sweep(z: Zone) {
        when(in_zone(r, z)) { add: [out(r)] },
        del: [out(r)],
    }

    // A universal effect with a condition in its parenthesis.
    pub close(z: Zone) {
        forall(r: Robot, in_zone(r, z)) { add: [out(r)] },
    }

    // A universal effect naming a variable already bound.
    pub recall(r: Robot) {
        forall(r: Robot) { add: [out(r)] },
    }

    // `_` in an effect of a block.
    pub open(z: Zone) {
        when(closed(z)) { del: [in_zone(_, z)] },
    }
}

fn main() {}

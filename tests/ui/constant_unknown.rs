htn::domain! {
    name: "ui",
    types: { Robot, Place },
    // A type that does not exist: one error, though the constant's code names it thrice.
    constants: { HOME: Plce },
    predicates: { at(Robot, Place) },
    tasks: [],
}

htn::operator! {
    // A constant that does not exist.
    pub go(r: Robot) {
        add: [at(r, HOEM)],
    }
}

fn main() {}

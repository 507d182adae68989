htn::domain! {
    name: "ui",
    types: { Robot, Place },
    constants: { base: Place, HOME: Place, HOME: Place },
    predicates: { at(Robot, Place) },
    tasks: [],
}

fn main() {}

htn::domain! {
    name: "ui",
    types: { Rover: Drone, Drone: Rover },
    predicates: {},
    tasks: [],
}

fn main() {}

htn::domain! {
    name: "ui",
    types: { Rover, Waypoint },
    predicates: { at(Rover, Waypoint) },
    functions: { energy(Rover), distance(Waypoint, Waypoint) },
    tasks: [],
}
htn::operator! {
    pub drive(r: Rover, from: Waypoint, to: Waypoint) {
        pre: [at(r, from), energy(r)],
        duration: distance(from, to) / 2,
    }
}

fn main() {}

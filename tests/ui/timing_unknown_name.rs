htn::domain! {
    name: "ui",
    types: { Rover: robot, Waypoint: place },
    predicates: { at(Rover, Waypoint) },
    functions: { energy(Rover) },
    tasks: [],
}

htn::operator! {
    pub drive(r: Rover, a: Waypoint, b: Waypoint) {
        agent: r,
        overlaps: true,
        at_start: [enrgy],
        pre: [at(r, a), energy(r) >= 8],
        del: [at(r, a)],
        add: [at(r, b)],
        change: [decrease energy(r) by 8],
        duration: 5,
    }
}

fn main() {}

// A type declared twice: one error; the first declaration stands, and its uses compile.
htn::domain! {
    name: "ui",
    types: { Rover: robot, Waypoint: place, Rover: robot },
    predicates: {
        at(Rover, Waypoint),
    },
    tasks: [go],
}

htn::operator! {
    pub go(r: Rover, w: Waypoint) {
        pre: [at(r, w)],
        attitude: [reach(r, w)],
        add: [at(r, w)],
    }
}

fn main() {}

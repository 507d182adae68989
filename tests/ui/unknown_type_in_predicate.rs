htn::domain! {
    name: "ui",
    types: { Rover: robot, Waypoint: place },
    predicates: {
        at(Rover, Waypont),
        free(Rover),
    },
    tasks: [],
}

htn::operator! {
    pub go(r: Rover, w: Waypoint) {
        pre: [free(r)],
        add: [at(r, w)],
    }
}

fn main() {}

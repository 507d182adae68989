htn::domain! {
    name: "ui",
    types: {
        Vehicle: robot,
        Rover: Vehicle,
        Drone: Vehicl,
        Boat: Rover + Drone,
        Place: place,
    },
    predicates: {
        at(Vehicle, Place),
        wheels(Rover),
    },
    tasks: [],
}

htn::operator! {
    // A vehicle where a rover is declared: not every vehicle is a rover.
    pub drive(v: Vehicle, p: Place) {
        pre: [at(v, p), wheels(v)],
    }
}

fn main() {}

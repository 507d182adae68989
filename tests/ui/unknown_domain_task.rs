htn::domain! {
    name: "ui",
    types: { Rover: robot, Zone: zone },
    predicates: { seen(Rover, Zone) },
    tasks: [look, survey],
}

htn::operator! {
    pub look(r: Rover, z: Zone) {
        add: [seen(r, z)],
    }
}

fn main() {}

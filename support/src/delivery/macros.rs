//! The two-robot delivery domain of [`super::hand`], written in the domain language.
//!
//! Robots carry packages between places. `deliver(p, dest)` has three decompositions:
//! `already` (nothing to do), `express` (the express robot carries it) and `carry` (any
//! free robot does). Picking and dropping have an attitude precondition: the robot must
//! reach the place, which the path planner may refuse.

htn::domain! {
    name: "delivery",
    types: {
        /// A robot that carries packages.
        Robot: robot,
        /// Where packages wait and go.
        Place: place,
        /// What is delivered.
        Package,
    },
    predicates: {
        package_at(Package, Place),
        carrying(Robot, Package),
        free(Robot),
        express(Robot),
    },
    tasks: [pick, drop, deliver],
}

htn::operator! {
    /// Picks `p` up at `l`: the robot must be free and reach `l`.
    pub pick(r: Robot, p: Package, l: Place) {
        pre: [package_at(p, l), free(r)],
        attitude: [distance(r.pos, l.pos) == 0.0],
        del: [package_at(p, l), free(r)],
        add: [carrying(r, p)],
    }

    /// Drops `p` at `l`: the robot must carry it and reach `l`.
    pub drop(r: Robot, p: Package, l: Place) {
        pre: [carrying(r, p)],
        attitude: [reach(r, l)],
        del: [carrying(r, p)],
        add: [package_at(p, l), free(r)],
    }
}

htn::method! {
    /// Brings `p` to `dest`.
    pub deliver(p: Package, dest: Place) {
        already: { pre: [package_at(p, dest)], tasks: [] },
        express: {
            pre: [package_at(p, l), express(r), free(r)],
            tasks: [pick(r, p, l), drop(r, p, dest)],
        },
        carry: {
            pre: [package_at(p, l), free(r)],
            tasks: [pick(r, p, l), drop(r, p, dest)],
        },
    }
}

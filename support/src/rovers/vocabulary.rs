//! The Rovers vocabulary (IPC-2002 types, predicates and the temporal track's numeric
//! fluents), shared by every Rovers domain: STRIPS hybrid and task-only, and temporal.
//! Names match `domain.pddl`, so problems load by name.

htn::domain! {
    /// The IPC-2002 Rovers vocabulary, plus `visited` for the task-only variant's
    /// loop marking and `next_hop` for the temporal domain's shortest-path navigation.
    name: "rover",
    types: {
        /// A rover: the robot the path planner moves.
        Rover: robot,
        /// A waypoint: a place rovers drive to.
        Waypoint: place,
        Store,
        Camera,
        Mode,
        Lander,
        Objective,
    },
    predicates: {
        at(Rover, Waypoint),
        at_lander(Lander, Waypoint),
        can_traverse(Rover, Waypoint, Waypoint),
        equipped_for_soil_analysis(Rover),
        equipped_for_rock_analysis(Rover),
        equipped_for_imaging(Rover),
        empty(Store),
        have_rock_analysis(Rover, Waypoint),
        have_soil_analysis(Rover, Waypoint),
        full(Store),
        calibrated(Camera, Rover),
        supports(Camera, Mode),
        available(Rover),
        visible(Waypoint, Waypoint),
        have_image(Rover, Objective, Mode),
        communicated_soil_data(Waypoint),
        communicated_rock_data(Waypoint),
        communicated_image_data(Objective, Mode),
        at_soil_sample(Waypoint),
        at_rock_sample(Waypoint),
        visible_from(Objective, Waypoint),
        store_of(Store, Rover),
        calibration_target(Camera, Objective),
        on_board(Camera, Rover),
        channel_free(Lander),
        /// Task-only navigation: the waypoint is on the current walk.
        visited(Rover, Waypoint),
        // Last, after the STRIPS predicates: the hand-written hybrid domain indexes those
        // by hand.
        /// Temporal: a rover recharges here.
        in_sun(Waypoint),
        /// `next_hop(r, from, to, mid)`: `mid` is the first waypoint of a shortest drive
        /// of `r` from `from` to `to` (computed from `can_traverse` and `visible`).
        next_hop(Rover, Waypoint, Waypoint, Waypoint),
    },
    functions: {
        /// Temporal: a rover's charge.
        energy(Rover),
        /// Temporal: charge a rover gains per time unit in the sun.
        #[name = "recharge-rate"]
        recharge_rate(Rover),
    },
    tasks: [
        super::hybrid::get_soil_data,
        super::hybrid::get_rock_data,
        super::hybrid::get_image_data,
    ],
}

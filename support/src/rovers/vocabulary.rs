//! The Rovers vocabulary (IPC-2002 STRIPS types and predicates), shared by both variants
//! of the domain. Names match `domain.pddl`, so problems load by name.

htn::domain! {
    /// The IPC-2002 Rovers vocabulary, plus `visited` for the task-only variant's
    /// loop marking.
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
    },
    tasks: [
        super::hybrid::get_soil_data,
        super::hybrid::get_rock_data,
        super::hybrid::get_image_data,
    ],
}

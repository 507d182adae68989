//! Rovers as an HTN, task-only variant: navigation is the recursive method
//! `navigate_to`, which walks `can_traverse`/`visible` neighbours depth first and marks
//! the waypoints of the current walk to avoid loops (`visit`/`unvisit`, bookkeeping
//! operators left out of IPC plans), as pure HTN planners do (the seed's "méthode
//! naviguer"). Operators need `(at r w)` as a symbolic fact.

use htn::TaskDef;

use super::vocabulary::*;

htn::operator! {
    pub navigate(x: Rover, y: Waypoint, z: Waypoint) {
        pre: [can_traverse(x, y, z), available(x), at(x, y), visible(y, z)],
        del: [at(x, y)],
        add: [at(x, z)],
    }

    /// Bookkeeping: `w` is on the current walk.
    pub visit(r: Rover, w: Waypoint) {
        add: [visited(r, w)],
        cost: 0,
    }

    /// Bookkeeping: `w` leaves the current walk.
    pub unvisit(r: Rover, w: Waypoint) {
        del: [visited(r, w)],
        cost: 0,
    }

    pub sample_soil(x: Rover, s: Store, p: Waypoint) {
        pre: [at(x, p), at_soil_sample(p), equipped_for_soil_analysis(x), store_of(s, x), empty(s)],
        del: [empty(s), at_soil_sample(p)],
        add: [full(s), have_soil_analysis(x, p)],
    }

    pub sample_rock(x: Rover, s: Store, p: Waypoint) {
        pre: [at(x, p), at_rock_sample(p), equipped_for_rock_analysis(x), store_of(s, x), empty(s)],
        del: [empty(s), at_rock_sample(p)],
        add: [full(s), have_rock_analysis(x, p)],
    }

    pub calibrate(r: Rover, i: Camera, t: Objective, w: Waypoint) {
        pre: [at(r, w), equipped_for_imaging(r), calibration_target(i, t), visible_from(t, w), on_board(i, r)],
        add: [calibrated(i, r)],
    }

    pub take_image(r: Rover, p: Waypoint, o: Objective, i: Camera, m: Mode) {
        pre: [at(r, p), calibrated(i, r), on_board(i, r), equipped_for_imaging(r), supports(i, m), visible_from(o, p)],
        del: [calibrated(i, r)],
        add: [have_image(r, o, m)],
    }

    pub communicate_soil_data(r: Rover, l: Lander, p: Waypoint, x: Waypoint, y: Waypoint) {
        pre: [at(r, x), have_soil_analysis(r, p), at_lander(l, y), visible(x, y), available(r), channel_free(l)],
        add: [communicated_soil_data(p)],
    }

    pub communicate_rock_data(r: Rover, l: Lander, p: Waypoint, x: Waypoint, y: Waypoint) {
        pre: [at(r, x), have_rock_analysis(r, p), at_lander(l, y), visible(x, y), available(r), channel_free(l)],
        add: [communicated_rock_data(p)],
    }

    pub communicate_image_data(r: Rover, l: Lander, o: Objective, m: Mode, x: Waypoint, y: Waypoint) {
        pre: [at(r, x), have_image(r, o, m), at_lander(l, y), visible(x, y), available(r), channel_free(l)],
        add: [communicated_image_data(o, m)],
    }
}

htn::method! {
    /// Goes to `to`: nothing if there; else mark the start and walk.
    pub navigate_to(r: Rover, to: Waypoint) {
        there: { pre: [at(r, to)], tasks: [] },
        go: { pre: [at(r, from)], tasks: [visit(r, from), walk(r, from, to), unvisit(r, from)] },
    }

    /// Arrived, or one step to a neighbour not on the walk, and on.
    pub walk(r: Rover, from: Waypoint, to: Waypoint) {
        arrived: { pre: [from == to], tasks: [] },
        step: {
            pre: [can_traverse(r, from, mid), visible(from, mid), !visited(r, mid)],
            tasks: [navigate(r, from, mid), visit(r, mid), walk(r, mid, to), unvisit(r, mid)],
        },
    }

    /// The goal `(communicated_soil_data w)`.
    pub get_soil_data(w: Waypoint) {
        already_sent: { pre: [communicated_soil_data(w)], tasks: [] },
        sample_and_send: {
            pre: [at_soil_sample(w), equipped_for_soil_analysis(r), store_of(s, r)],
            tasks: [empty_store(r, s), navigate_to(r, w), sample_soil(r, s, w), send_soil_data(r, w)],
        },
    }

    /// The goal `(communicated_rock_data w)`.
    pub get_rock_data(w: Waypoint) {
        already_sent: { pre: [communicated_rock_data(w)], tasks: [] },
        sample_and_send: {
            pre: [at_rock_sample(w), equipped_for_rock_analysis(r), store_of(s, r)],
            tasks: [empty_store(r, s), navigate_to(r, w), sample_rock(r, s, w), send_rock_data(r, w)],
        },
    }
}

// Written alike in other Rovers domains: see `super::methods`.
rovers_methods!(drop);
rovers_methods!(empty_store);
rovers_methods!(relays);
rovers_methods!(get_image_data);

/// The task for a goal predicate, if it is a Rovers goal.
pub fn goal_task(predicate: &str) -> Option<&'static TaskDef> {
    super::goal_task_among(predicate, [get_soil_data::DEF, get_rock_data::DEF, get_image_data::DEF])
}

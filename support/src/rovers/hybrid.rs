//! Rovers as an HTN, hybrid variant: there is no `navigate`. Operators that need the rover
//! at a waypoint say so as an attitude precondition (`reach(x, p)`), and the path planner
//! (Dijkstra over that rover's traversable graph) answers it; the plan printer expands
//! each answer into `navigate` steps.

use htn::TaskDef;

use super::vocabulary::*;

htn::operator! {
    pub sample_soil(x: Rover, s: Store, p: Waypoint) {
        pre: [at_soil_sample(p), equipped_for_soil_analysis(x), store_of(s, x), empty(s)],
        attitude: [reach(x, p)],
        del: [empty(s), at_soil_sample(p)],
        add: [full(s), have_soil_analysis(x, p)],
    }

    pub sample_rock(x: Rover, s: Store, p: Waypoint) {
        pre: [at_rock_sample(p), equipped_for_rock_analysis(x), store_of(s, x), empty(s)],
        attitude: [reach(x, p)],
        del: [empty(s), at_rock_sample(p)],
        add: [full(s), have_rock_analysis(x, p)],
    }

    pub calibrate(r: Rover, i: Camera, t: Objective, w: Waypoint) {
        pre: [equipped_for_imaging(r), calibration_target(i, t), visible_from(t, w), on_board(i, r)],
        attitude: [reach(r, w)],
        add: [calibrated(i, r)],
    }

    pub take_image(r: Rover, p: Waypoint, o: Objective, i: Camera, m: Mode) {
        pre: [calibrated(i, r), on_board(i, r), equipped_for_imaging(r), supports(i, m), visible_from(o, p)],
        attitude: [reach(r, p)],
        del: [calibrated(i, r)],
        add: [have_image(r, o, m)],
    }

    pub communicate_soil_data(r: Rover, l: Lander, p: Waypoint, x: Waypoint, y: Waypoint) {
        pre: [have_soil_analysis(r, p), at_lander(l, y), visible(x, y), available(r), channel_free(l)],
        attitude: [reach(r, x)],
        add: [communicated_soil_data(p)],
    }

    pub communicate_rock_data(r: Rover, l: Lander, p: Waypoint, x: Waypoint, y: Waypoint) {
        pre: [have_rock_analysis(r, p), at_lander(l, y), visible(x, y), available(r), channel_free(l)],
        attitude: [reach(r, x)],
        add: [communicated_rock_data(p)],
    }

    pub communicate_image_data(r: Rover, l: Lander, o: Objective, m: Mode, x: Waypoint, y: Waypoint) {
        pre: [have_image(r, o, m), at_lander(l, y), visible(x, y), available(r), channel_free(l)],
        attitude: [reach(r, x)],
        add: [communicated_image_data(o, m)],
    }
}

htn::method! {
    /// Sends the soil analysis of `w` from the nearest waypoint the lander can see.
    pub send_soil_data(r: Rover, w: Waypoint) {
        nearest_relay: {
            pre: [have_soil_analysis(r, w), at_lander(l, y), visible(x, y)],
            order_by: distance(r.pos, x.pos),
            tasks: [communicate_soil_data(r, l, w, x, y)],
        },
    }

    /// Sends the rock analysis of `w` from the nearest waypoint the lander can see.
    pub send_rock_data(r: Rover, w: Waypoint) {
        nearest_relay: {
            pre: [have_rock_analysis(r, w), at_lander(l, y), visible(x, y)],
            order_by: distance(r.pos, x.pos),
            tasks: [communicate_rock_data(r, l, w, x, y)],
        },
    }

    /// The goal `(communicated_soil_data w)`: the nearest equipped rover samples and sends.
    pub get_soil_data(w: Waypoint) {
        already_sent: { pre: [communicated_soil_data(w)], tasks: [] },
        sample_and_send: {
            pre: [at_soil_sample(w), equipped_for_soil_analysis(r), store_of(s, r)],
            order_by: distance(r.pos, w.pos),
            tasks: [empty_store(r, s), sample_soil(r, s, w), send_soil_data(r, w)],
        },
    }

    /// The goal `(communicated_rock_data w)`.
    pub get_rock_data(w: Waypoint) {
        already_sent: { pre: [communicated_rock_data(w)], tasks: [] },
        sample_and_send: {
            pre: [at_rock_sample(w), equipped_for_rock_analysis(r), store_of(s, r)],
            order_by: distance(r.pos, w.pos),
            tasks: [empty_store(r, s), sample_rock(r, s, w), send_rock_data(r, w)],
        },
    }

    /// Nothing if calibrated; else where the image will be taken (`p`) if the camera's
    /// target is visible from there, else at the nearest waypoint that sees the target.
    pub calibrate_camera(r: Rover, i: Camera, p: Waypoint) {
        already: { pre: [calibrated(i, r)], tasks: [] },
        at_the_view: {
            pre: [calibration_target(i, t), visible_from(t, p)],
            tasks: [calibrate(r, i, t, p)],
        },
        nearest_target: {
            pre: [calibration_target(i, t), visible_from(t, w)],
            order_by: distance(r.pos, w.pos),
            tasks: [calibrate(r, i, t, w)],
        },
    }

    /// Calibrates, then takes the image (adjacent in one list, so no other image
    /// interleaves between them): from the nearest waypoint that sees `o` and from which
    /// the lander can be reached at once, else from the nearest one that sees `o`.
    pub shoot(r: Rover, o: Objective, i: Camera, m: Mode) {
        view_in_sight_of_lander: {
            pre: [visible_from(o, p), at_lander(_, y), visible(p, y)],
            order_by: distance(r.pos, p.pos),
            tasks: [calibrate_camera(r, i, p), take_image(r, p, o, i, m)],
        },
        nearest_view: {
            pre: [visible_from(o, p)],
            order_by: distance(r.pos, p.pos),
            tasks: [calibrate_camera(r, i, p), take_image(r, p, o, i, m)],
        },
    }

    /// Sends the image from the nearest waypoint the lander can see.
    pub send_image_data(r: Rover, o: Objective, m: Mode) {
        nearest_relay: {
            pre: [have_image(r, o, m), at_lander(l, y), visible(x, y)],
            order_by: distance(r.pos, x.pos),
            tasks: [communicate_image_data(r, l, o, m, x, y)],
        },
    }
}

// Written alike in other Rovers domains: see `super::methods`.
rovers_methods!(drop);
rovers_methods!(empty_store);
rovers_methods!(get_image_data);

/// The task for a goal predicate, if it is a Rovers goal.
pub fn goal_task(predicate: &str) -> Option<&'static TaskDef> {
    super::goal_task_among(predicate, [get_soil_data::DEF, get_rock_data::DEF, get_image_data::DEF])
}

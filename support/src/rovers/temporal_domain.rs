//! IPC-2002 Rovers, temporal track ("Time"), as an HTN in the domain language: the
//! durative actions of `rovers-time-ipc2002/domain.pddl` with their durations, energy
//! costs and recharging (`functions:`), and methods that walk shortest paths
//! (`next_hop`, computed when a problem is loaded) and recharge in the sun on the way.
//!
//! Each operator reads and changes what its PDDL action does, so the timelines place it
//! as the PDDL semantics allow: a communication takes the lander's channel and gives it
//! back (`channel_free(l)` deleted and added), which serialises communications; rovers
//! run in parallel, and so do one rover's steps where the PDDL lets them (`overlaps`):
//! sampling, calibrating, imaging, sending and recharging at one waypoint need only
//! `over all (at r w)`, and energy is spent `at start` (`at_start: [energy]`), so it
//! orders the steps' starts, not their whole durations. What else a step touches it
//! reads and changes over its whole duration, which is what the PDDL says or safer.

use htn::TaskDef;

use super::vocabulary::*;

htn::operator! {
    pub navigate(x: Rover, y: Waypoint, z: Waypoint) {
        agent: x,
        overlaps: true,
        at_start: [energy],
        pre: [can_traverse(x, y, z), available(x), at(x, y), visible(y, z), energy(x) >= 8],
        del: [at(x, y)],
        add: [at(x, z)],
        change: [decrease energy(x) by 8],
        duration: 5,
    }

    /// Not `at_start` for energy: it is restored at the end.
    pub recharge(x: Rover, w: Waypoint) {
        agent: x,
        overlaps: true,
        pre: [at(x, w), in_sun(w), energy(x) < 80],
        change: [assign energy(x) to 80],
        duration: (80 - energy(x)) / recharge_rate(x),
    }

    pub sample_soil(x: Rover, s: Store, p: Waypoint) {
        agent: x,
        overlaps: true,
        at_start: [energy],
        pre: [at(x, p), at_soil_sample(p), equipped_for_soil_analysis(x), energy(x) >= 3, store_of(s, x), empty(s)],
        del: [empty(s), at_soil_sample(p)],
        add: [full(s), have_soil_analysis(x, p)],
        change: [decrease energy(x) by 3],
        duration: 10,
    }

    pub sample_rock(x: Rover, s: Store, p: Waypoint) {
        agent: x,
        overlaps: true,
        at_start: [energy],
        pre: [at(x, p), energy(x) >= 5, at_rock_sample(p), equipped_for_rock_analysis(x), store_of(s, x), empty(s)],
        del: [empty(s), at_rock_sample(p)],
        add: [full(s), have_rock_analysis(x, p)],
        change: [decrease energy(x) by 5],
        duration: 8,
    }

    pub drop(x: Rover, y: Store) {
        pre: [store_of(y, x), full(y)],
        del: [full(y)],
        add: [empty(y)],
        duration: 1,
    }

    pub calibrate(r: Rover, i: Camera, t: Objective, w: Waypoint) {
        agent: r,
        overlaps: true,
        at_start: [energy],
        pre: [equipped_for_imaging(r), energy(r) >= 2, calibration_target(i, t), at(r, w), visible_from(t, w), on_board(i, r)],
        add: [calibrated(i, r)],
        change: [decrease energy(r) by 2],
        duration: 5,
    }

    pub take_image(r: Rover, p: Waypoint, o: Objective, i: Camera, m: Mode) {
        agent: r,
        overlaps: true,
        at_start: [energy],
        pre: [calibrated(i, r), on_board(i, r), equipped_for_imaging(r), supports(i, m), visible_from(o, p), at(r, p), energy(r) >= 1],
        del: [calibrated(i, r)],
        add: [have_image(r, o, m)],
        change: [decrease energy(r) by 1],
        duration: 7,
    }

    pub communicate_soil_data(r: Rover, l: Lander, p: Waypoint, x: Waypoint, y: Waypoint) {
        agent: r,
        overlaps: true,
        at_start: [energy],
        pre: [at(r, x), at_lander(l, y), have_soil_analysis(r, p), energy(r) >= 4, visible(x, y), available(r), channel_free(l)],
        del: [available(r), channel_free(l)],
        add: [channel_free(l), communicated_soil_data(p), available(r)],
        change: [decrease energy(r) by 4],
        duration: 10,
    }

    pub communicate_rock_data(r: Rover, l: Lander, p: Waypoint, x: Waypoint, y: Waypoint) {
        agent: r,
        overlaps: true,
        at_start: [energy],
        pre: [at(r, x), at_lander(l, y), have_rock_analysis(r, p), visible(x, y), available(r), channel_free(l), energy(r) >= 4],
        del: [available(r), channel_free(l)],
        add: [channel_free(l), communicated_rock_data(p), available(r)],
        change: [decrease energy(r) by 4],
        duration: 10,
    }

    pub communicate_image_data(r: Rover, l: Lander, o: Objective, m: Mode, x: Waypoint, y: Waypoint) {
        agent: r,
        overlaps: true,
        at_start: [energy],
        pre: [at(r, x), at_lander(l, y), have_image(r, o, m), visible(x, y), available(r), channel_free(l), energy(r) >= 6],
        del: [available(r), channel_free(l)],
        add: [channel_free(l), communicated_image_data(o, m), available(r)],
        change: [decrease energy(r) by 6],
        duration: 15,
    }
}

htn::method! {
    /// Drives to `to` along a shortest path; in the sun and low on energy, recharges
    /// first (and, backtracking, at any sunny waypoint on the way).
    pub navigate_to(r: Rover, to: Waypoint) {
        there: { pre: [at(r, to)], tasks: [] },
        top_up: {
            pre: [at(r, from), in_sun(from), energy(r) < 30],
            tasks: [recharge(r, from), navigate_to(r, to)],
        },
        hop: {
            pre: [at(r, from), next_hop(r, from, to, mid)],
            tasks: [navigate(r, from, mid), navigate_to(r, to)],
        },
        recharge_here: {
            pre: [at(r, from), in_sun(from), energy(r) < 80],
            tasks: [recharge(r, from), navigate_to(r, to)],
        },
    }

    /// Before a goal: nothing with energy to spare; else (or when the goal runs out
    /// of energy below, backtracking) recharge here in the sun, or drive to a sunny
    /// waypoint and recharge there; else try anyway.
    pub energise(r: Rover) {
        enough: { pre: [energy(r) >= 50], tasks: [] },
        here: { pre: [at(r, w), in_sun(w), energy(r) < 80], tasks: [recharge(r, w)] },
        via_sun: {
            pre: [at(r, from), energy(r) < 80, in_sun(s), next_hop(r, from, s, _)],
            tasks: [drive_to(r, s), recharge(r, s)],
        },
        anyway: { pre: [energy(r) < 50], tasks: [] },
    }

    /// Drives to `to` along a shortest path, without recharging.
    pub drive_to(r: Rover, to: Waypoint) {
        there: { pre: [at(r, to)], tasks: [] },
        hop: {
            pre: [at(r, from), next_hop(r, from, to, mid)],
            tasks: [navigate(r, from, mid), drive_to(r, to)],
        },
    }

    /// The goal `(communicated_soil_data w)`.
    pub get_soil_data(w: Waypoint) {
        already_sent: { pre: [communicated_soil_data(w)], tasks: [] },
        sample_and_send: {
            pre: [at_soil_sample(w), equipped_for_soil_analysis(r), store_of(s, r)],
            tasks: [empty_store(r, s), energise(r), navigate_to(r, w), sample_soil(r, s, w), send_soil_data(r, w)],
        },
    }

    /// The goal `(communicated_rock_data w)`.
    pub get_rock_data(w: Waypoint) {
        already_sent: { pre: [communicated_rock_data(w)], tasks: [] },
        sample_and_send: {
            pre: [at_rock_sample(w), equipped_for_rock_analysis(r), store_of(s, r)],
            tasks: [empty_store(r, s), energise(r), navigate_to(r, w), sample_rock(r, s, w), send_rock_data(r, w)],
        },
    }

    /// The goal `(communicated_image_data o m)`.
    pub get_image_data(o: Objective, m: Mode) {
        already_sent: { pre: [communicated_image_data(o, m)], tasks: [] },
        shoot_and_send: {
            pre: [equipped_for_imaging(r), on_board(i, r), supports(i, m)],
            tasks: [energise(r), shoot(r, o, i, m), send_image_data(r, o, m)],
        },
    }
}

// Written alike in other Rovers domains: see `super::methods`.
rovers_methods!(empty_store);
rovers_methods!(relays);

/// The task for a goal predicate, if it is a Rovers goal.
pub fn goal_task(predicate: &str) -> Option<&'static TaskDef> {
    super::goal_task_among(predicate, [get_soil_data::DEF, get_rock_data::DEF, get_image_data::DEF])
}

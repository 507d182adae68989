//! Tasks the Rovers domains write alike (methods, and the STRIPS `drop`), declared in
//! the calling domain's module by `rovers_methods!(...)`. A method names its subtasks
//! (`drop`, `navigate_to`, `shoot`) and they are found where it is declared, so one text
//! serves domains whose operators and navigation differ: `navigate_to` is a walk with
//! loop marking in the task-only domain and a shortest-path drive with recharging in the
//! temporal one. (`method!` has no way to take its subtasks from elsewhere, and Rust
//! modules are not generic: hence a macro.)

/// Declares the named group of shared tasks in the calling module: `drop` (the STRIPS
/// operator), `empty_store`, `get_image_data` (shoot, then send), or `relays`
/// (`send_soil_data`, `send_rock_data`, `calibrate_camera`, `shoot`, `send_image_data`,
/// each going there by the domain's `navigate_to`).
macro_rules! rovers_methods {
    (drop) => {
        htn::operator! {
            pub drop(x: Rover, y: Store) {
                pre: [store_of(y, x), full(y)],
                del: [full(y)],
                add: [empty(y)],
            }
        }
    };
    (empty_store) => {
        htn::method! {
            /// Drops the sample if the store is full.
            pub empty_store(r: Rover, s: Store) {
                is_empty: { pre: [empty(s)], tasks: [] },
                is_full: { pre: [full(s)], tasks: [drop(r, s)] },
            }
        }
    };
    (get_image_data) => {
        htn::method! {
            /// The goal `(communicated_image_data o m)`.
            pub get_image_data(o: Objective, m: Mode) {
                already_sent: { pre: [communicated_image_data(o, m)], tasks: [] },
                shoot_and_send: {
                    pre: [equipped_for_imaging(r), on_board(i, r), supports(i, m)],
                    tasks: [shoot(r, o, i, m), send_image_data(r, o, m)],
                },
            }
        }
    };
    (relays) => {
        htn::method! {
            /// Goes to a waypoint the lander sees and sends the soil analysis of `w`.
            pub send_soil_data(r: Rover, w: Waypoint) {
                relay: {
                    pre: [have_soil_analysis(r, w), at_lander(l, y), visible(x, y)],
                    tasks: [navigate_to(r, x), communicate_soil_data(r, l, w, x, y)],
                },
            }

            /// Goes to a waypoint the lander sees and sends the rock analysis of `w`.
            pub send_rock_data(r: Rover, w: Waypoint) {
                relay: {
                    pre: [have_rock_analysis(r, w), at_lander(l, y), visible(x, y)],
                    tasks: [navigate_to(r, x), communicate_rock_data(r, l, w, x, y)],
                },
            }

            /// Nothing if calibrated; else go to a waypoint that sees the camera's target.
            pub calibrate_camera(r: Rover, i: Camera) {
                already: { pre: [calibrated(i, r)], tasks: [] },
                some_target: {
                    pre: [calibration_target(i, t), visible_from(t, w)],
                    tasks: [navigate_to(r, w), calibrate(r, i, t, w)],
                },
            }

            /// Calibrates, goes to a waypoint that sees `o` and takes the image.
            pub shoot(r: Rover, o: Objective, i: Camera, m: Mode) {
                some_view: {
                    pre: [visible_from(o, p)],
                    tasks: [calibrate_camera(r, i), navigate_to(r, p), take_image(r, p, o, i, m)],
                },
            }

            /// Goes to a waypoint the lander sees and sends the image.
            pub send_image_data(r: Rover, o: Objective, m: Mode) {
                relay: {
                    pre: [have_image(r, o, m), at_lander(l, y), visible(x, y)],
                    tasks: [navigate_to(r, x), communicate_image_data(r, l, o, m, x, y)],
                },
            }
        }
    };
}

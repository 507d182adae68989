//! The hybrid Rovers domain written by hand against `htn-core` (the baseline the DSL
//! version in `support/src/rovers/hybrid.rs` is benchmarked against).
//!
//! Rovers as an HTN, hybrid variant: there is no `navigate`. Operators that need the rover
//! at a waypoint say so as an attitude precondition, and the path planner (Dijkstra over
//! that rover's traversable graph) answers it; the plan printer expands each answer into
//! `navigate` steps.

use htn::prelude::*;

use super::schema::*;

fn all(state: &State, atoms: &[(PredId, &[Sym])]) -> bool {
    atoms.iter().all(|(p, a)| state.holds(*p, a))
}

fn reach_1(b: &[Sym], out: &mut Constraints) {
    out.push(Constraint::reach(b[0], b[1]));
}
fn reach_2(b: &[Sym], out: &mut Constraints) {
    out.push(Constraint::reach(b[0], b[2]));
}
fn reach_3(b: &[Sym], out: &mut Constraints) {
    out.push(Constraint::reach(b[0], b[3]));
}
fn reach_4(b: &[Sym], out: &mut Constraints) {
    out.push(Constraint::reach(b[0], b[4]));
}
fn unit(_: &[Sym]) -> f64 {
    1.0
}
fn none(_: &[Sym], _: &mut NetworkBuilder) {}

const fn op(
    name: &'static str,
    params: &'static [ObjectType],
    bindings: BindingsFn,
    attitude: Option<ConstraintsFn>,
    effects: fn(&[Sym], &mut Effects),
) -> TaskDef {
    TaskDef {
        name,
        params,
        body: TaskBody::Operator(OperatorDef {
            variables: params.len(),
            bindings,
            variable_types: params,
            agent: Some(0),
            attitude,
            behaviour: None,
            attitude_text: &[],
            behaviour_text: &[],
            effects,
            cost: unit,
            literals: &[],
            diagnose: None,
            reads: None,
            duration: None,
            numeric: None,
            timing: htn::Timing::WHOLE,
        }),
    }
}

const fn decomposition(
    label: &'static str,
    variables: usize,
    bindings: BindingsFn,
    subtasks: fn(&[Sym], &mut NetworkBuilder),
    order_by: Option<fn(&[Sym]) -> Quantity>,
) -> DecompositionDef {
    DecompositionDef { label, variables, bindings, subtasks, order_by, literals: &[], diagnose: None }
}

fn distance(a: Sym, b: Sym) -> Quantity {
    Quantity::Distance(PropertyRef::new(a, Property::Position), PropertyRef::new(b, Property::Position))
}

// ---- operators: arguments are bound by the methods; preconditions are checks ----

macro_rules! sample {
    ($name:literal, $static:ident, $sample_at:ident, $equipped:ident, $have:ident) => {
        #[doc = concat!("The task `", $name, "`: an equipped rover with an empty store samples at `p`.")]
        pub static $static: TaskDef = op(
            $name,
            &[ROVER, STORE, WAYPOINT],
            |a, s, out| {
                let (x, st, p) = (a[0], a[1], a[2]);
                if all(s, &[($sample_at, &[p]), ($equipped, &[x]), (STORE_OF, &[st, x]), (EMPTY, &[st])]) {
                    out.push(a);
                }
            },
            Some(reach_2),
            |b, fx| {
                fx.delete(EMPTY, &[b[1]]);
                fx.add(FULL, &[b[1]]);
                fx.add($have, &[b[0], b[2]]);
                fx.delete($sample_at, &[b[2]]);
            },
        );
    };
}
sample!("sample_soil", SAMPLE_SOIL, AT_SOIL_SAMPLE, EQUIPPED_FOR_SOIL_ANALYSIS, HAVE_SOIL_ANALYSIS);
sample!("sample_rock", SAMPLE_ROCK, AT_ROCK_SAMPLE, EQUIPPED_FOR_ROCK_ANALYSIS, HAVE_ROCK_ANALYSIS);

/// The task `drop`.
pub static DROP: TaskDef = op(
    "drop",
    &[ROVER, STORE],
    |a, s, out| {
        if all(s, &[(STORE_OF, &[a[1], a[0]]), (FULL, &[a[1]])]) {
            out.push(a);
        }
    },
    None,
    |b, fx| {
        fx.delete(FULL, &[b[1]]);
        fx.add(EMPTY, &[b[1]]);
    },
);

/// The task `calibrate`.
pub static CALIBRATE: TaskDef = op(
    "calibrate",
    &[ROVER, CAMERA, OBJECTIVE, WAYPOINT],
    |a, s, out| {
        let (r, i, t, w) = (a[0], a[1], a[2], a[3]);
        if all(
            s,
            &[
                (EQUIPPED_FOR_IMAGING, &[r]),
                (CALIBRATION_TARGET, &[i, t]),
                (VISIBLE_FROM, &[t, w]),
                (ON_BOARD, &[i, r]),
            ],
        ) {
            out.push(a);
        }
    },
    Some(reach_3),
    |b, fx| fx.add(CALIBRATED, &[b[1], b[0]]),
);

/// The task `take_image`.
pub static TAKE_IMAGE: TaskDef = op(
    "take_image",
    &[ROVER, WAYPOINT, OBJECTIVE, CAMERA, MODE],
    |a, s, out| {
        let (r, p, o, i, m) = (a[0], a[1], a[2], a[3], a[4]);
        if all(
            s,
            &[
                (CALIBRATED, &[i, r]),
                (ON_BOARD, &[i, r]),
                (EQUIPPED_FOR_IMAGING, &[r]),
                (SUPPORTS, &[i, m]),
                (VISIBLE_FROM, &[o, p]),
            ],
        ) {
            out.push(a);
        }
    },
    Some(reach_1),
    |b, fx| {
        fx.add(HAVE_IMAGE, &[b[0], b[2], b[4]]);
        fx.delete(CALIBRATED, &[b[3], b[0]]);
    },
);

fn can_communicate(s: &State, r: Sym, l: Sym, x: Sym, y: Sym) -> bool {
    all(s, &[(AT_LANDER, &[l, y]), (VISIBLE, &[x, y]), (AVAILABLE, &[r]), (CHANNEL_FREE, &[l])])
}

macro_rules! communicate_analysis {
    ($name:literal, $static:ident, $have:ident, $communicated:ident) => {
        #[doc = concat!("The task `", $name, "`: the rover at `x`, seen from the lander at `y`, sends")]
        /// the analysis of `p`. Binding: [r, l, p, x, y].
        pub static $static: TaskDef = op(
            $name,
            &[ROVER, LANDER, WAYPOINT, WAYPOINT, WAYPOINT],
            |a, s, out| {
                if s.holds($have, &[a[0], a[2]]) && can_communicate(s, a[0], a[1], a[3], a[4]) {
                    out.push(a);
                }
            },
            Some(reach_3),
            |b, fx| fx.add($communicated, &[b[2]]),
        );
    };
}
communicate_analysis!(
    "communicate_soil_data",
    COMMUNICATE_SOIL_DATA,
    HAVE_SOIL_ANALYSIS,
    COMMUNICATED_SOIL_DATA
);
communicate_analysis!(
    "communicate_rock_data",
    COMMUNICATE_ROCK_DATA,
    HAVE_ROCK_ANALYSIS,
    COMMUNICATED_ROCK_DATA
);

/// The task `communicate_image_data`.
pub static COMMUNICATE_IMAGE_DATA: TaskDef = op(
    "communicate_image_data",
    &[ROVER, LANDER, OBJECTIVE, MODE, WAYPOINT, WAYPOINT],
    |a, s, out| {
        if s.holds(HAVE_IMAGE, &[a[0], a[2], a[3]]) && can_communicate(s, a[0], a[1], a[4], a[5]) {
            out.push(a);
        }
    },
    Some(reach_4),
    |b, fx| fx.add(COMMUNICATED_IMAGE_DATA, &[b[2], b[3]]),
);

// ---- methods ----

/// Every (lander, its waypoint y, a waypoint x visible to y): where to send data from.
fn relay_points(s: &State, mut each: impl FnMut(Sym, Sym, Sym)) {
    for at in s.facts(AT_LANDER) {
        let (l, y) = (at.arg(0), at.arg(1));
        for v in s.with_arg(VISIBLE, 1, y) {
            each(l, y, v.arg(0));
        }
    }
}

/// `(empty_store r s)`: drop the sample if the store is full.
pub static EMPTY_STORE: TaskDef = {
    static D: [DecompositionDef; 2] = [
        decomposition(
            "empty",
            2,
            |a, s, out| {
                if s.holds(EMPTY, &[a[1]]) {
                    out.push(a)
                }
            },
            none,
            None,
        ),
        decomposition(
            "full",
            2,
            |a, s, out| {
                if s.holds(FULL, &[a[1]]) {
                    out.push(a)
                }
            },
            |b, net| {
                net.task(&DROP, &[b[0], b[1]]);
            },
            None,
        ),
    ];
    TaskDef {
        name: "empty_store",
        params: &[ROVER, STORE],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

macro_rules! send_data {
    ($name:literal, $static:ident, $have:ident, $comm:ident) => {
        /// `($name r w)`: send the analysis of `w` from a waypoint visible to the lander,
        /// nearest first. Binding: [r, w, l, y, x].
        pub static $static: TaskDef = {
            static D: [DecompositionDef; 1] = [decomposition(
                "nearest_relay",
                5,
                |a, s, out| {
                    let (r, w) = (a[0], a[1]);
                    if s.holds($have, &[r, w]) {
                        relay_points(s, |l, y, x| out.push(&[r, w, l, y, x]));
                    }
                },
                |b, net| {
                    net.task(&$comm, &[b[0], b[2], b[1], b[4], b[3]]);
                },
                Some(|b| distance(b[0], b[4])),
            )];
            TaskDef {
                name: $name,
                params: &[ROVER, WAYPOINT],
                body: TaskBody::Method(MethodDef { decompositions: &D }),
            }
        };
    };
}
send_data!("send_soil_data", SEND_SOIL_DATA, HAVE_SOIL_ANALYSIS, COMMUNICATE_SOIL_DATA);
send_data!("send_rock_data", SEND_ROCK_DATA, HAVE_ROCK_ANALYSIS, COMMUNICATE_ROCK_DATA);

macro_rules! get_data {
    ($name:literal, $static:ident, $done:ident, $equipped:ident, $sample_at:ident, $sample:ident, $send:ident) => {
        /// `($name w)`: the nearest equipped rover samples `w` (emptying its store first)
        /// and sends the data. Binding: [w, r, s].
        pub static $static: TaskDef = {
            static D: [DecompositionDef; 2] = [
                decomposition(
                    "already_sent",
                    1,
                    |a, s, out| {
                        if s.holds($done, &[a[0]]) {
                            out.push(a)
                        }
                    },
                    none,
                    None,
                ),
                decomposition(
                    "sample_and_send",
                    3,
                    |a, s, out| {
                        let w = a[0];
                        if !s.holds($sample_at, &[w]) {
                            return;
                        }
                        for e in s.facts($equipped) {
                            let r = e.arg(0);
                            for st in s.with_arg(STORE_OF, 1, r) {
                                out.push(&[w, r, st.arg(0)]);
                            }
                        }
                    },
                    |b, net| {
                        net.task(&EMPTY_STORE, &[b[1], b[2]])
                            .task(&$sample, &[b[1], b[2], b[0]])
                            .task(&$send, &[b[1], b[0]]);
                    },
                    Some(|b| distance(b[1], b[0])),
                ),
            ];
            TaskDef {
                name: $name,
                params: &[WAYPOINT],
                body: TaskBody::Method(MethodDef { decompositions: &D }),
            }
        };
    };
}
get_data!(
    "get_soil_data",
    GET_SOIL_DATA,
    COMMUNICATED_SOIL_DATA,
    EQUIPPED_FOR_SOIL_ANALYSIS,
    AT_SOIL_SAMPLE,
    SAMPLE_SOIL,
    SEND_SOIL_DATA
);
get_data!(
    "get_rock_data",
    GET_ROCK_DATA,
    COMMUNICATED_ROCK_DATA,
    EQUIPPED_FOR_ROCK_ANALYSIS,
    AT_ROCK_SAMPLE,
    SAMPLE_ROCK,
    SEND_ROCK_DATA
);

/// `(calibrate_camera r i p)`: nothing if calibrated; else at `p` (where the image will be
/// taken) if the camera's target is visible from there; else at the nearest waypoint that
/// sees the target. Bindings: [r, i, p, t] and [r, i, p, t, w].
pub static CALIBRATE_CAMERA: TaskDef = {
    static D: [DecompositionDef; 3] = [
        decomposition(
            "already",
            3,
            |a, s, out| {
                if s.holds(CALIBRATED, &[a[1], a[0]]) {
                    out.push(a)
                }
            },
            none,
            None,
        ),
        decomposition(
            "at_the_view",
            4,
            |a, s, out| {
                let (r, i, p) = (a[0], a[1], a[2]);
                for ct in s.with_arg(CALIBRATION_TARGET, 0, i) {
                    let t = ct.arg(1);
                    if s.holds(VISIBLE_FROM, &[t, p]) {
                        out.push(&[r, i, p, t]);
                    }
                }
            },
            |b, net| {
                net.task(&CALIBRATE, &[b[0], b[1], b[3], b[2]]);
            },
            None,
        ),
        decomposition(
            "nearest_target",
            5,
            |a, s, out| {
                let (r, i, p) = (a[0], a[1], a[2]);
                for ct in s.with_arg(CALIBRATION_TARGET, 0, i) {
                    let t = ct.arg(1);
                    for vf in s.with_arg(VISIBLE_FROM, 0, t) {
                        out.push(&[r, i, p, t, vf.arg(1)]);
                    }
                }
            },
            |b, net| {
                net.task(&CALIBRATE, &[b[0], b[1], b[3], b[4]]);
            },
            Some(|b| distance(b[0], b[4])),
        ),
    ];
    TaskDef {
        name: "calibrate_camera",
        params: &[ROVER, CAMERA, WAYPOINT],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

fn calibrate_then_shoot(b: &[Sym], net: &mut NetworkBuilder) {
    net.task(&CALIBRATE_CAMERA, &[b[0], b[2], b[4]]).task(&TAKE_IMAGE, &[b[0], b[4], b[1], b[2], b[3]]);
}

/// `(shoot r o i m)`: calibrate, then take the image (adjacent, so that no other image
/// interleaves between them), from the nearest waypoint that sees `o` and from which the
/// lander can be reached at once, else from the nearest one that sees `o`.
/// Bindings: [r, o, i, m, p, y] and [r, o, i, m, p].
pub static SHOOT: TaskDef = {
    static D: [DecompositionDef; 2] = [
        decomposition(
            "view_in_sight_of_lander",
            6,
            |a, s, out| {
                for vf in s.with_arg(VISIBLE_FROM, 0, a[1]) {
                    let p = vf.arg(1);
                    for al in s.facts(AT_LANDER) {
                        let y = al.arg(1);
                        if s.holds(VISIBLE, &[p, y]) {
                            out.push(&[a[0], a[1], a[2], a[3], p, y]);
                        }
                    }
                }
            },
            calibrate_then_shoot,
            Some(|b| distance(b[0], b[4])),
        ),
        decomposition(
            "nearest_view",
            5,
            |a, s, out| {
                for vf in s.with_arg(VISIBLE_FROM, 0, a[1]) {
                    out.push(&[a[0], a[1], a[2], a[3], vf.arg(1)]);
                }
            },
            calibrate_then_shoot,
            Some(|b| distance(b[0], b[4])),
        ),
    ];
    TaskDef {
        name: "shoot",
        params: &[ROVER, OBJECTIVE, CAMERA, MODE],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

/// `(send_image_data r o m)`. Binding: [r, o, m, l, y, x].
pub static SEND_IMAGE_DATA: TaskDef = {
    static D: [DecompositionDef; 1] = [decomposition(
        "nearest_relay",
        6,
        |a, s, out| {
            let (r, o, m) = (a[0], a[1], a[2]);
            if s.holds(HAVE_IMAGE, &[r, o, m]) {
                relay_points(s, |l, y, x| out.push(&[r, o, m, l, y, x]));
            }
        },
        |b, net| {
            net.task(&COMMUNICATE_IMAGE_DATA, &[b[0], b[3], b[1], b[2], b[5], b[4]]);
        },
        Some(|b| distance(b[0], b[5])),
    )];
    TaskDef {
        name: "send_image_data",
        params: &[ROVER, OBJECTIVE, MODE],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

/// `(get_image_data o m)`: a rover with a camera supporting `m` calibrates, shoots and
/// sends. Binding: [o, m, r, i].
pub static GET_IMAGE_DATA: TaskDef = {
    static D: [DecompositionDef; 2] = [
        decomposition(
            "already_sent",
            2,
            |a, s, out| {
                if s.holds(COMMUNICATED_IMAGE_DATA, &[a[0], a[1]]) {
                    out.push(a)
                }
            },
            none,
            None,
        ),
        decomposition(
            "calibrate_shoot_send",
            4,
            |a, s, out| {
                let (o, m) = (a[0], a[1]);
                for e in s.facts(EQUIPPED_FOR_IMAGING) {
                    let r = e.arg(0);
                    for ob in s.with_arg(ON_BOARD, 1, r) {
                        let i = ob.arg(0);
                        if s.holds(SUPPORTS, &[i, m]) {
                            out.push(&[o, m, r, i]);
                        }
                    }
                }
            },
            |b, net| {
                net.task(&SHOOT, &[b[2], b[0], b[3], b[1]]).task(&SEND_IMAGE_DATA, &[b[2], b[0], b[1]]);
            },
            None,
        ),
    ];
    TaskDef {
        name: "get_image_data",
        params: &[OBJECTIVE, MODE],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

/// The hybrid domain.
pub static DOMAIN: Domain = Domain {
    schema: &SCHEMA,
    tasks: &[
        &SAMPLE_SOIL,
        &SAMPLE_ROCK,
        &DROP,
        &CALIBRATE,
        &TAKE_IMAGE,
        &COMMUNICATE_SOIL_DATA,
        &COMMUNICATE_ROCK_DATA,
        &COMMUNICATE_IMAGE_DATA,
        &EMPTY_STORE,
        &SEND_SOIL_DATA,
        &SEND_ROCK_DATA,
        &GET_SOIL_DATA,
        &GET_ROCK_DATA,
        &CALIBRATE_CAMERA,
        &SHOOT,
        &SEND_IMAGE_DATA,
        &GET_IMAGE_DATA,
    ],
};

/// The task for a goal atom `(predicate args...)`, if it is a Rovers goal.
pub fn goal_task(predicate: &str) -> Option<&'static TaskDef> {
    super::super::goal_task_among(predicate, [&GET_SOIL_DATA, &GET_ROCK_DATA, &GET_IMAGE_DATA])
}

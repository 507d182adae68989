//! Rovers as an HTN, task-only variant: navigation is the recursive method
//! `navigate_to`, which walks `can_traverse`/`visible` neighbours depth first and marks
//! visited waypoints to avoid loops (`visit`/`unvisit`, bookkeeping operators left out of
//! IPC plans), as pure HTN planners do. Operators need `(at r w)` as a symbolic fact.
#![allow(dead_code)]

use htn::prelude::*;

use super::schema::*;

fn all(state: &State, atoms: &[(PredId, &[Sym])]) -> bool {
    atoms.iter().all(|(p, a)| state.holds(*p, a))
}

fn unit(_: &[Sym]) -> f64 {
    1.0
}
fn free(_: &[Sym]) -> f64 {
    0.0
}
fn none(_: &[Sym], _: &mut NetworkBuilder) {}

const fn op(
    name: &'static str,
    params: &'static [ObjectType],
    bindings: BindingsFn,
    effects: fn(&[Sym], &mut Effects),
    cost: fn(&[Sym]) -> f64,
) -> TaskDef {
    TaskDef {
        name,
        params,
        body: TaskBody::Operator(OperatorDef {
            variables: params.len(),
            bindings,
            agent: None,
            attitude: None,
            behaviour: None,
            effects,
            cost,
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
    DecompositionDef { label, variables, bindings, subtasks, order_by }
}

// ---- operators: arguments are bound by the methods; preconditions are checks ----

pub static SAMPLE_SOIL: TaskDef = op(
    "sample_soil",
    &[ROVER, STORE, WAYPOINT],
    |a, s, out| {
        let (x, st, p) = (a[0], a[1], a[2]);
        if all(
            s,
            &[
                (AT_SOIL_SAMPLE, &[p]),
                (EQUIPPED_FOR_SOIL_ANALYSIS, &[x]),
                (STORE_OF, &[st, x]),
                (EMPTY, &[st]),
            ],
        ) {
            out.push(a);
        }
    },
    |b, fx| {
        fx.delete(EMPTY, &[b[1]]);
        fx.add(FULL, &[b[1]]);
        fx.add(HAVE_SOIL_ANALYSIS, &[b[0], b[2]]);
        fx.delete(AT_SOIL_SAMPLE, &[b[2]]);
    },
    unit,
);

pub static SAMPLE_ROCK: TaskDef = op(
    "sample_rock",
    &[ROVER, STORE, WAYPOINT],
    |a, s, out| {
        let (x, st, p) = (a[0], a[1], a[2]);
        if all(
            s,
            &[
                (AT_ROCK_SAMPLE, &[p]),
                (EQUIPPED_FOR_ROCK_ANALYSIS, &[x]),
                (STORE_OF, &[st, x]),
                (EMPTY, &[st]),
            ],
        ) {
            out.push(a);
        }
    },
    |b, fx| {
        fx.delete(EMPTY, &[b[1]]);
        fx.add(FULL, &[b[1]]);
        fx.add(HAVE_ROCK_ANALYSIS, &[b[0], b[2]]);
        fx.delete(AT_ROCK_SAMPLE, &[b[2]]);
    },
    unit,
);

pub static DROP: TaskDef = op(
    "drop",
    &[ROVER, STORE],
    |a, s, out| {
        if all(s, &[(STORE_OF, &[a[1], a[0]]), (FULL, &[a[1]])]) {
            out.push(a);
        }
    },
    |b, fx| {
        fx.delete(FULL, &[b[1]]);
        fx.add(EMPTY, &[b[1]]);
    },
    unit,
);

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
    |b, fx| fx.add(CALIBRATED, &[b[1], b[0]]),
    unit,
);

pub static TAKE_IMAGE: TaskDef = op(
    "take_image",
    &[ROVER, WAYPOINT, OBJECTIVE, CAMERA, MODE],
    |a, s, out| {
        let (r, p, o, i, m) = (a[0], a[1], a[2], a[3], a[4]);
        if all(
            s,
            &[
                (AT, &[r, p]),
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
    |b, fx| {
        fx.add(HAVE_IMAGE, &[b[0], b[2], b[4]]);
        fx.delete(CALIBRATED, &[b[3], b[0]]);
    },
    unit,
);

fn can_communicate(s: &State, r: Sym, l: Sym, x: Sym, y: Sym) -> bool {
    all(s, &[(AT_LANDER, &[l, y]), (VISIBLE, &[x, y]), (AVAILABLE, &[r]), (CHANNEL_FREE, &[l])])
}

pub static COMMUNICATE_SOIL_DATA: TaskDef = op(
    "communicate_soil_data",
    &[ROVER, LANDER, WAYPOINT, WAYPOINT, WAYPOINT],
    |a, s, out| {
        if s.holds(HAVE_SOIL_ANALYSIS, &[a[0], a[2]])
            && s.holds(AT, &[a[0], a[3]])
            && can_communicate(s, a[0], a[1], a[3], a[4])
        {
            out.push(a);
        }
    },
    |b, fx| fx.add(COMMUNICATED_SOIL_DATA, &[b[2]]),
    unit,
);

pub static COMMUNICATE_ROCK_DATA: TaskDef = op(
    "communicate_rock_data",
    &[ROVER, LANDER, WAYPOINT, WAYPOINT, WAYPOINT],
    |a, s, out| {
        if s.holds(HAVE_ROCK_ANALYSIS, &[a[0], a[2]])
            && s.holds(AT, &[a[0], a[3]])
            && can_communicate(s, a[0], a[1], a[3], a[4])
        {
            out.push(a);
        }
    },
    |b, fx| fx.add(COMMUNICATED_ROCK_DATA, &[b[2]]),
    unit,
);

pub static COMMUNICATE_IMAGE_DATA: TaskDef = op(
    "communicate_image_data",
    &[ROVER, LANDER, OBJECTIVE, MODE, WAYPOINT, WAYPOINT],
    |a, s, out| {
        if s.holds(HAVE_IMAGE, &[a[0], a[2], a[3]])
            && s.holds(AT, &[a[0], a[4]])
            && can_communicate(s, a[0], a[1], a[4], a[5])
        {
            out.push(a);
        }
    },
    |b, fx| fx.add(COMMUNICATED_IMAGE_DATA, &[b[2], b[3]]),
    unit,
);

// ---- navigation, as pure HTN planners do it ----

pub static NAVIGATE: TaskDef = op(
    "navigate",
    &[ROVER, WAYPOINT, WAYPOINT],
    |a, s, out| {
        let (x, y, z) = (a[0], a[1], a[2]);
        if all(s, &[(CAN_TRAVERSE, &[x, y, z]), (AVAILABLE, &[x]), (AT, &[x, y]), (VISIBLE, &[y, z])]) {
            out.push(a);
        }
    },
    |b, fx| {
        fx.delete(AT, &[b[0], b[1]]);
        fx.add(AT, &[b[0], b[2]]);
    },
    unit,
);

/// Bookkeeping: marks a waypoint visited during the current navigation.
pub static VISIT: TaskDef =
    op("visit", &[ROVER, WAYPOINT], |a, _, out| out.push(a), |b, fx| fx.add(VISITED, b), free);

/// Bookkeeping: unmarks it.
pub static UNVISIT: TaskDef =
    op("unvisit", &[ROVER, WAYPOINT], |a, _, out| out.push(a), |b, fx| fx.delete(VISITED, b), free);

/// `(navigate_to r to)`: nothing if there; else mark the start and walk.
/// Binding of `go`: [r, to, from].
pub static NAVIGATE_TO: TaskDef = {
    static D: [DecompositionDef; 2] = [
        decomposition(
            "there",
            2,
            |a, s, out| {
                if s.holds(AT, a) {
                    out.push(a)
                }
            },
            none,
            None,
        ),
        decomposition(
            "go",
            3,
            |a, s, out| {
                for at in s.with_arg(AT, 0, a[0]) {
                    out.push(&[a[0], a[1], at.arg(1)]);
                }
            },
            |b, net| {
                net.task(&VISIT, &[b[0], b[2]])
                    .task(&MOVE, &[b[0], b[2], b[1]])
                    .task(&UNVISIT, &[b[0], b[2]]);
            },
            None,
        ),
    ];
    TaskDef {
        name: "navigate_to",
        params: &[ROVER, WAYPOINT],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

/// `(move r from to)`: arrived, or one step to an unvisited neighbour and on.
/// Binding of `step`: [r, from, to, mid].
pub static MOVE: TaskDef = {
    static D: [DecompositionDef; 2] = [
        decomposition(
            "arrived",
            3,
            |a, _, out| {
                if a[1] == a[2] {
                    out.push(a)
                }
            },
            none,
            None,
        ),
        decomposition(
            "step",
            4,
            |a, s, out| {
                let (r, from, to) = (a[0], a[1], a[2]);
                for ct in s.with_arg(CAN_TRAVERSE, 1, from) {
                    let mid = ct.arg(2);
                    if ct.arg(0) == r && s.holds(VISIBLE, &[from, mid]) && !s.holds(VISITED, &[r, mid]) {
                        out.push(&[r, from, to, mid]);
                    }
                }
            },
            |b, net| {
                net.task(&NAVIGATE, &[b[0], b[1], b[3]])
                    .task(&VISIT, &[b[0], b[3]])
                    .task(&MOVE, &[b[0], b[3], b[2]])
                    .task(&UNVISIT, &[b[0], b[3]]);
            },
            None,
        ),
    ];
    TaskDef {
        name: "move",
        params: &[ROVER, WAYPOINT, WAYPOINT],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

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
                    net.task(&NAVIGATE_TO, &[b[0], b[4]]).task(&$comm, &[b[0], b[2], b[1], b[4], b[3]]);
                },
                None,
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
                            .task(&NAVIGATE_TO, &[b[1], b[0]])
                            .task(&$sample, &[b[1], b[2], b[0]])
                            .task(&$send, &[b[1], b[0]]);
                    },
                    None,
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

/// `(calibrate_camera r i)`: nothing if calibrated, else at the nearest waypoint that sees
/// the camera's target. Binding: [r, i, t, w].
pub static CALIBRATE_CAMERA: TaskDef = {
    static D: [DecompositionDef; 2] = [
        decomposition(
            "calibrated",
            2,
            |a, s, out| {
                if s.holds(CALIBRATED, &[a[1], a[0]]) {
                    out.push(a)
                }
            },
            none,
            None,
        ),
        decomposition(
            "calibrate",
            4,
            |a, s, out| {
                let (r, i) = (a[0], a[1]);
                for ct in s.with_arg(CALIBRATION_TARGET, 0, i) {
                    let t = ct.arg(1);
                    for vf in s.with_arg(VISIBLE_FROM, 0, t) {
                        out.push(&[r, i, t, vf.arg(1)]);
                    }
                }
            },
            |b, net| {
                net.task(&NAVIGATE_TO, &[b[0], b[3]]).task(&CALIBRATE, b);
            },
            None,
        ),
    ];
    TaskDef {
        name: "calibrate_camera",
        params: &[ROVER, CAMERA],
        body: TaskBody::Method(MethodDef { decompositions: &D }),
    }
};

/// `(shoot r o i m)`: calibrate, then take the image from the nearest waypoint that sees
/// `o` (adjacent, so that no other image interleaves between them). Binding: [r, o, i, m, p].
pub static SHOOT: TaskDef = {
    static D: [DecompositionDef; 1] = [decomposition(
        "nearest_view",
        5,
        |a, s, out| {
            for vf in s.with_arg(VISIBLE_FROM, 0, a[1]) {
                out.push(&[a[0], a[1], a[2], a[3], vf.arg(1)]);
            }
        },
        |b, net| {
            net.task(&CALIBRATE_CAMERA, &[b[0], b[2]])
                .task(&NAVIGATE_TO, &[b[0], b[4]])
                .task(&TAKE_IMAGE, &[b[0], b[4], b[1], b[2], b[3]]);
        },
        None,
    )];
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
            net.task(&NAVIGATE_TO, &[b[0], b[5]])
                .task(&COMMUNICATE_IMAGE_DATA, &[b[0], b[3], b[1], b[2], b[5], b[4]]);
        },
        None,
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

/// The task-only domain.
pub static DOMAIN: Domain = Domain {
    schema: &SCHEMA,
    tasks: &[
        &NAVIGATE,
        &VISIT,
        &UNVISIT,
        &NAVIGATE_TO,
        &MOVE,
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
    match predicate {
        "communicated_soil_data" => Some(&GET_SOIL_DATA),
        "communicated_rock_data" => Some(&GET_ROCK_DATA),
        "communicated_image_data" => Some(&GET_IMAGE_DATA),
        _ => None,
    }
}

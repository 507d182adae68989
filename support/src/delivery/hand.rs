//! A two-robot delivery domain written by hand against `htn-core`'s traits: what the
//! domain language compiles to.
//!
//! Robots carry packages between places. `deliver(p, dest)` has three decompositions:
//! `already` (nothing to do), `express` (the express robot carries it) and `carry` (any
//! free robot does). Picking and dropping have an attitude precondition: the robot must
//! reach the place, which the path planner may refuse.

use htn::prelude::*;

/// The object type `robot`.
pub const ROBOT: ObjectType = ObjectType(0);
/// The object type `place`.
pub const PLACE: ObjectType = ObjectType(1);
/// The object type `package`.
pub const PACKAGE: ObjectType = ObjectType(2);

/// The predicate `package_at`.
pub const PACKAGE_AT: PredId = PredId(0);
/// The predicate `carrying`.
pub const CARRYING: PredId = PredId(1);
/// The predicate `free`.
pub const FREE: PredId = PredId(2);
/// The predicate `express`.
pub const EXPRESS: PredId = PredId(3);

/// The types and predicates.
pub static SCHEMA: Schema = Schema {
    constants: &[],
    name: "delivery",
    types: &[
        TypeDecl { name: "robot", parent: None, concept: Some(Concept::Robot) },
        TypeDecl { name: "place", parent: None, concept: Some(Concept::Place) },
        TypeDecl { name: "package", parent: None, concept: None },
    ],
    predicates: &[
        PredicateDecl { name: "package_at", params: &[PACKAGE, PLACE] },
        PredicateDecl { name: "carrying", params: &[ROBOT, PACKAGE] },
        PredicateDecl { name: "free", params: &[ROBOT] },
        PredicateDecl { name: "express", params: &[ROBOT] },
    ],
};

/// How many leading ground literals hold (the diagnosis of a precondition whose
/// literals bind nothing new).
fn leading(holds: &[bool]) -> usize {
    holds.iter().take_while(|&&h| h).count()
}

/// `pick(r, p, l)`: `package_at(p, l)`, `free(r)`; attitude: reach `l`.
pub struct Pick;
impl Operator for Pick {
    const NAME: &'static str = "pick";
    const PARAMS: &'static [ObjectType] = &[ROBOT, PACKAGE, PLACE];
    const VARIABLES: usize = 3;
    const AGENT: Option<usize> = Some(0);
    const ATTITUDE: Option<ConstraintsFn> = Some(|b, out| out.push(Constraint::reach(b[0], b[2])));
    const LITERALS: &'static [&'static str] = &["package_at(p, l)", "free(r)"];
    const DIAGNOSE: Option<DiagnoseFn> = Some(|args, state| {
        leading(&[state.holds(PACKAGE_AT, &[args[1], args[2]]), state.holds(FREE, &[args[0]])])
    });
    fn bindings(args: &[Sym], state: &State, out: &mut Bindings) {
        if state.holds(PACKAGE_AT, &[args[1], args[2]]) && state.holds(FREE, &[args[0]]) {
            out.push(args);
        }
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.delete(PACKAGE_AT, &[b[1], b[2]]);
        fx.delete(FREE, &[b[0]]);
        fx.add(CARRYING, &[b[0], b[1]]);
    }
}
/// The task `pick`.
pub static PICK: TaskDef = TaskDef::operator::<Pick>();

/// `drop(r, p, l)`: `carrying(r, p)`; attitude: reach `l`.
pub struct Drop;
impl Operator for Drop {
    const NAME: &'static str = "drop";
    const PARAMS: &'static [ObjectType] = &[ROBOT, PACKAGE, PLACE];
    const VARIABLES: usize = 3;
    const AGENT: Option<usize> = Some(0);
    const ATTITUDE: Option<ConstraintsFn> = Some(|b, out| out.push(Constraint::reach(b[0], b[2])));
    const LITERALS: &'static [&'static str] = &["carrying(r, p)"];
    const DIAGNOSE: Option<DiagnoseFn> =
        Some(|args, state| leading(&[state.holds(CARRYING, &[args[0], args[1]])]));
    fn bindings(args: &[Sym], state: &State, out: &mut Bindings) {
        if state.holds(CARRYING, &[args[0], args[1]]) {
            out.push(args);
        }
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.delete(CARRYING, &[b[0], b[1]]);
        fx.add(PACKAGE_AT, &[b[1], b[2]]);
        fx.add(FREE, &[b[0]]);
    }
}
/// The task `drop`.
pub static DROP: TaskDef = TaskDef::operator::<Drop>();

// deliver(p, dest); bindings: [p, dest, l, r] for express and carry.
fn already(args: &[Sym], state: &State, out: &mut Bindings) {
    if state.holds(PACKAGE_AT, &args[..2]) {
        out.push(args);
    }
}
fn no_subtasks(_: &[Sym], _: &mut NetworkBuilder) {}

fn express(args: &[Sym], state: &State, out: &mut Bindings) {
    let (p, dest) = (args[0], args[1]);
    for at in state.with_arg(PACKAGE_AT, 0, p) {
        let l = at.arg(1);
        for e in state.facts(EXPRESS) {
            let r = e.arg(0);
            if state.holds(FREE, &[r]) {
                out.push(&[p, dest, l, r]);
            }
        }
    }
}

fn carry(args: &[Sym], state: &State, out: &mut Bindings) {
    let (p, dest) = (args[0], args[1]);
    for at in state.with_arg(PACKAGE_AT, 0, p) {
        let l = at.arg(1);
        for f in state.facts(FREE) {
            out.push(&[p, dest, l, f.arg(0)]);
        }
    }
}

/// The diagnoses (see `DiagnoseFn`): how many leading literals some partial binding
/// satisfies.
fn already_depth(args: &[Sym], state: &State) -> usize {
    leading(&[state.holds(PACKAGE_AT, &args[..2])])
}

fn express_depth(args: &[Sym], state: &State) -> usize {
    let mut depth = 0;
    for _ in state.with_arg(PACKAGE_AT, 0, args[0]) {
        depth = depth.max(1);
        for e in state.facts(EXPRESS) {
            depth = depth.max(2);
            if state.holds(FREE, &[e.arg(0)]) {
                return 3;
            }
        }
    }
    depth
}

fn carry_depth(args: &[Sym], state: &State) -> usize {
    let mut depth = 0;
    for _ in state.with_arg(PACKAGE_AT, 0, args[0]) {
        depth = depth.max(1);
        if state.facts(FREE).next().is_some() {
            return 2;
        }
    }
    depth
}

fn pick_then_drop(b: &[Sym], net: &mut NetworkBuilder) {
    net.task(&PICK, &[b[3], b[0], b[2]]).task(&DROP, &[b[3], b[0], b[1]]);
}

/// The method `deliver(p, dest)`.
pub struct Deliver;
impl Method for Deliver {
    const NAME: &'static str = "deliver";
    const PARAMS: &'static [ObjectType] = &[PACKAGE, PLACE];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[
        DecompositionDef {
            label: "already",
            variables: 2,
            bindings: already,
            subtasks: no_subtasks,
            order_by: None,
            literals: &["package_at(p, dest)"],
            diagnose: Some(already_depth),
        },
        DecompositionDef {
            label: "express",
            variables: 4,
            bindings: express,
            subtasks: pick_then_drop,
            order_by: None,
            literals: &["package_at(p, l)", "express(r)", "free(r)"],
            diagnose: Some(express_depth),
        },
        DecompositionDef {
            label: "carry",
            variables: 4,
            bindings: carry,
            subtasks: pick_then_drop,
            order_by: None,
            literals: &["package_at(p, l)", "free(r)"],
            diagnose: Some(carry_depth),
        },
    ];
}
/// The task `deliver`.
pub static DELIVER: TaskDef = TaskDef::method::<Deliver>();

/// The schema and the tasks.
pub static DOMAIN: Domain = Domain { schema: &SCHEMA, tasks: &[&PICK, &DROP, &DELIVER] };

/// The tests' scenario: r1 (express) and r2 at the depot; p1, p2 at `a`; deliver p1 to `b`
/// and p2 to `c` (in either order when `unordered`); r2 starts at `a` if `r2_at_a`.
pub struct Scenario {
    /// The problem.
    pub problem: htn::Problem,
    /// Each robot's place, for a `(robot, place)` test planner.
    pub geometry: Vec<(Sym, Sym)>,
    /// The express robot.
    pub r1: Sym,
    /// The other robot.
    pub r2: Sym,
    /// p2's destination.
    pub c: Sym,
}

/// Builds the [`Scenario`].
pub fn scenario(unordered: bool, r2_at_a: bool) -> Scenario {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.object("r1", ROBOT).unwrap();
    let r2 = b.object("r2", ROBOT).unwrap();
    let depot = b.object("depot", PLACE).unwrap();
    let a = b.object("a", PLACE).unwrap();
    let pb = b.object("b", PLACE).unwrap();
    let c = b.object("c", PLACE).unwrap();
    let p1 = b.object("p1", PACKAGE).unwrap();
    let p2 = b.object("p2", PACKAGE).unwrap();
    for (pred, args) in [
        (FREE, vec![r1]),
        (FREE, vec![r2]),
        (EXPRESS, vec![r1]),
        (PACKAGE_AT, vec![p1, a]),
        (PACKAGE_AT, vec![p2, a]),
    ] {
        b.fact(pred, &args).unwrap();
    }
    b.task(&DELIVER, &[p1, pb]).unwrap();
    b.task(&DELIVER, &[p2, c]).unwrap();
    b.unordered(unordered);
    let geometry = vec![(r1, depot), (r2, if r2_at_a { a } else { depot })];
    Scenario { problem: b.build(), geometry, r1, r2, c }
}

//! Integration tests of the domain language: the seed's sweep operator, precondition
//! matching, effects, constraints and units, methods with ordered and unordered
//! networks and order hints, and domains spread over modules.

use std::collections::HashMap;
use std::f64::consts::PI;

use htn::prelude::*;
use htn::{
    Answer, AttitudeRequest, BehaviourRequest, Impossible, InformationRequest, Motion, OperatorDef, Rule,
    Satisfied,
};

/// The domain, its operators and its methods live in separate modules and refer to
/// one another by ordinary paths.
mod survey {
    pub mod domain {
        htn::domain! {
            /// The seed's survey domain (sweeping zones with a side-looking sensor).
            name: "survey",
            types: {
                /// A rover.
                Rover: robot,
                Zone: zone,
                Waypoint: place,
                /// A sensor (the seed's `capteur`).
                #[name = "capteur"]
                Sensor,
            },
            predicates: {
                /// `a(?r ?c)`: the rover carries the sensor.
                has(Rover, Sensor),
                side_sensor(Sensor),
                calibrated(Sensor),
                synthetic_image(Rover, Zone),
                at(Rover, Waypoint),
                visited(Rover, Waypoint),
                to_survey(Zone),
                /// A predicate without arguments.
                daylight(),
            },
            tasks: [
                super::ops::sweep,
                super::ops::sweep_seed_form,
                super::ops::goto,
                super::ops::visit_other,
                super::ops::dawn,
                super::methods::survey_all,
                super::methods::survey,
                super::methods::tour,
            ],
        }
    }

    pub mod ops {
        use super::domain::*;

        htn::operator! {
            /// The seed's `!Balayer`: sweep zone `o` with a calibrated side-looking
            /// sensor, 10 to 20 m from the zone, the zone abeam (90 degrees to the left),
            /// at full speed, then 10 s straight at constant heading and speed.
            #[name = "!balayer"]
            pub sweep(r: Rover, o: Zone) {
                pre: [has(r, c), side_sensor(c), calibrated(c)],
                attitude: [
                    distance(r.pos, o.pos) in 10.0..=20.0,
                    angle(r.pos, o.pos, r.heading) == 90 deg,
                    r.speed == r.max_speed,
                ],
                behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
                add: [synthetic_image(r, o)],
            }

            /// The same, in the seed's own split form: two comparisons instead of a range.
            pub sweep_seed_form(r: Rover, o: Zone) {
                pre: [has(r, c), side_sensor(c), calibrated(c)],
                attitude: [
                    distance(r.pos, o.pos) >= 10,
                    distance(r.pos, o.pos) <= 20,
                    angle(r.pos, o.pos, r.heading) == 90deg,
                    r.speed == r.max_speed,
                ],
                behaviour: [duration(10 s), constant(r.heading), constant(r.speed)],
                add: [synthetic_image(r, o)],
            }

            /// Moves to `w`: units, tolerances, half-open ranges and Rust expressions.
            pub goto(r: Rover, w: Waypoint) {
                pre: [at(r, from), from != w],
                attitude: [
                    reach(r, w),
                    r.heading == 1.5 rad +- 5 deg,
                    r.speed in ..=10 km/h,
                    distance(r.pos, w.pos) in 0.5 m..,
                ],
                behaviour: [duration({ super::SETTLE }), r.speed <= 2.0],
                del: [at(r, from)],
                add: [at(r, w), visited(r, w)],
                cost: 2,
            }

            /// No parameters, a predicate without arguments.
            pub dawn() {
                pre: [!daylight()],
                add: [daylight()],
                cost: 0,
            }

            /// A symbolic operator: `_`, negation and repeated variables.
            pub visit_other(r: Rover) {
                pre: [at(r, here), visited(s, w), !visited(r, w), !at(_, w), has(s, c), has(r, c)],
                add: [visited(r, w)],
                cost: 0.5,
            }
        }
    }

    /// A Rust constant used inside a constraint, in SI units (seconds).
    pub const SETTLE: f64 = 0.25;

    pub mod methods {
        use super::domain::*;
        use super::ops;

        htn::method! {
            /// Sweeps every zone to survey, nearest first.
            pub survey_all(r: Rover) {
                next: {
                    pre: [to_survey(z), !synthetic_image(r, z)],
                    order_by: distance(r.pos, z.pos),
                    tasks: [survey(r, z), survey_all(r)],
                },
                done: { tasks: [] },
            }

            /// One zone: already imaged, or swept.
            pub survey(r: Rover, z: Zone) {
                already: { pre: [synthetic_image(r, z)], tasks: [] },
                sweep: { tasks: [ops::sweep(r, z)] },
            }

            /// A tour: go to `a`, then to `b` and `c` in any order (each followed by a
            /// visit), then back to `a`.
            pub tour(r: Rover, a: Waypoint, b: Waypoint, c: Waypoint) {
                only: {
                    tasks: [
                        ops::goto(r, a),
                        unordered[ordered[ops::goto(r, b), ops::visit_other(r)], ops::goto(r, c)],
                        ops::goto(r, a),
                    ],
                },
            }
        }
    }
}

use survey::domain::*;
use survey::methods::{survey_all, tour};
use survey::ops::{dawn, goto, sweep, sweep_seed_form, visit_other};

/// A path planner that records requests and knows distances for information requests.
#[derive(Default)]
struct Recorder {
    attitude: Vec<AttitudeRequest>,
    behaviour: Vec<BehaviourRequest>,
    distances: HashMap<(Sym, Sym), f64>,
    information: usize,
}

fn satisfied() -> Answer<Recorder> {
    Ok(Satisfied { motion: Motion { path: (), length: 1.0, duration: 1.0, cost: 0.0 }, geometry: () })
}

impl PathPlanner for Recorder {
    type Geometry = ();
    type Path = ();

    fn attitude(&mut self, _: &(), request: &AttitudeRequest) -> Answer<Self> {
        self.attitude.push(request.clone());
        satisfied()
    }

    fn behaviour(&mut self, _: &(), request: &BehaviourRequest) -> Answer<Self> {
        self.behaviour.push(request.clone());
        satisfied()
    }

    fn information(&mut self, _: &(), request: &InformationRequest) -> Result<f64, Impossible> {
        self.information += 1;
        match request.quantity {
            Quantity::Distance(a, b) => Ok(self.distances.get(&(a.object, b.object)).copied().unwrap_or(1e9)),
            _ => Ok(0.0),
        }
    }
}

fn op(def: &'static TaskDef) -> &'static OperatorDef {
    match &def.body {
        TaskBody::Operator(op) => op,
        TaskBody::Method(_) => panic!("{} is a method", def.name),
    }
}

fn pos(s: Sym) -> PropertyRef {
    PropertyRef::new(s, Property::Position)
}

fn prop(s: Sym, p: Property) -> PropertyRef {
    PropertyRef::new(s, p)
}

/// r1 carries a calibrated side sensor; three zones to survey.
struct World {
    b: ProblemBuilder,
    r1: Rover,
    zones: [Zone; 3],
}

fn world() -> World {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Rover>("r1").unwrap();
    let c = b.add_object::<Sensor>("c1").unwrap();
    let zones = ["z1", "z2", "z3"].map(|z| b.add_object::<Zone>(z).unwrap());
    b.add_fact(has(r1, c)).unwrap();
    b.add_fact(side_sensor(c)).unwrap();
    b.add_fact(calibrated(c)).unwrap();
    for z in zones {
        b.add_fact(to_survey(z)).unwrap();
    }
    World { b, r1, zones }
}

#[test]
fn the_seeds_sweep_operator_sends_its_attitude_and_behaviour_requests() {
    let mut w = world();
    let (r, z) = (w.r1.sym(), w.zones[1].sym());
    w.b.add_task(sweep(w.r1, w.zones[1])).unwrap();
    let problem = w.b.build();
    let mut planner = Planner::new(Recorder::default());
    let solution = planner.plan(&problem, ()).expect("a plan");
    assert_eq!(solution.plan.display(&problem.objects).to_string(), "(!balayer r1 z2)\n");

    let attitude = Constraints::from_slice(&[
        Constraint::within(Quantity::Distance(pos(r), pos(z)), Interval::new(10.0, 20.0)),
        Constraint::within(
            Quantity::Angle { from: pos(r), to: pos(z), heading: prop(r, Property::Heading) },
            Interval::around(PI / 2.0, 0.0),
        ),
        Constraint::equals(
            Quantity::Property(prop(r, Property::Speed)),
            Quantity::Property(prop(r, Property::MaxSpeed)),
            0.0,
        ),
    ]);
    let behaviour = Constraints::from_slice(&[
        Constraint::duration(10.0),
        Constraint::constant(Quantity::Property(prop(r, Property::Heading))),
        Constraint::constant(Quantity::Property(prop(r, Property::Speed))),
    ]);
    let rec = &planner.path_planner;
    assert_eq!(rec.attitude.len(), 1);
    assert_eq!(rec.attitude[0].agent, r);
    assert_eq!(rec.attitude[0].action.name, "!balayer");
    assert_eq!(rec.attitude[0].constraints, attitude);
    assert_eq!(rec.attitude[0].then, behaviour, "the attitude request announces the behaviour");
    assert_eq!(rec.behaviour.len(), 1);
    assert_eq!(rec.behaviour[0].constraints, behaviour);
    assert!(problem.state.holds_atom(has(w.r1, Sensor::from_sym(problem.objects.get("c1").unwrap()))));
}

#[test]
fn the_seeds_split_form_compiles_to_the_same_region() {
    let (r, z) = (Sym(0), Sym(1));
    let b = [r, z, Sym(2)];
    let mut range = Constraints::new();
    let mut split = Constraints::new();
    (op(sweep::DEF).attitude.unwrap())(&b, &mut range);
    (op(sweep_seed_form::DEF).attitude.unwrap())(&b, &mut split);
    let distance = Quantity::Distance(pos(r), pos(z));
    assert_eq!(split[0], Constraint::within(distance, Interval::at_least(10.0)));
    assert_eq!(split[1], Constraint::within(distance, Interval::at_most(20.0)));
    let Rule::In(a) = range[0].rule else { panic!() };
    let (Rule::In(lo), Rule::In(hi)) = (split[0].rule, split[1].rule) else { panic!() };
    assert_eq!(lo.intersect(&hi), a);
    assert_eq!(&range[1..], &split[2..]);
}

#[test]
fn an_uncalibrated_sensor_leaves_no_binding() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Rover>("r1").unwrap();
    let c = b.add_object::<Sensor>("c1").unwrap();
    let z = b.add_object::<Zone>("z").unwrap();
    b.add_fact(has(r1, c)).unwrap();
    b.add_fact(side_sensor(c)).unwrap();
    b.add_task(sweep(r1, z)).unwrap();
    let failure = Planner::new(Recorder::default()).plan(&b.build(), ()).unwrap_err();
    assert!(failure.to_string().contains("(!balayer r1 z)"), "{failure}");
    assert_eq!(failure.stats.attitude_requests, 0);
}

#[test]
fn preconditions_bind_left_to_right_with_negation_wildcards_and_inequality() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let [r1, r2, r3] = ["r1", "r2", "r3"].map(|r| b.add_object::<Rover>(r).unwrap());
    let [w0, w1, w2, w3] = ["w0", "w1", "w2", "w3"].map(|w| b.add_object::<Waypoint>(w).unwrap());
    let c = b.add_object::<Sensor>("c").unwrap();
    let d = b.add_object::<Sensor>("d").unwrap();
    b.add_fact(at(r1, w0)).unwrap();
    b.add_fact(at(r3, w3)).unwrap();
    // r2 and r3 visited w1, w2 and w3; r1 visited w2.
    for (r, w) in [(r2, w1), (r2, w2), (r2, w3), (r1, w2), (r3, w1)] {
        b.add_fact(visited(r, w)).unwrap();
    }
    // r1 shares sensor c with r2 only.
    for (r, s) in [(r1, c), (r2, c), (r3, d)] {
        b.add_fact(has(r, s)).unwrap();
    }
    let problem = b.build();
    let mut out = Bindings::new(0);
    let visit = op(visit_other::DEF);
    out.reset(visit.variables);
    (visit.bindings)(&[r1.sym()], &problem.state, &mut out);
    // Variables: r, here, s, w, c. w2 is visited by r1; w3 has a rover (r3) on it;
    // r3 visited w1 but shares no sensor with r1.
    let rows: Vec<Vec<Sym>> = (0..out.len()).map(|i| out.get(i).to_vec()).collect();
    assert_eq!(visit.variables, 5);
    assert_eq!(rows, vec![vec![r1.sym(), w0.sym(), r2.sym(), w1.sym(), c.sym()]]);

    // `from != w`: no move to where the rover already is.
    let go = op(goto::DEF);
    out.reset(go.variables);
    (go.bindings)(&[r1.sym(), w0.sym()], &problem.state, &mut out);
    assert!(out.is_empty());
    out.reset(go.variables);
    (go.bindings)(&[r1.sym(), w1.sym()], &problem.state, &mut out);
    assert_eq!(out.get(0), &[r1.sym(), w1.sym(), w0.sym()]);
    assert_eq!((go.cost)(out.get(0)), 2.0, "`cost: 2` is a float");
    let _ = (w2, w3);
}

#[test]
fn effects_delete_then_add() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let [w0, w1] = ["w0", "w1"].map(|w| b.add_object::<Waypoint>(w).unwrap());
    b.add_fact(at(r, w0)).unwrap();
    let mut state = b.build().state;
    let mut fx = Effects::default();
    (op(goto::DEF).effects)(&[r.sym(), w1.sym(), w0.sym()], &mut fx);
    fx.apply(&mut state);
    assert!(!state.holds_atom(at(r, w0)));
    assert!(state.holds_atom(at(r, w1)) && state.holds_atom(visited(r, w1)));
}

#[test]
fn units_tolerances_and_expressions_convert_to_si() {
    let (r, w) = (Sym(0), Sym(1));
    let mut c = Constraints::new();
    let go_to = op(goto::DEF);
    (go_to.attitude.unwrap())(&[r, w, Sym(2)], &mut c);
    assert_eq!(c[0], Constraint::reach(r, w));
    let Rule::In(heading) = c[1].rule else { panic!() };
    assert!((heading.min - (1.5 - 5.0 * PI / 180.0)).abs() < 1e-12);
    assert!((heading.max - (1.5 + 5.0 * PI / 180.0)).abs() < 1e-12);
    let Rule::In(speed) = c[2].rule else { panic!() };
    assert_eq!(speed.min, f64::NEG_INFINITY);
    assert!((speed.max - 10.0 / 3.6).abs() < 1e-12);
    assert_eq!(c[3].rule, Rule::In(Interval::at_least(0.5)));
    let mut b = Constraints::new();
    (go_to.behaviour.unwrap())(&[r, w, Sym(2)], &mut b);
    assert_eq!(b[0], Constraint::duration(0.25));
    assert_eq!(
        b[1],
        Constraint::within(Quantity::Property(prop(r, Property::Speed)), Interval::at_most(2.0))
    );
    assert_eq!(go_to.agent, Some(0));
    assert_eq!(op(visit_other::DEF).agent, None, "no geometry, no agent");
}

#[test]
fn methods_order_bindings_nearest_first_and_recurse() {
    let mut w = world();
    w.b.add_task(survey_all(w.r1)).unwrap();
    let problem = w.b.build();
    let r = w.r1.sym();
    let mut recorder = Recorder::default();
    for (z, d) in w.zones.iter().zip([30.0, 10.0, 20.0]) {
        recorder.distances.insert((r, z.sym()), d);
    }
    let mut planner = Planner::new(recorder);
    let solution = planner.plan(&problem, ()).expect("a plan");
    assert_eq!(
        solution.plan.display(&problem.objects).to_string(),
        "(!balayer r1 z2)\n(!balayer r1 z3)\n(!balayer r1 z1)\n",
        "nearest first (the test planner's distances do not change as the rover moves)"
    );
    assert!(planner.path_planner.information >= 3 + 2, "one request per candidate zone and step");
}

#[test]
fn unordered_networks_nest_ordered_ones() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let [a, p, q] = ["a", "b", "c"].map(|w| b.add_object::<Waypoint>(w).unwrap());
    b.add_fact(at(r, a)).unwrap();
    let task = tour(r, a, p, q);
    let TaskBody::Method(m) = &tour::DEF.body else { panic!() };
    let mut net = NetworkBuilder::new();
    let d = &m.decompositions[0];
    assert_eq!(d.label, "only");
    (d.subtasks)(&task.args(), &mut net);
    let tree = net.take();
    let expected = Network::Ordered(vec![
        Network::of(goto(r, a)),
        Network::Unordered(vec![
            Network::Ordered(vec![Network::of(goto(r, p)), Network::of(visit_other(r))]),
            Network::of(goto(r, q)),
        ]),
        Network::of(goto(r, a)),
    ]);
    assert_eq!(tree, expected);
    b.add_task(task).unwrap();
    // goto(r, a) first: r is already at a, so `from != w` fails: no plan.
    let problem = b.build();
    assert!(Planner::new(Recorder::default()).plan(&problem, ()).is_err());
}

#[test]
fn the_domain_lists_its_tasks_and_names_its_types() {
    let names: Vec<&str> = DOMAIN.tasks.iter().map(|t| t.name).collect();
    assert_eq!(
        names,
        ["!balayer", "sweep_seed_form", "goto", "visit_other", "dawn", "survey_all", "survey", "tour"]
    );
    assert_eq!(SCHEMA.type_name(Sensor::TYPE), "capteur");
    assert_eq!(SCHEMA.concept_of(Rover::TYPE), Some(Concept::Robot));
    assert_eq!(SCHEMA.concept_of(Zone::TYPE), Some(Concept::Zone));
    assert_eq!(SCHEMA.concept_of(Sensor::TYPE), None);
    assert_eq!(SCHEMA.predicate(has::ID).params, &[Rover::TYPE, Sensor::TYPE]);
    assert_eq!(<synthetic_image as Atom>::NAME, "synthetic_image");
    assert_eq!(sweep::DEF.params, &[Rover::TYPE, Zone::TYPE]);
    assert!(std::ptr::eq(DOMAIN.task("!balayer").unwrap(), sweep::DEF));
    // Problems can still be written by names.
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    b.object_named("r", "rover").unwrap();
    b.object_named("c", "capteur").unwrap();
    b.fact_named("has", &["r", "c"]).unwrap();
    b.object_named("z", "zone").unwrap();
    b.task_named(&DOMAIN, "!balayer", &["r", "z"]).unwrap();
}

#[test]
fn nullary_predicates_and_operators() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    b.add_task(dawn()).unwrap();
    b.add_task(dawn()).unwrap();
    let problem = b.build();
    // The second `dawn` finds daylight: no plan.
    let failure = Planner::new(NoGeometry).plan(&problem, ()).unwrap_err();
    assert!(failure.to_string().contains("(dawn)"), "{failure}");
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    b.add_task(dawn()).unwrap();
    let problem = b.build();
    let solution = Planner::new(NoGeometry).plan(&problem, ()).unwrap();
    assert_eq!(solution.plan.display(&problem.objects).to_string(), "(dawn)\n");
    assert_eq!(solution.plan.cost(), 0.0);
    assert_eq!(SCHEMA.predicate(daylight::ID).arity(), 0);
}

#[test]
fn operators_carry_their_variable_types_and_constraint_texts() {
    let sw = op(sweep::DEF);
    // r, o (parameters), then c (bound by `has(r, c)`).
    assert_eq!(sw.variable_types, &[Rover::TYPE, Zone::TYPE, Sensor::TYPE]);
    assert_eq!(
        sw.attitude_text,
        &[
            "distance(r.pos, o.pos) in 10.0..=20.0",
            "angle(r.pos, o.pos, r.heading) == 90 deg",
            "r.speed == r.max_speed"
        ]
    );
    assert_eq!(sw.behaviour_text, &["duration(10.0 s)", "constant(r.heading)", "constant(r.speed)"]);

    let go = op(goto::DEF);
    assert_eq!(go.variable_types, &[Rover::TYPE, Waypoint::TYPE, Waypoint::TYPE], "`from` is a waypoint");
    assert_eq!(
        go.attitude_text,
        &[
            "reach(r, w)",
            "r.heading == 1.5 rad +- 5 deg",
            "r.speed in ..=10 km/h",
            "distance(r.pos, w.pos) in 0.5 m.."
        ]
    );
    assert_eq!(go.behaviour_text, &["duration({ super::SETTLE })", "r.speed <= 2.0"]);
    let visit = op(visit_other::DEF);
    assert_eq!(
        visit.variable_types,
        &[Rover::TYPE, Waypoint::TYPE, Rover::TYPE, Waypoint::TYPE, Sensor::TYPE],
        "r, here, s, w, c"
    );
    assert_eq!(op(dawn::DEF).variable_types, &[]);

    // One constraint per text, in order: `reach` too.
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r = b.add_object::<Rover>("r").unwrap();
    let [w, from] = ["w", "from"].map(|n| b.add_object::<Waypoint>(n).unwrap());
    let row = [r.sym(), w.sym(), from.sym()];
    for (def, texts) in [(sw, sw.attitude_text), (go, go.attitude_text)] {
        let mut c = Constraints::new();
        (def.attitude.unwrap())(&row, &mut c);
        assert_eq!(c.len(), texts.len());
    }
    let mut c = Constraints::new();
    (go.behaviour.unwrap())(&row, &mut c);
    assert_eq!(c.len(), go.behaviour_text.len());
}

//! `schedule` on hand-written steps: what a step's effects make it change or use, who
//! waits for whom, and the makespan, each by hand.

use htn_core::prelude::*;
use htn_core::schedule::{Named, Timing, schedule, schedule_after};
use htn_core::{DecompositionDef, FunId, Motion, NoGeometry, ReadsFn, Step, Sym, ValueFn};

const ROBOT: ObjectType = ObjectType(0);
const THING: ObjectType = ObjectType(1);
/// `free(c)`: the channel `c` is free (a send takes it and gives it back).
const FREE: PredId = PredId(0);
/// `done(t)`.
const DONE: PredId = PredId(1);
/// `idle(r)`: `r` takes jobs.
const IDLE: PredId = PredId(2);
/// `energy(r)`.
const ENERGY: FunId = FunId(0);

static SCHEMA: Schema = Schema {
    constants: &[],
    name: "yard",
    types: &[
        TypeDecl { name: "robot", parent: None, concept: Some(Concept::Robot) },
        TypeDecl { name: "thing", parent: None, concept: None },
    ],
    predicates: &[
        PredicateDecl { name: "free", params: &[THING] },
        PredicateDecl { name: "done", params: &[THING] },
        PredicateDecl { name: "idle", params: &[ROBOT] },
    ],
};

/// `(!send r c)`, 10 s: deletes and adds `free(c)`, so it uses the channel when it is free.
struct Send;
impl Operator for Send {
    const NAME: &'static str = "!send";
    const PARAMS: &'static [ObjectType] = &[ROBOT, THING];
    const VARIABLES: usize = 2;
    const AGENT: Option<usize> = Some(0);
    const READS: Option<ReadsFn> = Some(|_, _| {});
    const DURATION: Option<ValueFn> = Some(|_, _| 10.0);
    fn bindings(args: &[Sym], _: &State, out: &mut Bindings) {
        out.push(args);
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.delete(FREE, &[b[1]]);
        fx.add(FREE, &[b[1]]);
    }
}
static SEND: TaskDef = TaskDef::operator::<Send>();

/// `(!mark r t)`, 2 s: adds `done(t)`; reads nothing.
struct Mark;
impl Operator for Mark {
    const NAME: &'static str = "!mark";
    const PARAMS: &'static [ObjectType] = &[ROBOT, THING];
    const VARIABLES: usize = 2;
    const AGENT: Option<usize> = Some(0);
    const READS: Option<ReadsFn> = Some(|_, _| {});
    const DURATION: Option<ValueFn> = Some(|_, _| 2.0);
    fn bindings(args: &[Sym], _: &State, out: &mut Bindings) {
        out.push(args);
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.add(DONE, &[b[1]]);
    }
}
static MARK: TaskDef = TaskDef::operator::<Mark>();

/// `(!touch r t)`: adds `done(t)` and takes no time.
struct Touch;
impl Operator for Touch {
    const NAME: &'static str = "!touch";
    const PARAMS: &'static [ObjectType] = &[ROBOT, THING];
    const VARIABLES: usize = 2;
    const AGENT: Option<usize> = Some(0);
    const READS: Option<ReadsFn> = Some(|_, _| {});
    fn bindings(args: &[Sym], _: &State, out: &mut Bindings) {
        out.push(args);
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.add(DONE, &[b[1]]);
    }
}
static TOUCH: TaskDef = TaskDef::operator::<Touch>();

/// `(!open r t)`, 10 s: at its start (PDDL's `at start`) adds `done(t)` and sets
/// `energy(r)`; over the whole step adds `free(t)`.
struct Open;
impl Operator for Open {
    const NAME: &'static str = "!open";
    const PARAMS: &'static [ObjectType] = &[ROBOT, THING];
    const VARIABLES: usize = 2;
    const AGENT: Option<usize> = Some(0);
    const READS: Option<ReadsFn> = Some(|_, _| {});
    const DURATION: Option<ValueFn> = Some(|_, _| 10.0);
    const TIMING: Timing =
        Timing { at_start: &[Named::Predicate(DONE), Named::Function(ENERGY)], overlaps: false };
    fn bindings(args: &[Sym], _: &State, out: &mut Bindings) {
        out.push(args);
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.add(DONE, &[b[1]]);
        fx.add(FREE, &[b[1]]);
        fx.assign(ENERGY, &[b[0]], 1.0);
    }
}
static OPEN: TaskDef = TaskDef::operator::<Open>();

/// `(!charge r other)`, 2 s: sets `energy(other)`.
struct Charge;
impl Operator for Charge {
    const NAME: &'static str = "!charge";
    const PARAMS: &'static [ObjectType] = &[ROBOT, ROBOT];
    const VARIABLES: usize = 2;
    const AGENT: Option<usize> = Some(0);
    const READS: Option<ReadsFn> = Some(|_, _| {});
    const DURATION: Option<ValueFn> = Some(|_, _| 2.0);
    fn bindings(args: &[Sym], _: &State, out: &mut Bindings) {
        out.push(args);
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.assign(ENERGY, &[b[1]], 5.0);
    }
}
static CHARGE: TaskDef = TaskDef::operator::<Charge>();

/// `(job t)`: some robot that takes jobs (state order) marks `t`.
struct Job;
impl Method for Job {
    const NAME: &'static str = "job";
    const PARAMS: &'static [ObjectType] = &[THING];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[DecompositionDef {
        label: "by_a_robot",
        variables: 2,
        bindings: |args, state, out| {
            for f in state.facts(IDLE) {
                out.push(&[args[0], f.arg(0)]);
            }
        },
        subtasks: |b, net| {
            net.task(&MARK, &[b[1], b[0]]);
        },
        order_by: None,
        literals: &[],
        diagnose: None,
    }];
}
static JOB: TaskDef = TaskDef::method::<Job>();

fn step(def: &'static TaskDef, args: &[Sym]) -> Step<()> {
    Step {
        def,
        name: def.name,
        args: args.into(),
        binding: args.into(),
        cost: 0.0,
        approach: None,
        behaviour: None,
        action_duration: 0.0,
        start: 0.0,
        end: 0.0,
    }
}

fn spans(steps: &[Step<()>]) -> Vec<(f64, f64)> {
    steps.iter().map(|s| (s.start, s.end)).collect()
}

/// r1 marks five things (10 s), then sends on `channel`; r2 sends next in the plan.
fn busy_then_send(r1: Sym, r2: Sym, channel: Sym) -> Vec<Step<()>> {
    let mut steps: Vec<Step<()>> = (0..5).map(|i| step(&MARK, &[r1, Sym(10 + i)])).collect();
    steps.push(step(&SEND, &[r1, channel]));
    steps.push(step(&SEND, &[r2, channel]));
    steps
}

#[test]
fn a_send_on_a_free_channel_uses_it_and_fills_the_gap_before_an_earlier_send() {
    let (r1, r2, channel) = (Sym(0), Sym(1), Sym(2));
    let mut state = State::new(&SCHEMA).unwrap();
    state.add(FREE, &[channel]);
    let mut steps = busy_then_send(r1, r2, channel);
    assert_eq!(schedule(&mut steps, &mut state, 0.0), 20.0);
    let spans = spans(&steps);
    assert_eq!(spans[..5], [(0.0, 2.0), (2.0, 4.0), (4.0, 6.0), (6.0, 8.0), (8.0, 10.0)]);
    // r1 sends when its marks are done; r2's send takes the channel while it is idle.
    assert_eq!(spans[5..], [(10.0, 20.0), (0.0, 10.0)]);
    assert_eq!(
        steps.iter().map(|s| s.action_duration).collect::<Vec<_>>(),
        [2.0, 2.0, 2.0, 2.0, 2.0, 10.0, 10.0]
    );
    // The state is given back as it was.
    assert!(state.holds(FREE, &[channel]) && !state.holds(DONE, &[Sym(10)]));
}

#[test]
fn a_send_on_a_channel_that_is_not_free_changes_it_and_waits_its_turn() {
    let (r1, r2, channel) = (Sym(0), Sym(1), Sym(2));
    // Not free: a send deletes and adds `free(c)` without taking it from anyone, so it
    // changes the channel, and the next send in the plan waits for its end.
    let mut state = State::new(&SCHEMA).unwrap();
    let mut steps = busy_then_send(r1, r2, channel);
    assert_eq!(schedule(&mut steps, &mut state, 0.0), 30.0);
    assert_eq!(spans(&steps)[5..], [(10.0, 20.0), (20.0, 30.0)]);
}

#[test]
fn two_robots_marking_one_thing_take_turns_and_marking_two_things_go_at_once() {
    let (r1, r2, t, u) = (Sym(0), Sym(1), Sym(3), Sym(4));
    let mut state = State::new(&SCHEMA).unwrap();
    let mut steps = vec![step(&MARK, &[r1, t]), step(&MARK, &[r2, t]), step(&MARK, &[r2, u])];
    assert_eq!(schedule(&mut steps, &mut state, 0.5), 7.0);
    assert_eq!(spans(&steps), [(0.0, 2.0), (2.5, 4.5), (5.0, 7.0)]);
    let mut steps = vec![step(&MARK, &[r1, t]), step(&MARK, &[r2, u])];
    assert_eq!(schedule(&mut steps, &mut state, 0.5), 2.0);
    assert_eq!(spans(&steps), [(0.0, 2.0), (0.0, 2.0)]);
}

#[test]
fn steps_that_take_no_time_are_kept_apart_by_the_separation_and_by_a_release_time() {
    let (r1, r2, t) = (Sym(0), Sym(1), Sym(3));
    let mut state = State::new(&SCHEMA).unwrap();
    let mut steps = vec![step(&TOUCH, &[r1, t]), step(&TOUCH, &[r2, t])];
    assert_eq!(schedule(&mut steps, &mut state, 0.0), 0.0);
    assert_eq!(spans(&steps), [(0.0, 0.0), (0.0, 0.0)]);
    // 0.5 s between a change and the next change of the same fact.
    assert_eq!(schedule(&mut steps, &mut state, 0.5), 0.5);
    assert_eq!(spans(&steps), [(0.0, 0.0), (0.5, 0.5)]);
    // r1 may not touch before 5 s: r2's touch, after it, waits too.
    assert_eq!(schedule_after(&mut steps, &mut state, 0.0, &[5.0]), 5.0);
    assert_eq!(spans(&steps), [(5.0, 5.0), (5.0, 5.0)]);
    // A touch that drives there first lasts its motion.
    steps[0].approach = Some(Motion { path: (), length: 6.0, duration: 3.0, cost: 6.0 });
    assert_eq!(schedule(&mut steps, &mut state, 0.0), 3.0);
    assert_eq!(spans(&steps), [(0.0, 3.0), (3.0, 3.0)]);
    // Alone, too: a step with a motion is not a step that takes no time.
    steps.truncate(1);
    assert_eq!(schedule(&mut steps, &mut state, 0.0), 3.0);
    assert_eq!(spans(&steps), [(0.0, 3.0)]);
}

#[test]
fn what_a_step_changes_at_its_start_is_free_to_change_again_from_its_start() {
    let (r1, r2, t) = (Sym(0), Sym(1), Sym(3));
    let mut state = State::new(&SCHEMA).unwrap();
    let mut steps = vec![step(&OPEN, &[r1, t]), step(&MARK, &[r2, t])];
    assert_eq!(schedule(&mut steps, &mut state, 0.5), 10.0);
    // r1 opens t at 0: r2 may mark it from 0.5, while r1's step runs.
    assert_eq!(spans(&steps), [(0.0, 10.0), (0.5, 2.5)]);
    // What it changes over its whole step, `free(t)`, is used only after it.
    let mut steps = vec![step(&OPEN, &[r1, t]), step(&SEND, &[r2, t])];
    schedule(&mut steps, &mut state, 0.5);
    assert_eq!(spans(&steps), [(0.0, 10.0), (10.5, 20.5)]);
    // r1's energy, set at the start, may be set again from then.
    let mut steps = vec![step(&OPEN, &[r1, t]), step(&CHARGE, &[r2, r1])];
    schedule(&mut steps, &mut state, 0.5);
    assert_eq!(spans(&steps), [(0.0, 10.0), (0.5, 2.5)]);
    // Marked over its whole step, t is changed again only after it.
    let mut steps = vec![step(&MARK, &[r1, t]), step(&OPEN, &[r2, t])];
    assert_eq!(schedule(&mut steps, &mut state, 0.5), 12.5);
    assert_eq!(spans(&steps), [(0.0, 2.0), (2.5, 12.5)]);
}

#[test]
fn minimising_the_makespan_gives_the_second_job_to_the_robot_free_first() {
    let mut p = ProblemBuilder::new(&SCHEMA).unwrap();
    let (r1, r2) = (p.object("r1", ROBOT).unwrap(), p.object("r2", ROBOT).unwrap());
    let (t1, t2) = (p.object("t1", THING).unwrap(), p.object("t2", THING).unwrap());
    p.fact(IDLE, &[r1]).unwrap();
    p.fact(IDLE, &[r2]).unwrap();
    p.task(&JOB, &[t1]).unwrap();
    p.task(&JOB, &[t2]).unwrap();
    let problem = p.build();
    // The first plan takes robots in state order: r1 marks both, one after the other.
    let first = Planner::new(NoGeometry).with_config(SearchConfig::first_plan()).plan(&problem, ()).unwrap();
    assert_eq!(first.plan.display(&problem.objects).to_string(), "(!mark r1 t1)\n(!mark r1 t2)\n");
    assert_eq!(first.plan.makespan(), 4.0);
    // By makespan, r1 is busy until 2 when t2 comes: r2, free at 0, marks it beside r1.
    let quick = Planner::new(NoGeometry).with_config(SearchConfig::makespan()).plan(&problem, ()).unwrap();
    assert_eq!(quick.plan.display(&problem.objects).to_string(), "(!mark r1 t1)\n(!mark r2 t2)\n");
    assert_eq!(quick.plan.makespan(), 2.0);
}

/// Who waits for whom, by hand and against one delayed schedule per step: r1 marks five
/// things one after another, then sends on the channel (not free: each send changes
/// it); r2 sends after. Each mark waits for the marks before it (r1 does one thing at a
/// time), r1's send for all five, r2's send for r1's send (the channel) and so for the
/// marks too: a delay of any of them moves it.
#[test]
fn the_steps_that_wait_for_each_step_are_those_a_delay_of_it_moves() {
    let (r1, r2, channel) = (Sym(0), Sym(1), Sym(2));
    let mut state = State::new(&SCHEMA).unwrap();
    let mut steps = busy_then_send(r1, r2, channel);
    schedule(&mut steps, &mut state, 0.0);
    let waiting = htn_core::dependents(&steps, &mut state, 0.0, &[], 1000.0);
    assert_eq!(
        waiting,
        [
            vec![1, 2, 3, 4, 5, 6],
            vec![2, 3, 4, 5, 6],
            vec![3, 4, 5, 6],
            vec![4, 5, 6],
            vec![5, 6],
            vec![6],
            vec![]
        ]
    );
    // The same as delaying each step alone in a schedule of its own.
    for (i, after) in waiting.iter().enumerate() {
        let mut probe = steps.clone();
        let mut not_before = vec![0.0; steps.len()];
        not_before[i] = steps[i].start + 1000.0;
        htn_core::schedule_after(&mut probe, &mut state, 0.0, &not_before);
        let moved: Vec<usize> =
            (i + 1..steps.len()).filter(|&j| probe[j].start > steps[j].start + 500.0).collect();
        assert_eq!(&moved, after, "step {i}");
    }
    assert!(!state.holds(DONE, &[Sym(10)]), "the state is given back");
}

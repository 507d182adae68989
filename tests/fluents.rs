//! Numeric fluents and plans in time: a two-rover domain with energy, written with the
//! macros: preconditions on fluents, `decrease`/`increase`/`assign` effects, durations
//! as expressions, and the timelines (rovers overlap; a shared channel serialises).

use htn::prelude::*;
use htn::{Improvement, Objective, Plan};

htn::domain! {
    name: "energy",
    types: { Rover, Waypoint, Lander },
    predicates: {
        at(Rover, Waypoint),
        can_traverse(Rover, Waypoint, Waypoint),
        sampled(Rover, Waypoint),
        sent(Waypoint),
        channel_free(Lander),
    },
    functions: { energy(Rover), recharge_rate(Rover) },
    tasks: [navigate, recharge, sample, send, get_data],
}

htn::operator! {
    /// Drive to a neighbouring waypoint: 8 units of energy, 5 s.
    pub navigate(r: Rover, from: Waypoint, to: Waypoint) {
        pre: [at(r, from), can_traverse(r, from, to), energy(r) >= 8],
        del: [at(r, from)],
        add: [at(r, to)],
        change: [decrease energy(r) by 8],
        duration: 5,
    }
}

htn::operator! {
    /// Recharge to 80: as long as the missing energy over the rate.
    pub recharge(r: Rover) {
        pre: [energy(r) < 80],
        change: [assign energy(r) to 80],
        duration: (80 - energy(r)) / recharge_rate(r),
    }
}

htn::operator! {
    /// Sample the waypoint the rover is at: 3 units, 10 s.
    pub sample(r: Rover, w: Waypoint) {
        pre: [at(r, w), energy(r) >= 3],
        add: [sampled(r, w)],
        change: [decrease energy(r) by 3],
        duration: 10,
    }
}

htn::operator! {
    /// Send a sample's data through the lander's one channel: 15 s.
    pub send(r: Rover, w: Waypoint, l: Lander) {
        pre: [sampled(r, w), channel_free(l)],
        del: [channel_free(l)],
        add: [sent(w), channel_free(l)],
        duration: 15,
    }
}

htn::method! {
    pub get_data(w: Waypoint, l: Lander) {
        here: { pre: [at(r, w)], tasks: [sample(r, w), send(r, w, l)] },
        next_door: { pre: [can_traverse(r, from, w), at(r, from)], tasks: [navigate(r, from, w), sample(r, w), send(r, w, l)] },
    }
}

struct World {
    problem: htn::Problem,
    r1: Rover,
}

fn world(energy1: f64) -> World {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Rover>("r1").unwrap();
    let r2 = b.add_object::<Rover>("r2").unwrap();
    let w: Vec<Waypoint> = (0..4).map(|i| b.add_object::<Waypoint>(&format!("w{i}")).unwrap()).collect();
    let l = b.add_object::<Lander>("l").unwrap();
    b.add_fact(at(r1, w[0])).unwrap();
    b.add_fact(at(r2, w[2])).unwrap();
    b.add_fact(can_traverse(r1, w[0], w[1])).unwrap();
    b.add_fact(can_traverse(r2, w[2], w[3])).unwrap();
    b.add_fact(channel_free(l)).unwrap();
    b.set_value(energy(r1), energy1);
    b.set_value(energy(r2), 50.0);
    b.set_value(recharge_rate(r1), 2.0);
    b.set_value(recharge_rate(r2), 2.0);
    b.add_task(get_data(w[1], l)).unwrap();
    b.add_task(get_data(w[3], l)).unwrap();
    b.unordered(true);
    World { problem: b.build(), r1 }
}

fn lines(plan: &Plan<()>, problem: &htn::Problem) -> Vec<String> {
    plan.steps
        .iter()
        .map(|s| format!("{:.1}-{:.1} {}", s.start, s.end, s.display(&problem.objects)))
        .collect()
}

#[test]
fn rovers_overlap_and_the_shared_channel_serialises_their_sends() {
    let w = world(50.0);
    let solution = Planner::new(NoGeometry).plan(&w.problem, ()).expect("a plan");
    assert_eq!(
        lines(&solution.plan, &w.problem),
        [
            "0.0-5.0 (navigate r1 w0 w1)",
            "5.0-15.0 (sample r1 w1)",
            "15.0-30.0 (send r1 w1 l)",
            "0.0-5.0 (navigate r2 w2 w3)",
            "5.0-15.0 (sample r2 w3)",
            "30.0-45.0 (send r2 w3 l)",
        ]
    );
    assert_eq!(solution.plan.makespan(), 45.0);
    assert_eq!(solution.plan.sequential_duration(), 60.0);
}

#[test]
fn energy_is_checked_spent_and_recharged_with_a_duration_read_from_the_fluents() {
    // 10 units: enough to drive (8), not then to sample (3): no plan without recharging.
    let w = world(10.0);
    let failure = Planner::new(NoGeometry).plan(&w.problem, ()).expect_err("too little energy");
    assert!(failure.to_string().contains("no plan"), "{failure}");
    let dead = failure.dead_end.expect("a dead end");
    assert!(dead.to_string().contains("energy(r) >= 3"), "the blocking literal as written: {dead}");

    let mut state = w.problem.state.clone();
    assert_eq!(state.value(energy::ID, &[w.r1.sym()]), Some(10.0));
    // Applying recharge by hand: its duration reads the energy before the step.
    let TaskBody::Operator(op) = &<recharge as htn::TypedTask>::DEF.body else { unreachable!() };
    let duration = op.duration.expect("a duration")(&[w.r1.sym()], &state);
    assert_eq!(duration, (80.0 - 10.0) / 2.0);
    let mut fx = Effects::default();
    (op.effects)(&[w.r1.sym()], &mut fx);
    op.numeric.expect("numeric effects")(&[w.r1.sym()], &state, &mut fx);
    fx.apply(&mut state);
    assert_eq!(state.value(energy::ID, &[w.r1.sym()]), Some(80.0));
}

#[test]
fn makespan_is_an_objective_for_branch_and_bound() {
    let w = world(50.0);
    let config = SearchConfig::default()
        .with_improvement(Improvement::BranchAndBound)
        .with_objective(Objective::Makespan);
    let solution = Planner::new(NoGeometry).with_config(config).plan(&w.problem, ()).expect("a plan");
    assert!(solution.complete);
    assert_eq!(solution.plan.makespan(), 45.0, "the two sends cannot overlap: 45 s is the least");
    let ends: Vec<f64> = solution.plan.steps.iter().map(|s| s.end).collect();
    assert!(ends.iter().all(|&e| e <= 45.0), "{ends:?}");
}

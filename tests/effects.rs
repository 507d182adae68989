//! Conditional and universal effects planned for real. Each step is followed by a
//! method whose first applicable decomposition names what the state became, so the plan
//! shows the effects: reading a `when` condition after the step's other effects (rather
//! than in the state before it, as PDDL does), ignoring a condition, or applying a
//! `forall` to fewer objects than all of its type changes the plan.

use htn::prelude::*;

htn::domain! {
    name: "effects",
    types: { Drill, Sample, Robot },
    predicates: {
        wet(Sample),
        drilled(Sample),
        worn(Drill),
        broken(Drill),
        out(Robot),
        home(Robot),
    },
    functions: { wear(Drill) },
    tasks: [drill, recall, report_worn, report_broken, report_fine, report_heavy, report_light,
        report_home, report_out, inspect, wear_check, where_is],
}

htn::operator! {
    /// A wet sample wears the drill (by 2); a drill already worn breaks.
    pub drill(d: Drill, s: Sample) {
        add: [drilled(s)],
        when(wet(s)) { add: [worn(d)], change: [increase wear(d) by 2] },
        when(worn(d)) { del: [worn(d)], add: [broken(d)] },
    }

    /// Every robot out comes home.
    pub recall() {
        forall(r: Robot) {
            when(out(r)) { del: [out(r)], add: [home(r)] },
        },
    }

    pub report_worn(d: Drill) {}
    pub report_broken(d: Drill) {}
    pub report_fine(d: Drill) {}
    pub report_heavy(d: Drill) {}
    pub report_light(d: Drill) {}
    pub report_home(r: Robot) {}
    pub report_out(r: Robot) {}
}

htn::method! {
    pub inspect(d: Drill) {
        is_broken: { pre: [broken(d)], tasks: [report_broken(d)] },
        is_worn: { pre: [worn(d)], tasks: [report_worn(d)] },
        fine: { tasks: [report_fine(d)] },
    }

    pub wear_check(d: Drill) {
        heavy: { pre: [wear(d) == 4], tasks: [report_heavy(d)] },
        light: { tasks: [report_light(d)] },
    }

    pub where_is(r: Robot) {
        at_home: { pre: [home(r)], tasks: [report_home(r)] },
        away: { tasks: [report_out(r)] },
    }
}

fn plan_of(problem: &htn::Problem) -> String {
    let solution = Planner::new(NoGeometry).plan(problem, ()).expect("a plan");
    solution.plan.display(&problem.objects).to_string()
}

#[test]
fn conditions_read_the_state_before_the_step() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let d = b.add_object::<Drill>("d1").unwrap();
    let s: Vec<Sample> = (1..=3).map(|i| b.add_object::<Sample>(&format!("s{i}")).unwrap()).collect();
    b.add_fact(wet(s[0])).unwrap();
    b.add_fact(wet(s[2])).unwrap();
    b.set_value(wear(d), 0.0);
    for &sample in &s {
        b.add_task(drill(d, sample)).unwrap();
        b.add_task(inspect(d)).unwrap();
    }
    b.add_task(wear_check(d)).unwrap();
    // s1 (wet) wears the drill, which was not worn: not broken yet. s2 (dry) breaks the
    // worn drill. s3 (wet) wears it again. Wear: 2 + 2 (s2 is dry).
    assert_eq!(
        plan_of(&b.build()),
        "(drill d1 s1)\n(report_worn d1)\n(drill d1 s2)\n(report_broken d1)\n(drill d1 s3)\n(report_broken d1)\n(report_heavy d1)\n"
    );
}

#[test]
fn a_universal_effect_reaches_every_object_of_its_type() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r: Vec<Robot> = (1..=3).map(|i| b.add_object::<Robot>(&format!("r{i}")).unwrap()).collect();
    b.add_fact(out(r[0])).unwrap();
    b.add_fact(out(r[2])).unwrap();
    b.add_task(recall()).unwrap();
    for &robot in &r {
        b.add_task(where_is(robot)).unwrap();
    }
    // r2 was not out: its `when` does not hold, it does not come home.
    assert_eq!(plan_of(&b.build()), "(recall)\n(report_home r1)\n(report_out r2)\n(report_home r3)\n");
}

//! Domain constants planned for real: `BASE` is an object of every problem, named in
//! preconditions, effects and quantifiers, and in problems by its name `base`.

use htn::prelude::*;

htn::domain! {
    name: "depot",
    types: { Robot, Place },
    constants: { BASE: Place },
    predicates: { at(Robot, Place) },
    tasks: [go_home, all_home],
}

htn::operator! {
    pub go_home(r: Robot) {
        pre: [at(r, from), from != BASE],
        del: [at(r, from)],
        add: [at(r, BASE)],
    }
}

htn::method! {
    /// Every robot at the base, in the order of their facts.
    pub all_home() {
        done: { pre: [forall(r: Robot, at(r, BASE))], tasks: [] },
        next: { pre: [at(r, w), w != BASE], tasks: [go_home(r), all_home()] },
    }
}

#[test]
fn a_constant_is_an_object_of_every_problem() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    assert_eq!(b.sym("base").unwrap(), BASE.sym());
    let p1 = b.add_object::<Place>("p1").unwrap();
    let p2 = b.add_object::<Place>("p2").unwrap();
    let r: Vec<Robot> = (1..=3).map(|i| b.add_object::<Robot>(&format!("r{i}")).unwrap()).collect();
    b.add_fact(at(r[0], p1)).unwrap();
    b.fact_named("at", &["r2", "base"]).unwrap();
    b.add_fact(at(r[2], p2)).unwrap();
    b.add_task(all_home()).unwrap();
    let problem = b.build();
    let solution = Planner::new(NoGeometry).plan(&problem, ()).expect("a plan");
    // r2 is at the base already: the constant in `from != BASE` and `w != BASE` is it.
    assert_eq!(solution.plan.display(&problem.objects).to_string(), "(go_home r1)\n(go_home r3)\n");
}

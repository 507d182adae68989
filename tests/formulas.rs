//! Compound preconditions planned for real: `or`, `forall`, `exists`, `imply` and `!`
//! over them, in methods and operators, with a numeric fluent under a quantifier. Each
//! zone's status is decided by the first decomposition whose precondition holds, so the
//! plan says which condition held; the cases are built so that reading `or` as `and`,
//! `forall` as `exists` (or over no object), `!exists` as `exists`, or `imply` as `and`
//! changes the plan.

use htn::prelude::*;

htn::domain! {
    name: "formulas",
    types: { Robot, Zone },
    predicates: {
        docked(Robot),
        excused(Robot, Zone),
        in_zone(Robot, Zone),
        charged(Robot),
        visible(Zone),
        closed(Zone),
        launched(Zone),
    },
    functions: { energy(Robot) },
    tasks: [every, empty, charged_all, seen, other, status, launch, celebrate, mission],
}

htn::operator! {
    pub every(z: Zone) {}
    pub empty(z: Zone) {}
    pub charged_all(z: Zone) {}
    pub seen(z: Zone) {}
    pub other(z: Zone) {}

    /// Every robot has the energy; no robot is still in the zone.
    pub launch(z: Zone) {
        pre: [forall(r: Robot, energy(r) >= 10), !exists(r: Robot, in_zone(r, z))],
        add: [launched(z)],
    }

    pub celebrate(z: Zone) {
        pre: [launched(z)],
    }
}

htn::method! {
    pub status(z: Zone) {
        // Every robot is docked or excused from this zone.
        all_docked: { pre: [forall(r: Robot, or(docked(r), excused(r, z)))], tasks: [every(z)] },
        // No robot is in the zone.
        nobody: { pre: [!exists(r: Robot, in_zone(r, z))], tasks: [empty(z)] },
        // Every robot in the zone is charged.
        all_charged: { pre: [imply(in_zone(r, z), charged(r))], tasks: [charged_all(z)] },
        // Visible or closed, and not both hidden and open.
        looked: { pre: [or(visible(z), closed(z)), !and(!visible(z), !closed(z))], tasks: [seen(z)] },
        rest: { tasks: [other(z)] },
    }

    pub mission(z: Zone) {
        go: { tasks: [launch(z), celebrate(z)] },
    }
}

fn plan_of(problem: &htn::Problem) -> Option<String> {
    let solution = Planner::new(NoGeometry).plan(problem, ()).ok()?;
    Some(solution.plan.display(&problem.objects).to_string())
}

#[test]
fn each_zone_takes_the_first_condition_that_holds() {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r: Vec<Robot> = (1..=3).map(|i| b.add_object::<Robot>(&format!("r{i}")).unwrap()).collect();
    let z: Vec<Zone> = (1..=6).map(|i| b.add_object::<Zone>(&format!("z{i}")).unwrap()).collect();
    b.add_fact(docked(r[0])).unwrap();
    for fact in [charged(r[0]), charged(r[1])] {
        b.add_fact(fact).unwrap();
    }
    // z1: r1 docked, r2 and r3 excused: every robot is docked or excused.
    b.add_fact(excused(r[1], z[0])).unwrap();
    b.add_fact(excused(r[2], z[0])).unwrap();
    // z2: r3 neither docked nor excused (r1 docked: `exists` would hold); nobody inside.
    b.add_fact(excused(r[1], z[1])).unwrap();
    // z3: r1 and r2 inside, both charged.
    b.add_fact(in_zone(r[0], z[2])).unwrap();
    b.add_fact(in_zone(r[1], z[2])).unwrap();
    // z4: r1 (charged) and r3 (not) inside, visible: `and` for `imply` would hold.
    b.add_fact(in_zone(r[0], z[3])).unwrap();
    b.add_fact(in_zone(r[2], z[3])).unwrap();
    b.add_fact(visible(z[3])).unwrap();
    // z5: r3 inside, closed but not visible: `and` for `or` would fail.
    b.add_fact(in_zone(r[2], z[4])).unwrap();
    b.add_fact(closed(z[4])).unwrap();
    // z6: r3 inside, neither visible nor closed.
    b.add_fact(in_zone(r[2], z[5])).unwrap();
    for &zone in &z {
        b.add_task(status(zone)).unwrap();
    }
    let problem = b.build();
    assert_eq!(
        plan_of(&problem).as_deref(),
        Some("(every z1)\n(empty z2)\n(charged_all z3)\n(seen z4)\n(seen z5)\n(other z6)\n")
    );
}

/// A launch needs every robot at 10 or more and nobody in the zone.
fn launch_problem(energies: [f64; 2], inside: bool) -> htn::Problem {
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let robots: Vec<Robot> = (1..=2).map(|i| b.add_object::<Robot>(&format!("r{i}")).unwrap()).collect();
    let z = b.add_object::<Zone>("pad").unwrap();
    for (&r, e) in robots.iter().zip(energies) {
        b.set_value(energy(r), e);
    }
    if inside {
        b.add_fact(in_zone(robots[1], z)).unwrap();
    }
    b.add_task(mission(z)).unwrap();
    b.build()
}

#[test]
fn a_quantified_fluent_and_a_negated_existential_gate_an_operator() {
    // Its effect applies (the replay of the binding skips the compound conditions).
    assert_eq!(
        plan_of(&launch_problem([12.0, 15.0], false)).as_deref(),
        Some("(launch pad)\n(celebrate pad)\n")
    );
    // One robot short: `forall`, not `exists`.
    assert_eq!(plan_of(&launch_problem([12.0, 8.0], false)), None);
    // A robot in the zone.
    assert_eq!(plan_of(&launch_problem([12.0, 15.0], true)), None);
}

//! The delivery domain written with the macros (`domains/delivery_macros.rs`) gives the
//! same plans, costs and search statistics as the hand-written one
//! (`domains/delivery_hand.rs`) on every scenario of `tests/delivery.rs`.

use htn_support::delivery::hand;
use htn_support::delivery::macros;

use htn::prelude::*;
use htn::{Improvement, MethodSemantics, Problem, Solution};
use htn_support::delivery::jumps::Jumps;

struct World {
    problem: Problem,
    geometry: Vec<(Sym, Sym)>,
    r1: Sym,
    c: Sym,
}

/// The scenario of `tests/delivery.rs`, with the hand-written domain (untyped ids).
fn hand_world(unordered: bool, r2_at_a: bool) -> World {
    let w = hand::scenario(unordered, r2_at_a);
    World { problem: w.problem, geometry: w.geometry, r1: w.r1, c: w.c }
}

/// The same world with the macro domain, built with its typed items.
fn macro_world(unordered: bool, r2_at_a: bool) -> World {
    use macros::*;
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Robot>("r1").unwrap();
    let r2 = b.add_object::<Robot>("r2").unwrap();
    let depot = b.add_object::<Place>("depot").unwrap();
    let a = b.add_object::<Place>("a").unwrap();
    let pb = b.add_object::<Place>("b").unwrap();
    let c = b.add_object::<Place>("c").unwrap();
    let p1 = b.add_object::<Package>("p1").unwrap();
    let p2 = b.add_object::<Package>("p2").unwrap();
    b.add_fact(free(r1)).unwrap();
    b.add_fact(free(r2)).unwrap();
    b.add_fact(express(r1)).unwrap();
    b.add_fact(package_at(p1, a)).unwrap();
    b.add_fact(package_at(p2, a)).unwrap();
    b.add_task(deliver(p1, pb)).unwrap();
    b.add_task(deliver(p2, c)).unwrap();
    b.unordered(unordered);
    let geometry = vec![(r1.sym(), depot.sym()), (r2.sym(), if r2_at_a { a } else { depot }.sym())];
    World { problem: b.build(), geometry, r1: r1.sym(), c: c.sym() }
}

fn refusing_r1_at_c(w: &World) -> Jumps {
    Jumps { refused: [(w.r1, w.c)].into_iter().collect(), ..Jumps::default() }
}

/// What must agree: the plan, its cost and length, and what the search did.
fn summary(w: &World, s: &Result<Solution<(Sym, Sym)>, htn::Failure>) -> String {
    match s {
        Ok(s) => {
            let mut stats = s.stats.clone();
            stats.elapsed = Default::default();
            format!(
                "{}cost {} length {}\n{stats:?}",
                s.plan.display(&w.problem.objects),
                s.plan.cost(),
                s.plan.length()
            )
        }
        Err(f) => {
            let mut stats = f.stats.clone();
            stats.elapsed = Default::default();
            format!("{f}\n{stats:?}")
        }
    }
}

fn same_plans(unordered: bool, r2_at_a: bool, refuse: bool, config: SearchConfig) -> String {
    let run = |w: &World| {
        let planner = if refuse { refusing_r1_at_c(w) } else { Jumps::default() };
        let result = Planner::new(planner).with_config(config.clone()).plan(&w.problem, w.geometry.clone());
        summary(w, &result)
    };
    let (h, m) = (hand_world(unordered, r2_at_a), macro_world(unordered, r2_at_a));
    let (hand, macros) = (run(&h), run(&m));
    assert_eq!(hand, macros, "the macro domain must plan exactly like the hand-written one");
    macros
}

#[test]
fn the_schemas_agree() {
    let (h, m) = (&hand::SCHEMA, &macros::SCHEMA);
    assert_eq!(h.name, m.name);
    assert_eq!(format!("{:?}", h.types), format!("{:?}", m.types));
    assert_eq!(format!("{:?}", h.predicates), format!("{:?}", m.predicates));
    let names = |d: &Domain| d.tasks.iter().map(|t| (t.name, t.params)).collect::<Vec<_>>();
    assert_eq!(names(&hand::DOMAIN), names(&macros::DOMAIN));
}

#[test]
fn backtracking_over_refused_geometry_gives_the_same_plan() {
    let out = same_plans(true, false, true, SearchConfig::default());
    assert!(out.starts_with("(pick r1 p1 a)\n(drop r1 p1 b)\n(pick r2 p2 a)\n(drop r2 p2 c)\n"), "{out}");
}

#[test]
fn symbolic_planning_gives_the_same_plan() {
    let out = same_plans(true, false, false, SearchConfig::default());
    assert!(out.starts_with("(pick r1 p1 a)\n(drop r1 p1 b)\n(pick r1 p2 a)\n(drop r1 p2 c)\n"), "{out}");
}

#[test]
fn ordered_tasks_give_the_same_plan() {
    same_plans(false, false, true, SearchConfig::default());
}

#[test]
fn first_applicable_semantics_fails_the_same_way() {
    let config = SearchConfig::default().with_methods(MethodSemantics::FirstApplicable);
    let out = same_plans(false, false, true, config);
    assert!(out.contains("no plan exists") && out.contains("(drop r1 p2 c)"), "{out}");
}

#[test]
fn branch_and_bound_finds_the_same_cheaper_plan() {
    let config = SearchConfig::default().with_improvement(Improvement::BranchAndBound);
    let out = same_plans(true, true, false, config);
    assert!(out.contains("cost 7"), "{out}");
}

#[test]
fn node_limits_stop_both_at_the_same_point() {
    let config = SearchConfig::default().with_node_limit(3);
    let out = same_plans(true, false, true, config);
    assert!(out.contains("node limit"), "{out}");
}

#[test]
fn a_symbolic_dead_end_is_explained_the_same_way() {
    let strip = |mut w: World, free: PredId, robots: [Sym; 2]| {
        let mut state = w.problem.state.clone();
        for r in robots {
            state.remove(free, &[r]);
        }
        w.problem.state = state;
        let f = Planner::new(NoGeometry).plan(&w.problem, ()).unwrap_err();
        format!("{f}")
    };
    let h = hand_world(true, false);
    let hr = [h.problem.objects.get("r1").unwrap(), h.problem.objects.get("r2").unwrap()];
    let m = macro_world(true, false);
    let mr = [m.problem.objects.get("r1").unwrap(), m.problem.objects.get("r2").unwrap()];
    let (hand_text, macro_text) = (strip(h, hand::FREE, hr), strip(m, macros::free::ID, mr));
    assert_eq!(hand_text, macro_text);
    assert!(macro_text.contains("`carry`"), "{macro_text}");
}

#[test]
fn typed_problems_refuse_nothing_the_compiler_accepted() {
    use macros::*;
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let r1 = b.add_object::<Robot>("r1").unwrap();
    // Untyped calls are still checked at run time.
    let a = b.add_object::<Place>("a").unwrap();
    let err = b.task(deliver::DEF, &[r1.sym(), a.sym()]).unwrap_err();
    assert_eq!(err.to_string(), "argument 1 of `deliver` must be a `package`, but `r1` is a `robot`");
    // The typed ones cannot go wrong: `deliver(r1, a)` does not compile.
    let p = b.add_object::<Package>("p").unwrap();
    b.add_task(deliver(p, a)).unwrap();
    assert_eq!(deliver(p, a).task().display(b.objects()).to_string(), "(deliver p a)");
}

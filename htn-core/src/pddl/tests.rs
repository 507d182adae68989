//! Tests of the PDDL reader: the IPC-2002 Rovers set, and every error kind at
//! its exact position.

use std::path::PathBuf;

use super::*;

/// The shared Rovers benchmark directory, or `None` (with a note) when absent.
fn rovers_dir() -> Option<PathBuf> {
    let root = env!("CARGO_MANIFEST_DIR");
    // From htn-core (`main/htn-core`), `shared/` is two levels up; the second
    // candidate serves a crate placed directly beside `shared/`.
    for rel in ["/../../shared/benchmarks/rovers-ipc2002", "/../shared/benchmarks/rovers-ipc2002"] {
        let dir = PathBuf::from(format!("{root}{rel}"));
        if dir.join("domain.pddl").is_file() {
            return Some(dir);
        }
    }
    eprintln!("note: shared/benchmarks/rovers-ipc2002 not found; skipping the benchmark test");
    None
}

#[test]
fn parses_and_checks_all_rovers_problems() {
    let Some(dir) = rovers_dir() else { return };
    let domain = load_domain(dir.join("domain.pddl")).unwrap();
    assert_eq!(domain.name, "rover");
    assert_eq!(domain.types.len(), 7);
    assert_eq!(domain.predicates.len(), 25);
    assert_eq!(domain.actions.len(), 9);
    let nav = domain.action("navigate").unwrap();
    assert_eq!(nav.params.len(), 3);
    assert_eq!(nav.precondition.len(), 4);
    assert_eq!(nav.add.len(), 1);
    assert_eq!(nav.del.len(), 1);
    assert_eq!(nav.del[0].predicate, "at");
    assert_eq!(nav.span, Span { line: 34, col: 1 });
    for i in 1..=20 {
        let path = dir.join(format!("p{i:02}.pddl"));
        let p = load_problem(&path, &domain).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.domain.name, "rover");
        assert!(!p.init.is_empty() && !p.goal.is_empty(), "{}", path.display());
        assert!(p.goal.iter().all(|g| g.positive));
    }
    let p01 = load_problem(dir.join("p01.pddl"), &domain).unwrap();
    assert_eq!(p01.name, "roverprob1234");
    assert_eq!(p01.objects.len(), 13);
    assert_eq!(p01.objects[0].name, "general");
    assert_eq!(p01.objects[0].ty, "lander");
    assert_eq!(p01.init.len(), 45);
    assert_eq!(p01.goal.len(), 3);
    assert_eq!(p01.goal[0].atom.predicate, "communicated_soil_data");
    assert_eq!(p01.goal[0].span, Span { line: 60, col: 1 });
}

const DOMAIN: &str = "\
(define (domain Mini)
  (:requirements :strips :typing)
  (:types rover waypoint - object camera)
  (:constants base - waypoint)
  (:predicates (at ?r - rover ?w - waypoint) (link ?a ?b - waypoint) (ready))
  (:action move
    :parameters (?r - rover ?from ?to - waypoint)
    :precondition (and (at ?r ?from) (link ?from ?to) (not (at ?r ?to)))
    :effect (and (not (at ?r ?from)) (at ?r ?to))))
";

fn domain() -> Domain {
    let d = parse_domain(DOMAIN).unwrap();
    d.check().unwrap();
    d
}

/// Parses `problem` and checks it against the mini domain; returns the error.
fn problem_err(problem: &str) -> PddlError {
    match parse_problem(problem) {
        Err(e) => e,
        Ok(p) => p.check(&domain()).expect_err("expected an error"),
    }
}

fn at(e: &PddlError) -> (u32, u32) {
    (e.line(), e.column())
}

#[test]
fn mini_domain_shape() {
    let d = domain();
    assert_eq!(d.name, "mini");
    assert_eq!(d.types[2].name, "camera");
    assert_eq!(d.types[2].parent, OBJECT);
    assert_eq!(d.constants[0].ty, "waypoint");
    let mv = d.action("move").unwrap();
    assert_eq!(mv.params[2].name, "?to");
    assert_eq!(mv.params[2].ty, "waypoint");
    assert!(!mv.precondition[2].positive);
    assert_eq!(mv.precondition[2].span, Span { line: 8, col: 55 });
    assert_eq!(mv.precondition[2].atom.span, Span { line: 8, col: 60 });
    assert_eq!(mv.del[0].args[1].span, Span { line: 9, col: 30 });
}

const GOOD: &str = "\
(define (problem p) (:domain mini)
 (:objects r1 - rover w1 w2 - waypoint)
 (:init (at r1 w1) (link w1 w2) (ready))
 (:goal (and (at r1 w2) (not (at r1 w1)))))
";

#[test]
fn good_problem_passes_and_keeps_negative_goals() {
    let p = parse_problem(GOOD).unwrap();
    p.check(&domain()).unwrap();
    assert_eq!(p.goal.len(), 2);
    assert!(!p.goal[1].positive);
    assert_eq!(p.goal[1].span, Span { line: 4, col: 25 });
    assert_eq!(p.object_type(&domain(), "base"), Some("waypoint"));
}

#[test]
fn misspelt_section_suggests_the_right_one() {
    let e = problem_err("(define (problem p) (:domain mini)\n (:object r1 - rover)\n (:init) (:goal (and)))");
    assert_eq!(at(&e), (2, 2));
    assert!(e.to_string().starts_with("line 2, column 2: expected `(:objects`, found `(:object`"), "{e}");
    let e = e.with_file("p01.pddl");
    assert!(e.to_string().starts_with("p01.pddl:2:2: expected `(:objects`"), "{e}");
}

#[test]
fn unknown_predicate() {
    let e = problem_err(&GOOD.replace("(ready)", "(redy)"));
    assert_eq!(at(&e), (3, 33));
    assert_eq!(
        *e.kind,
        PddlErrorKind::UnknownPredicate { name: "redy".into(), suggestion: Some("ready".into()) }
    );
}

#[test]
fn wrong_arity() {
    let e = problem_err(&GOOD.replace("(link w1 w2)", "(link w1)"));
    assert_eq!(at(&e), (3, 20));
    assert_eq!(
        *e.kind,
        PddlErrorKind::WrongArity {
            predicate: "link".into(),
            expected: 2,
            found: 1,
            declared: Span { line: 5, col: 46 }
        }
    );
}

#[test]
fn unknown_object() {
    let e = problem_err(&GOOD.replace("(at r1 w2)", "(at r1 w3)"));
    assert_eq!(at(&e), (4, 21));
    assert!(matches!(&*e.kind, PddlErrorKind::UnknownObject { name, .. } if name == "w3"));
}

#[test]
fn wrong_type() {
    let e = problem_err(&GOOD.replace("(at r1 w1)", "(at w1 w1)"));
    assert_eq!(at(&e), (3, 13));
    assert_eq!(
        *e.kind,
        PddlErrorKind::WrongType {
            name: "w1".into(),
            found: "waypoint".into(),
            predicate: "at".into(),
            position: 1,
            expected: "rover".into()
        }
    );
    assert!(e.to_string().contains("argument 1 of `at` must be of type `rover`"));
}

#[test]
fn unknown_type() {
    let e = problem_err(&GOOD.replace("r1 - rover", "r1 - robot"));
    assert_eq!(at(&e), (2, 17));
    assert!(matches!(&*e.kind, PddlErrorKind::UnknownType { name, .. } if name == "robot"));
}

#[test]
fn duplicate_object_and_clash_with_constant() {
    let e = problem_err(&GOOD.replace("w1 w2 - waypoint", "w1 w2 - waypoint w1 - rover"));
    assert_eq!(at(&e), (2, 40));
    assert_eq!(
        *e.kind,
        PddlErrorKind::Duplicate { what: "object", name: "w1".into(), first: Span { line: 2, col: 23 } }
    );
    let e = problem_err(&GOOD.replace("w1 w2 - waypoint", "w1 w2 base - waypoint"));
    assert_eq!(at(&e), (2, 29));
}

#[test]
fn domain_mismatch() {
    let e = problem_err(&GOOD.replace("(:domain mini)", "(:domain other)"));
    assert_eq!(at(&e), (1, 30));
    assert!(matches!(*e.kind, PddlErrorKind::DomainMismatch { .. }));
}

#[test]
fn check_all_reports_every_error_in_order() {
    let p = parse_problem(&GOOD.replace("(ready)", "(redy)").replace("(at r1 w2)", "(at r1 w3)")).unwrap();
    let errs = p.check_all(&domain());
    assert_eq!(errs.iter().map(at).collect::<Vec<_>>(), vec![(3, 33), (4, 21)]);
}

#[test]
fn syntax_errors_have_positions() {
    // Unclosed: points at the `(` of `(:init`.
    let e = problem_err("(define (problem p) (:domain mini)\n (:init (at r1 w1)\n (:goal (and)))");
    assert_eq!(
        (at(&e), &*e.kind),
        ((2, 2), &PddlErrorKind::UnclosedBefore { next: Span { line: 3, col: 2 } })
    );
    // Missing goal section: at the closing `)` of the define.
    let e = problem_err("(define (problem p) (:domain mini)\n (:init))");
    assert_eq!(at(&e), (2, 9));
    assert!(e.to_string().contains("expected `(:goal`, found `)`"), "{e}");
    // A variable in a problem.
    let e = problem_err("(define (problem p) (:domain mini)\n (:init (at ?r w1)) (:goal (and)))");
    assert_eq!(at(&e), (2, 13));
    // A domain file given as a problem.
    let e = parse_problem(DOMAIN).unwrap_err();
    assert_eq!(at(&e), (1, 10));
    assert!(e.to_string().contains("this is a domain file"), "{e}");
    // Misspelt action keyword.
    let e = parse_domain(&DOMAIN.replace(":effect", ":efect")).unwrap_err();
    assert_eq!(at(&e), (9, 5));
    assert!(e.to_string().contains("did you mean `:effect`?"), "{e}");
    // Typed list ending in `-`.
    let e = problem_err("(define (problem p) (:domain mini)\n (:objects r1 -) (:init) (:goal (and)))");
    assert_eq!(at(&e), (2, 15));
}

#[test]
fn unsupported_features_are_named() {
    let e = parse_domain(&DOMAIN.replace(":strips :typing", ":adl")).unwrap_err();
    assert_eq!(at(&e), (2, 18));
    assert!(matches!(&*e.kind, PddlErrorKind::Unsupported { feature, .. } if feature == "`:adl`"));
    let e = parse_domain(&DOMAIN.replace("(link ?from ?to)", "(= ?from ?to)")).unwrap_err();
    assert_eq!(at(&e), (8, 38));
    assert!(e.to_string().contains("unsupported PDDL feature `(=`"), "{e}");
    let e = parse_domain(&DOMAIN.replace("(and (at ?r ?from)", "(or (at ?r ?from)")).unwrap_err();
    assert_eq!(at(&e), (8, 19));
    let e = problem_err(&GOOD.replace("(ready))", "(ready))\n (:constraints (always (ready)))"));
    assert_eq!(at(&e), (4, 2));
    assert!(matches!(*e.kind, PddlErrorKind::Unsupported { .. }));
}

#[test]
fn domain_check_errors() {
    let e = parse_domain(&DOMAIN.replace("(link ?from ?to) (not", "(link ?from ?x) (not"))
        .unwrap()
        .check()
        .unwrap_err();
    assert_eq!(at(&e), (8, 50));
    assert!(matches!(*e.kind, PddlErrorKind::UnknownVariable { .. }));
    let e = parse_domain(&DOMAIN.replace("(at ?r ?to))", "(at ?to ?to))")).unwrap().check().unwrap_err();
    assert_eq!(at(&e), (8, 64));
    assert!(matches!(*e.kind, PddlErrorKind::WrongType { .. }));
    let e = parse_domain(&DOMAIN.replace("(ready))", "(ready) (at ?x))")).unwrap().check().unwrap_err();
    assert_eq!(at(&e), (5, 78));
    assert!(matches!(*e.kind, PddlErrorKind::Duplicate { what: "predicate", .. }));
    let e = parse_domain(&DOMAIN.replace("?to - waypoint)", "?to - place)")).unwrap().check().unwrap_err();
    assert_eq!(at(&e), (7, 41));
    assert!(matches!(*e.kind, PddlErrorKind::UnknownType { .. }));
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let e = load_domain("/nonexistent/domain.pddl").unwrap_err();
    assert!(matches!(*e.kind, PddlErrorKind::Io { .. }));
    assert!(e.to_string().starts_with("/nonexistent/domain.pddl:1:1: cannot read"));
}

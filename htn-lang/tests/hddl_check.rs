//! The HDDL checks, one mistake per case, each with its exact message and position.

use htn_lang::hddl::{HddlDomain, parse_domain, parse_problem, types_meet};

/// A small domain every case edits in one place: a truck is a vehicle, `depot` a
/// constant place, `deliver` refined through `get_to` down to `drive`.
const DOMAIN: &str = "(define (domain yard)
  (:requirements :typing :hierarchy)
  (:types place vehicle - object truck - vehicle)
  (:constants depot - place)
  (:predicates (at ?v - vehicle ?p - place) (road ?a ?b - place))
  (:task deliver :parameters (?t - truck ?p - place))
  (:task get_to :parameters (?v - vehicle ?p - place))
  (:action drive :parameters (?v - vehicle ?a ?b - place)
    :precondition (and (at ?v ?a) (road ?a ?b))
    :effect (and (not (at ?v ?a)) (at ?v ?b)))
  (:method m_deliver :parameters (?t - truck ?p - place)
    :task (deliver ?t ?p)
    :ordered-subtasks (get_to ?t ?p))
  (:method m_get_to :parameters (?v - vehicle ?a ?p - place)
    :task (get_to ?v ?p)
    :precondition (and (at ?v ?a) (road ?a ?p))
    :ordered-subtasks (drive ?v ?a ?p))
  (:method m_home :parameters (?v - vehicle ?a - place)
    :task (get_to ?v depot)
    :precondition (and (at ?v ?a) (road ?a depot))
    :ordered-subtasks (drive ?v ?a depot)))";

fn domain(text: &str) -> HddlDomain {
    parse_domain(text).unwrap_or_else(|e| panic!("the domain does not parse: {e}"))
}

/// The check's error on the domain with `from` replaced by `to` (once), as
/// `line:col: message`.
fn refusal(from: &str, to: &str) -> String {
    assert_eq!(DOMAIN.matches(from).count(), 1, "`{from}` must occur once in the domain");
    let d = domain(&DOMAIN.replacen(from, to, 1));
    let e = d.check().expect_err("the edited domain must be refused");
    format!("{}:{}: {}", e.span.line, e.span.col, e.kind)
}

#[test]
fn the_domain_checks_and_its_signatures_are_declared_ones() {
    let d = domain(DOMAIN);
    d.check().expect("the domain is valid");
    assert_eq!(d.task("get_to").map(|t| t.name.as_str()), Some("get_to"));
    assert!(d.task("drive").is_none(), "an action is no abstract task");
    let (types, at) = d.signature("deliver").expect("a task's signature");
    assert_eq!((types, at.line), (vec!["truck", "place"], 6));
    let (types, at) = d.signature("drive").expect("an action's signature");
    assert_eq!((types, at.line), (vec!["vehicle", "place", "place"], 8));
    assert!(d.signature("fly").is_none());
}

#[test]
fn types_meet_either_way_round_but_not_across() {
    let d = domain(DOMAIN);
    assert!(types_meet(&d.pddl, "truck", "vehicle"));
    assert!(types_meet(&d.pddl, "vehicle", "truck"));
    assert!(types_meet(&d.pddl, "place", "place"));
    assert!(!types_meet(&d.pddl, "truck", "place"));
}

#[test]
fn a_task_over_an_unknown_type() {
    assert_eq!(
        refusal("(:task get_to :parameters (?v - vehicle", "(:task get_to :parameters (?v - vehicel"),
        "7:35: unknown type `vehicel`: declare it in the domain's `(:types ...)`"
    );
}

#[test]
fn a_task_declared_twice_or_named_as_an_action() {
    assert_eq!(
        refusal("(:task get_to :parameters", "(:task deliver :parameters"),
        "7:3: duplicate task or action `deliver` (first declared at line 6, column 3): remove or rename one"
    );
    assert_eq!(
        refusal(
            "(:task get_to :parameters (?v - vehicle ?p - place))",
            "(:task drive :parameters (?v - vehicle ?p - place))"
        ),
        "7:3: duplicate task or action `drive` (first declared at line 8, column 3): remove or rename one"
    );
}

#[test]
fn a_method_declared_twice_or_with_a_parameter_twice() {
    assert_eq!(
        refusal("(:method m_home", "(:method m_deliver"),
        "18:3: duplicate method `m_deliver` (first declared at line 11, column 3): remove or rename one"
    );
    assert_eq!(
        refusal(
            "(:method m_home :parameters (?v - vehicle ?a - place)",
            "(:method m_home :parameters (?v - vehicle ?v - place)"
        ),
        "18:45: duplicate parameter `?v` (first declared at line 18, column 32): remove or rename one"
    );
}

#[test]
fn a_method_parameter_of_an_unknown_type_gets_a_suggestion() {
    assert_eq!(
        refusal("(:method m_home :parameters (?v - vehicle", "(:method m_home :parameters (?v - vehicel"),
        "18:37: unknown type `vehicel`: declare it in the domain's `(:types ...)`; did you mean `vehicle`?"
    );
}

#[test]
fn a_method_refining_an_unknown_task_or_an_action() {
    assert_eq!(
        refusal(":task (deliver ?t ?p)", ":task (delivr ?t ?p)"),
        "12:11: method `m_deliver` refines unknown task `delivr`; did you mean `deliver`?"
    );
    assert_eq!(
        refusal(":task (deliver ?t ?p)", ":task (drive ?t ?p ?p)"),
        "12:11: method `m_deliver` refines unknown task `drive`; it is an action: a method refines an abstract task `(:task ...)`"
    );
}

#[test]
fn arities_of_the_refined_task_of_subtasks_and_of_preconditions() {
    assert_eq!(
        refusal(":ordered-subtasks (get_to ?t ?p))", ":ordered-subtasks (get_to ?t))"),
        "13:23: `get_to` takes 2 argument(s), found 1: give it 2 (it is declared at line 7, column 3)"
    );
    assert_eq!(
        refusal(":task (deliver ?t ?p)", ":task (deliver ?t ?p ?p)"),
        "12:11: `deliver` takes 2 argument(s), found 3: give it 2 (it is declared at line 6, column 3)"
    );
    assert_eq!(
        refusal(
            ":precondition (and (at ?v ?a) (road ?a depot))",
            ":precondition (and (at ?v) (road ?a depot))"
        ),
        "20:24: `at` takes 2 argument(s), found 1: give it 2 (it is declared at line 5, column 16)"
    );
}

#[test]
fn argument_types_are_checked_at_their_position() {
    // The second argument: the position said is 2.
    assert_eq!(
        refusal(":ordered-subtasks (drive ?v ?a ?p))", ":ordered-subtasks (drive ?v ?v ?p))"),
        "17:33: `?v` is of type `vehicle` but argument 2 of `drive` must be of type `place`: pass an object of type `place` (or of a subtype)"
    );
    // A vehicle where a truck is expected meets it (the narrower type is checked when
    // the method runs); a place does not.
    let d = domain(&DOMAIN.replacen(
        ":ordered-subtasks (get_to ?t ?p))",
        ":ordered-subtasks (get_to ?t depot))",
        1,
    ));
    d.check().expect("a constant of the right type");
    assert_eq!(
        refusal(":ordered-subtasks (get_to ?t ?p))", ":ordered-subtasks (get_to ?p ?t))"),
        "13:31: `?p` is of type `place` but argument 1 of `get_to` must be of type `vehicle`: pass an object of type `vehicle` (or of a subtype)"
    );
}

#[test]
fn unknown_variables_and_constants() {
    assert_eq!(
        refusal(":ordered-subtasks (get_to ?t ?p))", ":ordered-subtasks (get_to ?t ?q))"),
        "13:34: unknown variable `?q` in method `m_deliver`: add it to `:parameters`"
    );
    assert_eq!(
        refusal(":ordered-subtasks (drive ?v ?a depot)))", ":ordered-subtasks (drive ?v ?a dpot)))"),
        "21:36: unknown object `dpot`: declare it in `(:objects ...)`; did you mean `depot`?"
    );
}

#[test]
fn a_problem_is_checked_against_the_domain_but_not_its_name() {
    let d = domain(DOMAIN);
    let problem = |init: &str| {
        parse_problem(&format!(
            "(define (problem p) (:domain another_name)
  (:objects t1 - truck a b - place)
  (:htn :ordered-subtasks (deliver t1 b))
  (:init {init}))"
        ))
        .expect("the problem parses")
    };
    problem("(at t1 a) (road a b)").check(&d).expect("another domain name is read, as pandaPIparser does");
    let e = problem("(at t1 a) (road a c)").check(&d).expect_err("an unknown object");
    assert_eq!(
        format!("{}:{}: {}", e.span.line, e.span.col, e.kind),
        "4:28: unknown object `c`: declare it in `(:objects ...)`"
    );
}

#[test]
fn quantified_preconditions_are_checked_inside() {
    let pre = ":precondition (and (at ?v ?a) (road ?a ?p))";
    let with = |formula: &str| format!(":precondition (and (at ?v ?a) (road ?a ?p) {formula})");
    // Well formed: a quantifier's variable hides nothing and is typed.
    let d = domain(&DOMAIN.replacen(pre, &with("(forall (?x - place) (not (road ?x ?a)))"), 1));
    d.check().expect("a valid quantified precondition");
    assert_eq!(
        refusal(pre, &with("(forall (?x - plac) (road ?x ?p))")),
        "16:62: unknown type `plac` of `?x`; did you mean `place`?"
    );
    assert_eq!(
        refusal(pre, &with("(exists (?x - place) (raod ?x ?p))")),
        "16:69: unknown predicate `raod`: declare it in the domain's `(:predicates ...)`"
    );
    assert_eq!(
        refusal(pre, &with("(or (at ?v ?a) (imply (road ?a ?p) (at ?p ?v)))")),
        "16:87: `?p` is of type `place` but argument 1 of `at` must be of type `vehicle`: pass an object of type `vehicle` (or of a subtype)"
    );
}

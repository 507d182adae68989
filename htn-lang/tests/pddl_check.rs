//! The PDDL checks' did-you-means and constants, each with its exact message.

use htn_lang::pddl::{Domain, parse_domain, parse_problem};

/// A domain that uses its constant `base` in an action.
const DOMAIN: &str = "(define (domain rovers)
  (:requirements :strips :typing)
  (:types rover waypoint - object)
  (:constants base - waypoint)
  (:predicates (at ?r - rover ?w - waypoint) (home ?r - rover))
  (:action go_home :parameters (?r - rover ?w - waypoint)
    :precondition (at ?r ?w)
    :effect (and (not (at ?r ?w)) (at ?r base) (home ?r))))";

fn domain(text: &str) -> Domain {
    parse_domain(text).unwrap_or_else(|e| panic!("the domain does not parse: {e}"))
}

/// The first error of the domain with `from` replaced by `to`, as `line:col: message`.
fn refusal(from: &str, to: &str) -> String {
    assert_eq!(DOMAIN.matches(from).count(), 1, "`{from}` must occur once in the domain");
    let e = domain(&DOMAIN.replacen(from, to, 1)).check().expect_err("the edited domain must be refused");
    format!("{}:{}: {}", e.span.line, e.span.col, e.kind)
}

#[test]
fn a_constant_used_in_an_action_is_known() {
    domain(DOMAIN).check().expect("`base` is a declared constant");
}

#[test]
fn unknown_names_in_a_domain_get_the_closest_known_one() {
    assert_eq!(
        refusal("(at ?r base)", "(at ?r bse)"),
        "8:42: unknown object `bse`: declare it in `(:objects ...)`; did you mean `base`?"
    );
    assert_eq!(
        refusal("(home ?r - rover)", "(home ?r - rovr)"),
        "5:57: unknown type `rovr`: declare it in the domain's `(:types ...)`; did you mean `rover`?"
    );
    // `object` is a type name too.
    assert_eq!(
        refusal("(home ?r - rover)", "(home ?r - objet)"),
        "5:57: unknown type `objet`: declare it in the domain's `(:types ...)`; did you mean `object`?"
    );
}

#[test]
fn unknown_objects_in_a_problem_get_the_closest_known_one() {
    let d = domain(DOMAIN);
    let p = parse_problem(
        "(define (problem p) (:domain rovers)
  (:objects curiosity - rover w1 w2 - waypoint)
  (:init (at curiosity w1))
  (:goal (home curiosty)))",
    )
    .expect("the problem parses");
    let e = p.check(&d).expect_err("a misspelt object");
    assert_eq!(
        format!("{}:{}: {}", e.span.line, e.span.col, e.kind),
        "4:16: unknown object `curiosty`: declare it in `(:objects ...)`; did you mean `curiosity`?"
    );
}

//! The checker on constraints and preconditions written as users write them.

use proc_macro2::{Span, TokenStream};
use quote::quote;
use syn::Ident;

use super::*;
use crate::ast;
use crate::ctxt::Errors;

fn scope(names: &[&str]) -> Scope {
    Scope::new(names.iter().map(|n| Ident::new(n, Span::call_site())).collect())
}

fn messages(errors: Errors) -> Vec<String> {
    match errors.finish() {
        Ok(()) => Vec::new(),
        Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
    }
}

fn check_constraint(tokens: TokenStream, section: Section) -> (Option<C>, Vec<String>) {
    let c: ast::Constraint = syn::parse2(tokens).unwrap();
    let mut errors = Errors::new();
    let out = constraint(&mut errors, &scope(&["r", "o"]), &c, section);
    (out, messages(errors))
}

#[test]
fn preconditions_bind_left_to_right() {
    let pre: Vec<ast::Literal> = vec![
        syn::parse2(quote!(has(r, c))).unwrap(),
        syn::parse2(quote!(at(c, w, w))).unwrap(),
        syn::parse2(quote!(!busy(c, _))).unwrap(),
    ];
    let mut errors = Errors::new();
    let mut s = scope(&["r"]);
    let lits = preconditions(&mut errors, &mut s, &pre);
    assert!(messages(errors).is_empty());
    let names: Vec<String> = s.vars().iter().map(|v| v.to_string()).collect();
    assert_eq!(names, ["r", "c", "w"]);
    let Lit::Atom { terms, .. } = &lits[1] else { panic!() };
    assert!(matches!(&terms[..], [Term::Bound(_), Term::Bind(_, 2), Term::Same(_, 1)]));
}

#[test]
fn negation_binds_nothing() {
    let pre: Vec<ast::Literal> = vec![syn::parse2(quote!(!at(r, w))).unwrap()];
    let mut errors = Errors::new();
    preconditions(&mut errors, &mut scope(&["r"]), &pre);
    assert!(messages(errors)[0].contains("negated literal binds no variable"));
}

#[test]
fn the_design_cards_constraints_check() {
    let (c, e) = check_constraint(quote!(distance(r.pos, o.pos) in 10.0..=20.0), Section::Attitude);
    assert!(e.is_empty(), "{e:?}");
    assert!(matches!(c, Some(C::Within { lo: Some(Num::Lit(10.0)), hi: Some(Num::Lit(20.0)), .. })));
    let (c, e) = check_constraint(quote!(angle(r.pos, o.pos, r.heading) == 90 deg), Section::Attitude);
    assert!(e.is_empty(), "{e:?}");
    let Some(C::Around { value: Num::Lit(v), tolerance: None, .. }) = c else { panic!() };
    assert!((v - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    let (c, e) = check_constraint(quote!(r.speed == r.max_speed), Section::Attitude);
    assert!(e.is_empty() && matches!(c, Some(C::Equals { .. })));
    let (c, e) = check_constraint(quote!(duration(10.0 s)), Section::Behaviour);
    assert!(e.is_empty() && matches!(c, Some(C::Duration(Num::Lit(10.0)))));
    let (_, e) = check_constraint(quote!(angle(r.pos, o.pos, r.heading) == 90deg + -1deg), Section::Attitude);
    assert!(e.is_empty(), "{e:?}");
}

#[test]
fn wrong_constraints_are_explained() {
    let cases = [
        (
            quote!(distance(r.pos, 10.0) <= 3.0),
            Section::Attitude,
            "must be a position like `o.pos`, found a number",
        ),
        (quote!(distance(r.pos, r.speed) <= 3.0), Section::Attitude, "found `r.speed`, a speed"),
        (quote!(angle(r.pos, o.pos, r.heading) == 90), Section::Attitude, "an angle needs a unit"),
        (quote!(distance(r.pos, o.pos) in 20.0..=10.0), Section::Attitude, "empty range"),
        (quote!(distance(r.pos, o.pos) in 10.0..20.0), Section::Attitude, "intervals are closed"),
        (quote!(r.poss == 1.0), Section::Attitude, "unknown property `poss` (did you mean `pos`?)"),
        (quote!(duration(10 s)), Section::Attitude, "move it to `behaviour:`"),
        (quote!(distance(r.pos, o.pos) <= 3.0), Section::Behaviour, "move this to `attitude:`"),
        (quote!(r.speed == 3 deg), Section::Attitude, "expected a speed"),
        (quote!(r.speed > 3.0), Section::Attitude, "use `>=`"),
        (quote!(distance(x.pos, o.pos) <= 3.0), Section::Attitude, "unbound variable `x`"),
        (quote!(r.speed == 1.0 furlong), Section::Attitude, "unknown unit `furlong`"),
        (quote!(constant(r.pos)), Section::Behaviour, "a position cannot stay constant"),
        (
            quote!(constant(distance(r.pos, o.pos))),
            Section::Behaviour,
            "the agent's own `heading` or `speed`",
        ),
        (quote!(constant(r.max_speed)), Section::Behaviour, "the agent's own `heading` or `speed`"),
        (quote!(r.max_speed <= 2.0), Section::Behaviour, "does not change while the action runs"),
        (quote!(duration(-1 s)), Section::Behaviour, "at least 0"),
        (quote!(r.speed <= -1.0), Section::Attitude, "a speed is at least 0"),
        (quote!(r.speed in -1.0..=2.0), Section::Behaviour, "a speed is at least 0"),
        (quote!(distance(r.pos, r.pos) <= 3.0), Section::Attitude, "is always 0"),
        (quote!(angle(r.pos, r.pos, r.heading) == 0 deg), Section::Attitude, "no bearing from itself"),
        (quote!(r.heading in -200 deg..=200 deg), Section::Attitude, "wider than 360 deg"),
        (quote!(angle(r.pos, o.pos, r.heading) == 0 deg +- 190 deg), Section::Attitude, "wider than 360 deg"),
    ];
    for (tokens, section, expected) in cases {
        let text = tokens.to_string();
        let (c, e) = check_constraint(tokens, section);
        assert!(c.is_none(), "{text}");
        assert!(e.iter().any(|m| m.contains(expected)), "{text}: {e:?}");
    }
}

#[test]
fn the_agent_is_the_robot_of_the_constraints() {
    let mut errors = Errors::new();
    let s = scope(&["o", "r"]);
    let c = [
        check_constraint(quote!(distance(o.pos, r.pos) <= 3.0), Section::Attitude).0.unwrap(),
        check_constraint(quote!(r.speed == r.max_speed), Section::Attitude).0.unwrap(),
    ];
    let (slot, name) = agent(&mut errors, &s, None, &c, Span::call_site()).unwrap();
    assert_eq!((slot, name.to_string().as_str()), (1, "r"));
    assert!(agent(&mut errors, &s, None, &[], Span::call_site()).is_none());
}

//! Compound conditions: what they mean and which variables each part sees.
//!
//! A compound condition binds nothing outside itself: the variables first seen in it
//! are its own (existential, as free variables of a PDDL condition under its
//! quantifier), visible to the parts after them in the same conjunction and nowhere
//! else. So a disjunct that is not taken leaves nothing bound, and a variable of a
//! quantifier used after it is unbound there (the usual error, at the use).

use syn::Ident;

use super::preconditions::{Lit, literal};
use super::scope::Scope;
use crate::ast::{Compound, Formula, Literal};
use crate::ctxt::Errors;

/// A checked compound condition.
pub enum Cond {
    /// Every literal holds for some binding of their new variables, left to right.
    All(Vec<Lit>),
    /// Some part holds.
    Any(Vec<Cond>),
    /// The part does not hold.
    Not(Box<Cond>),
    /// Every binding of the premise's new variables that satisfies it satisfies the
    /// conclusion (which sees those variables).
    Imply(Vec<Lit>, Box<Cond>),
    /// Every object of the type satisfies the body.
    Forall(Ident, Box<syn::Type>, Box<Cond>),
    /// Some object of the type satisfies the body.
    Exists(Ident, Box<syn::Type>, Box<Cond>),
}

/// Checks a compound condition in `scope` (which it leaves as it was).
pub fn compound(errors: &mut Errors, scope: &Scope, c: &Compound) -> Cond {
    let cond = formula(errors, scope, &c.formula);
    if c.not.is_some() { Cond::Not(Box::new(cond)) } else { cond }
}

/// The literals of a conjunction, each seeing the variables the earlier ones bind;
/// `scope` gains them.
fn conjunction(errors: &mut Errors, scope: &mut Scope, parts: &[&Literal]) -> Vec<Lit> {
    parts.iter().map(|p| literal(errors, scope, p)).collect()
}

/// One part of a disjunction or an implication: a conjunction of its own.
fn part(errors: &mut Errors, scope: &Scope, lit: &Literal) -> Cond {
    Cond::All(conjunction(errors, &mut scope.clone(), &[lit]))
}

fn formula(errors: &mut Errors, scope: &Scope, f: &Formula) -> Cond {
    match f {
        Formula::And(parts) => {
            Cond::All(conjunction(errors, &mut scope.clone(), &parts.iter().collect::<Vec<_>>()))
        }
        Formula::Or(parts) => Cond::Any(parts.iter().map(|p| part(errors, scope, p)).collect()),
        Formula::Imply(premise, conclusion) => {
            let mut inner = scope.clone();
            let premise = conjunction(errors, &mut inner, &[premise]);
            Cond::Imply(premise, Box::new(part(errors, &inner, conclusion)))
        }
        Formula::Forall { var, ty, body } | Formula::Exists { var, ty, body } => {
            let mut inner = scope.clone();
            inner.quantify(errors, var);
            let body = Cond::All(conjunction(errors, &mut inner, &body.iter().collect::<Vec<_>>()));
            if matches!(f, Formula::Forall { .. }) {
                Cond::Forall(var.clone(), Box::new(ty.clone()), Box::new(body))
            } else {
                Cond::Exists(var.clone(), Box::new(ty.clone()), Box::new(body))
            }
        }
    }
}

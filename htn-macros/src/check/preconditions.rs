//! Symbolic preconditions (binding new variables left to right) and subtask lists.

use proc_macro2::Span;
use syn::Ident;

use super::formulas::Cond;
use super::scope::{Scope, args, is_constant};
use crate::ast::{self, Arg, TaskItem};
use crate::ctxt::Errors;

/// What a literal says of one argument position.
#[derive(Clone)]
pub enum Term {
    Bound(Ident),
    /// A new variable, first seen here: its slot.
    Bind(Ident, usize),
    /// A new variable already bound at an earlier position of this literal.
    Same(Ident, usize),
    Any(Span),
}

/// A checked precondition.
pub enum Lit {
    Atom {
        not: bool,
        path: syn::Path,
        paren: Span,
        terms: Vec<Term>,
    },
    Compare {
        lhs: Ident,
        eq: bool,
        rhs: Ident,
    },
    /// A numeric comparison: the boolean expression reading fluents from `__s`.
    Numeric {
        test: proc_macro2::TokenStream,
        text: String,
    },
    /// A compound condition (`or(..)`, `forall(..)`, ..), binding nothing outside, and
    /// its text.
    Test {
        cond: Cond,
        text: String,
    },
}

/// A checked subtask list entry.
pub enum Task {
    Call { path: syn::Path, paren: Span, args: Vec<Ident> },
    Ordered(Vec<Task>),
    Unordered(Vec<Task>),
}

/// Checks a precondition, binding its new variables left to right.
pub fn preconditions(errors: &mut Errors, scope: &mut Scope, pre: &[ast::Literal]) -> Vec<Lit> {
    pre.iter().map(|lit| literal(errors, scope, lit)).collect()
}

/// Checks one literal, bringing the variables it binds into `scope`.
pub fn literal(errors: &mut Errors, scope: &mut Scope, lit: &ast::Literal) -> Lit {
    match lit {
        ast::Literal::Compare { lhs, eq, rhs } => {
            for v in [lhs, rhs] {
                if scope.slot(v).is_none() && !is_constant(v) {
                    errors.error(
                        v.span(),
                        format!(
                            "`{v}` is not bound here: `==` and `!=` compare variables bound by the parameters or by earlier literals ({})",
                            scope.names()
                        ),
                    );
                }
            }
            Lit::Compare { lhs: lhs.clone(), eq: *eq, rhs: rhs.clone() }
        }
        ast::Literal::Numeric(n) => {
            let test = super::numeric::comparison(errors, scope, &n.lhs, &n.op, &n.rhs);
            Lit::Numeric { test, text: n.text.clone() }
        }
        ast::Literal::Formula(c) => {
            Lit::Test { cond: super::formulas::compound(errors, scope, c), text: c.text.clone() }
        }
        ast::Literal::Atom { not, call } => {
            let mut terms: Vec<Term> = Vec::new();
            for arg in &call.args {
                let term = match arg {
                    Arg::Any(u) => Term::Any(u.span),
                    Arg::Var(v) => {
                        if scope.slot(v).is_some() || is_constant(v) {
                            Term::Bound(v.clone())
                        } else if let Some(pos) =
                            terms.iter().position(|t| matches!(t, Term::Bind(b, _) if b == v))
                        {
                            Term::Same(v.clone(), pos)
                        } else if not.is_some() {
                            errors.error(
                                v.span(),
                                format!("`{v}` is not bound here: a negated literal binds no variable; bind `{v}` in an earlier literal, or write `_` for \"any object\""),
                            );
                            Term::Any(v.span())
                        } else {
                            let slot =
                                scope.len() + terms.iter().filter(|t| matches!(t, Term::Bind(..))).count();
                            Term::Bind(v.clone(), slot)
                        }
                    }
                };
                terms.push(term);
            }
            for t in &terms {
                if let Term::Bind(v, _) = t {
                    scope.push(v.clone());
                }
            }
            Lit::Atom { not: not.is_some(), path: call.path.clone(), paren: call.paren.span.join(), terms }
        }
    }
}

/// Checks a subtask list.
pub fn tasks(errors: &mut Errors, scope: &Scope, items: &[TaskItem]) -> Vec<Task> {
    items
        .iter()
        .map(|item| match item {
            TaskItem::Task(call) => Task::Call {
                path: call.path.clone(),
                paren: call.paren.span.join(),
                args: args(errors, scope, call, "subtasks"),
            },
            TaskItem::Ordered(items) => Task::Ordered(tasks(errors, scope, items)),
            TaskItem::Unordered(items) => Task::Unordered(tasks(errors, scope, items)),
        })
        .collect()
}

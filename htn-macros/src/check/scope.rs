//! Variables in scope: parameters, the variables a precondition binds, and the checks
//! that a name is bound; decomposition labels.

use syn::Ident;

use crate::ast::{self, Arg, Call};
use htn_lang::did_you_mean::closest;

use crate::ctxt::Errors;

/// A variable in scope: its name and its slot in the binding row.
#[derive(Clone)]
pub struct Scope {
    vars: Vec<Ident>,
}

impl Scope {
    /// The scope of these variables, in slot order.
    pub fn new(vars: Vec<Ident>) -> Self {
        Scope { vars }
    }

    /// Brings a variable a precondition binds into scope, at the next slot.
    pub fn push(&mut self, var: Ident) {
        self.vars.push(var);
    }

    /// Brings the variable of a quantifier into scope, refusing a name already bound
    /// (it would hide the outer variable for the quantifier's body).
    pub fn quantify(&mut self, errors: &mut Errors, var: &Ident) {
        if self.slot(var).is_some() {
            errors.error(
                var.span(),
                format!("`{var}` is already bound here: a quantifier names a variable of its own; rename it"),
            );
        }
        self.push(var.clone());
    }

    /// The slot of a variable in scope.
    pub fn slot(&self, name: &Ident) -> Option<usize> {
        self.vars.iter().position(|v| v == name)
    }

    /// Variables per binding.
    pub fn len(&self) -> usize {
        self.vars.len()
    }

    /// The variables, in slot order.
    pub fn vars(&self) -> &[Ident] {
        &self.vars
    }

    /// The variables in scope, for messages: "`r`, `o`".
    pub fn names(&self) -> String {
        self.vars.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(", ")
    }
}

/// Checks that parameter names are distinct; returns the scope they open.
pub fn params(errors: &mut Errors, params: &[ast::Param]) -> Scope {
    let mut vars: Vec<Ident> = Vec::new();
    for p in params {
        if vars.contains(&p.name) {
            errors.error(
                p.name.span(),
                format!("parameter `{}` is declared twice; give each parameter its own name", p.name),
            );
        }
        vars.push(p.name.clone());
    }
    Scope::new(vars)
}

/// Whether `v` names a domain constant (`BASE`): a capital first, as Rust constants;
/// variables start with a lowercase letter or `_`.
pub fn is_constant(v: &Ident) -> bool {
    v.to_string().starts_with(|c: char| c.is_uppercase())
}

pub fn bound(errors: &mut Errors, scope: &Scope, v: &Ident, what: &str) -> bool {
    if scope.slot(v).is_some() || is_constant(v) {
        return true;
    }
    let hint = closest(
        &v.to_string(),
        scope.vars.iter().map(|s| s.to_string()).collect::<Vec<_>>().iter().map(String::as_str),
    )
    .map(|c| format!(" (did you mean `{c}`?)"))
    .unwrap_or_default();
    errors.error(
        v.span(),
        format!(
            "unbound variable `{v}` in {what}{hint}: no parameter and no earlier precondition binds it (bound here: {})",
            scope.names()
        ),
    );
    false
}

pub fn args(errors: &mut Errors, scope: &Scope, call: &Call, what: &str) -> Vec<Ident> {
    call.args
        .iter()
        .map(|a| match a {
            Arg::Var(v) => {
                bound(errors, scope, v, what);
                v.clone()
            }
            Arg::Any(u) => {
                errors.error(u.span, format!("`_` is not allowed in {what}: name a bound variable"));
                Ident::new("_", u.span)
            }
        })
        .collect()
}

/// Checks that decomposition labels are distinct.
pub fn labels(errors: &mut Errors, labels: &[&Ident]) {
    for (i, l) in labels.iter().enumerate() {
        if labels[..i].contains(l) {
            errors.error(
                l.span(),
                format!("decomposition `{l}` is defined twice; give each decomposition its own label"),
            );
        }
    }
}

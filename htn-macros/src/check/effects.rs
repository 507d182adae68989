//! Add and delete effects: atoms over bound variables only.

use proc_macro2::Span;
use syn::Ident;

use super::scope::{Scope, args};
use crate::ast::Call;
use crate::ctxt::Errors;

/// Checks effect atoms: every argument bound, no `_`.
pub fn effects(
    errors: &mut Errors,
    scope: &Scope,
    calls: &[Call],
    section: &str,
) -> Vec<(syn::Path, Span, Vec<Ident>)> {
    calls.iter().map(|c| (c.path.clone(), c.paren.span.join(), args(errors, scope, c, section))).collect()
}

//! Compound conditions as boolean expressions over the source `__s`: a conjunction is
//! the usual nested loops inside a labelled block that breaks out with `true` at the
//! first binding; quantifiers range over the objects of their type (see
//! `htn_core::dsl::forall`). They run only inside `Source::check`, so a replay of a
//! binding skips them.

use proc_macro2::{Span, TokenStream};
use quote::{quote, quote_spanned};
use syn::Lifetime;
use syn::spanned::Spanned;

use super::body::literal;
use crate::check::{Cond, Lit};

/// A fresh label for a block.
fn label(labels: &mut usize) -> Lifetime {
    *labels += 1;
    Lifetime::new(&format!("'__htn_t{labels}"), Span::call_site())
}

/// The literals `lits` around `inner` (what runs for each binding of them).
pub fn chain(lits: &[Lit], inner: TokenStream, labels: &mut usize) -> TokenStream {
    let mut code = inner;
    for (i, lit) in lits.iter().enumerate().rev() {
        code = literal(i, lit, code, false, labels);
    }
    code
}

/// Whether `cond` holds, as a `bool` expression.
pub fn test(cond: &Cond, labels: &mut usize) -> TokenStream {
    match cond {
        Cond::All(lits) => {
            let l = label(labels);
            let code = chain(lits, quote!(break #l true;), labels);
            quote!({ #l: { #code false } })
        }
        Cond::Any(parts) => {
            let parts = parts.iter().map(|p| test(p, labels));
            quote!((false #(|| #parts)*))
        }
        Cond::Not(inner) => {
            let inner = test(inner, labels);
            quote!((!#inner))
        }
        Cond::Imply(premise, conclusion) => {
            let l = label(labels);
            let conclusion = test(conclusion, labels);
            let code = chain(premise, quote!(if !#conclusion { break #l true; }), labels);
            quote!((!{ #l: { #code false } }))
        }
        Cond::Forall(var, ty, body) | Cond::Exists(var, ty, body) => {
            let body = test(body, labels);
            let f = if matches!(cond, Cond::Forall(..)) { quote!(forall) } else { quote!(exists) };
            quote_spanned!(ty.span()=> __htn::dsl::#f(__s, |#var: #ty| #body))
        }
    }
}

//! What explanations read: each literal as written, and a probe of the state through
//! the precondition function.

use proc_macro2::TokenStream;
use quote::quote;
use syn::Ident;

use crate::check::{Lit, Term};

/// A literal as the domain author wrote it, spacing normalised: `has(r, c)`,
/// `!visited(r, _)`, `from != to`.
fn literal_text(lit: &Lit) -> String {
    match lit {
        Lit::Numeric { text, .. } | Lit::Test { text, .. } => text.clone(),
        Lit::Compare { lhs, eq, rhs } => format!("{lhs} {} {rhs}", if *eq { "==" } else { "!=" }),
        Lit::Atom { not, path, terms, .. } => {
            let args: Vec<String> = terms
                .iter()
                .map(|t| match t {
                    Term::Bound(v) | Term::Bind(v, _) | Term::Same(v, _) => v.to_string(),
                    Term::Any(_) => "_".to_owned(),
                })
                .collect();
            format!("{}{}({})", if *not { "!" } else { "" }, crate::ast::path_text(path), args.join(", "))
        }
    }
}

/// The `literals` and `diagnose` fields of a definition whose precondition function is
/// `fn_name`: the texts, and a probe of the state through that same function.
pub fn diagnosis(name: &Ident, fn_name: &Ident, pre: &[Lit]) -> TokenStream {
    let texts = pre.iter().map(literal_text);
    quote! {
        literals: &[#(#texts),*],
        diagnose: ::core::option::Option::Some(|a, s| {
            let __p = __htn::dsl::Probe::new(s);
            #name::#fn_name(a, &__p, &mut __htn::dsl::Discard);
            __p.depth()
        }),
    }
}

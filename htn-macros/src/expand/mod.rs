//! Code generation for `domain!`, `operator!` and `method!`.
//!
//! Each task becomes a tuple struct (`pick(pub Robot, pub Package, pub Place)`: the typed
//! task constructor, so rustc checks every use of it) and, in an anonymous `const` block,
//! one generic precondition function per operator or decomposition (see
//! `htn_core::dsl`): nested loops over the state's indexes, binding variables left to
//! right, with the typed effects, constraints and subtasks at the innermost point. Every
//! user token is emitted exactly once, so each mistake rustc finds is reported once, at
//! the user's span.

mod body;
mod constraint;
mod diagnosis;
mod domain;
mod effects;
mod fallback;
mod formulas;
mod items;
mod method;
mod operator;
#[cfg(test)]
mod tests;
mod types;
mod variables;

use proc_macro2::TokenStream;
use quote::quote;
use syn::Ident;

use crate::ast::{Header, Methods, Operators};
use crate::ctxt::Errors;

/// The runtime, through the facade (users depend on `htn` only).
pub fn runtime() -> TokenStream {
    quote!(::htn::__private)
}

/// The name problems and plans use: `#[name = "..."]` or the identifier.
pub fn task_name(header: &Header) -> String {
    header.attrs.name.as_ref().map_or_else(|| header.name.unraw_string(), |n| n.value())
}

/// An identifier without its `r#`, as problems and plans name it.
pub trait Unraw {
    /// `r#type` -> `type`.
    fn unraw_string(&self) -> String;
}

impl Unraw for Ident {
    fn unraw_string(&self) -> String {
        let s = self.to_string();
        s.strip_prefix("r#").map(str::to_owned).unwrap_or(s)
    }
}

/// `items`, preceded by the `compile_error!`s of `errors`.
pub fn with_errors(errors: Errors, items: TokenStream) -> TokenStream {
    let errors = errors.finish().err().map(|e| e.to_compile_error());
    quote!(#errors #items)
}

/// `operator! { ... }`.
pub fn operators(input: TokenStream) -> TokenStream {
    match syn::parse2::<Operators>(input) {
        Ok(Operators(ops, syntax)) => {
            let items: TokenStream = ops.into_iter().map(operator::operator).collect();
            let outside = fallback::outside(syntax);
            quote!(#outside #items)
        }
        Err(e) => e.to_compile_error(),
    }
}

/// `domain! { ... }`.
pub fn domain(input: TokenStream) -> TokenStream {
    domain::domain(input)
}

/// `method! { ... }`.
pub fn methods(input: TokenStream) -> TokenStream {
    match syn::parse2::<Methods>(input) {
        Ok(Methods(ms, syntax)) => {
            let items: TokenStream = ms.into_iter().map(method::method).collect();
            let outside = fallback::outside(syntax);
            quote!(#outside #items)
        }
        Err(e) => e.to_compile_error(),
    }
}

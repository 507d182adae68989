//! What a definition with errors still emits: its typed struct and a definition that
//! never applies, so that the code using it compiles and one mistake gives one error
//! (the macro's), not a cascade of "cannot find" errors elsewhere.

use proc_macro2::TokenStream;
use quote::quote;

use super::items::task_items;
use super::{task_name, with_errors};
use crate::ast::{Header, Syntax};
use crate::ctxt::Errors;

/// The items of a task whose body has errors, and the errors. The body's predicates and
/// tasks (`names`) are named in a function never called, so that the imports they use
/// do not turn into warnings.
pub fn task(header: &Header, kind: &str, errors: Errors, names: &[&syn::Path]) -> TokenStream {
    let name = task_name(header);
    let def = quote! {
        __htn::TaskDef {
            name: #name,
            params: &__PARAMS,
            body: __htn::TaskBody::Method(__htn::MethodDef { decompositions: &[] }),
        }
    };
    with_errors(errors, task_items(header, kind, def, uses(names)))
}

/// A function never called that names `names`.
fn uses(names: &[&syn::Path]) -> TokenStream {
    quote! {
        #[allow(dead_code)]
        fn __htn_names() {
            #(let _ = #names;)*
        }
    }
}

/// The errors outside any definition of a macro, and the names in what they skipped.
pub fn outside(syntax: Syntax) -> TokenStream {
    if !syntax.errors.any() {
        return TokenStream::new();
    }
    let names: Vec<&syn::Path> = syntax.lost_names.iter().collect();
    let uses = uses(&names);
    with_errors(syntax.errors, quote!(const _: () = { #uses };))
}

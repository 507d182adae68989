//! What a definition with errors still emits: its typed struct and a definition that
//! never applies, so that the code using it compiles and one mistake gives one error
//! (the macro's), not a cascade of "cannot find" errors elsewhere.

use proc_macro2::TokenStream;
use quote::quote;

use super::items::task_items;
use super::task_name;
use crate::ast::Header;
use crate::ctxt::Errors;

/// The items of a task whose body has errors, and the errors.
pub fn task(header: &Header, kind: &str, errors: Errors) -> TokenStream {
    let name = task_name(header);
    let def = quote! {
        __htn::TaskDef {
            name: #name,
            params: &__PARAMS,
            body: __htn::TaskBody::Method(__htn::MethodDef { decompositions: &[] }),
        }
    };
    let items = task_items(header, kind, def, TokenStream::new());
    let errors = match errors.finish() {
        Ok(()) => TokenStream::new(),
        Err(e) => e.to_compile_error(),
    };
    quote!(#errors #items)
}

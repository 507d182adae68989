//! The type of every variable of an operator (parameters first, then the variables its
//! precondition binds), for the path planner's domain check.
//!
//! A bound variable's type is the type of a predicate argument, which only rustc knows:
//! the precondition function records the tuple of its variables at the innermost point
//! and returns its type (`PhantomData<(Rover, Sensor)>`, behind `impl Trait`), from
//! which a `const fn` reads each `Object::TYPE`. No user token is written a second time,
//! so a mistake in a literal is still reported once.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::Ident;

/// The return type of a precondition function that records its variables' types.
pub fn return_type() -> TokenStream {
    quote!(-> impl __HtnVariables + use<__S, __O>)
}

/// Before the loops: no binding yet.
pub fn prologue() -> TokenStream {
    quote!(let mut __htn_vars = ::core::option::Option::None;)
}

/// At the innermost point: the variables of a binding, for their types.
pub fn record(vars: &[Ident]) -> TokenStream {
    quote!(__htn_vars = ::core::option::Option::Some((#(#vars,)*));)
}

/// After the loops: the types, as a value of zero size.
pub fn epilogue() -> TokenStream {
    quote!(__htn_variables(__htn_vars))
}

/// The items that read the types of the `n` variables of `name::body` into
/// `__VARIABLE_TYPES`.
pub fn items(name: &Ident, body: &Ident, n: usize) -> TokenStream {
    let tys: Vec<Ident> = (0..n).map(|i| format_ident!("__T{}", i)).collect();
    quote! {
        trait __HtnVariables {
            const TYPES: [__htn::ObjectType; #n];
        }
        impl<#(#tys: __htn::Object),*> __HtnVariables for ::core::marker::PhantomData<(#(#tys,)*)> {
            const TYPES: [__htn::ObjectType; #n] = [#(<#tys as __htn::Object>::TYPE),*];
        }
        #[inline(always)]
        fn __htn_variables<__V>(_: ::core::option::Option<__V>) -> ::core::marker::PhantomData<__V> {
            ::core::marker::PhantomData
        }
        const fn __htn_variable_types<__V: __HtnVariables>(
            _: fn(&[__htn::Sym], &__htn::dsl::Replay<'static>, &mut __htn::dsl::Discard) -> __V,
        ) -> [__htn::ObjectType; #n] {
            __V::TYPES
        }
        static __VARIABLE_TYPES: [__htn::ObjectType; #n] =
            __htn_variable_types(#name::#body::<__htn::dsl::Replay<'static>, __htn::dsl::Discard>);
    }
}

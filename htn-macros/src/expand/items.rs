//! The items every task has: its typed struct, value impls, `TypedTask` and `DEF`.

use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};
use syn::Ident;

use super::{Unraw, runtime, task_name};
use crate::ast::Header;

/// The struct of a task and the items every task has; `inner` goes in the const block.
/// `self.0, self.1, ...` (for `receiver` "self"): the fields of a typed tuple struct.
pub fn tuple_fields(receiver: &str, n: usize) -> Vec<TokenStream> {
    let receiver = Ident::new(receiver, Span::call_site());
    (0..n)
        .map(|i| {
            let i = syn::Index::from(i);
            quote!(#receiver.#i)
        })
        .collect()
}

/// `Clone`, `Copy`, `PartialEq`, `Eq`, `Hash` and `Debug` for a typed tuple struct of `n`
/// objects (predicates and tasks), comparing and hashing their symbols; `__htn` (the
/// runtime) must be in scope where they are expanded.
pub fn value_impls(name: &Ident, name_str: &str, n: usize) -> TokenStream {
    let fields = tuple_fields("self", n);
    // `__`-names: a task or predicate may be called `other`, `state` or `f`.
    let others = tuple_fields("__other", n);
    quote! {
        impl ::core::clone::Clone for #name {
            #[inline]
            fn clone(&self) -> Self {
                *self
            }
        }
        impl ::core::marker::Copy for #name {}
        impl ::core::cmp::PartialEq for #name {
            #[inline]
            fn eq(&self, __other: &Self) -> bool {
                true #(&& __htn::dsl::sym(#fields) == __htn::dsl::sym(#others))*
            }
        }
        impl ::core::cmp::Eq for #name {}
        impl ::core::hash::Hash for #name {
            fn hash<__H: ::core::hash::Hasher>(&self, __state: &mut __H) {
                #(::core::hash::Hash::hash(&__htn::dsl::sym(#fields), __state);)*
            }
        }
        impl ::core::fmt::Debug for #name {
            fn fmt(&self, __f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                __f.debug_tuple(#name_str)#(.field(&#fields))*.finish()
            }
        }
    }
}

pub fn task_items(header: &Header, kind: &str, def: TokenStream, inner: TokenStream) -> TokenStream {
    let rt = runtime();
    let name = &header.name;
    let vis = &header.vis;
    let docs = &header.attrs.docs;
    let types = header.params.iter().map(|p| &p.ty);
    let signature = header
        .params
        .iter()
        .map(|p| {
            let ty = &p.ty;
            format!("{}: {}", p.name, quote!(#ty).to_string().replace(' ', ""))
        })
        .collect::<Vec<_>>()
        .join(", ");
    let title = format!(" The {kind} `{}({signature})`: a typed task.", task_name(header));
    let n = header.params.len();
    let params_fn = format_ident!("params{}", n);
    let fields = tuple_fields("self", n);
    let indices = 0..n;
    let value_impls = value_impls(name, &name.unraw_string(), n);
    let struct_item = quote_spanned!(name.span()=> #vis struct #name(#(pub #types),*););
    // Spanned at the name, so that rustc's notes on it point there.
    let typed_task = quote_spanned! {name.span()=>
        impl __htn::TypedTask for #name {
            const DEF: &'static __htn::TaskDef = &__DEF;

            #[inline]
            fn args(&self) -> __htn::Args {
                __htn::Args::from_slice(&[#(__htn::dsl::sym(#fields)),*])
            }
        }
    };
    typed_item(
        docs,
        &title,
        struct_item,
        &rt,
        value_impls,
        quote! {
            impl #name {
                #[doc(hidden)]
                #[inline(always)]
                #[allow(dead_code)]
                fn __htn_decode(__a: &[__htn::Sym]) -> Self {
                    Self(#(__htn::dsl::obj(__a[#indices])),*)
                }

                /// The task's compiled definition.
                pub const DEF: &'static __htn::TaskDef = &__DEF;

                /// The untyped task.
                pub fn task(self) -> __htn::Task {
                    __htn::TypedTask::task(&self)
                }
            }

            static __PARAMS: [__htn::ObjectType; #n] = __htn::dsl::#params_fn(&#name);
            static __DEF: __htn::TaskDef = #def;

            #typed_task

            #inner
        },
    )
}

/// A generated tuple struct with its docs (the author's, then `title`), and `impls` beside
/// its value impls in an anonymous `const` block that names the runtime `__htn`: the shape
/// shared by tasks, predicates and fluents.
pub fn typed_item(
    docs: &[syn::Attribute],
    title: &str,
    struct_item: TokenStream,
    rt: &TokenStream,
    value_impls: TokenStream,
    impls: TokenStream,
) -> TokenStream {
    let doc_sep = if docs.is_empty() { quote!() } else { quote!(#[doc = ""]) };
    quote! {
        #(#docs)*
        #doc_sep
        #[doc = #title]
        #[allow(non_camel_case_types)]
        #struct_item

        const _: () = {
            use #rt as __htn;

            #value_impls

            #impls
        };
    }
}

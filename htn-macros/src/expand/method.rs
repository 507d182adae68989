//! `method!`: labelled decompositions, each with its task network and order key.

use proc_macro2::TokenStream;
use quote::{format_ident, quote, quote_spanned};
use syn::LitStr;

use super::body::{body_fn, call, path_span};
use super::constraint::quantity;
use super::diagnosis::diagnosis;
use super::items::task_items;
use super::{Unraw, fallback, task_name, with_errors};
use crate::ast::Method;
use crate::check::{self, Task};
use crate::ctxt::Errors;

pub fn method(m: Method) -> TokenStream {
    let mut errors = Errors::new();
    let header = &m.header;
    let scope0 = check::params(&mut errors, &header.params);
    let decompositions = &m.body;
    let names: Vec<&syn::Path> =
        decompositions.iter().flat_map(|d| d.names()).chain(&m.syntax.lost_names).collect();
    if m.syntax.incomplete || decompositions.iter().any(|d| check::pre_over_arity(&d.pre)) {
        errors.extend(m.syntax.errors);
        return fallback::task(header, "method", errors, &names);
    }
    check::labels(&mut errors, &decompositions.iter().map(|d| &d.label).collect::<Vec<_>>());
    if decompositions.is_empty() {
        errors.error(
            header.name.span(),
            format!(
                "method `{}` has no decomposition: add one, e.g. `label: {{ pre: [..], tasks: [..] }}`",
                header.name
            ),
        );
    }
    let mut fns = Vec::new();
    let mut defs = Vec::new();
    let name = &header.name;
    for (i, d) in decompositions.iter().enumerate() {
        let mut scope = scope0.clone();
        let pre = check::preconditions(&mut errors, &mut scope, &d.pre);
        let tasks = check::tasks(&mut errors, &scope, &d.tasks);
        let order = d.order_by.as_ref().and_then(|q| check::order_by(&mut errors, &scope, q));
        if errors.any() {
            continue;
        }
        let fn_name = format_ident!("__htn_d{}", i);
        let vars = scope.vars();
        let subtasks = network(&tasks);
        let order_tokens = order.as_ref().map(|q| {
            let q = quantity(q);
            quote! {
                if let ::core::option::Option::Some(__q) = __o.order_by() {
                    *__q = ::core::option::Option::Some(#q);
                }
            }
        });
        let innermost = quote! {
            __o.push(&[#(__htn::dsl::sym(#vars)),*]);
            if let ::core::option::Option::Some(__n) = __o.subtasks() {
                #subtasks
            }
            #order_tokens
        };
        let diagnosis = diagnosis(name, &fn_name, &pre);
        fns.push(body_fn(header, &fn_name, &pre, innermost, false));
        let label = d.name.as_ref().map_or_else(|| d.label.unraw_string(), LitStr::value);
        let variables = scope.len();
        let order_fn = if order.is_some() {
            quote!(::core::option::Option::Some(|b| {
                let mut q = ::core::option::Option::None;
                #name::#fn_name(b, &__htn::dsl::Replay::new(b), &mut q);
                q.unwrap_or(__htn::Quantity::Duration)
            }))
        } else {
            quote!(::core::option::Option::None)
        };
        defs.push(quote! {
            __htn::DecompositionDef {
                label: #label,
                variables: #variables,
                bindings: |a, s, o| #name::#fn_name(a, s, o),
                subtasks: |b, n| #name::#fn_name(b, &__htn::dsl::Replay::new(b), n),
                order_by: #order_fn,
                #diagnosis
            }
        });
    }
    let mut syntax = m.syntax.errors;
    if errors.any() {
        syntax.extend(errors);
        return fallback::task(header, "method", syntax, &names);
    }
    let task_name = task_name(header);
    let count = defs.len();
    let def = quote! {
        __htn::TaskDef {
            name: #task_name,
            params: &__PARAMS,
            body: __htn::TaskBody::Method(__htn::MethodDef { decompositions: &__DECOMPOSITIONS }),
        }
    };
    let inner = quote! {
        impl #name {
            #(#fns)*
        }
        static __DECOMPOSITIONS: [__htn::DecompositionDef; #count] = [#(#defs),*];
    };
    with_errors(syntax, task_items(header, "method", def, inner))
}

fn network(tasks: &[Task]) -> TokenStream {
    tasks
        .iter()
        .map(|t| match t {
            Task::Call { path, paren, args } => {
                let c = call(path, *paren, args);
                quote_spanned!(path_span(path)=> __n.push(#c);)
            }
            Task::Ordered(items) => {
                let inner = network(items);
                quote!(__n.ordered(|__n| { #inner });)
            }
            Task::Unordered(items) => {
                let inner = network(items);
                quote!(__n.unordered(|__n| { #inner });)
            }
        })
        .collect()
}

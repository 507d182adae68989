//! `operator!`: one operator's checked body, compiled to an `OperatorDef`.

use proc_macro2::{Literal as Lit2, TokenStream};
use quote::{format_ident, quote, quote_spanned};

use super::body::{body_fn, path_span};
use super::constraint::constraint;
use super::diagnosis::diagnosis;
use super::items::task_items;
use super::{effects, fallback, task_name, variables, with_errors};
use crate::ast::Operator;
use crate::check::{self, C, Section};
use crate::ctxt::Errors;

pub fn operator(op: Operator) -> TokenStream {
    let mut errors = Errors::new();
    let header = &op.header;
    let mut scope = check::params(&mut errors, &header.params);
    let body = &op.body;
    let names: Vec<&syn::Path> = body.names().into_iter().chain(&op.syntax.lost_names).collect();
    if op.syntax.incomplete
        || check::pre_over_arity(&body.pre)
        || check::effects_over_arity(&body.add, &body.del, &body.blocks)
    {
        errors.extend(op.syntax.errors);
        return fallback::task(header, "operator", errors, &names);
    }
    let pre = check::preconditions(&mut errors, &mut scope, &body.pre);
    let del = check::effects(&mut errors, &scope, &body.del, "effects");
    let add = check::effects(&mut errors, &scope, &body.add, "effects");
    let attitude: Vec<C> = body
        .attitude
        .iter()
        .filter_map(|c| check::constraint(&mut errors, &scope, &c.constraint, Section::Attitude))
        .collect();
    let behaviour: Vec<C> = body
        .behaviour
        .iter()
        .filter_map(|c| check::constraint(&mut errors, &scope, &c.constraint, Section::Behaviour))
        .collect();
    let all: Vec<C> = attitude.iter().chain(&behaviour).cloned().collect();
    // A constraint that did not check may be the one that named the agent: no guess then.
    let checked = attitude.len() == body.attitude.len() && behaviour.len() == body.behaviour.len();
    let agent = if checked || body.agent.is_some() {
        check::agent(&mut errors, &scope, body.agent.as_ref(), &all, header.name.span())
    } else {
        None
    };
    check::durations(&mut errors, &body.behaviour);
    let changes: Vec<_> =
        body.change.iter().map(|c| check::numeric::change(&mut errors, &scope, c)).collect();
    let blocks = check::blocks(&mut errors, &scope, &body.blocks);
    let duration = body.duration.as_ref().map(|d| check::numeric::expr(&mut errors, &scope, d));
    if let Some((_, a)) = &agent {
        check::own_motion(&mut errors, a, &behaviour);
    }
    let mut syntax = op.syntax.errors;
    if errors.any() {
        syntax.extend(errors);
        return fallback::task(header, "operator", syntax, &names);
    }

    let name = &header.name;
    let vars = scope.vars();
    let atoms = effects::atoms(&del, &add);
    // Conditional and universal effects read the state before the step: a probe of it.
    let blocks = if blocks.is_empty() {
        TokenStream::new()
    } else {
        let code = effects::blocks(&blocks, &mut 0);
        let rt = super::runtime();
        quote! {
            if let ::core::option::Option::Some(__st) = __s.state() {
                // A concrete source: its trait methods need the trait in scope.
                use #rt::dsl::Source as _;
                let __s = &__htn::dsl::Probe::new(__st);
                #code
            }
        }
    };
    let attitude_c = attitude.iter().map(constraint);
    let behaviour_c = behaviour.iter().map(constraint);
    let agent_check = agent
        .as_ref()
        .filter(|(_, a)| !check::uses_robot_property(&all, a))
        .map(|(_, a)| quote_spanned!(a.span()=> __htn::dsl::agent(#a);));
    let record = variables::record(vars);
    let duration_value = duration.clone().unwrap_or_else(|| quote!(0.0));
    let innermost = quote! {
        __o.push(&[#(__htn::dsl::sym(#vars)),*]);
        if let ::core::option::Option::Some(__fx) = __o.effects() {
            #atoms
        }
        if let ::core::option::Option::Some(__fx) = __o.numeric() {
            #(#changes)*
            #blocks
        }
        if let ::core::option::Option::Some(__d) = __o.duration() {
            *__d = #duration_value;
        }
        if let ::core::option::Option::Some(__c) = __o.attitude() {
            #(__c.push(#attitude_c);)*
        }
        if let ::core::option::Option::Some(__c) = __o.behaviour() {
            #(__c.push(#behaviour_c);)*
        }
        #agent_check
        #record
    };
    let body_name = format_ident!("__htn_body");
    let body_fn = body_fn(header, &body_name, &pre, innermost, true);
    let variables = scope.len();
    let agent = match &agent {
        Some((slot, _)) => quote!(::core::option::Option::Some(#slot)),
        None => quote!(::core::option::Option::None),
    };
    let attitude_fn = if attitude.is_empty() {
        quote!(::core::option::Option::None)
    } else {
        quote!(::core::option::Option::Some(|b, c| { #name::__htn_body(b, &__htn::dsl::Replay::new(b), &mut __htn::dsl::Attitude(c)); }))
    };
    let behaviour_fn = if behaviour.is_empty() {
        quote!(::core::option::Option::None)
    } else {
        quote!(::core::option::Option::Some(|b, c| { #name::__htn_body(b, &__htn::dsl::Replay::new(b), &mut __htn::dsl::Behaviour(c)); }))
    };
    let cost = match &body.cost {
        None => quote!(1.0),
        Some(syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. })) => {
            let span = i.span();
            match i.base10_parse::<f64>() {
                Ok(v) => {
                    let mut lit = Lit2::f64_suffixed(v);
                    lit.set_span(span);
                    quote!(#lit)
                }
                Err(e) => e.to_compile_error(),
            }
        }
        Some(e) => quote!(#e),
    };
    let duration_fn = if duration.is_none() {
        quote!(::core::option::Option::None)
    } else {
        quote!(::core::option::Option::Some(|b, s| {
            let mut __d = __htn::dsl::DurationOf(0.0);
            #name::__htn_body(b, &__htn::dsl::Evaluate::new(b, s), &mut __d);
            __d.0
        }))
    };
    let numeric_fn = if body.change.is_empty() && body.blocks.is_empty() {
        quote!(::core::option::Option::None)
    } else {
        quote!(::core::option::Option::Some(|b, s, fx| {
            #name::__htn_body(b, &__htn::dsl::Evaluate::new(b, s), &mut __htn::dsl::Numeric(fx));
        }))
    };
    let attitude_text = body.attitude.iter().map(|c| &c.text);
    let behaviour_text = body.behaviour.iter().map(|c| &c.text);
    let at_start = body.at_start.iter().map(|path| quote_spanned!(path_span(path)=> #path::NAMED));
    let overlaps = body.overlaps.as_ref().is_some_and(|b| b.value);
    let timing = quote!(__htn::Timing { at_start: &[#(#at_start),*], overlaps: #overlaps });
    let task_name = task_name(header);
    let diagnosis = diagnosis(name, &body_name, &pre);
    // What a compound condition reads depends on the state, which a replay does not
    // see: the step is then taken to read everything (the timelines' safe default).
    let reads_fn = if !body.blocks.is_empty() || pre.iter().any(|l| matches!(l, check::Lit::Test { .. })) {
        quote!(::core::option::Option::None)
    } else {
        quote!(::core::option::Option::Some(|b, r| { #name::__htn_body(b, r, &mut __htn::dsl::Discard); }))
    };
    let def = quote! {
        __htn::TaskDef {
            name: #task_name,
            params: &__PARAMS,
            body: __htn::TaskBody::Operator(__htn::OperatorDef {
                variables: #variables,
                bindings: |a, s, o| { #name::__htn_body(a, s, o); },
                variable_types: &__VARIABLE_TYPES,
                agent: #agent,
                attitude: #attitude_fn,
                behaviour: #behaviour_fn,
                attitude_text: &[#(#attitude_text),*],
                behaviour_text: &[#(#behaviour_text),*],
                effects: |b, fx| { #name::__htn_body(b, &__htn::dsl::Replay::new(b), fx); },
                cost: |_| -> f64 { const __COST: f64 = #cost; __COST },
                #diagnosis
                reads: #reads_fn,
                duration: #duration_fn,
                numeric: #numeric_fn,
                timing: #timing,
            }),
        }
    };
    let variable_types = variables::items(name, &body_name, variables);
    let inner = quote! {
        impl #name {
            #body_fn
        }
        #variable_types
    };
    with_errors(syntax, task_items(header, "operator", def, inner))
}

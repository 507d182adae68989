//! Code generation for `operator!` and `method!`.
//!
//! Each task becomes a tuple struct (`pick(pub Robot, pub Package, pub Place)`: the typed
//! task constructor, so rustc checks every use of it) and, in an anonymous `const` block,
//! one generic precondition function per operator or decomposition (see
//! `htn_core::dsl`): nested loops over the state's indexes, binding variables left to
//! right, with the typed effects, constraints and subtasks at the innermost point. Every
//! user token is emitted exactly once, so each mistake rustc finds is reported once, at
//! the user's span.

use proc_macro2::{Delimiter, Group, Literal as Lit2, Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};
use syn::Ident;

use crate::ast::{Header, Method, Methods, Operator, Operators};
use crate::check::{self, C, Lit, Num, Prop, Property, Q, Section, Task, Term};
use crate::ctxt::Errors;
use crate::fallback;

/// The runtime, through the facade (users depend on `htn` only).
pub fn runtime() -> TokenStream {
    quote!(::htn::__private)
}

/// The name problems and plans use: `#[name = "..."]` or the identifier.
pub fn task_name(header: &Header) -> String {
    header.attrs.name.as_ref().map_or_else(|| header.name.unraw_string(), |n| n.value())
}

trait Unraw {
    fn unraw_string(&self) -> String;
}

impl Unraw for Ident {
    fn unraw_string(&self) -> String {
        let s = self.to_string();
        s.strip_prefix("r#").map(str::to_owned).unwrap_or(s)
    }
}

/// `operator! { ... }`.
pub fn operators(input: TokenStream) -> TokenStream {
    match syn::parse2::<Operators>(input) {
        Ok(Operators(ops)) => ops.iter().map(operator).collect(),
        Err(e) => e.to_compile_error(),
    }
}

/// `method! { ... }`.
pub fn methods(input: TokenStream) -> TokenStream {
    match syn::parse2::<Methods>(input) {
        Ok(Methods(ms)) => ms.iter().map(method).collect(),
        Err(e) => e.to_compile_error(),
    }
}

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
    let others = tuple_fields("other", n);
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
            fn eq(&self, other: &Self) -> bool {
                true #(&& __htn::dsl::sym(#fields) == __htn::dsl::sym(#others))*
            }
        }
        impl ::core::cmp::Eq for #name {}
        impl ::core::hash::Hash for #name {
            fn hash<__H: ::core::hash::Hasher>(&self, state: &mut __H) {
                #(::core::hash::Hash::hash(&__htn::dsl::sym(#fields), state);)*
            }
        }
        impl ::core::fmt::Debug for #name {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.debug_tuple(#name_str)#(.field(&#fields))*.finish()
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
        };
    }
}

fn operator(op: &Operator) -> TokenStream {
    let mut errors = Errors::new();
    let header = &op.header;
    let mut scope = check::params(&mut errors, &header.params);
    let body = match &op.body {
        Ok(body) => body,
        Err(e) => {
            errors.push(e.clone());
            return fallback::task(header, "operator", errors);
        }
    };
    let pre = check::preconditions(&mut errors, &mut scope, &body.pre);
    let del = check::effects(&mut errors, &scope, &body.del, "effects");
    let add = check::effects(&mut errors, &scope, &body.add, "effects");
    let attitude: Vec<C> = body
        .attitude
        .iter()
        .filter_map(|c| check::constraint(&mut errors, &scope, c, Section::Attitude))
        .collect();
    let behaviour: Vec<C> = body
        .behaviour
        .iter()
        .filter_map(|c| check::constraint(&mut errors, &scope, c, Section::Behaviour))
        .collect();
    let all: Vec<C> = attitude.iter().chain(&behaviour).cloned().collect();
    let agent = check::agent(&mut errors, &scope, body.agent.as_ref(), &all, header.name.span());
    if errors.any() {
        return fallback::task(header, "operator", errors);
    }

    let name = &header.name;
    let vars = scope.vars();
    let del = del.iter().map(|(path, paren, args)| {
        let c = call(path, *paren, args);
        quote_spanned!(path_span(path)=> __fx.delete_atom(#c);)
    });
    let add = add.iter().map(|(path, paren, args)| {
        let c = call(path, *paren, args);
        quote_spanned!(path_span(path)=> __fx.add_atom(#c);)
    });
    let attitude_c = attitude.iter().map(constraint);
    let behaviour_c = behaviour.iter().map(constraint);
    let agent_check = agent
        .as_ref()
        .filter(|(_, a)| !check::uses_robot_property(&all, a))
        .map(|(_, a)| quote_spanned!(a.span()=> __htn::dsl::agent(#a);));
    let innermost = quote! {
        __o.push(&[#(__htn::dsl::sym(#vars)),*]);
        if let ::core::option::Option::Some(__fx) = __o.effects() {
            #(#del)*
            #(#add)*
        }
        if let ::core::option::Option::Some(__c) = __o.attitude() {
            #(__c.push(#attitude_c);)*
        }
        if let ::core::option::Option::Some(__c) = __o.behaviour() {
            #(__c.push(#behaviour_c);)*
        }
        #agent_check
    };
    let body_fn = body_fn(header, &format_ident!("__htn_body"), &pre, innermost);
    let variables = scope.len();
    let agent = match &agent {
        Some((slot, _)) => quote!(::core::option::Option::Some(#slot)),
        None => quote!(::core::option::Option::None),
    };
    let attitude_fn = if attitude.is_empty() {
        quote!(::core::option::Option::None)
    } else {
        quote!(::core::option::Option::Some(|b, c| #name::__htn_body(b, &__htn::dsl::Replay::new(b), &mut __htn::dsl::Attitude(c))))
    };
    let behaviour_fn = if behaviour.is_empty() {
        quote!(::core::option::Option::None)
    } else {
        quote!(::core::option::Option::Some(|b, c| #name::__htn_body(b, &__htn::dsl::Replay::new(b), &mut __htn::dsl::Behaviour(c))))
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
    let task_name = task_name(header);
    let diagnosis = diagnosis(name, &format_ident!("__htn_body"), &pre);
    let def = quote! {
        __htn::TaskDef {
            name: #task_name,
            params: &__PARAMS,
            body: __htn::TaskBody::Operator(__htn::OperatorDef {
                variables: #variables,
                bindings: |a, s, o| #name::__htn_body(a, s, o),
                variable_types: &[],
                agent: #agent,
                attitude: #attitude_fn,
                behaviour: #behaviour_fn,
                attitude_text: &[],
                behaviour_text: &[],
                effects: |b, fx| #name::__htn_body(b, &__htn::dsl::Replay::new(b), fx),
                cost: |_| -> f64 { const __COST: f64 = #cost; __COST },
                #diagnosis
            }),
        }
    };
    let inner = quote! {
        impl #name {
            #body_fn
        }
    };
    task_items(header, "operator", def, inner)
}

fn method(m: &Method) -> TokenStream {
    let mut errors = Errors::new();
    let header = &m.header;
    let scope0 = check::params(&mut errors, &header.params);
    let decompositions = match &m.body {
        Ok(d) => d,
        Err(e) => {
            errors.push(e.clone());
            return fallback::task(header, "method", errors);
        }
    };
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
        fns.push(body_fn(header, &fn_name, &pre, innermost));
        let label = d.label.unraw_string();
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
    if errors.any() {
        return fallback::task(header, "method", errors);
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
    task_items(header, "method", def, inner)
}

/// The generic precondition function of an operator or decomposition.
fn body_fn(header: &Header, fn_name: &Ident, pre: &[Lit], innermost: TokenStream) -> TokenStream {
    let params = header.params.iter().map(|p| &p.name);
    let mut code = innermost;
    for (i, lit) in pre.iter().enumerate().rev() {
        code = literal(i, lit, code);
    }
    quote! {
        #[doc(hidden)]
        #[inline(always)]
        #[allow(unused_variables, unused_mut, unused_parens, non_snake_case, clippy::all)]
        fn #fn_name<__S: __htn::dsl::Source + ?::core::marker::Sized, __O: __htn::dsl::Sink + ?::core::marker::Sized>(
            __args: &[__htn::Sym],
            __s: &__S,
            __o: &mut __O,
        ) {
            let Self(#(#params),*) = Self::__htn_decode(__args);
            #code
        }
    }
}

/// The span of a path's first segment.
fn path_span(path: &syn::Path) -> Span {
    path.segments.first().map_or_else(Span::call_site, |s| s.ident.span())
}

/// `path(args)` with the user's path, parenthesis and argument spans.
fn call(path: &syn::Path, paren: Span, args: &[Ident]) -> TokenStream {
    let mut group = Group::new(Delimiter::Parenthesis, quote!(#(#args),*));
    group.set_span(paren);
    quote!(#path #group)
}

/// A literal as the domain author wrote it, spacing normalised: `has(r, c)`,
/// `!visited(r, _)`, `from != to`.
fn literal_text(lit: &Lit) -> String {
    match lit {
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
fn diagnosis(name: &Ident, fn_name: &Ident, pre: &[Lit]) -> TokenStream {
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

fn literal(i: usize, lit: &Lit, inner: TokenStream) -> TokenStream {
    // Probing counts the literals a partial binding satisfies; a no-op when matching.
    let depth = i + 1;
    let inner = quote! {
        __s.reached(#depth);
        #inner
    };
    match lit {
        Lit::Compare { lhs, eq, rhs } => {
            let pair = format_ident!("__c{}", i);
            quote! {
                let #pair = __htn::dsl::pair(#lhs, #rhs);
                if __s.compare(#pair.0, #pair.1, #eq) {
                    #inner
                }
            }
        }
        Lit::Atom { not, path, paren, terms } => {
            let ground = terms.iter().all(|t| matches!(t, Term::Bound(_)));
            let args: Vec<TokenStream> = terms
                .iter()
                .enumerate()
                .map(|(pos, t)| match t {
                    Term::Bound(v) | Term::Bind(v, _) | Term::Same(v, _) => quote!(#v),
                    Term::Any(span) => quote_spanned!(*span=> __htn::dsl::obj(__f.0[#pos])),
                })
                .collect();
            let mut group = Group::new(Delimiter::Parenthesis, quote!(#(#args),*));
            group.set_span(*paren);
            let atom = quote!(#path #group);
            if ground {
                let (p, f) = (format_ident!("__p{}", i), format_ident!("__f{}", i));
                let test = if *not { quote!(absent) } else { quote!(holds) };
                let ground = quote_spanned!(path_span(path)=> __htn::dsl::ground(&#atom));
                return quote! {
                    let (#p, #f) = #ground;
                    if __s.#test(#p, &#f) {
                        #inner
                    }
                };
            }
            let binds: Vec<(&Ident, usize)> = terms
                .iter()
                .enumerate()
                .filter_map(|(pos, t)| match t {
                    Term::Bind(v, _) => Some((v, pos)),
                    _ => None,
                })
                .collect();
            let bind_lets = binds.iter().map(|(v, pos)| quote!(let #v = __htn::dsl::obj(__f.0[#pos]);));
            let bind_vars: Vec<&Ident> = binds.iter().map(|(v, _)| *v).collect();
            let term_tokens = terms.iter().map(|t| match t {
                Term::Bound(v) => quote!(__htn::dsl::Term::Bound(__htn::dsl::sym(#v))),
                Term::Bind(_, slot) => quote!(__htn::dsl::Term::Bind(#slot)),
                Term::Same(_, pos) => quote!(__htn::dsl::Term::Same(#pos)),
                Term::Any(_) => quote!(__htn::dsl::Term::Any),
            });
            let (l, t, p) = (format_ident!("__l{}", i), format_ident!("__t{}", i), format_ident!("__p{}", i));
            let id = quote_spanned!(path_span(path)=> __htn::dsl::id(&#atom));
            let head = quote! {
                let #l = move |__f: &__htn::Fact| {
                    #(#bind_lets)*
                    (#id, (#(#bind_vars,)*))
                };
                let #t = [#(#term_tokens),*];
                let #p = #l(&__htn::dsl::NO_FACT).0;
            };
            if *not || bind_vars.is_empty() {
                let test = if *not { quote!(none) } else { quote!(any) };
                quote! {
                    #head
                    if __s.#test(#p, &#t) {
                        #inner
                    }
                }
            } else {
                let bound: Vec<(usize, &Ident)> = terms
                    .iter()
                    .enumerate()
                    .filter_map(|(pos, t)| match t {
                        Term::Bound(v) => Some((pos, v)),
                        _ => None,
                    })
                    .collect();
                let repeated = terms.iter().any(|t| matches!(t, Term::Same(..)));
                let scan = match (bound.as_slice(), repeated) {
                    ([], false) => quote!(__s.scan_all(#p, &#t)),
                    ([(pos, v)], false) => quote!(__s.scan_by(#p, #pos, __htn::dsl::sym(#v), &#t)),
                    _ => quote!(__s.scan(#p, &#t)),
                };
                quote! {
                    #head
                    for __f in #scan {
                        let (_, (#(#bind_vars,)*)) = #l(__htn::dsl::fact(&__f));
                        #inner
                    }
                }
            }
        }
    }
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

fn prop(p: &Prop) -> TokenStream {
    let f = match p.prop {
        Property::Position => quote_spanned!(p.span=> pos),
        Property::Heading => quote_spanned!(p.span=> heading),
        Property::Speed => quote_spanned!(p.span=> speed),
        Property::MaxSpeed => quote_spanned!(p.span=> max_speed),
    };
    let var = &p.var;
    quote_spanned!(p.span=> __htn::dsl::#f(#var))
}

fn quantity(q: &Q) -> TokenStream {
    match q {
        Q::Distance(a, b) => {
            let (a, b) = (prop(a), prop(b));
            quote!(__htn::Quantity::Distance(#a, #b))
        }
        Q::Angle { from, to, heading } => {
            let (f, t, h) = (prop(from), prop(to), prop(heading));
            quote!(__htn::Quantity::Angle { from: #f, to: #t, heading: #h })
        }
        Q::Prop(p) => {
            let p = prop(p);
            quote!(__htn::Quantity::Property(#p))
        }
    }
}

fn num(n: &Num) -> TokenStream {
    match n {
        Num::Lit(x) if *x < 0.0 => {
            let lit = Lit2::f64_suffixed(-x);
            quote!((-#lit))
        }
        Num::Lit(x) => {
            let lit = Lit2::f64_suffixed(*x);
            quote!(#lit)
        }
        Num::Expr(tokens) => quote!({
            let __v: f64 = { #tokens };
            __v
        }),
    }
}

fn opt_num(n: Option<&Num>, default: TokenStream) -> TokenStream {
    n.map_or(default, num)
}

fn constraint(c: &C) -> TokenStream {
    match c {
        C::Within { q, lo, hi } => {
            let q = quantity(q);
            let lo = opt_num(lo.as_ref(), quote!(f64::NEG_INFINITY));
            let hi = opt_num(hi.as_ref(), quote!(f64::INFINITY));
            quote!(__htn::Constraint::within(#q, __htn::Interval::new(#lo, #hi)))
        }
        C::Around { q, value, tolerance } => {
            let q = quantity(q);
            let v = num(value);
            let t = opt_num(tolerance.as_ref(), quote!(0.0));
            quote!(__htn::Constraint::within(#q, __htn::Interval::around(#v, #t)))
        }
        C::Equals { q, rhs, tolerance } => {
            let (q, r) = (quantity(q), quantity(rhs));
            let t = opt_num(tolerance.as_ref(), quote!(0.0));
            quote!(__htn::Constraint::equals(#q, #r, #t))
        }
        C::Constant(q) => {
            let q = quantity(q);
            quote!(__htn::Constraint::constant(#q))
        }
        C::Duration(n) => {
            let n = num(n);
            quote!(__htn::Constraint::duration(#n))
        }
        C::Reach { robot, place } => {
            let a = quote_spanned!(robot.span()=> __htn::dsl::pos(#robot));
            let b = quote_spanned!(place.span()=> __htn::dsl::pos(#place));
            quote!(__htn::Constraint::within(__htn::Quantity::Distance(#a, #b), __htn::Interval::new(0.0, 0.0)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(tokens: TokenStream) -> String {
        tokens.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
    }

    #[test]
    fn matching_uses_the_indexes() {
        let out = flat(operators(quote! {
            pub pick(r: Robot, p: Package, l: Place) {
                pre: [package_at(p, l), at(r, w), free(_), !busy(r), near(r, x)],
                attitude: [reach(r, l)],
                del: [package_at(p, l)],
                add: [carrying(r, p)],
            }
        }));
        assert!(!out.contains("compile_error"), "{out}");
        // Fully bound: a hash lookup; one bound argument: its index; none: every fact.
        assert!(out.contains("__htn :: dsl :: ground (& package_at (p , l))"), "{out}");
        assert!(out.contains("__s . holds (__p0 , & __f0)"), "{out}");
        assert!(out.contains("__s . scan_by (__p1 , 0usize , __htn :: dsl :: sym (r) , & __t1)"), "{out}");
        assert!(out.contains("__s . any (__p2 , & __t2)"), "`free(_)` is tested once: {out}");
        assert!(out.contains("__s . absent (__p3 , & __f3)"), "{out}");
        assert!(out.contains("__s . scan_by (__p4 , 0usize"), "{out}");
        // Binding rows: parameters, then `w`.
        assert!(out.contains("__o . push (& [__htn :: dsl :: sym (r) , __htn :: dsl :: sym (p) , __htn :: dsl :: sym (l) , __htn :: dsl :: sym (w) , __htn :: dsl :: sym (x)])"), "{out}");
        assert!(out.contains("variables : 5usize"), "{out}");
        assert!(out.contains("agent : :: core :: option :: Option :: Some (0usize)"), "{out}");
        assert!(out.contains("__fx . delete_atom (package_at (p , l))"), "{out}");
        // Explanations: the literals as written, and a probe through the same function.
        assert!(
            out.contains(
                r#"literals : & ["package_at(p, l)" , "at(r, w)" , "free(_)" , "!busy(r)" , "near(r, x)"]"#
            ),
            "{out}"
        );
        assert!(out.contains("__htn :: dsl :: Probe :: new (s)"), "{out}");
        assert!(out.contains("__s . reached (1usize)") && out.contains("__s . reached (5usize)"), "{out}");
        // The user's paths appear once each (no duplicated diagnostics).
        assert_eq!(out.matches("carrying (").count(), 1, "{out}");
        assert_eq!(out.matches(" Package ").count(), 1, "{out}");
    }

    #[test]
    fn errors_come_with_fallback_items() {
        let out = flat(operators(quote! {
            pub look(r: Rover, r: Zone) {
                attitude: [distance(r.pos, r.pos) in 20.0..=10.0],
                add: [seen(r, q)],
            }
        }));
        assert_eq!(out.matches("compile_error").count(), 3, "three errors at once: {out}");
        assert!(out.contains("pub struct look (pub Rover , pub Zone)"), "{out}");
        assert!(out.contains("decompositions : & []"), "{out}");
        assert!(!out.contains("seen"), "the body is not emitted: {out}");
    }

    #[test]
    fn a_syntax_error_in_a_body_keeps_the_header() {
        let out = flat(operators(quote! {
            pub look(r: Rover) { pree: [] }
            pub other(r: Rover) { add: [seen(r)] }
        }));
        assert!(out.contains("unknown operator section `pree` (did you mean `pre`?)"), "{out}");
        assert!(out.contains("pub struct look (pub Rover)"), "{out}");
        assert!(out.contains("seen (r)"), "the next definition is still compiled: {out}");
    }

    #[test]
    fn methods_build_nested_networks() {
        let out = flat(methods(quote! {
            pub tour(r: Robot, a: Place, b: Place) {
                first: {
                    pre: [at(r, here)],
                    order_by: distance(r.pos, a.pos),
                    tasks: [go(r, a), unordered[go(r, b), ordered[go(r, a), go(r, b)]]],
                },
                second: { tasks: [] },
            }
        }));
        assert!(!out.contains("compile_error"), "{out}");
        assert!(out.contains("__n . push (go (r , a)) ; __n . unordered (| __n | { __n . push (go (r , b)) ; __n . ordered (| __n | {"), "{out}");
        assert!(out.contains("label : \"first\" , variables : 4usize"), "{out}");
        assert!(out.contains("label : \"second\" , variables : 3usize"), "{out}");
        assert!(out.contains("order_by : :: core :: option :: Option :: Some"), "{out}");
        assert!(out.contains("[__htn :: DecompositionDef ; 2usize]"), "{out}");
    }
}

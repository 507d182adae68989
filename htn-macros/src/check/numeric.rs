//! Numeric expressions over fluents (`(80 - energy(r)) / recharge_rate(r)`): numbers, the
//! four operations, parentheses, and fluents applied to variables in scope. Each fluent
//! is written once as an ordinary Rust call of the struct `domain!` declared for it, at
//! the user's tokens, so that an unknown fluent, a wrong arity, a wrong argument type or
//! a predicate where a fluent is expected is rustc's error there.

use proc_macro2::{Literal, TokenStream};
use quote::{quote, quote_spanned};
use syn::spanned::Spanned;

use super::scope::Scope;
use crate::ast::{Arg, Call, Change, ChangeKind};
use crate::ctxt::Errors;

/// The value of `expr` read from the source `__s` of a generated function, as `f64`.
pub fn expr(errors: &mut Errors, scope: &Scope, e: &syn::Expr) -> TokenStream {
    match e {
        syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => match i.base10_parse::<f64>() {
            Ok(v) => {
                let mut lit = Literal::f64_suffixed(v);
                lit.set_span(i.span());
                quote!(#lit)
            }
            Err(err) => {
                errors.push(err);
                quote!(0.0)
            }
        },
        syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Float(f), .. }) => match f.base10_parse::<f64>() {
            Ok(v) => {
                let mut lit = Literal::f64_suffixed(v);
                lit.set_span(f.span());
                quote!(#lit)
            }
            Err(err) => {
                errors.push(err);
                quote!(0.0)
            }
        },
        syn::Expr::Paren(p) => {
            let inner = expr(errors, scope, &p.expr);
            quote!((#inner))
        }
        syn::Expr::Unary(syn::ExprUnary { op: syn::UnOp::Neg(_), expr: inner, .. }) => {
            let inner = expr(errors, scope, inner);
            quote!((-#inner))
        }
        syn::Expr::Binary(b)
            if matches!(
                b.op,
                syn::BinOp::Add(_) | syn::BinOp::Sub(_) | syn::BinOp::Mul(_) | syn::BinOp::Div(_)
            ) =>
        {
            let (l, r, op) = (expr(errors, scope, &b.left), expr(errors, scope, &b.right), &b.op);
            quote!((#l #op #r))
        }
        syn::Expr::Call(c) => match call_of(c) {
            Some(call) => fluent_value(errors, scope, &call),
            None => {
                errors.error(c.span(), "expected a fluent applied to variables: `energy(r)`");
                quote!(0.0)
            }
        },
        syn::Expr::Path(p) if p.path.get_ident().is_some() => {
            let v = p.path.get_ident().map(ToString::to_string).unwrap_or_default();
            errors.error(
                p.span(),
                format!("`{v}` is an object, not a number: numeric expressions read fluents, `f({v})`"),
            );
            quote!(0.0)
        }
        other => {
            errors.error(
                other.span(),
                "unsupported in a numeric expression: write numbers, fluents `f(x)`, `+ - * /` and parentheses",
            );
            quote!(0.0)
        }
    }
}

/// A call expression as a [`Call`] of variables, if it is one.
fn call_of(c: &syn::ExprCall) -> Option<Call> {
    let syn::Expr::Path(func) = &*c.func else { return None };
    let args = c
        .args
        .iter()
        .map(|a| match a {
            syn::Expr::Path(p) => p.path.get_ident().cloned().map(Arg::Var),
            _ => None,
        })
        .collect::<Option<Vec<_>>>()?;
    Some(Call { path: func.path.clone(), paren: c.paren_token, args })
}

/// `f(x, ..)` with its arguments checked in scope: the typed fluent, rustc-checked.
fn fluent(errors: &mut Errors, scope: &Scope, call: &Call) -> TokenStream {
    let args = super::scope::args(errors, scope, call, "numeric expressions");
    // As the expansion writes arguments: an object of a subtype stands for its supertype.
    let args = args.iter().map(|v| quote_spanned!(v.span()=> __htn::dsl::up(#v)));
    let mut group = proc_macro2::Group::new(proc_macro2::Delimiter::Parenthesis, quote!(#(#args),*));
    group.set_span(call.paren.span.join());
    let path = &call.path;
    quote!(#path #group)
}

fn fluent_value(errors: &mut Errors, scope: &Scope, call: &Call) -> TokenStream {
    let f = fluent(errors, scope, call);
    let span = call.path.span();
    quote_spanned!(span=> __htn::dsl::value(__s, &#f))
}

/// A checked comparison: the boolean it evaluates to.
pub fn comparison(
    errors: &mut Errors,
    scope: &Scope,
    lhs: &syn::Expr,
    op: &syn::BinOp,
    rhs: &syn::Expr,
) -> TokenStream {
    let (l, r) = (expr(errors, scope, lhs), expr(errors, scope, rhs));
    quote!((#l #op #r))
}

/// A checked numeric effect: the statement assigning its new value, in a sink's
/// numeric effects `__fx`, read from the source `__s` (the state before the step).
pub fn change(errors: &mut Errors, scope: &Scope, c: &Change) -> TokenStream {
    let f = fluent(errors, scope, &c.fluent);
    let amount = expr(errors, scope, &c.amount);
    let span = c.fluent.path.span();
    let value = match c.kind {
        ChangeKind::Increase => quote!(__htn::dsl::value(__s, &__f) + #amount),
        ChangeKind::Decrease => quote!(__htn::dsl::value(__s, &__f) - #amount),
        ChangeKind::Assign => quote!(#amount),
    };
    quote_spanned! {span=>
        {
            let __f = #f;
            let __v: f64 = #value;
            __htn::dsl::assign(__fx, &__f, __v);
        }
    }
}

//! Geometric constraints, as `htn_core` values.

use proc_macro2::{Literal as Lit2, TokenStream};
use quote::{quote, quote_spanned};

use htn_lang::vocabulary::Property;

use crate::check::{C, Num, Prop, Q};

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

pub fn quantity(q: &Q) -> TokenStream {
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

pub fn constraint(c: &C) -> TokenStream {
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

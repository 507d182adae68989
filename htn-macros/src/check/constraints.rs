//! Geometric constraints: properties, dimensions and units, and which section each
//! form belongs to.

use proc_macro2::{Span, TokenStream};
use syn::Ident;

use super::scope::{Scope, bound};
use crate::ast::{self, Cmp, Operand, Quantity, Rhs, Value};
use htn_lang::did_you_mean::closest;
use htn_lang::units::{self, Dim};
use htn_lang::vocabulary::{Concept, Property};

use crate::ctxt::Errors;

/// A checked property use: `var.prop`.
#[derive(Clone)]
pub struct Prop {
    pub var: Ident,
    pub prop: Property,
    /// The span of `var.prop`.
    pub span: Span,
}

/// Only robots have it.
pub fn robot_only(p: Property) -> bool {
    !Concept::Place.has(p)
}

/// A checked quantity.
#[derive(Clone)]
pub enum Q {
    Distance(Prop, Prop),
    Angle { from: Prop, to: Prop, heading: Prop },
    Prop(Prop),
}

impl Q {
    /// The properties the quantity reads.
    pub fn props(&self) -> Vec<&Prop> {
        match self {
            Q::Distance(a, b) => vec![a, b],
            Q::Angle { from, to, heading } => vec![from, to, heading],
            Q::Prop(p) => vec![p],
        }
    }
}

/// A number in SI units.
#[derive(Clone)]
pub enum Num {
    Lit(f64),
    Expr(TokenStream),
}

/// A checked constraint.
#[derive(Clone)]
pub enum C {
    Within { q: Q, lo: Option<Num>, hi: Option<Num> },
    Around { q: Q, value: Num, tolerance: Option<Num> },
    Equals { q: Q, rhs: Q, tolerance: Option<Num> },
    Constant(Q),
    Duration(Num),
    Reach { robot: Ident, place: Ident },
}

impl C {
    /// The properties the constraint reads.
    pub fn props(&self) -> Vec<&Prop> {
        match self {
            C::Within { q, .. } | C::Around { q, .. } | C::Constant(q) => q.props(),
            C::Equals { q, rhs, .. } => q.props().into_iter().chain(rhs.props()).collect(),
            C::Duration(_) | C::Reach { .. } => Vec::new(),
        }
    }
}

/// Which section a constraint is in.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Section {
    Attitude,
    Behaviour,
}

fn prop(errors: &mut Errors, scope: &Scope, p: &ast::PropRef, what: &str) -> Option<Prop> {
    let name = p.prop.to_string();
    let property = Property::named(&name);
    let ok = bound(errors, scope, &p.var, what);
    let Some(property) = property else {
        let hint = closest(&name, Property::ALL.map(Property::name))
            .map(|c| format!(" (did you mean `{c}`?)"))
            .unwrap_or_default();
        errors.error(
            p.prop.span(),
            format!(
                "unknown property `{name}`{hint}; the properties are `pos` (robots, places and zones), `heading`, `speed` and `max_speed` (robots)"
            ),
        );
        return None;
    };
    ok.then(|| Prop { var: p.var.clone(), prop: property, span: p.span() })
}

/// A position operand of `distance` / `angle`.
fn position(errors: &mut Errors, scope: &Scope, op: &Operand, kw: &str, nth: &str, dim: Dim) -> Option<Prop> {
    let found = match op {
        Operand::Prop(p) => {
            let checked = prop(errors, scope, p, "a constraint")?;
            if checked.prop.dim() == dim {
                return Some(checked);
            }
            format!("`{}.{}`, {}", p.var, p.prop, checked.prop.dim())
        }
        Operand::Value(_) => "a number".to_owned(),
        Operand::Quantity(q) => match &**q {
            Quantity::Var(v) => {
                let want = if dim == Dim::Position { "pos" } else { "heading" };
                errors.error(v.span(), format!("`{kw}` takes properties, not objects: write `{v}.{want}`"));
                return None;
            }
            Quantity::Distance { .. } => "a distance".to_owned(),
            Quantity::Angle { .. } => "an angle".to_owned(),
            Quantity::Duration(_) => "a duration".to_owned(),
            Quantity::Prop(_) => unreachable!("parsed as Operand::Prop"),
        },
    };
    let want = if dim == Dim::Position { "a position like `o.pos`" } else { "a heading like `r.heading`" };
    let (first, last) = match op {
        Operand::Prop(p) => p.spans(),
        Operand::Value(v) => v.spans(),
        Operand::Quantity(q) => (q.span(), q.span()),
    };
    errors.error_between(first, last, format!("the {nth} argument of `{kw}` must be {want}, found {found}"));
    None
}

fn quantity(errors: &mut Errors, scope: &Scope, q: &Quantity) -> Option<(Q, Dim)> {
    match q {
        Quantity::Distance { kw, args } => {
            if args.len() != 2 {
                errors.error(
                    kw.span(),
                    format!("`distance` takes two positions: `distance(r.pos, o.pos)`, {} given", args.len()),
                );
                return None;
            }
            let a = position(errors, scope, &args[0], "distance", "first", Dim::Position);
            let b = position(errors, scope, &args[1], "distance", "second", Dim::Position);
            let (a, b) = (a?, b?);
            if a.var == b.var {
                errors.error(
                    b.span,
                    format!(
                        "`distance({v}.pos, {v}.pos)` is always 0: measure between two objects",
                        v = a.var
                    ),
                );
                return None;
            }
            Some((Q::Distance(a, b), Dim::Length))
        }
        Quantity::Angle { kw, args } => {
            if args.len() != 3 {
                errors.error(
                    kw.span(),
                    format!(
                        "`angle` takes an observer's position, a target's position and the observer's heading: `angle(r.pos, o.pos, r.heading)`, {} given",
                        args.len()
                    ),
                );
                return None;
            }
            let from = position(errors, scope, &args[0], "angle", "first", Dim::Position);
            let to = position(errors, scope, &args[1], "angle", "second", Dim::Position);
            let heading = position(errors, scope, &args[2], "angle", "third", Dim::Angle);
            let (from, to, heading) = (from?, to?, heading?);
            if heading.var != from.var {
                errors.error(
                    heading.span,
                    format!(
                        "`angle` measures the bearing of the target from the observer's own heading: write `angle({o}.pos, {t}.pos, {o}.heading)`",
                        o = from.var,
                        t = to.var
                    ),
                );
                return None;
            }
            if to.var == from.var {
                errors.error(
                    to.span,
                    format!(
                        "`{v}` has no bearing from itself: `angle` measures the bearing of another object",
                        v = to.var
                    ),
                );
                return None;
            }
            Some((Q::Angle { from, to, heading }, Dim::Angle))
        }
        Quantity::Prop(p) => {
            let p = prop(errors, scope, p, "a constraint")?;
            let dim = p.prop.dim();
            Some((Q::Prop(p), dim))
        }
        Quantity::Var(v) => {
            errors.error(
                v.span(),
                format!("expected a quantity: `distance(..)`, `angle(..)` or a property like `{v}.speed`, found the object `{v}`"),
            );
            None
        }
        Quantity::Duration(d) => {
            errors.error(d.span(), "the duration is constrained with `duration(10.0 s)`, in `behaviour:`");
            None
        }
    }
}

/// A value of dimension `dim`, in SI units.
fn value(errors: &mut Errors, v: &Value, dim: Dim) -> Option<Num> {
    match v {
        Value::Expr { tokens, .. } => Some(Num::Expr(tokens.clone())),
        Value::Number { value, span, unit: None } => {
            if dim.bare_allowed() {
                Some(Num::Lit(*value))
            } else {
                errors.error(
                    *span,
                    format!("an angle needs a unit: write `{value} deg` or `{value} rad` (or a suffix: `{value}deg`)"),
                );
                None
            }
        }
        Value::Number { value, unit: Some(u), .. } => match units::unit(&u.text) {
            None => {
                errors.error(u.span, format!("unknown unit `{}`; the units are {}", u.text, units::UNITS));
                None
            }
            Some((found, factor)) if found == dim => Some(Num::Lit(value * factor)),
            Some((found, _)) => {
                errors.error(
                    u.span,
                    format!("expected {dim} (units: {}), found {found} in `{}`", dim.units(), u.text),
                );
                None
            }
        },
    }
}

fn section_name(s: Section) -> &'static str {
    match s {
        Section::Attitude => "attitude",
        Section::Behaviour => "behaviour",
    }
}

/// Checks one constraint of `section`.
pub fn constraint(errors: &mut Errors, scope: &Scope, c: &ast::Constraint, section: Section) -> Option<C> {
    match c {
        ast::Constraint::Duration { kw, value: v } => {
            if section != Section::Behaviour {
                errors.error(
                    kw.span(),
                    format!(
                        "`duration(..)` is a behaviour constraint (how long the action runs): move it to `behaviour:`, it means nothing in `{}:`",
                        section_name(section)
                    ),
                );
                return None;
            }
            let n = value(errors, v, Dim::Time)?;
            if let Num::Lit(x) = n
                && !(x >= 0.0 && x.is_finite())
            {
                errors.error(v.span(), "a duration must be a finite number of seconds, at least 0");
                return None;
            }
            Some(C::Duration(n))
        }
        ast::Constraint::Constant { kw, quantity: q } => {
            if section != Section::Behaviour {
                errors.error(
                    kw.span(),
                    format!(
                        "`constant(..)` is a behaviour constraint (what stays constant while the action runs): move it to `behaviour:`, it means nothing in `{}:`",
                        section_name(section)
                    ),
                );
                return None;
            }
            let written = q;
            let (q, dim) = quantity(errors, scope, written)?;
            if dim == Dim::Position {
                errors.error(
                    q.props()[0].span,
                    "a position cannot stay constant while the robot drives; constrain `heading` or `speed`",
                );
                return None;
            }
            if !matches!(&q, Q::Prop(p) if matches!(p.prop, Property::Heading | Property::Speed)) {
                errors.error(
                    written.span(),
                    "`constant(..)` holds the agent's own `heading` or `speed` while the action runs (what a path planner can hold): write `constant(r.heading)` or `constant(r.speed)`",
                );
                return None;
            }
            Some(C::Constant(q))
        }
        ast::Constraint::Reach { kw, robot, place } => {
            if section == Section::Behaviour {
                errors.error(
                    kw.span(),
                    "`reach(..)` is an attitude constraint (where the action starts): move it to `attitude:`",
                );
                return None;
            }
            let ok =
                bound(errors, scope, robot, "a constraint") & bound(errors, scope, place, "a constraint");
            ok.then(|| C::Reach { robot: robot.clone(), place: place.clone() })
        }
        ast::Constraint::In { lhs, range } => {
            let (q, dim) = quantity(errors, scope, lhs)?;
            let q = attitude_only(errors, q, section, lhs.span())?;
            motion_only(errors, &q, section)?;
            scalar(errors, &q, dim)?;
            if let Some(span) = range.exclusive {
                errors.error(
                    span,
                    "intervals are closed: write `lo..=hi` (an exclusive bound means nothing to a measured quantity)",
                );
                return None;
            }
            let lo = match &range.lo {
                Some(v) => Some(bound_value(errors, v, dim)?),
                None => None,
            };
            let hi = match &range.hi {
                Some(v) => Some(bound_value(errors, v, dim)?),
                None => None,
            };
            if let (Some(Num::Lit(a)), Some(Num::Lit(b))) = (&lo, &hi)
                && dim == Dim::Angle
                && b - a > FULL_TURN
            {
                errors.error_between(range.spans.0, range.spans.1, WIDER_THAN_A_TURN);
                return None;
            }
            if let (Some(Num::Lit(a)), Some(Num::Lit(b))) = (&lo, &hi)
                && a > b
            {
                errors.error_between(
                    range.spans.0,
                    range.spans.1,
                    format!("empty range: the lower bound is above the upper bound, so no value lies in it (`{a:?}..={b:?}` in SI units); did you swap the bounds?"),
                );
                return None;
            }
            Some(C::Within { q, lo, hi })
        }
        ast::Constraint::Compare { lhs, op, op_span, rhs, tolerance } => {
            let (q, dim) = quantity(errors, scope, lhs)?;
            let q = attitude_only(errors, q, section, lhs.span())?;
            motion_only(errors, &q, section)?;
            if let Cmp::Other(o) = op {
                let better = match *o {
                    ">" => "`>=`",
                    "<" => "`<=`",
                    _ => "`==`, `>=`, `<=` or `in`",
                };
                errors.error(
                    *op_span,
                    format!("`{o}` is not supported: constraints are closed intervals, use {better}"),
                );
                return None;
            }
            scalar(errors, &q, dim)?;
            match rhs {
                Rhs::Value(v) => {
                    let v = bound_value(errors, v, dim)?;
                    let tol = match tolerance {
                        Some((span, t)) if *op != Cmp::Eq => {
                            errors.error(*span, "a tolerance `+- t` goes with `==` only");
                            let _ = t;
                            return None;
                        }
                        Some((_, t)) => Some(tolerance_value(errors, t, dim)?),
                        None => None,
                    };
                    if let (Some(Num::Lit(t)), Some((_, written))) = (&tol, tolerance)
                        && dim == Dim::Angle
                        && 2.0 * t > FULL_TURN
                    {
                        errors.error(written.span(), WIDER_THAN_A_TURN);
                        return None;
                    }
                    Some(match op {
                        Cmp::Eq => C::Around { q, value: v, tolerance: tol },
                        Cmp::Ge => C::Within { q, lo: Some(v), hi: None },
                        _ => C::Within { q, lo: None, hi: Some(v) },
                    })
                }
                Rhs::Quantity(r) => {
                    let (rq, rdim) = quantity(errors, scope, r)?;
                    if *op != Cmp::Eq {
                        errors.error(
                            *op_span,
                            "two quantities can only be compared with `==` (optionally `+- tolerance`); compare a quantity with a number for `>=` / `<=`",
                        );
                        return None;
                    }
                    if rdim != dim {
                        errors.error(r.span(), format!("cannot compare {dim} with {rdim}"));
                        return None;
                    }
                    let tol = match tolerance {
                        Some((_, t)) => Some(tolerance_value(errors, t, dim)?),
                        None => None,
                    };
                    Some(C::Equals { q, rhs: rq, tolerance: tol })
                }
            }
        }
    }
}

/// 360 degrees, and a little more (rounding of `deg`).
const FULL_TURN: f64 = 2.0 * std::f64::consts::PI * (1.0 + 1e-9);

const WIDER_THAN_A_TURN: &str = "this range of angles is wider than 360 deg: every direction lies in it; narrow it, or drop the constraint";

/// A bound of a quantity: a speed bound is at least 0 (a speed is a magnitude).
fn bound_value(errors: &mut Errors, v: &Value, dim: Dim) -> Option<Num> {
    let n = value(errors, v, dim)?;
    if let Num::Lit(x) = n
        && dim == Dim::Speed
        && x < 0.0
    {
        errors.error(v.span(), "a speed is at least 0: a negative speed bound means nothing");
        return None;
    }
    Some(n)
}

/// In `behaviour:`, comparisons are on the agent's own motion: `speed`, `heading`.
fn motion_only(errors: &mut Errors, q: &Q, section: Section) -> Option<()> {
    if let (Section::Behaviour, Q::Prop(p)) = (section, q)
        && p.prop == Property::MaxSpeed
    {
        errors.error(
            p.span,
            format!("`{}.max_speed` does not change while the action runs: `behaviour:` compares the agent's own `speed` or `heading`", p.var),
        );
        return None;
    }
    Some(())
}

/// Checks that a behaviour gives its duration at most once.
pub fn durations(errors: &mut Errors, behaviour: &[ast::Written]) {
    let mut kws = behaviour.iter().filter_map(|w| match &w.constraint {
        ast::Constraint::Duration { kw, .. } => Some(kw),
        _ => None,
    });
    kws.next();
    for kw in kws {
        errors
            .error(kw.span(), "`duration(..)` is given twice in this behaviour: an action has one duration");
    }
}

fn tolerance_value(errors: &mut Errors, t: &Value, dim: Dim) -> Option<Num> {
    let n = value(errors, t, dim)?;
    if let Num::Lit(x) = n
        && x < 0.0
    {
        errors.error(t.span(), "a tolerance must be at least 0");
        return None;
    }
    Some(n)
}

fn scalar(errors: &mut Errors, q: &Q, dim: Dim) -> Option<()> {
    if dim == Dim::Position {
        errors.error(
            q.props()[0].span,
            "a position is not a number: compare positions with `distance(a.pos, b.pos)`, or use `reach(a, b)`",
        );
        return None;
    }
    Some(())
}

/// Distances and angles to other objects describe the pose the action starts in.
fn attitude_only(errors: &mut Errors, q: Q, section: Section, span: Span) -> Option<Q> {
    if section == Section::Behaviour && matches!(q, Q::Distance(..) | Q::Angle { .. }) {
        let kw = if matches!(q, Q::Distance(..)) { "distance" } else { "angle" };
        errors.error(
            span,
            format!("`{kw}(..)` comparisons are attitude constraints (the pose the action starts in): move this to `attitude:`; `behaviour:` takes `duration(..)`, `constant(..)` and the agent's own `speed` / `heading`"),
        );
        return None;
    }
    Some(q)
}

/// Checks an `order_by` quantity.
pub fn order_by(errors: &mut Errors, scope: &Scope, q: &Quantity) -> Option<Q> {
    let (q, _) = quantity(errors, scope, q)?;
    if let Q::Prop(p) = &q
        && p.prop == Property::Position
    {
        errors.error(p.span, "a position is not a number: order by `distance(a.pos, b.pos)`");
        return None;
    }
    Some(q)
}

//! The checks rustc cannot make: duplicate names, variables used before any parameter or
//! precondition binds them, properties and units of geometric constraints, and which
//! section a constraint may appear in. Every error is recorded (see [`Errors`]); the
//! result is the checked form the expansion works from.
//!
//! Names, arities and argument types of predicates, operators, methods and object types
//! are left to rustc: the expansion writes each as an ordinary Rust item use, once, at
//! the user's tokens.

use proc_macro2::{Span, TokenStream};
use syn::Ident;

use crate::ast::{self, Arg, Call, Cmp, Operand, Quantity, Rhs, TaskItem, Value};
use crate::ctxt::{Errors, closest};
use crate::units::{self, Dim};

/// A variable in scope: its name and its slot in the binding row.
#[derive(Clone)]
pub struct Scope {
    vars: Vec<Ident>,
}

impl Scope {
    fn slot(&self, name: &Ident) -> Option<usize> {
        self.vars.iter().position(|v| v == name)
    }

    /// Variables per binding.
    pub fn len(&self) -> usize {
        self.vars.len()
    }

    /// The variables, in slot order.
    pub fn vars(&self) -> &[Ident] {
        &self.vars
    }

    fn names(&self) -> String {
        self.vars.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(", ")
    }
}

/// What a literal says of one argument position.
#[derive(Clone)]
pub enum Term {
    Bound(Ident),
    /// A new variable, first seen here: its slot.
    Bind(Ident, usize),
    /// A new variable already bound at an earlier position of this literal.
    Same(Ident, usize),
    Any(Span),
}

/// A checked precondition.
pub enum Lit {
    Atom { not: bool, path: syn::Path, paren: Span, terms: Vec<Term> },
    Compare { lhs: Ident, eq: bool, rhs: Ident },
}

/// A checked property use: `var.prop`.
#[derive(Clone)]
pub struct Prop {
    pub var: Ident,
    pub prop: Property,
    /// The span of `var.prop`.
    pub span: Span,
}

/// The concept properties of the vocabulary.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Property {
    Position,
    Heading,
    Speed,
    MaxSpeed,
}

impl Property {
    const ALL: [(&'static str, Property); 4] = [
        ("pos", Property::Position),
        ("heading", Property::Heading),
        ("speed", Property::Speed),
        ("max_speed", Property::MaxSpeed),
    ];

    fn dim(self) -> Dim {
        match self {
            Property::Position => Dim::Position,
            Property::Heading => Dim::Angle,
            Property::Speed | Property::MaxSpeed => Dim::Speed,
        }
    }

    /// Only robots have it.
    fn robot_only(self) -> bool {
        self != Property::Position
    }
}

/// A checked quantity.
#[derive(Clone)]
pub enum Q {
    Distance(Prop, Prop),
    Angle { from: Prop, to: Prop, heading: Prop },
    Prop(Prop),
}

impl Q {
    fn props(&self) -> Vec<&Prop> {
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
    fn props(&self) -> Vec<&Prop> {
        match self {
            C::Within { q, .. } | C::Around { q, .. } | C::Constant(q) => q.props(),
            C::Equals { q, rhs, .. } => q.props().into_iter().chain(rhs.props()).collect(),
            C::Duration(_) | C::Reach { .. } => Vec::new(),
        }
    }
}

/// A checked subtask list entry.
pub enum Task {
    Call { path: syn::Path, paren: Span, args: Vec<Ident> },
    Ordered(Vec<Task>),
    Unordered(Vec<Task>),
}

/// Which section a constraint is in.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Section {
    Attitude,
    Behaviour,
}

/// Checks that parameter names are distinct; returns the scope they open.
pub fn params(errors: &mut Errors, params: &[ast::Param]) -> Scope {
    let mut vars: Vec<Ident> = Vec::new();
    for p in params {
        if vars.contains(&p.name) {
            errors.error(
                p.name.span(),
                format!("parameter `{}` is declared twice; give each parameter its own name", p.name),
            );
        }
        vars.push(p.name.clone());
    }
    Scope { vars }
}

/// Checks a precondition, binding its new variables left to right.
pub fn preconditions(errors: &mut Errors, scope: &mut Scope, pre: &[ast::Literal]) -> Vec<Lit> {
    let mut out = Vec::new();
    for lit in pre {
        match lit {
            ast::Literal::Compare { lhs, eq, rhs } => {
                for v in [lhs, rhs] {
                    if scope.slot(v).is_none() {
                        errors.error(
                            v.span(),
                            format!(
                                "`{v}` is not bound here: `==` and `!=` compare variables bound by the parameters or by earlier literals ({})",
                                scope.names()
                            ),
                        );
                    }
                }
                out.push(Lit::Compare { lhs: lhs.clone(), eq: *eq, rhs: rhs.clone() });
            }
            ast::Literal::Atom { not, call } => {
                let mut terms: Vec<Term> = Vec::new();
                for arg in &call.args {
                    let term = match arg {
                        Arg::Any(u) => Term::Any(u.span),
                        Arg::Var(v) => {
                            if scope.slot(v).is_some() {
                                Term::Bound(v.clone())
                            } else if let Some(pos) =
                                terms.iter().position(|t| matches!(t, Term::Bind(b, _) if b == v))
                            {
                                Term::Same(v.clone(), pos)
                            } else if not.is_some() {
                                errors.error(
                                    v.span(),
                                    format!("`{v}` is not bound here: a negated literal binds no variable; bind `{v}` in an earlier literal, or write `_` for \"any object\""),
                                );
                                Term::Any(v.span())
                            } else {
                                let slot = scope.len()
                                    + terms.iter().filter(|t| matches!(t, Term::Bind(..))).count();
                                Term::Bind(v.clone(), slot)
                            }
                        }
                    };
                    terms.push(term);
                }
                for t in &terms {
                    if let Term::Bind(v, _) = t {
                        scope.vars.push(v.clone());
                    }
                }
                out.push(Lit::Atom {
                    not: not.is_some(),
                    path: call.path.clone(),
                    paren: call.paren.span.join(),
                    terms,
                });
            }
        }
    }
    out
}

fn bound(errors: &mut Errors, scope: &Scope, v: &Ident, what: &str) -> bool {
    if scope.slot(v).is_some() {
        return true;
    }
    let hint = closest(
        &v.to_string(),
        scope.vars.iter().map(|s| s.to_string()).collect::<Vec<_>>().iter().map(String::as_str),
    )
    .map(|c| format!(" (did you mean `{c}`?)"))
    .unwrap_or_default();
    errors.error(
        v.span(),
        format!(
            "unbound variable `{v}` in {what}{hint}: no parameter and no earlier precondition binds it (bound here: {})",
            scope.names()
        ),
    );
    false
}

/// Checks effect atoms: every argument bound, no `_`.
pub fn effects(
    errors: &mut Errors,
    scope: &Scope,
    calls: &[Call],
    section: &str,
) -> Vec<(syn::Path, Span, Vec<Ident>)> {
    calls.iter().map(|c| (c.path.clone(), c.paren.span.join(), args(errors, scope, c, section))).collect()
}

fn args(errors: &mut Errors, scope: &Scope, call: &Call, what: &str) -> Vec<Ident> {
    call.args
        .iter()
        .map(|a| match a {
            Arg::Var(v) => {
                bound(errors, scope, v, what);
                v.clone()
            }
            Arg::Any(u) => {
                errors.error(u.span, format!("`_` is not allowed in {what}: name a bound variable"));
                Ident::new("_", u.span)
            }
        })
        .collect()
}

/// Checks a subtask list.
pub fn tasks(errors: &mut Errors, scope: &Scope, items: &[TaskItem]) -> Vec<Task> {
    items
        .iter()
        .map(|item| match item {
            TaskItem::Task(call) => Task::Call {
                path: call.path.clone(),
                paren: call.paren.span.join(),
                args: args(errors, scope, call, "subtasks"),
            },
            TaskItem::Ordered(items) => Task::Ordered(tasks(errors, scope, items)),
            TaskItem::Unordered(items) => Task::Unordered(tasks(errors, scope, items)),
        })
        .collect()
}

fn prop(errors: &mut Errors, scope: &Scope, p: &ast::PropRef, what: &str) -> Option<Prop> {
    let name = p.prop.to_string();
    let property = Property::ALL.iter().find(|(n, _)| *n == name).map(|&(_, p)| p);
    let ok = bound(errors, scope, &p.var, what);
    let Some(property) = property else {
        let hint = closest(&name, Property::ALL.iter().map(|(n, _)| *n))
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
            Some((Q::Distance(a?, b?), Dim::Length))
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
            let (q, dim) = quantity(errors, scope, q)?;
            if dim == Dim::Position {
                errors.error(
                    q.props()[0].span,
                    "a position cannot stay constant while the robot drives; constrain `heading` or `speed`",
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
            scalar(errors, &q, dim)?;
            if let Some(span) = range.exclusive {
                errors.error(
                    span,
                    "intervals are closed: write `lo..=hi` (an exclusive bound means nothing to a measured quantity)",
                );
                return None;
            }
            let lo = match &range.lo {
                Some(v) => Some(value(errors, v, dim)?),
                None => None,
            };
            let hi = match &range.hi {
                Some(v) => Some(value(errors, v, dim)?),
                None => None,
            };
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
                    let v = value(errors, v, dim)?;
                    let tol = match tolerance {
                        Some((span, t)) if *op != Cmp::Eq => {
                            errors.error(*span, "a tolerance `+- t` goes with `==` only");
                            let _ = t;
                            return None;
                        }
                        Some((_, t)) => Some(tolerance_value(errors, t, dim)?),
                        None => None,
                    };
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

/// Whether the constraints use a robot-only property of `var` (then rustc already
/// checks that `var` is a robot, through that property).
pub fn uses_robot_property(constraints: &[C], var: &Ident) -> bool {
    constraints.iter().flat_map(C::props).any(|p| p.prop.robot_only() && p.var == *var)
}

/// The agent: named with `agent:`, or the one object whose robot properties
/// (`heading`, `speed`, `max_speed`) the constraints use, or the first object of the
/// first `distance` / `angle` / `reach`.
pub fn agent(
    errors: &mut Errors,
    scope: &Scope,
    explicit: Option<&Ident>,
    constraints: &[C],
    span: Span,
) -> Option<(usize, Ident)> {
    if let Some(a) = explicit {
        return bound(errors, scope, a, "`agent:`").then(|| (scope.slot(a).unwrap_or(0), a.clone()));
    }
    if constraints.is_empty() {
        return None;
    }
    let mut robots: Vec<&Ident> = Vec::new();
    for c in constraints {
        for p in c.props() {
            if p.prop.robot_only() && !robots.contains(&&p.var) {
                robots.push(&p.var);
            }
        }
    }
    let chosen = match robots.as_slice() {
        [one] => Some((*one).clone()),
        [] => constraints.iter().find_map(|c| match c {
            C::Reach { robot, .. } => Some(robot.clone()),
            C::Within { q, .. } | C::Around { q, .. } | C::Equals { q, .. } | C::Constant(q) => match q {
                Q::Distance(a, _) => Some(a.var.clone()),
                Q::Angle { from, .. } => Some(from.var.clone()),
                Q::Prop(p) => Some(p.var.clone()),
            },
            C::Duration(_) => None,
        }),
        many => {
            let names = many.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(", ");
            errors.error(
                many[1].span(),
                format!("several robots appear in the constraints ({names}): name the one that moves with `agent: {}`", many[0]),
            );
            return None;
        }
    };
    match chosen {
        Some(a) => scope.slot(&a).map(|slot| (slot, a)),
        None => {
            errors.error(span, "which robot performs this operator? name it with `agent: r`");
            None
        }
    }
}

/// Checks that decomposition labels are distinct.
pub fn labels(errors: &mut Errors, labels: &[&Ident]) {
    for (i, l) in labels.iter().enumerate() {
        if labels[..i].contains(l) {
            errors.error(
                l.span(),
                format!("decomposition `{l}` is defined twice; give each decomposition its own label"),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn scope(names: &[&str]) -> Scope {
        Scope { vars: names.iter().map(|n| Ident::new(n, Span::call_site())).collect() }
    }

    fn messages(errors: Errors) -> Vec<String> {
        match errors.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        }
    }

    fn check_constraint(tokens: TokenStream, section: Section) -> (Option<C>, Vec<String>) {
        let c: ast::Constraint = syn::parse2(tokens).unwrap();
        let mut errors = Errors::new();
        let out = constraint(&mut errors, &scope(&["r", "o"]), &c, section);
        (out, messages(errors))
    }

    #[test]
    fn preconditions_bind_left_to_right() {
        let pre: Vec<ast::Literal> = vec![
            syn::parse2(quote!(has(r, c))).unwrap(),
            syn::parse2(quote!(at(c, w, w))).unwrap(),
            syn::parse2(quote!(!busy(c, _))).unwrap(),
        ];
        let mut errors = Errors::new();
        let mut s = scope(&["r"]);
        let lits = preconditions(&mut errors, &mut s, &pre);
        assert!(messages(errors).is_empty());
        let names: Vec<String> = s.vars().iter().map(|v| v.to_string()).collect();
        assert_eq!(names, ["r", "c", "w"]);
        let Lit::Atom { terms, .. } = &lits[1] else { panic!() };
        assert!(matches!(&terms[..], [Term::Bound(_), Term::Bind(_, 2), Term::Same(_, 1)]));
    }

    #[test]
    fn negation_binds_nothing() {
        let pre: Vec<ast::Literal> = vec![syn::parse2(quote!(!at(r, w))).unwrap()];
        let mut errors = Errors::new();
        preconditions(&mut errors, &mut scope(&["r"]), &pre);
        assert!(messages(errors)[0].contains("negated literal binds no variable"));
    }

    #[test]
    fn the_design_cards_constraints_check() {
        let (c, e) = check_constraint(quote!(distance(r.pos, o.pos) in 10.0..=20.0), Section::Attitude);
        assert!(e.is_empty(), "{e:?}");
        assert!(matches!(c, Some(C::Within { lo: Some(Num::Lit(10.0)), hi: Some(Num::Lit(20.0)), .. })));
        let (c, e) = check_constraint(quote!(angle(r.pos, o.pos, r.heading) == 90 deg), Section::Attitude);
        assert!(e.is_empty(), "{e:?}");
        let Some(C::Around { value: Num::Lit(v), tolerance: None, .. }) = c else { panic!() };
        assert!((v - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let (c, e) = check_constraint(quote!(r.speed == r.max_speed), Section::Attitude);
        assert!(e.is_empty() && matches!(c, Some(C::Equals { .. })));
        let (c, e) = check_constraint(quote!(duration(10.0 s)), Section::Behaviour);
        assert!(e.is_empty() && matches!(c, Some(C::Duration(Num::Lit(10.0)))));
        let (_, e) =
            check_constraint(quote!(angle(r.pos, o.pos, r.heading) == 90deg + -1deg), Section::Attitude);
        assert!(e.is_empty(), "{e:?}");
    }

    #[test]
    fn wrong_constraints_are_explained() {
        let cases = [
            (
                quote!(distance(r.pos, 10.0) <= 3.0),
                Section::Attitude,
                "must be a position like `o.pos`, found a number",
            ),
            (quote!(distance(r.pos, r.speed) <= 3.0), Section::Attitude, "found `r.speed`, a speed"),
            (quote!(angle(r.pos, o.pos, r.heading) == 90), Section::Attitude, "an angle needs a unit"),
            (quote!(distance(r.pos, o.pos) in 20.0..=10.0), Section::Attitude, "empty range"),
            (quote!(distance(r.pos, o.pos) in 10.0..20.0), Section::Attitude, "intervals are closed"),
            (quote!(r.poss == 1.0), Section::Attitude, "unknown property `poss` (did you mean `pos`?)"),
            (quote!(duration(10 s)), Section::Attitude, "move it to `behaviour:`"),
            (quote!(distance(r.pos, o.pos) <= 3.0), Section::Behaviour, "move this to `attitude:`"),
            (quote!(r.speed == 3 deg), Section::Attitude, "expected a speed"),
            (quote!(r.speed > 3.0), Section::Attitude, "use `>=`"),
            (quote!(distance(x.pos, o.pos) <= 3.0), Section::Attitude, "unbound variable `x`"),
            (quote!(r.speed == 1.0 furlong), Section::Attitude, "unknown unit `furlong`"),
        ];
        for (tokens, section, expected) in cases {
            let text = tokens.to_string();
            let (c, e) = check_constraint(tokens, section);
            assert!(c.is_none(), "{text}");
            assert!(e.iter().any(|m| m.contains(expected)), "{text}: {e:?}");
        }
    }

    #[test]
    fn the_agent_is_the_robot_of_the_constraints() {
        let mut errors = Errors::new();
        let s = scope(&["o", "r"]);
        let c = [
            check_constraint(quote!(distance(o.pos, r.pos) <= 3.0), Section::Attitude).0.unwrap(),
            check_constraint(quote!(r.speed == r.max_speed), Section::Attitude).0.unwrap(),
        ];
        let (slot, name) = agent(&mut errors, &s, None, &c, Span::call_site()).unwrap();
        assert_eq!((slot, name.to_string().as_str()), (1, "r"));
        assert!(agent(&mut errors, &s, None, &[], Span::call_site()).is_none());
    }
}

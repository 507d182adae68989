//! From s-expressions to the typed syntax tree.

use super::ast::{
    Action, Atom, Domain, GroundAtom, GroundLiteral, Literal, Metric, Name, OBJECT, Optimization,
    PredicateDecl, Problem, Span, TypeDecl, TypedName,
};
use super::error::{PddlError, PddlErrorKind, closest_name};
use crate::sexpr::{SExpr, parse_one};

/// Requirement flags this reader accepts.
pub const SUPPORTED_REQUIREMENTS: &[&str] = &[":strips", ":typing", ":negative-preconditions"];

const DOMAIN_SECTIONS: &[&str] = &[":requirements", ":types", ":constants", ":predicates", ":action"];
const UNSUPPORTED_DOMAIN_SECTIONS: &[&str] =
    &[":functions", ":durative-action", ":derived", ":constraints", ":process", ":event"];
const PROBLEM_SECTIONS: &[&str] = &[":domain", ":requirements", ":objects", ":init", ":goal", ":metric"];
const UNSUPPORTED_PROBLEM_SECTIONS: &[&str] = &[":constraints", ":length"];
/// Requirement flags of PDDL 1.2 to 3.1 that this reader does not handle,
/// for did-you-mean on misspelt flags.
const OTHER_REQUIREMENTS: &[&str] = &[
    ":adl",
    ":equality",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":conditional-effects",
    ":disjunctive-preconditions",
    ":fluents",
    ":numeric-fluents",
    ":object-fluents",
    ":durative-actions",
    ":duration-inequalities",
    ":continuous-effects",
    ":derived-predicates",
    ":timed-initial-literals",
    ":preferences",
    ":constraints",
    ":action-costs",
];
/// Formula heads refused where an atom is expected (also the quick HDDL reader's:
/// `htn_core::pddl::hddl`, which declines a problem using one).
pub const UNSUPPORTED_FORMULAS: &[&str] = &[
    "or",
    "imply",
    "exists",
    "forall",
    "when",
    "=",
    "<",
    ">",
    "<=",
    ">=",
    "increase",
    "decrease",
    "assign",
    "scale-up",
    "scale-down",
];

pub(crate) type Result<T> = std::result::Result<T, PddlError>;

pub(crate) fn err<T>(span: Span, kind: PddlErrorKind) -> Result<T> {
    Err(PddlError::new(span, kind))
}

pub(crate) fn expected<T>(span: Span, expected: impl Into<String>, found: String, hint: &str) -> Result<T> {
    err(span, PddlErrorKind::Expected { expected: expected.into(), found, hint: hint.to_string() })
}

/// The items of a list, or an error saying `what` was expected.
pub(crate) fn list<'a>(e: &'a SExpr, what: &str, hint: &str) -> Result<&'a [SExpr]> {
    match e {
        SExpr::List { items, .. } => Ok(items),
        SExpr::Atom { .. } => expected(e.span(), what, e.describe(), hint),
    }
}

/// A name (not a list), checked to be a variable or not as `var` says.
pub(crate) fn name(e: &SExpr, what: &str, var: Option<bool>) -> Result<Name> {
    match e {
        SExpr::Atom { text, span } => {
            let is_var = text.starts_with('?');
            match var {
                Some(true) if !is_var => expected(*span, what, e.describe(), "variables start with `?`"),
                Some(false) if is_var => {
                    expected(*span, what, e.describe(), "variables are only allowed in action schemas")
                }
                _ if text == "-" => expected(*span, what, e.describe(), ""),
                _ => Ok(Name { name: text.clone(), span: *span }),
            }
        }
        SExpr::List { .. } => expected(e.span(), what, e.describe(), ""),
    }
}

/// The element at `i` of `items`, or an "expected ..., found `)`" error at the
/// closing parenthesis of `parent`.
pub(crate) fn nth<'a>(items: &'a [SExpr], i: usize, parent: &SExpr, what: &str) -> Result<&'a SExpr> {
    match items.get(i) {
        Some(e) => Ok(e),
        None => expected(parent.end(), what, "`)`".into(), ""),
    }
}

/// Parses a typed list: `a b - t c - u d` (untyped names get [`OBJECT`]).
pub(crate) fn typed_list(items: &[SExpr], var: bool, what: &str) -> Result<Vec<TypedName>> {
    typed_list_of(items, var, what, false)
}

/// [`typed_list`] of variables whose types may be unions, `?x - (either a b)`: the
/// type is then written `(either a b)` (see [`either_members`](super::either_members)).
pub(crate) fn typed_variables(items: &[SExpr], what: &str) -> Result<Vec<TypedName>> {
    typed_list_of(items, true, what, true)
}

fn typed_list_of(items: &[SExpr], var: bool, what: &str, either: bool) -> Result<Vec<TypedName>> {
    let mut out = Vec::new();
    let mut pending: Vec<Name> = Vec::new();
    let mut i = 0;
    while i < items.len() {
        let e = &items[i];
        if e.as_atom() == Some("-") {
            let Some(ty) = items.get(i + 1) else {
                return expected(e.span(), "a type name after `-`", "`)`".into(), "");
            };
            if ty.head() == Some("either") && either {
                let members = list(ty, "", "")?[1..]
                    .iter()
                    .map(|m| name(m, "a type name in `(either ..)`", Some(false)).map(|n| n.name))
                    .collect::<Result<Vec<_>>>()?;
                if pending.is_empty() || members.is_empty() {
                    return expected(ty.span(), "`(either type ...)` after names", ty.describe(), "");
                }
                let union = format!("(either {})", members.join(" "));
                for n in pending.drain(..) {
                    out.push(TypedName { name: n.name, ty: union.clone(), span: n.span, ty_span: ty.span() });
                }
                i += 2;
                continue;
            }
            if ty.head() == Some("either") {
                return err(
                    ty.span(),
                    PddlErrorKind::Unsupported {
                        feature: "`(either`".into(),
                        hint: "declare a common parent type instead".into(),
                    },
                );
            }
            let ty = name(ty, "a type name after `-`", Some(false))?;
            if pending.is_empty() {
                return expected(e.span(), what, "`-`".into(), "a `-` must follow the names it types");
            }
            for n in pending.drain(..) {
                out.push(TypedName { name: n.name, ty: ty.name.clone(), span: n.span, ty_span: ty.span });
            }
            i += 2;
        } else {
            pending.push(name(e, what, Some(var))?);
            i += 1;
        }
    }
    out.extend(pending.into_iter().map(|n| TypedName {
        name: n.name,
        ty: OBJECT.to_string(),
        span: n.span,
        ty_span: n.span,
    }));
    Ok(out)
}

/// Checks `(define (KIND NAME) ...)` and returns the name and the sections.
pub(crate) fn define<'a>(e: &'a SExpr, kind: &str) -> Result<(Name, &'a [SExpr])> {
    let items = list(e, "`(define`", "")?;
    match items.first().and_then(SExpr::as_atom) {
        Some("define") => {}
        _ => {
            let found = items.first().map_or("`()`".into(), SExpr::describe);
            let at = items.first().map_or(e.span(), SExpr::span);
            return expected(at, "`define`", found, "a PDDL file starts with `(define`");
        }
    }
    let what = format!("`({kind} NAME)`");
    let header = nth(items, 1, e, &what)?;
    let h = list(header, &what, "")?;
    match h.first().and_then(SExpr::as_atom) {
        Some(k) if k == kind => {}
        _ => {
            let other = if kind == "domain" { "problem" } else { "domain" };
            let hint = if h.first().and_then(SExpr::as_atom) == Some(other) {
                format!("this is a {other} file, not a {kind} file")
            } else {
                String::new()
            };
            let at = h.first().map_or(header.span(), SExpr::span);
            let found = h.first().map_or("`)`".into(), SExpr::describe);
            return expected(at, format!("`{kind}`"), found, &hint);
        }
    }
    let n = name(nth(h, 1, header, &format!("the {kind}'s name"))?, "a name", Some(false))?;
    if let Some(extra) = h.get(2) {
        return expected(extra.span(), "`)`", extra.describe(), "");
    }
    Ok((n, &items[2..]))
}

/// The keyword heading a section, or an error listing the known ones.
fn section<'a>(e: &'a SExpr, known: &[&str], unsupported: &[&str]) -> Result<(&'a str, &'a [SExpr])> {
    let listing = known.iter().map(|k| format!("`({k}`")).collect::<Vec<_>>().join(", ");
    let items = list(e, "a section such as `(:init`", "")?;
    let head = items.first().and_then(SExpr::as_atom);
    match head {
        Some(k) if known.contains(&k) => Ok((k, &items[1..])),
        Some(k) if unsupported.contains(&k) => {
            err(e.span(), PddlErrorKind::Unsupported { feature: format!("`({k}`"), hint: String::new() })
        }
        _ => {
            let found = e.describe();
            match head.and_then(|h| closest_name(h, known.iter().copied())) {
                Some(s) => {
                    expected(e.span(), format!("`({s}`"), found, &format!("the sections are {listing}"))
                }
                None => expected(e.span(), format!("one of {listing}"), found, ""),
            }
        }
    }
}

fn requirements(items: &[SExpr]) -> Result<Vec<Name>> {
    let mut out = Vec::new();
    for e in items {
        let n = name(e, "a requirement flag such as `:typing`", Some(false))?;
        if !n.name.starts_with(':') {
            return expected(
                n.span,
                "a requirement flag such as `:typing`",
                e.describe(),
                "flags start with `:`",
            );
        }
        if !SUPPORTED_REQUIREMENTS.contains(&n.name.as_str()) {
            let known = SUPPORTED_REQUIREMENTS.iter().chain(OTHER_REQUIREMENTS).copied();
            let hint = match closest_name(&n.name, known)
                .filter(|_| !OTHER_REQUIREMENTS.contains(&n.name.as_str()))
            {
                Some(s) => format!(
                    "did you mean `{s}`? supported flags are :strips, :typing and :negative-preconditions"
                ),
                None => "supported flags are :strips, :typing and :negative-preconditions".into(),
            };
            return err(n.span, PddlErrorKind::Unsupported { feature: format!("`{}`", n.name), hint });
        }
        out.push(n);
    }
    Ok(out)
}

/// A formula's head as an unsupported feature, if it is one.
fn reject_unsupported(e: &SExpr) -> Result<()> {
    if let Some(h) = e.head()
        && UNSUPPORTED_FORMULAS.contains(&h)
    {
        let hint = if h == "=" {
            "equality is not supported; use a predicate such as `(different ?a ?b)`"
        } else {
            ""
        };
        return err(e.span(), PddlErrorKind::Unsupported { feature: format!("`({h}`"), hint: hint.into() });
    }
    Ok(())
}

/// `(pred arg ...)`; `var` says whether variables are allowed (None: both).
pub(crate) fn atom(e: &SExpr, var: Option<bool>) -> Result<(String, Vec<Name>, Span)> {
    reject_unsupported(e)?;
    let items = list(e, "an atom `(predicate arg ...)`", "")?;
    let Some(first) = items.first() else {
        return expected(e.span(), "an atom `(predicate arg ...)`", "`()`".into(), "");
    };
    let pred = name(first, "a predicate name", Some(false))?;
    let what = match var {
        Some(false) => "an object name",
        _ => "a variable or constant",
    };
    let args = items[1..]
        .iter()
        .map(|a| {
            if a.as_list().is_some() {
                let hint = format!(
                    "arguments are names; if this is the next atom, the `)` of `({}` at line {}, column {} is \
                     missing",
                    pred.name,
                    e.span().line,
                    e.span().col
                );
                return expected(a.span(), what, a.describe(), &hint);
            }
            let n = name(a, what, var)?;
            if n.name.starts_with(':') {
                return expected(n.span, what, a.describe(), "");
            }
            Ok(n)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((pred.name, args, e.span()))
}

/// `(= (f o ...) number)` in `:init`.
fn ground_value(e: &SExpr) -> Result<super::ast::GroundValue> {
    let hint = "a fluent's initial value is `(= (function object ...) number)`";
    let items = list(e, "`(= (function object ...) number)`", hint)?;
    let (Some(fluent), Some(value)) = (items.get(1), items.get(2)) else {
        return expected(e.span(), "`(= (function object ...) number)`", e.describe(), hint);
    };
    if let Some(extra) = items.get(3) {
        return expected(extra.span(), "`)`", extra.describe(), hint);
    }
    let (function, args, _) = atom(fluent, Some(false))?;
    let text = match value.as_atom() {
        Some(t) if t.parse::<f64>().is_ok_and(f64::is_finite) => t.to_owned(),
        _ => return expected(value.span(), "a number", value.describe(), hint),
    };
    Ok(super::ast::GroundValue { function, args, value: text, span: e.span() })
}

/// A conjunction of literals: `()`, a literal, or `(and ...)` (nested `and`s
/// are flattened). Calls `f(positive, atom expression, literal span)` for each
/// literal, in source order; the literal span is that of the `(not` when
/// negated. Iterative: the nesting is bounded by the reader, but a walk over
/// it needs no stack frames of its own.
pub(crate) fn conjunction(e: &SExpr, f: &mut dyn FnMut(bool, &SExpr, Span) -> Result<()>) -> Result<()> {
    let mut todo: Vec<&SExpr> = vec![e];
    while let Some(e) = todo.pop() {
        reject_unsupported(e)?;
        let items = list(e, "a formula such as `(and ...)`", "")?;
        match e.head() {
            _ if items.is_empty() => {}
            // Reversed, so that popping visits the conjuncts in order.
            Some("and") => todo.extend(items[1..].iter().rev()),
            Some("not") => {
                let inner = match &items[1..] {
                    [inner] => inner,
                    _ => {
                        return expected(
                            e.span(),
                            "`(not (predicate ...))`",
                            e.describe(),
                            "`not` takes one atom",
                        );
                    }
                };
                reject_unsupported(inner)?;
                if matches!(inner.head(), Some("and" | "not")) {
                    return err(
                        inner.span(),
                        PddlErrorKind::Unsupported {
                            feature: format!("`(not {}`", inner.describe().trim_matches('`')),
                            hint: "only a single atom may be negated".into(),
                        },
                    );
                }
                f(false, inner, e.span())?;
            }
            _ => f(true, e, e.span())?,
        }
    }
    Ok(())
}

/// Renders an expression as normalised text: names separated by single
/// spaces, lists in parentheses. Recursive, within [`MAX_NESTING`](super::sexpr::MAX_NESTING).
fn render(e: &SExpr, out: &mut String) {
    match e {
        SExpr::Atom { text, .. } => out.push_str(text),
        SExpr::List { items, .. } => {
            out.push('(');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(' ');
                }
                render(item, out);
            }
            out.push(')');
        }
    }
}

/// `(:metric minimize EXPR)`.
fn metric(items: &[SExpr], whole: &SExpr) -> Result<Metric> {
    let what = "`minimize` or `maximize`";
    let dir = nth(items, 0, whole, what)?;
    let optimization = match dir.as_atom() {
        Some("minimize") => Optimization::Minimize,
        Some("maximize") => Optimization::Maximize,
        _ => {
            let hint = dir
                .as_atom()
                .and_then(|d| closest_name(d, ["minimize", "maximize"]))
                .map(|s| format!("did you mean `{s}`?"))
                .unwrap_or_else(|| "write `(:metric minimize (total-cost))`".into());
            return expected(dir.span(), what, dir.describe(), &hint);
        }
    };
    let expr = nth(items, 1, whole, "the expression to optimise, e.g. `(total-cost)`")?;
    if let Some(extra) = items.get(2) {
        return expected(extra.span(), "`)`", extra.describe(), "the metric is one expression");
    }
    let mut expression = String::new();
    render(expr, &mut expression);
    Ok(Metric { optimization, expression, span: whole.span() })
}

pub(crate) fn action(items: &[SExpr], whole: &SExpr) -> Result<Action> {
    let n = name(nth(items, 0, whole, "the action's name")?, "the action's name", Some(false))?;
    let mut act = Action::named(n.name, whole.span());
    let mut i = 1;
    while i < items.len() {
        let key = &items[i];
        let what = "`:parameters`, `:precondition` or `:effect`";
        let k = match key.as_atom() {
            Some(k @ (":parameters" | ":precondition" | ":effect")) => k,
            Some(":vars" | ":duration" | ":condition") => {
                return err(
                    key.span(),
                    PddlErrorKind::Unsupported { feature: key.describe(), hint: String::new() },
                );
            }
            _ => {
                let hint = key
                    .as_atom()
                    .and_then(|k| closest_name(k, [":parameters", ":precondition", ":effect"]))
                    .map(|s| format!("did you mean `{s}`?"))
                    .unwrap_or_default();
                return expected(key.span(), what, key.describe(), &hint);
            }
        };
        let value = nth(items, i + 1, whole, &format!("a value after `{k}`"))?;
        match k {
            ":parameters" => {
                let ps = list(value, "a parameter list `(?x - type ...)`", "")?;
                act.params = typed_list(ps, true, "a parameter `?name`")?;
            }
            ":precondition" => conjunction(value, &mut |positive, e, literal| {
                let (predicate, args, span) = atom(e, None)?;
                act.precondition.push(Literal {
                    positive,
                    atom: Atom { predicate, args, span },
                    span: literal,
                });
                Ok(())
            })?,
            _ => conjunction(value, &mut |positive, e, _| {
                let (predicate, args, span) = atom(e, None)?;
                let a = Atom { predicate, args, span };
                if positive {
                    act.add.push(a);
                } else {
                    act.del.push(a);
                }
                Ok(())
            })?,
        }
        i += 2;
    }
    Ok(act)
}

/// Parses a domain from PDDL text (syntax only; see [`Domain::check`]).
pub fn parse_domain(src: &str) -> Result<Domain> {
    let root = parse_one(src)?;
    let (n, sections) = define(&root, "domain")?;
    let mut d = Domain { name: n.name, span: root.span(), ..Domain::default() };
    for s in sections {
        domain_section(&mut d, s, requirements)?;
    }
    Ok(d)
}

/// Reads one section of a domain into `d` (requirement flags checked by `flags`): shared
/// with the HDDL reader, whose domains have these sections too.
pub(crate) fn domain_section(
    d: &mut Domain,
    s: &SExpr,
    flags: fn(&[SExpr]) -> Result<Vec<Name>>,
) -> Result<()> {
    {
        let (k, items) = section(s, DOMAIN_SECTIONS, UNSUPPORTED_DOMAIN_SECTIONS)?;
        match k {
            ":requirements" => d.requirements.extend(flags(items)?),
            ":types" => {
                for t in typed_list(items, false, "a type name")? {
                    d.types.push(TypeDecl { name: t.name, parent: t.ty, span: t.span });
                }
            }
            ":constants" => d.constants.extend(typed_list(items, false, "a constant name")?),
            ":predicates" => {
                for p in items {
                    let ps = list(p, "a predicate declaration `(name ?x - type ...)`", "")?;
                    let n = name(nth(ps, 0, p, "a predicate name")?, "a predicate name", Some(false))?;
                    d.predicates.push(PredicateDecl {
                        name: n.name,
                        params: typed_list(&ps[1..], true, "a parameter `?name`")?,
                        span: p.span(),
                    });
                }
            }
            _ => d.actions.push(action(items, s)?),
        }
    }
    Ok(())
}

/// Parses a problem from PDDL text (syntax only; see [`Problem::check`]).
pub fn parse_problem(src: &str) -> Result<Problem> {
    let root = parse_one(src)?;
    let (n, sections) = define(&root, "problem")?;
    let mut p = Problem { name: n.name, span: root.span(), ..Problem::default() };
    let mut seen: Vec<&str> = Vec::new();
    for s in sections {
        let (k, items) = section(s, PROBLEM_SECTIONS, UNSUPPORTED_PROBLEM_SECTIONS)?;
        if seen.contains(&k) {
            return expected(
                s.span(),
                "each section once",
                s.describe(),
                "merge the repeated section into the first",
            );
        }
        seen.push(k);
        match k {
            ":domain" => {
                p.domain = name(nth(items, 0, s, "the domain's name")?, "the domain's name", Some(false))?;
                if let Some(extra) = items.get(1) {
                    return expected(extra.span(), "`)`", extra.describe(), "");
                }
            }
            ":requirements" => p.requirements = requirements(items)?,
            ":objects" => p.objects = typed_list(items, false, "an object name")?,
            ":init" => init(&mut p, items)?,
            ":goal" => goal(&mut p, items, s)?,
            // `section` returned a known keyword: the last one is `:metric`.
            _ => p.metric = Some(metric(items, s)?),
        }
    }
    for (k, shown) in [(":domain", "`(:domain`"), (":init", "`(:init`"), (":goal", "`(:goal`")] {
        if !seen.contains(&k) {
            return expected(root.end(), shown, "`)`".into(), "the section is missing");
        }
    }
    Ok(p)
}

/// The atoms of `(:init ...)` into `p`: shared with the HDDL reader.
pub(crate) fn init(p: &mut Problem, items: &[SExpr]) -> Result<()> {
    for e in items {
        if e.head() == Some("=") {
            p.values.push(ground_value(e)?);
            continue;
        }
        if e.head() == Some("not") {
            return expected(
                e.span(),
                "a ground atom",
                e.describe(),
                "the initial state lists true atoms only; leave out false ones",
            );
        }
        let (predicate, args, span) = atom(e, Some(false))?;
        p.init.push(GroundAtom { predicate, args, span });
    }
    Ok(())
}

/// The conjunction of `(:goal ...)` (section `s`) into `p`: shared with the HDDL reader.
pub(crate) fn goal(p: &mut Problem, items: &[SExpr], s: &SExpr) -> Result<()> {
    let goal = nth(items, 0, s, "a goal formula")?;
    if let Some(extra) = items.get(1) {
        return expected(extra.span(), "`)`", extra.describe(), "wrap several goals in `(and ...)`");
    }
    conjunction(goal, &mut |positive, e, literal| {
        let (predicate, args, span) = atom(e, Some(false))?;
        p.goal.push(GroundLiteral { positive, atom: GroundAtom { predicate, args, span }, span: literal });
        Ok(())
    })?;
    Ok(())
}

//! The HDDL reader: tasks, methods and networks on top of the PDDL reader's own
//! functions for types, constants, predicates, actions, objects, `:init` and `:goal`.

use std::collections::HashMap;

use super::ast::{
    ActionExtra, Condition, Effect, Formula, HDDL_REQUIREMENTS, HddlDomain, HddlProblem, MethodDecl, Subtask,
    TaskDecl, TaskNetwork,
};
use super::order::order_tree;
use crate::pddl::error::closest_name;
use crate::pddl::parse::{
    Result, atom, define, domain_section, err, expected, goal, init, list, name, nth, typed_list,
    typed_variables,
};
use crate::pddl::{Action, Atom, Literal, Name, PddlErrorKind, Span, TypedName};
use crate::sexpr::{SExpr, parse_one};

pub(super) fn hddl_error<T>(span: Span, message: String) -> Result<T> {
    err(span, PddlErrorKind::Htn { message })
}

fn flags(items: &[SExpr]) -> Result<Vec<Name>> {
    let mut out = Vec::new();
    for e in items {
        let n = name(e, "a requirement flag such as `:hierarchy`", Some(false))?;
        if !HDDL_REQUIREMENTS.contains(&n.name.as_str()) {
            let hint = match closest_name(&n.name, HDDL_REQUIREMENTS.iter().copied()) {
                Some(s) => format!("did you mean `{s}`? supported: {}", HDDL_REQUIREMENTS.join(" ")),
                None => format!("supported: {}", HDDL_REQUIREMENTS.join(" ")),
            };
            return err(n.span, PddlErrorKind::Unsupported { feature: format!("`{}`", n.name), hint });
        }
        out.push(n);
    }
    Ok(out)
}

/// HDDL constructs outside the supported subset, refused where they appear.
const UNSUPPORTED: &[&str] = &["forall", "when", "exists", "or", "imply"];

fn refuse_unsupported(e: &SExpr) -> Result<()> {
    if let Some(h) = e.head()
        && UNSUPPORTED.contains(&h)
    {
        return hddl_error(
            e.span(),
            format!(
                "`({h}` is not supported by the HDDL compiler, which handles conjunctions of atoms, \
                 negated atoms and equalities: rewrite it as methods (one per case)"
            ),
        );
    }
    Ok(())
}

/// Walks every list below `e`, refusing what is unsupported (the PDDL reader's own
/// message would name PDDL). Bounded by the reader's nesting limit.
fn refuse_below(e: &SExpr) -> Result<()> {
    let mut todo = vec![e];
    while let Some(e) = todo.pop() {
        refuse_unsupported(e)?;
        if let Some(items) = e.as_list() {
            todo.extend(items);
        }
    }
    Ok(())
}

/// Reads `:key value` pairs of a `(:task`, `(:method` or `(:htn` form.
fn keyed<'a>(items: &'a [SExpr], whole: &SExpr, keys: &[&str]) -> Result<Vec<(&'a str, &'a SExpr, Span)>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < items.len() {
        let key = &items[i];
        let k = match key.as_atom() {
            Some(k) if keys.contains(&k) => k,
            _ => {
                let listing = keys.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
                let hint = key
                    .as_atom()
                    .and_then(|k| closest_name(k, keys.iter().copied()))
                    .map(|s| format!("did you mean `{s}`?"))
                    .unwrap_or_default();
                return expected(key.span(), format!("one of {listing}"), key.describe(), &hint);
            }
        };
        let value = nth(items, i + 1, whole, &format!("a value after `{k}`"))?;
        out.push((k, value, key.span()));
        i += 2;
    }
    Ok(out)
}

fn params(value: &SExpr) -> Result<Vec<TypedName>> {
    let ps = list(value, "a parameter list `(?x - type ...)`", "")?;
    typed_variables(ps, "a parameter `?name`")
}

/// The heads of compound conditions, read in method preconditions.
const COMPOUND: &[&str] = &["or", "imply", "forall", "exists"];

/// Whether `e` is a compound condition: `(or ..)`, `(imply ..)`, `(forall ..)`,
/// `(exists ..)`, or a `not` of a compound or of an `and`.
fn is_compound(e: &SExpr) -> bool {
    match e.head() {
        Some(h) if COMPOUND.contains(&h) => true,
        Some("not") => e
            .as_list()
            .and_then(|i| i.get(1))
            .is_some_and(|inner| matches!(inner.head(), Some("and" | "not")) || is_compound(inner)),
        _ => false,
    }
}

/// A condition of a compound one. Recursive, within the reader's nesting limit.
fn formula(e: &SExpr) -> Result<Formula> {
    let items = list(e, "a condition such as `(p ?x)`", "")?;
    let parts = |from: usize| items[from..].iter().map(formula).collect::<Result<Vec<_>>>();
    match e.head() {
        Some("and") => Ok(Formula::And(parts(1)?)),
        Some("or") => Ok(Formula::Or(parts(1)?)),
        Some("not") if is_compound(e) => match &items[1..] {
            [inner] => Ok(Formula::Not(Box::new(formula(inner)?))),
            _ => expected(e.span(), "`(not f)`", e.describe(), "`not` takes one condition"),
        },
        Some("imply") => match &items[1..] {
            [a, b] => Ok(Formula::Imply(Box::new(formula(a)?), Box::new(formula(b)?))),
            _ => expected(e.span(), "`(imply a b)`", e.describe(), "`imply` takes two conditions"),
        },
        Some(q @ ("forall" | "exists")) => match &items[1..] {
            [vars, body] => {
                let vars =
                    typed_variables(list(vars, "a variable list `(?x - type ...)`", "")?, "a variable `?x`")?;
                let body = Box::new(formula(body)?);
                Ok(if q == "forall" { Formula::Forall(vars, body) } else { Formula::Exists(vars, body) })
            }
            _ => expected(e.span(), format!("`({q} (?x - type) condition)`"), e.describe(), ""),
        },
        _ => {
            refuse_below(e)?;
            let mut leaf = precondition(e)?;
            match (leaf.pop(), leaf.is_empty()) {
                (Some(c), true) => Ok(Formula::Leaf(Box::new(c))),
                _ => expected(e.span(), "a literal or an equality", e.describe(), ""),
            }
        }
    }
}

/// `(and e ...)`, `()` or a single `e`: the conjuncts, nested `and`s flattened.
/// Iterative: the nesting is bounded by the reader, and the walk needs no frames.
fn conjuncts(e: &SExpr) -> Result<Vec<&SExpr>> {
    let mut out = Vec::new();
    let mut todo = vec![e];
    while let Some(e) = todo.pop() {
        if is_compound(e) {
            out.push(e);
            continue;
        }
        refuse_unsupported(e)?;
        let items = list(e, "a formula such as `(and ...)`", "")?;
        match e.head() {
            _ if items.is_empty() => {}
            // Reversed, so that popping visits the conjuncts in order.
            Some("and") => todo.extend(items[1..].iter().rev()),
            _ => out.push(e),
        }
    }
    Ok(out)
}

fn equality(items: &[SExpr], whole: &SExpr, positive: bool, span: Span) -> Result<Condition> {
    let a = name(nth(items, 1, whole, "two arguments of `=`")?, "a variable or constant", None)?;
    let b = name(nth(items, 2, whole, "two arguments of `=`")?, "a variable or constant", None)?;
    if let Some(extra) = items.get(3) {
        return expected(extra.span(), "`)`", extra.describe(), "`=` compares two arguments");
    }
    Ok(Condition::Equal { positive, a, b, span })
}

fn precondition(e: &SExpr) -> Result<Vec<Condition>> {
    let mut out = Vec::new();
    for c in conjuncts(e)? {
        if is_compound(c) {
            out.push(Condition::Formula { formula: formula(c)?, span: c.span() });
            continue;
        }
        refuse_below(c)?;
        let (positive, inner) = if c.head() == Some("not") {
            match c.as_list() {
                Some([_, inner]) => (false, inner),
                _ => {
                    return expected(
                        c.span(),
                        "`(not (predicate ...))`",
                        c.describe(),
                        "`not` takes one atom",
                    );
                }
            }
        } else {
            (true, c)
        };
        if inner.head() == Some("=") {
            out.push(equality(inner.as_list().unwrap_or_default(), inner, positive, c.span())?);
        } else if matches!(inner.head(), Some("and" | "not")) {
            return hddl_error(inner.span(), "only a single atom or equality may be negated".into());
        } else {
            let (predicate, args, span) = atom(inner, None)?;
            out.push(Condition::Atom(Literal {
                positive,
                atom: Atom { predicate, args, span },
                span: c.span(),
            }));
        }
    }
    Ok(out)
}

fn subtasks(e: &SExpr) -> Result<Vec<Subtask>> {
    let mut out = Vec::new();
    for c in conjuncts(e)? {
        refuse_below(c)?;
        let items = list(c, "a subtask `(id (task ...))` or `(task ...)`", "")?;
        let sub = match items {
            [id, task @ SExpr::List { .. }] if id.as_atom().is_some() => {
                let id = name(id, "a subtask id", Some(false))?;
                let (predicate, args, span) = atom(task, None)?;
                Subtask { id: Some(id), task: Atom { predicate, args, span } }
            }
            _ => {
                let (predicate, args, span) = atom(c, None)?;
                Subtask { id: None, task: Atom { predicate, args, span } }
            }
        };
        out.push(sub);
    }
    Ok(out)
}

fn ordering(e: &SExpr, subs: &[Subtask]) -> Result<Vec<(usize, usize)>> {
    let mut out = Vec::new();
    let index = |n: &SExpr| -> Result<usize> {
        let n = name(n, "a subtask id", Some(false))?;
        match subs.iter().position(|s| s.id.as_ref().is_some_and(|i| i.name == n.name)) {
            Some(i) => Ok(i),
            None => {
                let ids = subs.iter().filter_map(|s| s.id.as_ref().map(|i| i.name.as_str()));
                let hint =
                    closest_name(&n.name, ids).map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
                hddl_error(n.span, format!("unknown subtask id `{}` in `:ordering`{hint}", n.name))
            }
        }
    };
    for c in conjuncts(e)? {
        match c.as_list() {
            Some([lt, a, b]) if lt.as_atom() == Some("<") => out.push((index(a)?, index(b)?)),
            Some([gt, a, b]) if gt.as_atom() == Some(">") => out.push((index(b)?, index(a)?)),
            _ => return expected(c.span(), "an ordering `(< t1 t2)`", c.describe(), ""),
        }
    }
    Ok(out)
}

/// `:ordered-subtasks`/`:ordered-tasks` or `:subtasks`/`:tasks` with `:ordering`, and
/// the (in)equalities of `:constraints`.
fn network(entries: &[(&str, &SExpr, Span)]) -> Result<(TaskNetwork, Vec<Condition>)> {
    let mut net = TaskNetwork::default();
    let mut order = None;
    let mut constrained = Vec::new();
    for (k, v, _) in entries {
        match *k {
            ":ordered-subtasks" | ":ordered-tasks" => {
                net.subtasks = subtasks(v)?;
                net.ordering = (1..net.subtasks.len()).map(|i| (i - 1, i)).collect();
            }
            ":subtasks" | ":tasks" => net.subtasks = subtasks(v)?,
            ":ordering" => order = Some(*v),
            // Constraints on the method's variables: (in)equalities, which hold of the
            // binding as a precondition's do (nothing the subtasks do changes them).
            ":constraints" => {
                for c in precondition(v)? {
                    match c {
                        Condition::Equal { .. } => constrained.push(c),
                        Condition::Atom(Literal { span, .. }) | Condition::Formula { span, .. } => {
                            return hddl_error(
                                span,
                                "a `:constraints` entry is `(= ?a ?b)` or `(not (= ?a ?b))`: move this one \
                                 to the method's `:precondition`"
                                    .into(),
                            );
                        }
                    }
                }
            }
            _ => {}
        }
    }
    if let Some(o) = order {
        net.ordering.extend(ordering(o, &net.subtasks)?);
    }
    let mut seen: HashMap<&str, Span> = HashMap::new();
    for s in &net.subtasks {
        if let Some(id) = &s.id
            && let Some(first) = seen.insert(id.name.as_str(), id.span)
        {
            return err(
                id.span,
                PddlErrorKind::Duplicate { what: "subtask id", name: id.name.clone(), first },
            );
        }
    }
    if order_tree(net.subtasks.len(), &net.ordering).is_none() {
        let span = o_span(order).unwrap_or_default();
        return hddl_error(
            span,
            "the `:ordering` has a cycle: no subtask can go first; remove one `<`".into(),
        );
    }
    Ok((net, constrained))
}

fn o_span(e: Option<&SExpr>) -> Option<Span> {
    e.map(SExpr::span)
}

const NETWORK_KEYS: [&str; 6] =
    [":ordered-subtasks", ":ordered-tasks", ":subtasks", ":tasks", ":ordering", ":constraints"];

fn task_decl(items: &[SExpr], whole: &SExpr) -> Result<TaskDecl> {
    let n = name(nth(items, 1, whole, "the task's name")?, "the task's name", Some(false))?;
    let mut t = TaskDecl { name: n.name, params: Vec::new(), span: whole.span() };
    for (_, v, _) in keyed(&items[2..], whole, &[":parameters"])? {
        t.params = params(v)?;
    }
    Ok(t)
}

fn method_decl(items: &[SExpr], whole: &SExpr) -> Result<MethodDecl> {
    let n = name(nth(items, 1, whole, "the method's name")?, "the method's name", Some(false))?;
    let mut keys = vec![":parameters", ":task", ":precondition"];
    keys.extend(NETWORK_KEYS);
    let entries = keyed(&items[2..], whole, &keys)?;
    let (network, constrained) = network(&entries)?;
    let mut m = MethodDecl {
        name: n.name,
        params: Vec::new(),
        task: Atom { predicate: String::new(), args: Vec::new(), span: whole.span() },
        precondition: Vec::new(),
        network,
        span: whole.span(),
    };
    let mut has_task = false;
    for (k, v, _) in &entries {
        match *k {
            ":parameters" => m.params = params(v)?,
            ":task" => {
                let (predicate, args, span) = atom(v, None)?;
                m.task = Atom { predicate, args, span };
                has_task = true;
            }
            ":precondition" => m.precondition = precondition(v)?,
            _ => {}
        }
    }
    if !has_task {
        return hddl_error(
            whole.span(),
            format!("method `{}` has no `:task`: name the task it refines", m.name),
        );
    }
    m.precondition.extend(constrained);
    Ok(m)
}

/// An action: its STRIPS part (the precondition's literals, plain additions and
/// deletions) and what it has beyond (equalities, compound conditions, effect blocks).
fn action_decl(items: &[SExpr], whole: &SExpr) -> Result<(Action, ActionExtra)> {
    let n = name(nth(items, 1, whole, "the action's name")?, "the action's name", Some(false))?;
    let mut act = Action::named(n.name, whole.span());
    let mut extra = ActionExtra::default();
    for (k, v, _) in keyed(&items[2..], whole, &[":parameters", ":precondition", ":effect"])? {
        match k {
            ":parameters" => act.params = params(v)?,
            ":precondition" => {
                for c in precondition(v)? {
                    match c {
                        Condition::Atom(l) => act.precondition.push(l),
                        other => extra.conditions.push(other),
                    }
                }
            }
            _ => {
                for e in effects(v)? {
                    match e {
                        Effect::Add(a) => act.add.push(a),
                        Effect::Del(a) => act.del.push(a),
                        block => extra.effects.push(block),
                    }
                }
            }
        }
    }
    Ok((act, extra))
}

/// Numeric effects, refused by name.
const NUMERIC_EFFECTS: &[&str] = &["increase", "decrease", "assign", "scale-up", "scale-down"];

/// An effect: `()`, an atom, `(not atom)`, `(and ..)`, `(when c e)`, `(forall (..) e)`.
/// Recursive, within the reader's nesting limit.
fn effects(e: &SExpr) -> Result<Vec<Effect>> {
    let items = list(e, "an effect such as `(p ?x)` or `(and ...)`", "")?;
    if items.is_empty() {
        return Ok(Vec::new());
    }
    match e.head() {
        Some("and") => {
            let mut out = Vec::new();
            for i in &items[1..] {
                out.extend(effects(i)?);
            }
            Ok(out)
        }
        Some("when") => match &items[1..] {
            [c, body] => Ok(vec![Effect::When {
                condition: precondition(c)?,
                effects: effects(body)?,
                span: e.span(),
            }]),
            _ => expected(
                e.span(),
                "`(when condition effect)`",
                e.describe(),
                "`when` takes a condition and an effect",
            ),
        },
        Some("forall") => match &items[1..] {
            [vars, body] => {
                let vars =
                    typed_variables(list(vars, "a variable list `(?x - type ...)`", "")?, "a variable `?x`")?;
                Ok(vec![Effect::Forall { vars, effects: effects(body)?, span: e.span() }])
            }
            _ => expected(e.span(), "`(forall (?x - type) effect)`", e.describe(), ""),
        },
        Some(h) if NUMERIC_EFFECTS.contains(&h) => hddl_error(
            e.span(),
            format!(
                "the numeric effect `({h}` is not supported: HDDL domains are compiled without numeric \
                 fluents (action costs are not read); remove it"
            ),
        ),
        Some("not") => match &items[1..] {
            [inner] if !matches!(inner.head(), Some("and" | "not" | "when" | "forall")) => {
                let (predicate, args, span) = atom(inner, None)?;
                Ok(vec![Effect::Del(Atom { predicate, args, span })])
            }
            _ => expected(
                e.span(),
                "`(not (predicate ...))`",
                e.describe(),
                "`not` takes one atom in an effect",
            ),
        },
        _ => {
            refuse_unsupported(e)?;
            let (predicate, args, span) = atom(e, None)?;
            Ok(vec![Effect::Add(Atom { predicate, args, span })])
        }
    }
}

/// Parses an HDDL domain (syntax only; see [`HddlDomain::check`]).
pub fn parse_domain(src: &str) -> Result<HddlDomain> {
    let root = parse_one(src)?;
    let (n, sections) = define(&root, "domain")?;
    let mut d = HddlDomain::default();
    d.pddl.name = n.name;
    d.pddl.span = root.span();
    for s in sections {
        match s.head() {
            Some(":task") => d.tasks.push(task_decl(list(s, "", "")?, s)?),
            Some(":method") => d.methods.push(method_decl(list(s, "", "")?, s)?),
            Some(":action") => {
                let (action, extra) = action_decl(list(s, "", "")?, s)?;
                d.pddl.actions.push(action);
                d.extras.push(extra);
            }
            _ => domain_section(&mut d.pddl, s, flags)?,
        }
    }
    Ok(d)
}

/// Parses an HDDL problem (syntax only; `htn_core::pddl::hddl::load_problem` checks it
/// against a domain).
pub fn parse_problem(src: &str) -> Result<HddlProblem> {
    let root = parse_one(src)?;
    let (n, sections) = define(&root, "problem")?;
    let mut p = HddlProblem::default();
    p.pddl.name = n.name;
    p.pddl.span = root.span();
    let mut has_domain = false;
    for s in sections {
        let items = list(s, "a section such as `(:init`", "")?;
        match s.head() {
            Some(":domain") => {
                p.pddl.domain =
                    name(nth(items, 1, s, "the domain's name")?, "the domain's name", Some(false))?;
                has_domain = true;
            }
            Some(":requirements") => p.pddl.requirements = flags(&items[1..])?,
            Some(":objects") => p.pddl.objects = typed_list(&items[1..], false, "an object name")?,
            Some(":init") => init(&mut p.pddl, &items[1..])?,
            Some(":goal") => goal(&mut p.pddl, &items[1..], s)?,
            Some(":htn") => {
                let mut keys = vec![":parameters"];
                keys.extend(NETWORK_KEYS);
                let entries = keyed(&items[1..], s, &keys)?;
                for (k, v, span) in &entries {
                    if *k == ":parameters" && !list(v, "a parameter list", "")?.is_empty() {
                        return err(
                            *span,
                            PddlErrorKind::Unsupported {
                                feature: "parameters of the initial task network".into(),
                                hint: "name objects in its tasks instead".into(),
                            },
                        );
                    }
                }
                let (net, constrained) = network(&entries)?;
                if let Some(Condition::Equal { span, .. }) = constrained.first() {
                    return hddl_error(
                        *span,
                        "`:constraints` in the initial task network, which has no variables to \
                         constrain: remove them"
                            .into(),
                    );
                }
                p.network = net;
            }
            _ => {
                return expected(
                    s.span(),
                    "one of `(:domain`, `(:objects`, `(:htn`, `(:init`, `(:goal`",
                    s.describe(),
                    "",
                );
            }
        }
    }
    if !has_domain {
        return expected(root.end(), "`(:domain`", "`)`".into(), "the section is missing");
    }
    Ok(p)
}

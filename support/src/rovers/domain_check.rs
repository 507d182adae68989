//! A `--domain` file checked against the Rovers domain compiled into the program (the
//! IPC-2002 STRIPS domain the HTN operators were written from): the same types,
//! predicates and actions, each action with the same parameter types, preconditions and
//! effects (parameter names may differ; order does not matter). Otherwise the planner
//! would write plans the file's actions do not allow and call them solved.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use htn::pddl::{self, Action, Atom, Domain};

/// The most differences listed in one message.
const SHOWN: usize = 12;

/// An argument of a literal: a parameter by position, or a constant.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Arg {
    Param(usize),
    Name(String),
}

/// A literal in a form that does not depend on parameter names.
type Lit = (bool, String, Vec<Arg>);

fn lit(action: &Action, positive: bool, atom: &Atom) -> Lit {
    let args = atom
        .args
        .iter()
        .map(|a| match action.params.iter().position(|p| p.name.eq_ignore_ascii_case(&a.name)) {
            Some(i) => Arg::Param(i),
            None => Arg::Name(a.name.to_ascii_lowercase()),
        })
        .collect();
    (positive, atom.predicate.to_ascii_lowercase(), args)
}

/// `(at ?x ?p)`, named with `action`'s own parameters.
fn show(action: &Action, (positive, predicate, args): &Lit) -> String {
    let mut s = format!("({predicate}");
    for a in args {
        let name = match a {
            Arg::Param(i) => action.params.get(*i).map_or("?", |p| p.name.as_str()),
            Arg::Name(n) => n.as_str(),
        };
        let _ = write!(s, " {name}");
    }
    s.push(')');
    if *positive { s } else { format!("(not {s})") }
}

fn params(action: &Action) -> String {
    let p: Vec<String> = action.params.iter().map(|p| format!("{} - {}", p.name, p.ty)).collect();
    format!("({})", p.join(" "))
}

fn signature(p: &pddl::PredicateDecl) -> String {
    let mut s = format!("({}", p.name);
    for a in &p.params {
        let _ = write!(s, " {} - {}", a.name, a.ty);
    }
    s + ")"
}

/// Differences of `found`'s action from `compiled`'s (same name), in `file`'s words.
fn action_differences(file: &str, found: &Action, compiled: &Action, out: &mut Vec<String>) {
    let name = &compiled.name;
    if found.params.len() != compiled.params.len() {
        out.push(format!(
            "action `{name}` in {file} has {} parameter(s) {}, the compiled domain has {} {}",
            found.params.len(),
            params(found),
            compiled.params.len(),
            params(compiled)
        ));
        return;
    }
    for (i, (f, c)) in found.params.iter().zip(&compiled.params).enumerate() {
        if !f.ty.eq_ignore_ascii_case(&c.ty) {
            out.push(format!(
                "action `{name}` in {file} has {} parameters, the compiled domain has {} but parameter {} is `{} - {}`, expected `{}`",
                found.params.len(),
                compiled.params.len(),
                i + 1,
                f.name,
                f.ty,
                c.ty
            ));
        }
    }
    let pre = |a: &Action| -> BTreeSet<Lit> {
        a.precondition.iter().map(|l| lit(a, l.positive, &l.atom)).collect()
    };
    let adds = |a: &Action| -> BTreeSet<Lit> { a.add.iter().map(|x| lit(a, true, x)).collect() };
    let dels = |a: &Action| -> BTreeSet<Lit> { a.del.iter().map(|x| lit(a, true, x)).collect() };
    for (what, f, c) in [
        ("precondition", pre(found), pre(compiled)),
        ("add effect", adds(found), adds(compiled)),
        ("delete effect", dels(found), dels(compiled)),
    ] {
        for missing in c.difference(&f) {
            out.push(format!(
                "action `{name}` in {file} lacks the {what} `{}` of the compiled domain",
                show(found, missing)
            ));
        }
        for extra in f.difference(&c) {
            out.push(format!(
                "action `{name}` in {file} has the {what} `{}`, which the compiled domain does not",
                show(found, extra)
            ));
        }
    }
}

/// Every difference between `found` (read from `file`) and the `compiled` domain.
pub fn differences(file: &str, found: &Domain, compiled: &Domain) -> Vec<String> {
    let mut out = Vec::new();
    let types = |d: &Domain| -> BTreeSet<(String, String)> {
        d.types.iter().map(|t| (t.name.to_ascii_lowercase(), t.parent.to_ascii_lowercase())).collect()
    };
    let (ft, ct) = (types(found), types(compiled));
    for (t, parent) in ct.difference(&ft) {
        out.push(format!("type `{t}` (a `{parent}`) of the compiled domain is not declared so in {file}"));
    }
    for (t, parent) in ft.difference(&ct) {
        out.push(format!("type `{t}` (a `{parent}`) in {file} is not in the compiled domain"));
    }
    for c in &compiled.predicates {
        match found.predicate(&c.name) {
            None => out.push(format!(
                "predicate `{}` of the compiled domain is not declared in {file}",
                signature(c)
            )),
            Some(f) => {
                let tys = |p: &pddl::PredicateDecl| -> Vec<String> {
                    p.params.iter().map(|a| a.ty.to_ascii_lowercase()).collect()
                };
                if tys(f) != tys(c) {
                    out.push(format!(
                        "predicate `{}` in {file} is `{}`, the compiled domain has `{}`",
                        c.name,
                        signature(f),
                        signature(c)
                    ));
                }
            }
        }
    }
    for f in found.predicates.iter().filter(|f| compiled.predicate(&f.name).is_none()) {
        out.push(format!("predicate `{}` in {file} is not in the compiled domain", signature(f)));
    }
    let missing: Vec<&Action> = compiled.actions.iter().filter(|c| found.action(&c.name).is_none()).collect();
    let extra: Vec<&Action> = found.actions.iter().filter(|f| compiled.action(&f.name).is_none()).collect();
    for c in &compiled.actions {
        if let Some(f) = found.action(&c.name) {
            action_differences(file, f, c, &mut out);
        }
    }
    for c in &missing {
        let renamed = match extra.as_slice() {
            [only] if missing.len() == 1 => format!(" (renamed `{}`?)", only.name),
            _ => String::new(),
        };
        out.push(format!("action `{}` of the compiled domain is missing from {file}{renamed}", c.name));
    }
    for f in &extra {
        out.push(format!(
            "action `{}` in {file} is not in the compiled domain, which has: {}",
            f.name,
            compiled.actions.iter().map(|a| a.name.as_str()).collect::<Vec<_>>().join(", ")
        ));
    }
    out
}

/// `Ok` if `found` (read from `file`) is the compiled domain up to names and order; else
/// the differences, spelled out.
pub fn check(file: &str, found: &Domain, compiled: &Domain) -> Result<(), String> {
    let diffs = differences(file, found, compiled);
    if diffs.is_empty() {
        return Ok(());
    }
    let mut message = format!(
        "{file} does not match the Rovers domain compiled into this program ({} difference(s)); plans made with it would not be valid for it:",
        diffs.len()
    );
    for d in diffs.iter().take(SHOWN) {
        let _ = write!(message, "\n  - {d}");
    }
    if diffs.len() > SHOWN {
        let _ = write!(message, "\n  - ... and {} more", diffs.len() - SHOWN);
    }
    message +=
        "\nFix the file, or leave out --domain to use the IPC-2002 domain (data/rovers-ipc2002/domain.pddl).";
    Err(message)
}

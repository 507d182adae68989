//! An independent checker of PDDL 2.1 temporal plans (durative actions with `at start`,
//! `over all` and `at end` conditions and effects, numeric fluents), for the temporal
//! Rovers plans. It shares no code with the planner: its own s-expression reader, its
//! own state, its own reading of the domain file. It simulates the plan's happenings in
//! time order: at a start, the `at start` conditions are checked and its effects applied,
//! and the `over all` conditions become invariants until the end; at an end, the `at end`
//! conditions are checked and its effects applied. Every running action's invariants are
//! checked after its start and after every happening strictly inside it; the duration must equal the
//! action's `(= ?duration e)` evaluated at its start; the goal must hold at the end.
//! Happenings less than [`EPSILON`] apart (VAL's `-t 0.001`) count as simultaneous, and
//! simultaneous happenings must not interfere: none may change what another reads or
//! changes (its conditions at that point, its invariants, its effects), so one rover's
//! steps overlap only where the PDDL lets them and that far apart.

use std::collections::{BTreeMap, BTreeSet};

/// An s-expression.
#[derive(Clone, Debug, PartialEq)]
pub enum S {
    /// A name or a number.
    Atom(String),
    /// A parenthesised list.
    List(Vec<S>),
}

impl S {
    fn list(&self) -> &[S] {
        match self {
            S::List(items) => items,
            S::Atom(_) => &[],
        }
    }

    fn atom(&self) -> &str {
        match self {
            S::Atom(a) => a,
            S::List(_) => "",
        }
    }

    fn head(&self) -> &str {
        self.list().first().map_or("", S::atom)
    }
}

/// Reads s-expressions (comments stripped, names lowercased).
pub fn read(src: &str) -> Vec<S> {
    let mut stack: Vec<Vec<S>> = vec![Vec::new()];
    for line in src.lines() {
        let line = line.split(';').next().unwrap_or("");
        let spaced = line.replace('(', " ( ").replace(')', " ) ");
        for tok in spaced.split_whitespace() {
            match tok {
                "(" => stack.push(Vec::new()),
                ")" => {
                    let done = stack.pop().expect("balanced");
                    stack.last_mut().expect("balanced").push(S::List(done));
                }
                t => stack.last_mut().expect("balanced").push(S::Atom(t.to_lowercase())),
            }
        }
    }
    stack.pop().expect("one level")
}

#[derive(Clone, Debug)]
struct Action {
    params: Vec<String>,
    duration: S,
    start: Vec<S>,
    over_all: Vec<S>,
    end: Vec<S>,
    start_effects: Vec<S>,
    end_effects: Vec<S>,
}

fn conjuncts(e: &S) -> Vec<S> {
    if e.head() == "and" {
        e.list()[1..].to_vec()
    } else if e.list().is_empty() {
        vec![]
    } else {
        vec![e.clone()]
    }
}

fn params(list: &[S]) -> Vec<String> {
    let mut out = Vec::new();
    let mut skip = false;
    for a in list {
        let a = a.atom();
        if skip {
            skip = false;
        } else if a == "-" {
            skip = true;
        } else {
            out.push(a.to_owned());
        }
    }
    out
}

/// The durative actions of a domain file.
pub struct Domain {
    actions: BTreeMap<String, Action>,
}

/// Reads the durative actions of a PDDL 2.1 domain file (panics on one it cannot read).
pub fn domain(src: &str) -> Domain {
    let root = read(src).remove(0);
    let mut actions = BTreeMap::new();
    for item in root.list() {
        if item.head() != ":durative-action" {
            continue;
        }
        let l = item.list();
        let name = l[1].atom().to_owned();
        let mut a = Action {
            params: vec![],
            duration: S::Atom("0".into()),
            start: vec![],
            over_all: vec![],
            end: vec![],
            start_effects: vec![],
            end_effects: vec![],
        };
        let mut i = 2;
        while i + 1 < l.len() {
            let v = &l[i + 1];
            match l[i].atom() {
                ":parameters" => a.params = params(v.list()),
                ":duration" => a.duration = v.list()[2].clone(),
                ":condition" => {
                    for c in conjuncts(v) {
                        let body = c.list()[2].clone();
                        match (c.list()[0].atom(), c.list()[1].atom()) {
                            ("at", "start") => a.start.push(body),
                            ("at", "end") => a.end.push(body),
                            _ => a.over_all.push(body),
                        }
                    }
                }
                ":effect" => {
                    for c in conjuncts(v) {
                        let body = c.list()[2].clone();
                        if c.list()[1].atom() == "start" {
                            a.start_effects.push(body);
                        } else {
                            a.end_effects.push(body);
                        }
                    }
                }
                _ => {}
            }
            i += 2;
        }
        actions.insert(name, a);
    }
    Domain { actions }
}

/// A state: true atoms and fluent values, ground (`"at rover0 waypoint1"`).
#[derive(Clone, Debug, Default)]
pub struct State {
    facts: BTreeSet<String>,
    values: BTreeMap<String, f64>,
}

fn ground(e: &S, bind: &BTreeMap<String, String>) -> String {
    e.list()
        .iter()
        .map(|a| bind.get(a.atom()).cloned().unwrap_or_else(|| a.atom().to_owned()))
        .collect::<Vec<_>>()
        .join(" ")
}

fn eval(e: &S, bind: &BTreeMap<String, String>, st: &State) -> Result<f64, String> {
    match e {
        S::Atom(a) if a == "?duration" => {
            bind.get("?duration").and_then(|d| d.parse().ok()).ok_or("no duration".into())
        }
        S::Atom(a) => a.parse().map_err(|_| format!("not a number: {a}")),
        S::List(l) => {
            let op = l[0].atom();
            if ["+", "-", "*", "/"].contains(&op) && l.len() == 3 {
                let (x, y) = (eval(&l[1], bind, st)?, eval(&l[2], bind, st)?);
                return Ok(match op {
                    "+" => x + y,
                    "-" => x - y,
                    "*" => x * y,
                    _ => x / y,
                });
            }
            let key = ground(e, bind);
            st.values.get(&key).copied().ok_or(format!("undefined fluent ({key})"))
        }
    }
}

fn holds(c: &S, bind: &BTreeMap<String, String>, st: &State) -> Result<bool, String> {
    let l = c.list();
    match l[0].atom() {
        "not" => Ok(!holds(&l[1], bind, st)?),
        op @ (">=" | "<=" | ">" | "<" | "=") => {
            let (x, y) = (eval(&l[1], bind, st)?, eval(&l[2], bind, st)?);
            Ok(match op {
                ">=" => x >= y - 1e-9,
                "<=" => x <= y + 1e-9,
                ">" => x > y,
                "<" => x < y,
                _ => (x - y).abs() < 1e-9,
            })
        }
        _ => Ok(st.facts.contains(&ground(c, bind))),
    }
}

fn apply(effects: &[S], bind: &BTreeMap<String, String>, st: &mut State) -> Result<(), String> {
    // Numeric effects read the state before any of them; deletions before additions.
    let before = st.clone();
    let mut adds = Vec::new();
    for e in effects {
        let l = e.list();
        match l[0].atom() {
            "not" => {
                st.facts.remove(&ground(&l[1], bind));
            }
            op @ ("increase" | "decrease" | "assign") => {
                let key = ground(&l[1], bind);
                let amount = eval(&l[2], bind, &before)?;
                let old = before.values.get(&key).copied().unwrap_or(0.0);
                let v = match op {
                    "increase" => old + amount,
                    "decrease" => old - amount,
                    _ => amount,
                };
                st.values.insert(key, v);
            }
            _ => adds.push(ground(e, bind)),
        }
    }
    st.facts.extend(adds);
    Ok(())
}

/// The problem's initial state and goal.
pub fn problem(src: &str) -> (State, Vec<S>) {
    let root = read(src).remove(0);
    let mut st = State::default();
    let mut goal = Vec::new();
    for sec in root.list() {
        match sec.head() {
            ":init" => {
                for f in &sec.list()[1..] {
                    if f.head() == "=" {
                        let v = f.list()[2].atom().parse().expect("a number");
                        st.values.insert(ground(&f.list()[1], &BTreeMap::new()), v);
                    } else {
                        st.facts.insert(ground(f, &BTreeMap::new()));
                    }
                }
            }
            ":goal" => goal = conjuncts(&sec.list()[1]),
            _ => {}
        }
    }
    (st, goal)
}

/// Happenings closer than this are simultaneous (VAL's `-t 0.001`).
pub const EPSILON: f64 = 0.001;

/// The atoms and fluents (ground, as in [`State`]) that the conditions `conds` read.
fn reads_of(conds: &[S], bind: &BTreeMap<String, String>, out: &mut BTreeSet<String>) {
    for c in conds {
        let l = c.list();
        match l.first().map_or("", S::atom) {
            "not" => reads_of(&l[1..], bind, out),
            ">=" | "<=" | ">" | "<" | "=" => fluents_of(&l[1..], bind, out),
            _ => {
                out.insert(ground(c, bind));
            }
        }
    }
}

/// The fluents numeric expressions `es` read.
fn fluents_of(es: &[S], bind: &BTreeMap<String, String>, out: &mut BTreeSet<String>) {
    for e in es {
        if let S::List(l) = e {
            if ["+", "-", "*", "/"].contains(&l[0].atom()) {
                fluents_of(&l[1..], bind, out);
            } else {
                out.insert(ground(e, bind));
            }
        }
    }
}

/// What the effects `effects` read (the amounts of numeric ones) and change.
fn effects_touch(
    effects: &[S],
    bind: &BTreeMap<String, String>,
    reads: &mut BTreeSet<String>,
    changes: &mut BTreeSet<String>,
) {
    for e in effects {
        let l = e.list();
        match l[0].atom() {
            "not" => {
                changes.insert(ground(&l[1], bind));
            }
            "increase" | "decrease" | "assign" => {
                changes.insert(ground(&l[1], bind));
                fluents_of(&l[2..], bind, reads);
            }
            _ => {
                changes.insert(ground(e, bind));
            }
        }
    }
}

/// Checks `plan` (IPC temporal format) for the problem; returns its makespan.
pub fn check(domain: &Domain, problem_src: &str, plan: &str) -> Result<f64, String> {
    let (mut st, goal) = problem(problem_src);
    // (time, is_start, index) for every step.
    let mut steps = Vec::new();
    for (n, line) in plan.lines().filter(|l| !l.trim().is_empty()).enumerate() {
        let (time, rest) = line.split_once(':').ok_or(format!("line {}: no `time:`", n + 1))?;
        let start: f64 = time.trim().parse().map_err(|_| format!("line {}: bad time", n + 1))?;
        let (call, dur) = rest.split_once('[').ok_or(format!("line {}: no `[duration]`", n + 1))?;
        let dur: f64 =
            dur.trim_end_matches(']').trim().parse().map_err(|_| format!("line {}: bad duration", n + 1))?;
        let call = read(call).remove(0);
        let name = call.head().to_owned();
        let action = domain.actions.get(&name).ok_or(format!("line {}: unknown action {name}", n + 1))?;
        let args: Vec<String> = call.list()[1..].iter().map(|a| a.atom().to_owned()).collect();
        if args.len() != action.params.len() {
            return Err(format!("line {}: {name} takes {} arguments", n + 1, action.params.len()));
        }
        let mut bind: BTreeMap<String, String> = action.params.iter().cloned().zip(args).collect();
        bind.insert("?duration".into(), format!("{dur}"));
        steps.push((start, dur, action, bind, line.to_owned()));
    }
    let mut events: Vec<(f64, bool, usize)> = Vec::new();
    for (i, (start, dur, ..)) in steps.iter().enumerate() {
        events.push((*start, true, i));
        events.push((start + dur, false, i));
    }
    // Ends before starts at the same instant, then plan order.
    events.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    // What each happening reads and changes: its conditions there, the step's invariants,
    // and its effects there.
    let touch: Vec<(BTreeSet<String>, BTreeSet<String>)> = events
        .iter()
        .map(|&(_, is_start, i)| {
            let (_, _, action, bind, _) = &steps[i];
            let (mut reads, mut changes) = (BTreeSet::new(), BTreeSet::new());
            let (conds, effects) = if is_start {
                (&action.start, &action.start_effects)
            } else {
                (&action.end, &action.end_effects)
            };
            reads_of(conds, bind, &mut reads);
            reads_of(&action.over_all, bind, &mut reads);
            if is_start {
                fluents_of(std::slice::from_ref(&action.duration), bind, &mut reads);
            }
            effects_touch(effects, bind, &mut reads, &mut changes);
            (reads, changes)
        })
        .collect();
    for (a, &(ta, _, i)) in events.iter().enumerate() {
        for (b, &(tb, _, j)) in events.iter().enumerate().skip(a + 1) {
            if tb - ta >= EPSILON {
                break;
            }
            if i == j {
                continue;
            }
            let ((ra, ca), (rb, cb)) = (&touch[a], &touch[b]);
            let clash = ca
                .iter()
                .find(|k| rb.contains(*k) || cb.contains(*k))
                .or_else(|| cb.iter().find(|k| ra.contains(*k)));
            if let Some(k) = clash {
                return Err(format!(
                    "`{}` at {ta} and `{}` at {tb} are simultaneous and both touch ({k})",
                    steps[i].4, steps[j].4
                ));
            }
        }
    }
    let mut running: BTreeSet<usize> = BTreeSet::new();
    let mut makespan: f64 = 0.0;
    for &(t, is_start, i) in &events {
        let (_, dur, action, bind, line) = &steps[i];
        makespan = makespan.max(t);
        if is_start {
            let expected = eval(&action.duration, bind, &st)?;
            if (expected - dur).abs() > 0.01 {
                return Err(format!("`{line}`: duration {dur}, the action's is {expected:.4}"));
            }
            for c in &action.start {
                if !holds(c, bind, &st)? {
                    return Err(format!("`{line}`: at start condition {c:?} fails at {t}"));
                }
            }
            apply(&action.start_effects, bind, &mut st)?;
            running.insert(i);
        } else {
            for c in &action.end {
                if !holds(c, bind, &st)? {
                    return Err(format!("`{line}`: at end condition {c:?} fails at {t}"));
                }
            }
            running.remove(&i);
            apply(&action.end_effects, bind, &mut st)?;
        }
        // The invariants hold on each running step's open interval, from just after its
        // start (after its own start effects) on.
        for &j in &running {
            let (_, _, other, obind, oline) = &steps[j];
            for c in &other.over_all {
                if !holds(c, obind, &st)? {
                    return Err(format!("`{oline}`: over all condition {c:?} broken at {t} by `{line}`"));
                }
            }
        }
    }
    for g in &goal {
        if !holds(g, &BTreeMap::new(), &st)? {
            return Err(format!("goal {g:?} not reached"));
        }
    }
    Ok(makespan)
}

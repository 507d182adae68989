//! An independent STRIPS plan checker for the test suite.
//!
//! It shares no code with the planner or with `htn_core::pddl`: it has its own
//! small s-expression reader, reads `domain.pddl` and the problem file itself,
//! and replays an IPC-format plan (one `(action arg ...)` per line, `;`
//! comments, case-insensitive) from the problem's initial state:
//!
//! - each action must exist in the domain, with the right number of arguments,
//!   each argument a declared object (or domain constant) of the parameter's
//!   type (or a subtype);
//! - every precondition literal must hold (positive: present; `(not ...)`:
//!   absent);
//! - effects apply deletions first, then additions;
//! - after the last step every goal literal must hold.
//!
//! Supported PDDL: STRIPS with `:typing`, negative preconditions and goals,
//! `:constants`. Anything else in a formula is reported as unsupported.

use std::collections::{HashMap, HashSet};
use std::fmt;
use std::path::Path;

/// A plan that passed every check.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlanReport {
    /// Number of actions in the plan.
    pub steps: usize,
}

/// Why a plan (or the domain or problem it is checked against) was rejected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CheckError {
    /// 1-based index of the failing plan step; `None` when the error is not
    /// about one step (reading the files, or a goal unreached at the end).
    pub step: Option<usize>,
    /// 1-based line of the failing step in the plan text, or of the offending
    /// text in the domain or problem file; `None` for an unreached goal.
    pub line: Option<usize>,
    /// What failed, e.g. "step 3 `(sample_soil rover0 rover0store waypoint2)`:
    /// precondition `(at rover0 waypoint2)` does not hold".
    pub message: String,
}

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for CheckError {}

fn fail<T>(step: Option<usize>, line: Option<usize>, message: String) -> Result<T, CheckError> {
    Err(CheckError { step, line, message })
}

// ---------------------------------------------------------------- reader --

#[derive(Debug, Clone)]
enum Sx {
    Sym(String, usize),
    List(Vec<Sx>, usize),
}

impl Sx {
    fn line(&self) -> usize {
        match self {
            Sx::Sym(_, l) | Sx::List(_, l) => *l,
        }
    }
    fn sym(&self) -> Option<&str> {
        match self {
            Sx::Sym(s, _) => Some(s),
            Sx::List(..) => None,
        }
    }
    fn items(&self) -> Option<&[Sx]> {
        match self {
            Sx::List(v, _) => Some(v),
            Sx::Sym(..) => None,
        }
    }
    fn head(&self) -> Option<&str> {
        self.items()?.first()?.sym()
    }
}

impl fmt::Display for Sx {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Sx::Sym(s, _) => f.write_str(s),
            Sx::List(v, _) => {
                f.write_str("(")?;
                for (i, x) in v.iter().enumerate() {
                    if i > 0 {
                        f.write_str(" ")?;
                    }
                    write!(f, "{x}")?;
                }
                f.write_str(")")
            }
        }
    }
}

/// Reads every top-level form of `src`; `what` names the text in errors.
fn read_all(src: &str, what: &str) -> Result<Vec<Sx>, CheckError> {
    let mut stack: Vec<(Vec<Sx>, usize)> = Vec::new();
    let mut top = Vec::new();
    let mut line = 1;
    let mut word = String::new();
    let mut chars = src.chars().peekable();
    fn push(stack: &mut [(Vec<Sx>, usize)], top: &mut Vec<Sx>, x: Sx) {
        match stack.last_mut() {
            Some((v, _)) => v.push(x),
            None => top.push(x),
        }
    }
    while let Some(c) = chars.next() {
        if c == '(' || c == ')' || c == ';' || c.is_whitespace() {
            if !word.is_empty() {
                let w = std::mem::take(&mut word).to_lowercase();
                push(&mut stack, &mut top, Sx::Sym(w, line));
            }
        } else {
            word.push(c);
            continue;
        }
        match c {
            '(' => stack.push((Vec::new(), line)),
            ')' => match stack.pop() {
                Some((v, l)) => push(&mut stack, &mut top, Sx::List(v, l)),
                None => return fail(None, Some(line), format!("{what}: unmatched `)`")),
            },
            ';' => {
                while chars.peek().is_some_and(|&n| n != '\n') {
                    chars.next();
                }
            }
            '\n' => line += 1,
            _ => {}
        }
    }
    if !word.is_empty() {
        push(&mut stack, &mut top, Sx::Sym(word.to_lowercase(), line));
    }
    if let Some((_, l)) = stack.last() {
        return fail(None, Some(*l), format!("{what}: `(` never closed"));
    }
    Ok(top)
}

// ---------------------------------------------------------------- model --

type Fact = Vec<String>;

#[derive(Debug, Clone)]
struct Lit {
    positive: bool,
    pred: String,
    args: Vec<String>,
}

#[derive(Debug, Clone)]
struct Schema {
    params: Vec<(String, String)>,
    pre: Vec<Lit>,
    add: Vec<Lit>,
    del: Vec<Lit>,
}

#[derive(Debug, Default)]
struct Model {
    parents: HashMap<String, String>,
    predicates: HashMap<String, Vec<String>>,
    actions: HashMap<String, Schema>,
    objects: HashMap<String, String>,
    init: HashSet<Fact>,
    goal: Vec<Lit>,
}

impl Model {
    fn is_a(&self, ty: &str, want: &str) -> bool {
        let mut cur = ty.to_string();
        for _ in 0..=self.parents.len() + 1 {
            if cur == want || want == "object" {
                return true;
            }
            match self.parents.get(&cur) {
                Some(p) => cur = p.clone(),
                None => return false,
            }
        }
        false
    }
}

fn bad(what: &str, x: &Sx, msg: &str) -> CheckError {
    CheckError { step: None, line: Some(x.line()), message: format!("{what}: {msg} at `{x}`") }
}

/// `a b - t c` into (name, type) pairs.
fn typed(items: &[Sx], what: &str) -> Result<Vec<(String, String)>, CheckError> {
    let mut out = Vec::new();
    let mut pending = Vec::new();
    let mut it = items.iter();
    while let Some(x) = it.next() {
        let Some(s) = x.sym() else {
            return Err(bad(what, x, "expected a name"));
        };
        if s == "-" {
            let ty =
                it.next().and_then(Sx::sym).ok_or_else(|| bad(what, x, "expected a type name after `-`"))?;
            out.extend(pending.drain(..).map(|n| (n, ty.to_string())));
        } else {
            pending.push(s.to_string());
        }
    }
    out.extend(pending.into_iter().map(|n| (n, "object".to_string())));
    Ok(out)
}

fn atom(x: &Sx, positive: bool, what: &str) -> Result<Lit, CheckError> {
    let items = x.items().ok_or_else(|| bad(what, x, "expected an atom"))?;
    let syms: Option<Vec<&str>> = items.iter().map(Sx::sym).collect();
    match syms.as_deref() {
        Some([pred, args @ ..])
            if !matches!(*pred, "and" | "or" | "not" | "imply" | "forall" | "exists" | "when" | "=") =>
        {
            Ok(Lit { positive, pred: pred.to_string(), args: args.iter().map(|a| a.to_string()).collect() })
        }
        _ => Err(bad(what, x, "unsupported formula (STRIPS literals only)")),
    }
}

/// Flattens a conjunction of literals.
fn literals(x: &Sx, what: &str, out: &mut Vec<Lit>) -> Result<(), CheckError> {
    let items = x.items().ok_or_else(|| bad(what, x, "expected a formula"))?;
    match x.head() {
        _ if items.is_empty() => Ok(()),
        Some("and") => items[1..].iter().try_for_each(|c| literals(c, what, out)),
        Some("not") if items.len() == 2 => {
            out.push(atom(&items[1], false, what)?);
            Ok(())
        }
        _ => {
            out.push(atom(x, true, what)?);
            Ok(())
        }
    }
}

/// The sections of `(define (KIND name) sections...)`.
fn sections<'a>(forms: &'a [Sx], kind: &str, what: &str) -> Result<&'a [Sx], CheckError> {
    let [root] = forms else {
        return fail(None, None, format!("{what}: expected one `(define ...)` form"));
    };
    let items = root.items().unwrap_or(&[]);
    let ok = root.head() == Some("define") && items.get(1).and_then(Sx::head) == Some(kind);
    if !ok {
        return Err(bad(what, root, &format!("expected `(define ({kind} ...) ...)`")));
    }
    Ok(&items[2..])
}

fn read_domain(src: &str, m: &mut Model) -> Result<(), CheckError> {
    let what = "domain";
    let forms = read_all(src, what)?;
    for s in sections(&forms, "domain", what)? {
        let items = s.items().ok_or_else(|| bad(what, s, "expected a section"))?;
        let rest = &items[1..];
        match s.head() {
            Some(":requirements") => {}
            Some(":types") => {
                for (t, p) in typed(rest, what)? {
                    m.parents.insert(t, p);
                }
            }
            Some(":constants") => m.objects.extend(typed(rest, what)?),
            Some(":predicates") => {
                for p in rest {
                    let ps = p.items().unwrap_or(&[]);
                    let name = ps
                        .first()
                        .and_then(Sx::sym)
                        .ok_or_else(|| bad(what, p, "expected a predicate declaration"))?;
                    let types = typed(&ps[1..], what)?.into_iter().map(|(_, t)| t).collect();
                    m.predicates.insert(name.to_string(), types);
                }
            }
            Some(":action") => {
                let name =
                    rest.first().and_then(Sx::sym).ok_or_else(|| bad(what, s, "expected an action name"))?;
                let mut a = Schema { params: Vec::new(), pre: Vec::new(), add: Vec::new(), del: Vec::new() };
                let mut i = 1;
                while i + 1 < rest.len() {
                    let v = &rest[i + 1];
                    match rest[i].sym() {
                        Some(":parameters") => a.params = typed(v.items().unwrap_or(&[]), what)?,
                        Some(":precondition") => literals(v, what, &mut a.pre)?,
                        Some(":effect") => {
                            let mut eff = Vec::new();
                            literals(v, what, &mut eff)?;
                            for l in eff {
                                if l.positive {
                                    a.add.push(l);
                                } else {
                                    a.del.push(l);
                                }
                            }
                        }
                        _ => return Err(bad(what, &rest[i], "unsupported action part")),
                    }
                    i += 2;
                }
                m.actions.insert(name.to_string(), a);
            }
            _ => return Err(bad(what, s, "unsupported section")),
        }
    }
    Ok(())
}

fn read_problem(src: &str, m: &mut Model) -> Result<(), CheckError> {
    let what = "problem";
    let forms = read_all(src, what)?;
    for s in sections(&forms, "problem", what)? {
        let items = s.items().ok_or_else(|| bad(what, s, "expected a section"))?;
        let rest = &items[1..];
        match s.head() {
            Some(":domain" | ":requirements") => {}
            Some(":objects") => m.objects.extend(typed(rest, what)?),
            Some(":init") => {
                for x in rest {
                    let l = atom(x, true, what)?;
                    let mut f = vec![l.pred];
                    f.extend(l.args);
                    m.init.insert(f);
                }
            }
            Some(":goal") => {
                for g in rest {
                    literals(g, what, &mut m.goal)?;
                }
            }
            _ => return Err(bad(what, s, "unsupported section")),
        }
    }
    Ok(())
}

fn show(pred: &str, args: &[String], positive: bool) -> String {
    let mut s = format!("({pred}");
    for a in args {
        s.push(' ');
        s.push_str(a);
    }
    s.push(')');
    if positive { s } else { format!("(not {s})") }
}

// ---------------------------------------------------------------- check --

/// Checks `plan` (IPC format) against the domain and problem texts.
pub fn check_plan(domain: &str, problem: &str, plan: &str) -> Result<PlanReport, CheckError> {
    let mut m = Model::default();
    read_domain(domain, &mut m)?;
    read_problem(problem, &mut m)?;
    let steps = read_all(plan, "plan")?;
    let mut state = m.init.clone();
    for (i, step) in steps.iter().enumerate() {
        let n = i + 1;
        let line = Some(step.line());
        let here = format!("step {n} `{step}`");
        let Some(items) = step.items() else {
            return fail(Some(n), line, format!("{here}: expected `(action arg ...)`"));
        };
        let syms: Option<Vec<&str>> = items.iter().map(Sx::sym).collect();
        let Some([name, args @ ..]) = syms.as_deref() else {
            return fail(Some(n), line, format!("{here}: expected `(action arg ...)`"));
        };
        let Some(a) = m.actions.get(*name) else {
            return fail(Some(n), line, format!("{here}: unknown action `{name}`"));
        };
        if a.params.len() != args.len() {
            return fail(
                Some(n),
                line,
                format!("{here}: `{name}` takes {} argument(s), found {}", a.params.len(), args.len()),
            );
        }
        let mut bind = HashMap::new();
        for (k, (arg, (var, ty))) in args.iter().zip(&a.params).enumerate() {
            let Some(oty) = m.objects.get(*arg) else {
                return fail(Some(n), line, format!("{here}: unknown object `{arg}`"));
            };
            if !m.is_a(oty, ty) {
                return fail(
                    Some(n),
                    line,
                    format!(
                        "{here}: argument {} `{arg}` is of type `{oty}`, but parameter `{var}` of `{name}` is of type `{ty}`",
                        k + 1
                    ),
                );
            }
            bind.insert(var.as_str(), arg.to_string());
        }
        let ground = |l: &Lit| -> Result<Fact, CheckError> {
            let mut f = vec![l.pred.clone()];
            for a in &l.args {
                match bind.get(a.as_str()) {
                    Some(v) => f.push(v.clone()),
                    None if !a.starts_with('?') => f.push(a.clone()),
                    None => {
                        return fail(
                            Some(n),
                            line,
                            format!("{here}: variable `{a}` of `{name}` is not a parameter"),
                        );
                    }
                }
            }
            Ok(f)
        };
        for l in &a.pre {
            let f = ground(l)?;
            if state.contains(&f) != l.positive {
                let kind = if l.positive { "precondition" } else { "negative precondition" };
                return fail(
                    Some(n),
                    line,
                    format!("{here}: {kind} `{}` does not hold", show(&f[0], &f[1..], l.positive)),
                );
            }
        }
        let dels = a.del.iter().map(&ground).collect::<Result<Vec<_>, _>>()?;
        let adds = a.add.iter().map(&ground).collect::<Result<Vec<_>, _>>()?;
        for f in &dels {
            state.remove(f);
        }
        state.extend(adds);
    }
    for g in &m.goal {
        let mut f = vec![g.pred.clone()];
        f.extend(g.args.iter().cloned());
        if state.contains(&f) != g.positive {
            return fail(
                None,
                None,
                format!(
                    "after step {}: goal `{}` does not hold",
                    steps.len(),
                    show(&g.pred, &g.args, g.positive)
                ),
            );
        }
    }
    Ok(PlanReport { steps: steps.len() })
}

/// Reads the domain and problem files, then checks `plan` (IPC format).
pub fn check_plan_files(
    domain: impl AsRef<Path>,
    problem: impl AsRef<Path>,
    plan: &str,
) -> Result<PlanReport, CheckError> {
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| CheckError {
            step: None,
            line: None,
            message: format!("cannot read {}: {e}", p.display()),
        })
    };
    check_plan(&read(domain.as_ref())?, &read(problem.as_ref())?, plan)
}

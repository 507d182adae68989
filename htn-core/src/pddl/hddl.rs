//! A reader for HDDL (the HTN extension of PDDL of the IPC 2020 HTN track): domains with
//! `(:task ...)` and `(:method ...)`, problems with an initial task network `(:htn ...)`.
//!
//! The PDDL parts (types with parents, constants, predicates, actions, objects, `:init`,
//! `:goal`) are read by the PDDL reader's own functions; this module adds tasks, methods
//! (parameters, the task they refine, preconditions with negation and equality, subtasks
//! with `:ordered-subtasks` or `:subtasks` and `:ordering`) and the problem's network.
//! `htn::hddl_domain!` compiles a domain with it at build time; [`load_problem`] reads a
//! problem at run time into the compiled domain, and [`write_plan`] writes the IPC plan
//! format that `pandaPIparser -V` verifies.
//!
//! Every error carries its line and column; what is outside the supported subset
//! (`forall`, `when`, `exists`, `or`, `:constraints`) is refused at its position.

use std::collections::HashMap;

use super::ast::{Atom, Domain, Literal, Name, OBJECT, Problem, Span, TypedName};
use super::error::{PddlError, PddlErrorKind, closest};
use super::parse::{
    Result, atom, define, domain_section, err, expected, goal, init, list, name, nth, typed_list,
};
use super::sexpr::{SExpr, parse_one};
use crate::network::Network;
use crate::plan::{Plan, TreeChild};
use crate::problem::ProblemBuilder;
use crate::symbol::Sym;

/// Requirement flags an HDDL domain or problem may list.
pub const HDDL_REQUIREMENTS: &[&str] =
    &[":strips", ":typing", ":negative-preconditions", ":hierarchy", ":method-preconditions", ":equality"];

/// The prefix of the schema's type predicates: `type:rover` holds of every rover (and
/// of every object of a subtype), so that a method can enumerate the objects of a type.
pub const TYPE_PREDICATE: &str = "type:";
/// The prefix of the schema's constant predicates: `const:c` holds of constant `c` only.
pub const CONST_PREDICATE: &str = "const:";

/// An abstract task: `(:task get_soil_data :parameters (?w - waypoint))`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskDecl {
    /// The task's name.
    pub name: String,
    /// Its typed parameters.
    pub params: Vec<TypedName>,
    /// Where the `(:task` is.
    pub span: Span,
}

/// A method precondition: a possibly negated atom, or a possibly negated equality.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Condition {
    /// `(p ?x)` or `(not (p ?x))`.
    Atom(Literal),
    /// `(= ?a ?b)` (`positive`) or `(not (= ?a ?b))`.
    Equal {
        /// `false` for `(not (= ..))`.
        positive: bool,
        /// The left argument.
        a: Name,
        /// The right argument.
        b: Name,
        /// Where the literal starts.
        span: Span,
    },
}

/// One subtask of a network: `(t1 (navigate ?x ?from ?to))` or `(navigate ?x ?from ?to)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Subtask {
    /// Its id, if it has one (orderings name it).
    pub id: Option<Name>,
    /// The task (abstract or primitive) and its arguments (variables or constants).
    pub task: Atom,
}

/// A task network: subtasks and `(< a b)` orderings between them (indices).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct TaskNetwork {
    /// The subtasks, as written.
    pub subtasks: Vec<Subtask>,
    /// `before < after` pairs, by index into `subtasks`.
    pub ordering: Vec<(usize, usize)>,
}

/// A method: `(:method m :parameters (..) :task (t ..) :precondition .. :subtasks ..)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MethodDecl {
    /// The method's name.
    pub name: String,
    /// Its typed parameters (every variable it uses).
    pub params: Vec<TypedName>,
    /// The abstract task it refines, with its arguments.
    pub task: Atom,
    /// Its precondition: a conjunction.
    pub precondition: Vec<Condition>,
    /// Its subtasks and their order.
    pub network: TaskNetwork,
    /// Where the `(:method` is.
    pub span: Span,
}

/// An HDDL domain: the PDDL part (types, constants, predicates, actions), tasks, methods.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HddlDomain {
    /// Types, constants, predicates and actions.
    pub pddl: Domain,
    /// The abstract tasks.
    pub tasks: Vec<TaskDecl>,
    /// The methods.
    pub methods: Vec<MethodDecl>,
}

/// An HDDL problem: objects, initial state, goal (the PDDL part) and the initial network.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HddlProblem {
    /// Objects, `:init` and `:goal` (possibly empty).
    pub pddl: Problem,
    /// The initial task network of `(:htn ...)`.
    pub network: TaskNetwork,
}

/// A series-parallel reading of a partial order: what `htn`'s networks express.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Order {
    /// One subtask (its index).
    Task(usize),
    /// Each child before the next.
    Ordered(Vec<Order>),
    /// The children in any order.
    Unordered(Vec<Order>),
}

fn hddl_error<T>(span: Span, message: String) -> Result<T> {
    err(span, PddlErrorKind::Htn { message })
}

fn flags(items: &[SExpr]) -> Result<Vec<Name>> {
    let mut out = Vec::new();
    for e in items {
        let n = name(e, "a requirement flag such as `:hierarchy`", Some(false))?;
        if !HDDL_REQUIREMENTS.contains(&n.name.as_str()) {
            let hint = match closest(&n.name, HDDL_REQUIREMENTS.iter().copied()) {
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
                    .and_then(|k| closest(k, keys.iter().copied()))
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
    typed_list(ps, true, "a parameter `?name`")
}

/// `(and e ...)`, `()` or a single `e`: the conjuncts.
fn conjuncts(e: &SExpr) -> Result<Vec<&SExpr>> {
    refuse_unsupported(e)?;
    let items = list(e, "a formula such as `(and ...)`", "")?;
    Ok(match e.head() {
        _ if items.is_empty() => Vec::new(),
        Some("and") => items[1..].iter().collect(),
        _ => vec![e],
    })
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
                    closest(&n.name, ids).map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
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

/// `:ordered-subtasks`/`:ordered-tasks` or `:subtasks`/`:tasks` with `:ordering`.
fn network(entries: &[(&str, &SExpr, Span)]) -> Result<TaskNetwork> {
    let mut net = TaskNetwork::default();
    let mut order = None;
    for (k, v, _) in entries {
        match *k {
            ":ordered-subtasks" | ":ordered-tasks" => {
                net.subtasks = subtasks(v)?;
                net.ordering = (1..net.subtasks.len()).map(|i| (i - 1, i)).collect();
            }
            ":subtasks" | ":tasks" => net.subtasks = subtasks(v)?,
            ":ordering" => order = Some(*v),
            ":constraints" => {
                let constraints = conjuncts(v)?;
                if !constraints.is_empty() {
                    return err(
                        v.span(),
                        PddlErrorKind::Unsupported {
                            feature: "`:constraints`".into(),
                            hint: "express them as method preconditions".into(),
                        },
                    );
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
    Ok(net)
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
    let mut m = MethodDecl {
        name: n.name,
        params: Vec::new(),
        task: Atom { predicate: String::new(), args: Vec::new(), span: whole.span() },
        precondition: Vec::new(),
        network: network(&entries)?,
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
    Ok(m)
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
                refuse_below(s)?;
                domain_section(&mut d.pddl, s, flags)?;
            }
            _ => domain_section(&mut d.pddl, s, flags)?,
        }
    }
    Ok(d)
}

/// Parses an HDDL problem (syntax only; [`load_problem`] checks it against a domain).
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
                p.network = network(&entries)?;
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

/// The transitive closure of `before < after` pairs over `n` subtasks:
/// `closure[i][j]` when `i` comes before `j` (pairs out of range are ignored). Networks
/// are small (tens of subtasks), so a matrix.
pub fn ordering_closure(n: usize, pairs: &[(usize, usize)]) -> Vec<Vec<bool>> {
    let mut before = vec![vec![false; n]; n];
    for &(a, b) in pairs {
        if a < n && b < n {
            before[a][b] = true;
        }
    }
    for k in 0..n {
        let via = before[k].clone();
        for row in before.iter_mut().filter(|row| row[k]) {
            row.iter_mut().zip(&via).filter(|(_, v)| **v).for_each(|(b, _)| *b = true);
        }
    }
    before
}

/// The series-parallel order of `n` subtasks under `before < after` pairs: parallel
/// groups (no ordering between them) become [`Order::Unordered`], sequences of groups
/// each wholly before the next [`Order::Ordered`]. An order that is neither (an "N"
/// shape) is read as one of its linearisations: sound (each plan respects every `<`),
/// possibly missing plans that interleave. `None` if the pairs have a cycle.
pub fn order_tree(n: usize, pairs: &[(usize, usize)]) -> Option<Order> {
    let before = ordering_closure(n, pairs);
    if (0..n).any(|i| before[i][i]) {
        return None;
    }
    Some(split(&(0..n).collect::<Vec<_>>(), &before))
}

fn split(set: &[usize], before: &[Vec<bool>]) -> Order {
    if let [one] = set {
        return Order::Task(*one);
    }
    // Parallel: connected components of the comparability graph.
    let mut comp = vec![usize::MAX; set.len()];
    let mut count = 0;
    for start in 0..set.len() {
        if comp[start] != usize::MAX {
            continue;
        }
        comp[start] = count;
        let mut todo = vec![start];
        while let Some(i) = todo.pop() {
            for j in 0..set.len() {
                if comp[j] == usize::MAX && (before[set[i]][set[j]] || before[set[j]][set[i]]) {
                    comp[j] = count;
                    todo.push(j);
                }
            }
        }
        count += 1;
    }
    if count > 1 {
        let groups = (0..count)
            .map(|c| {
                split(
                    &set.iter().zip(&comp).filter(|(_, k)| **k == c).map(|(s, _)| *s).collect::<Vec<_>>(),
                    before,
                )
            })
            .collect();
        return Order::Unordered(groups);
    }
    // Series: topological order (by number of predecessors in the set), cut where every
    // element before the cut precedes every element after it.
    let mut topo = set.to_vec();
    topo.sort_by_key(|&i| set.iter().filter(|&&j| before[j][i]).count());
    let mut parts = Vec::new();
    let mut from = 0;
    for cut in 1..topo.len() {
        if topo[from..cut].iter().all(|&a| topo[cut..].iter().all(|&b| before[a][b])) {
            parts.push(split(&topo[from..cut], before));
            from = cut;
        }
    }
    if from == 0 {
        // Not series-parallel: one linearisation.
        return Order::Ordered(topo.into_iter().map(Order::Task).collect());
    }
    parts.push(split(&topo[from..], before));
    Order::Ordered(parts)
}

/// The type names of the domain, `object` included.
fn type_known(d: &Domain, ty: &str) -> bool {
    d.has_type(ty)
}

/// Whether values of type `a` may be passed where `b` is expected: one is a subtype of
/// the other (the narrower one is then checked when the method runs).
pub fn types_meet(d: &Domain, a: &str, b: &str) -> bool {
    d.is_subtype(a, b) || d.is_subtype(b, a)
}

impl HddlProblem {
    /// Checks objects, `:init` and `:goal` against `domain` ([`Problem::check`]), but not
    /// the domain's name: the IPC 2020 files themselves name other domains (partial-order
    /// Transport's problems say `domain_htn`), and pandaPIparser reads them all.
    pub fn check(&self, domain: &HddlDomain) -> Result<()> {
        let errors = self.pddl.check_all(&domain.pddl);
        match errors.into_iter().find(|e| !matches!(*e.kind, PddlErrorKind::DomainMismatch { .. })) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

impl HddlDomain {
    /// The abstract task called `name`.
    pub fn task(&self, name: &str) -> Option<&TaskDecl> {
        self.tasks.iter().find(|t| t.name == name)
    }

    /// The parameter types of task or action `name`, and where it is declared.
    pub fn signature(&self, name: &str) -> Option<(Vec<&str>, Span)> {
        if let Some(t) = self.task(name) {
            return Some((t.params.iter().map(|p| p.ty.as_str()).collect(), t.span));
        }
        self.pddl.action(name).map(|a| (a.params.iter().map(|p| p.ty.as_str()).collect(), a.span))
    }

    /// The type of variable or constant `arg` in a method with parameters `params`.
    fn arg_type<'a>(&'a self, params: &'a [TypedName], arg: &Name, method: &str) -> Result<&'a str> {
        if arg.is_variable() {
            match params.iter().find(|p| p.name == arg.name) {
                Some(p) => Ok(&p.ty),
                None => hddl_error(
                    arg.span,
                    format!("unknown variable `{}` in method `{method}`: add it to `:parameters`", arg.name),
                ),
            }
        } else {
            match self.pddl.constants.iter().find(|c| c.name == arg.name) {
                Some(c) => Ok(&c.ty),
                None => {
                    let names = self.pddl.constants.iter().map(|c| c.name.as_str());
                    err(
                        arg.span,
                        PddlErrorKind::UnknownObject {
                            name: arg.name.clone(),
                            suggestion: closest(&arg.name, names),
                        },
                    )
                }
            }
        }
    }

    /// Checks `what(args)` against its declared types `expected`.
    fn check_args(
        &self,
        (params, method): (&[TypedName], &str),
        (what, expected, declared): (&str, &[&str], Span),
        args: &[Name],
        span: Span,
    ) -> Result<()> {
        if args.len() != expected.len() {
            return err(
                span,
                PddlErrorKind::WrongArity {
                    predicate: what.into(),
                    expected: expected.len(),
                    found: args.len(),
                    declared,
                },
            );
        }
        for (i, (a, ty)) in args.iter().zip(expected).enumerate() {
            let found = self.arg_type(params, a, method)?;
            if !types_meet(&self.pddl, found, ty) {
                return err(
                    a.span,
                    PddlErrorKind::WrongType {
                        name: a.name.clone(),
                        found: found.into(),
                        predicate: what.into(),
                        position: i + 1,
                        expected: (*ty).into(),
                    },
                );
            }
        }
        Ok(())
    }

    /// Checks names, arities and types: the PDDL part ([`Domain::check`]), then every
    /// task and method (the task it refines, its preconditions and subtasks).
    pub fn check(&self) -> Result<()> {
        self.pddl.check()?;
        let mut seen: HashMap<&str, Span> =
            self.pddl.actions.iter().map(|a| (a.name.as_str(), a.span)).collect();
        for t in &self.tasks {
            if let Some(first) = seen.insert(&t.name, t.span) {
                return err(
                    t.span,
                    PddlErrorKind::Duplicate { what: "task or action", name: t.name.clone(), first },
                );
            }
            for p in &t.params {
                if !type_known(&self.pddl, &p.ty) {
                    return err(
                        p.ty_span,
                        PddlErrorKind::UnknownType { name: p.ty.clone(), suggestion: None },
                    );
                }
            }
        }
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for m in &self.methods {
            if let Some(first) = seen.insert(&m.name, m.span) {
                return err(m.span, PddlErrorKind::Duplicate { what: "method", name: m.name.clone(), first });
            }
            self.check_method(m)?;
        }
        Ok(())
    }

    fn check_method(&self, m: &MethodDecl) -> Result<()> {
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for p in &m.params {
            if let Some(first) = seen.insert(&p.name, p.span) {
                return err(
                    p.span,
                    PddlErrorKind::Duplicate { what: "parameter", name: p.name.clone(), first },
                );
            }
            if !type_known(&self.pddl, &p.ty) {
                let names = std::iter::once(OBJECT).chain(self.pddl.types.iter().map(|t| t.name.as_str()));
                return err(
                    p.ty_span,
                    PddlErrorKind::UnknownType { name: p.ty.clone(), suggestion: closest(&p.ty, names) },
                );
            }
        }
        let Some(task) = self.task(&m.task.predicate) else {
            let hint = if self.pddl.action(&m.task.predicate).is_some() {
                "; it is an action: a method refines an abstract task `(:task ...)`".to_string()
            } else {
                closest(&m.task.predicate, self.tasks.iter().map(|t| t.name.as_str()))
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default()
            };
            return hddl_error(
                m.task.span,
                format!("method `{}` refines unknown task `{}`{hint}", m.name, m.task.predicate),
            );
        };
        let types: Vec<&str> = task.params.iter().map(|p| p.ty.as_str()).collect();
        self.check_args((&m.params, &m.name), (&task.name, &types, task.span), &m.task.args, m.task.span)?;
        for c in &m.precondition {
            match c {
                Condition::Atom(l) => {
                    let Some(p) = self.pddl.predicate(&l.atom.predicate) else {
                        let names = self.pddl.predicates.iter().map(|p| p.name.as_str());
                        return err(
                            l.atom.span,
                            PddlErrorKind::UnknownPredicate {
                                name: l.atom.predicate.clone(),
                                suggestion: closest(&l.atom.predicate, names),
                            },
                        );
                    };
                    let types: Vec<&str> = p.params.iter().map(|p| p.ty.as_str()).collect();
                    self.check_args(
                        (&m.params, &m.name),
                        (&p.name, &types, p.span),
                        &l.atom.args,
                        l.atom.span,
                    )?;
                }
                Condition::Equal { a, b, .. } => {
                    self.arg_type(&m.params, a, &m.name)?;
                    self.arg_type(&m.params, b, &m.name)?;
                }
            }
        }
        for s in &m.network.subtasks {
            let Some((types, declared)) = self.signature(&s.task.predicate) else {
                let names = self
                    .tasks
                    .iter()
                    .map(|t| t.name.as_str())
                    .chain(self.pddl.actions.iter().map(|a| a.name.as_str()));
                let hint = closest(&s.task.predicate, names)
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                return hddl_error(
                    s.task.span,
                    format!(
                        "unknown task `{}`: declare it with `(:task ...)` or `(:action ...)`{hint}",
                        s.task.predicate
                    ),
                );
            };
            self.check_args(
                (&m.params, &m.name),
                (&s.task.predicate, &types, declared),
                &s.task.args,
                s.task.span,
            )?;
        }
        Ok(())
    }
}

/// A domain compiled by `htn::hddl_domain!`: its source (to tell which file it was
/// compiled from, and to read it again when a problem needs an error message), what
/// reading a problem needs of it, and its tasks.
#[derive(Debug)]
pub struct Compiled {
    /// The domain file, as compiled.
    pub source: &'static str,
    /// The names and types a problem is checked against.
    pub signatures: &'static Signatures,
    /// The compiled domain.
    pub domain: &'static crate::Domain,
}

/// What reading a problem needs of its HDDL domain, as `htn::hddl_domain!` read it at
/// build time, so that a problem is read without parsing the domain's text again.
#[derive(Debug)]
pub struct Signatures {
    /// The domain's name (lowercase).
    pub name: &'static str,
    /// Each declared type and its parent, in order.
    pub types: &'static [(&'static str, &'static str)],
    /// Each constant and its type, in order.
    pub constants: &'static [(&'static str, &'static str)],
    /// Each predicate and its parameter types, in order.
    pub predicates: &'static [(&'static str, &'static [&'static str])],
    /// Each abstract task, then each action, and its parameter types.
    pub tasks: &'static [(&'static str, &'static [&'static str])],
}

/// A problem read into a compiled domain. Its `:goal` is the problem's
/// [`goal`](crate::Problem::goal): the search only returns plans that reach it.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The problem, ready to plan.
    pub problem: crate::Problem,
}

fn htn_error(span: Span, e: crate::ProblemError) -> PddlError {
    PddlError::new(span, PddlErrorKind::Htn { message: e.to_string() })
}

/// Reads HDDL problem text into `compiled`: objects (and the domain's constants) with
/// their type facts, the initial state, the initial task network (its order read as in
/// [`order_tree`]) and the goal. Every name, arity and type is checked; errors carry
/// line and column.
pub fn load_problem(compiled: &Compiled, src: &str) -> Result<Loaded> {
    // Most problems are plain: read quickly; the rest, and every mistake, read carefully.
    if let Some(loaded) = load_problem_quickly(compiled, src) {
        return Ok(loaded);
    }
    load_problem_carefully(compiled, src)
}

/// [`load_problem`]'s quick reader alone: one pass over the text, the domain's
/// [`Signatures`]; `None` for a problem outside the plain IPC form or with a mistake
/// (where [`load_problem`] reads it carefully). When it reads a problem, it reads what
/// [`load_problem_carefully`] does.
pub fn load_problem_quickly(compiled: &Compiled, src: &str) -> Option<Loaded> {
    super::hddl_fast::load(compiled, src)
}

/// [`load_problem`]'s careful reader alone: the domain's text and the problem parsed
/// into their syntax trees, every check with its message.
pub fn load_problem_carefully(compiled: &Compiled, src: &str) -> Result<Loaded> {
    let domain = parse_domain(compiled.source)?;
    let p = parse_problem(src)?;
    p.check(&domain)?;
    let schema = compiled.domain.schema;
    let mut b = ProblemBuilder::new(schema).map_err(|e| htn_error(p.pddl.span, e))?;
    for o in domain.pddl.constants.iter().chain(&p.pddl.objects) {
        let sym = b.object_named(&o.name, OBJECT).map_err(|e| htn_error(o.span, e))?;
        let mut ty = o.ty.as_str();
        // Bounded walk up the hierarchy (a cycle was refused by the domain's check).
        for _ in 0..=domain.pddl.types.len() {
            if let Some(pred) = schema.predicate_named(&format!("{TYPE_PREDICATE}{ty}")) {
                b.fact(pred, &[sym]).map_err(|e| htn_error(o.span, e))?;
            }
            match domain.pddl.types.iter().find(|t| t.name == ty) {
                Some(t) if ty != OBJECT => ty = &t.parent,
                _ => break,
            }
        }
        if let Some(pred) = schema.predicate_named(&format!("{CONST_PREDICATE}{}", o.name))
            && domain.pddl.constants.iter().any(|c| c.name == o.name)
        {
            b.fact(pred, &[sym]).map_err(|e| htn_error(o.span, e))?;
        }
    }
    for a in &p.pddl.init {
        let args: Vec<&str> = a.args.iter().map(|n| n.name.as_str()).collect();
        b.fact_named(&a.predicate, &args).map_err(|e| htn_error(a.span, e))?;
    }
    let mut tasks = Vec::new();
    for s in &p.network.subtasks {
        let Some(decl) = domain.signature(&s.task.predicate) else {
            let names = domain.tasks.iter().map(|t| t.name.as_str());
            return err(
                s.task.span,
                PddlErrorKind::UnknownAction {
                    name: s.task.predicate.clone(),
                    suggestion: closest(&s.task.predicate, names),
                },
            );
        };
        let (types, declared) = decl;
        if types.len() != s.task.args.len() {
            return err(
                s.task.span,
                PddlErrorKind::WrongArity {
                    predicate: s.task.predicate.clone(),
                    expected: types.len(),
                    found: s.task.args.len(),
                    declared,
                },
            );
        }
        let mut syms = Vec::new();
        for (i, (a, ty)) in s.task.args.iter().zip(&types).enumerate() {
            let Some(found) = p.pddl.object_type(&domain.pddl, &a.name) else {
                let names = p.pddl.objects.iter().map(|o| o.name.as_str());
                return err(
                    a.span,
                    PddlErrorKind::UnknownObject {
                        name: a.name.clone(),
                        suggestion: closest(&a.name, names),
                    },
                );
            };
            if !domain.pddl.is_subtype(found, ty) {
                return err(
                    a.span,
                    PddlErrorKind::WrongType {
                        name: a.name.clone(),
                        found: found.into(),
                        predicate: s.task.predicate.clone(),
                        position: i + 1,
                        expected: (*ty).into(),
                    },
                );
            }
            syms.push(b.sym(&a.name).map_err(|e| htn_error(a.span, e))?);
        }
        let def = compiled.domain.task(&s.task.predicate).ok_or_else(|| {
            PddlError::new(
                s.task.span,
                PddlErrorKind::Htn {
                    message: format!("task `{}` is not in the compiled domain", s.task.predicate),
                },
            )
        })?;
        tasks.push(b.make_task(def, &syms).map_err(|e| htn_error(s.task.span, e))?);
    }
    let order = order_tree(tasks.len(), &p.network.ordering).ok_or_else(|| {
        PddlError::new(
            p.pddl.span,
            PddlErrorKind::Htn { message: "the initial network's ordering has a cycle".into() },
        )
    })?;
    b.network(to_network(&order, &tasks)).map_err(|e| htn_error(p.pddl.span, e))?;
    for g in &p.pddl.goal {
        let pred = schema.predicate_named(&g.atom.predicate).ok_or_else(|| {
            PddlError::new(
                g.span,
                PddlErrorKind::UnknownPredicate { name: g.atom.predicate.clone(), suggestion: None },
            )
        })?;
        let args = g.atom.args.iter().map(|a| b.sym(&a.name)).collect::<std::result::Result<Vec<_>, _>>();
        let args = args.map_err(|e| htn_error(g.span, e))?;
        b.goal(pred, &args, g.positive).map_err(|e| htn_error(g.span, e))?;
    }
    Ok(Loaded { problem: b.build() })
}

pub(super) fn to_network(order: &Order, tasks: &[crate::Task]) -> Network {
    match order {
        Order::Task(i) => Network::Task(tasks[*i].clone()),
        Order::Ordered(c) => Network::Ordered(c.iter().map(|o| to_network(o, tasks)).collect()),
        Order::Unordered(c) => Network::Unordered(c.iter().map(|o| to_network(o, tasks)).collect()),
    }
}

impl Loaded {
    /// Whether the goal holds after `steps` (a plan of the symbolic search, with
    /// [`NoGeometry`](crate::NoGeometry)), replayed from the initial state: a check of a
    /// plan independent of the search (which returns only plans that reach the goal).
    pub fn goal_reached(
        &self,
        steps: &[crate::Step<()>],
    ) -> std::result::Result<bool, crate::replay::ReplayError> {
        if let Some(reached) = self.goal_reached_quickly(steps) {
            return Ok(reached);
        }
        let mut state = self.problem.state.clone();
        crate::replay::replay(
            &mut crate::NoGeometry,
            &self.problem.objects,
            &mut state,
            &mut (),
            steps,
            |_, _, _| None,
        )?;
        Ok(self.problem.goal_holds(&state))
    }

    /// [`Loaded::goal_reached`] for a plan each of whose steps applies with its own
    /// binding: the effects applied, nothing else of a replay done (no geometry here);
    /// `None` at a step that does not apply so, which the replay then explains.
    fn goal_reached_quickly(&self, steps: &[crate::Step<()>]) -> Option<bool> {
        let mut state = self.problem.state.clone();
        let mut bindings = crate::task::Bindings::default();
        let mut effects = crate::task::Effects::default();
        for step in steps {
            let crate::TaskBody::Operator(op) = &step.def.body else { return None };
            bindings.reset(op.variables);
            (op.bindings)(&step.args, &state, &mut bindings);
            if !(0..bindings.len()).any(|i| bindings.get(i) == &step.binding[..]) {
                return None;
            }
            effects.clear();
            (op.effects)(&step.binding, &mut effects);
            if let Some(numeric) = op.numeric {
                numeric(&step.binding, &state, &mut effects);
            }
            effects.apply(&mut state);
        }
        Some(self.problem.goal_holds(&state))
    }
}

/// The plan in the IPC 2020 HTN format that `pandaPIparser -V` verifies: `==>`, one
/// `id action args` line per step (ids are step indices), `root ids`, one
/// `id task args -> method child-ids` line per decomposition, `<==`. Needs the plan's
/// decomposition tree ([`PlanOutput::record_tree`](crate::PlanOutput::record_tree)).
pub fn write_plan<P>(plan: &Plan<P>, objects: &crate::Objects) -> String {
    // About a line of 40 bytes per step and per decomposition.
    let mut out = String::with_capacity(64 + 80 * plan.steps.len());
    let mut digits = itoa::Buffer::new();
    out.push_str("==>\n");
    for (i, s) in plan.steps.iter().enumerate() {
        out.push_str(digits.format(i));
        out.push(' ');
        out.push_str(s.name);
        push_args(&mut out, &s.args, objects);
        out.push('\n');
    }
    let mut numbering = Numbering {
        next: plan.steps.len(),
        text: String::with_capacity(80 * plan.steps.len()),
        lines: Vec::new(),
        ids: Vec::new(),
        digits,
    };
    let roots: Vec<usize> = plan.tree.iter().map(|c| numbering.number(c, objects)).collect();
    out.push_str("root");
    for r in roots {
        out.push(' ');
        out.push_str(numbering.digits.format(r));
    }
    out.push('\n');
    for range in numbering.lines {
        out.push_str(&numbering.text[range]);
    }
    out.push_str("<==\n");
    out
}

fn push_args(out: &mut String, args: &[Sym], objects: &crate::Objects) {
    for a in args {
        out.push(' ');
        out.push_str(objects.name(*a));
    }
}

/// The decomposition lines of a plan being written: their text, one buffer, and where
/// each line is in it, by id (a line is written after its children, listed before them).
struct Numbering {
    next: usize,
    text: String,
    lines: Vec<std::ops::Range<usize>>,
    /// Children's ids, a stack shared by the nodes being numbered.
    ids: Vec<usize>,
    /// Writes ids (a plan has thousands; `write!` would cost several times as much).
    digits: itoa::Buffer,
}

impl Numbering {
    /// The id of `c`; compound nodes get the next free id and their line (children
    /// numbered after it, so that ids follow the tree). Recursion is as deep as the
    /// decomposition.
    fn number(&mut self, c: &TreeChild, objects: &crate::Objects) -> usize {
        match c {
            TreeChild::Step(i) => *i,
            TreeChild::Node(n) => {
                let id = self.next;
                self.next += 1;
                let slot = self.lines.len();
                self.lines.push(0..0);
                let base = self.ids.len();
                for c in &n.children {
                    let child = self.number(c, objects);
                    self.ids.push(child);
                }
                let start = self.text.len();
                self.text.push_str(self.digits.format(id));
                self.text.push(' ');
                self.text.push_str(n.task.def.name);
                push_args(&mut self.text, &n.task.args, objects);
                self.text.push_str(" -> ");
                self.text.push_str(n.decomposition);
                for c in self.ids.drain(base..) {
                    self.text.push(' ');
                    self.text.push_str(self.digits.format(c));
                }
                self.text.push('\n');
                self.lines[slot] = start..self.text.len();
                id
            }
        }
    }
}

//! The checks of an HDDL domain (its PDDL part, then tasks and methods) and problem.

use std::collections::HashMap;

use super::ast::{Condition, Effect, Formula, HddlDomain, HddlProblem, MethodDecl, TaskDecl};
use super::parse::hddl_error;
use crate::pddl::error::closest_name;
use crate::pddl::parse::{Result, err};
use crate::pddl::{Domain, Name, OBJECT, PddlErrorKind, Span, TypedName};

/// An effect's atom as a positive literal, to be checked as one.
fn htn_lang_literal(a: &crate::pddl::Atom) -> crate::pddl::Literal {
    crate::pddl::Literal { positive: true, atom: a.clone(), span: a.span }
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
    /// Checks objects, `:init` and `:goal` against `domain` ([`Problem::check`](crate::pddl::Problem::check)), but not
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
                    format!("unknown variable `{}` in {method}: add it to `:parameters`", arg.name),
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
                            suggestion: closest_name(&arg.name, names),
                        },
                    )
                }
            }
        }
    }

    /// Checks `what(args)` against its declared types `expected`.
    /// Checks a precondition's literal, equality or compound condition, whose variables
    /// are `params` (the method's, then those of the quantifiers around it).
    fn check_condition(&self, params: &[TypedName], method: &str, c: &Condition) -> Result<()> {
        match c {
            Condition::Atom(l) => {
                let Some(p) = self.pddl.predicate(&l.atom.predicate) else {
                    let names = self.pddl.predicates.iter().map(|p| p.name.as_str());
                    return err(
                        l.atom.span,
                        PddlErrorKind::UnknownPredicate {
                            name: l.atom.predicate.clone(),
                            suggestion: closest_name(&l.atom.predicate, names),
                        },
                    );
                };
                let types: Vec<&str> = p.params.iter().map(|p| p.ty.as_str()).collect();
                self.check_args((params, method), (&p.name, &types, p.span), &l.atom.args, l.atom.span)
            }
            Condition::Equal { a, b, .. } => {
                self.arg_type(params, a, method)?;
                self.arg_type(params, b, method)?;
                Ok(())
            }
            Condition::Formula { formula, .. } => self.check_formula(params, method, formula),
        }
    }

    fn check_formula(&self, params: &[TypedName], method: &str, f: &Formula) -> Result<()> {
        match f {
            Formula::Leaf(c) => self.check_condition(params, method, c),
            Formula::And(fs) | Formula::Or(fs) => {
                fs.iter().try_for_each(|f| self.check_formula(params, method, f))
            }
            Formula::Not(f) => self.check_formula(params, method, f),
            Formula::Imply(a, b) => {
                self.check_formula(params, method, a)?;
                self.check_formula(params, method, b)
            }
            Formula::Forall(vars, body) | Formula::Exists(vars, body) => {
                let inner = self.quantified(vars, params)?;
                self.check_formula(&inner, method, body)
            }
        }
    }

    /// The variables in scope below a quantifier over `vars` (whose types must be
    /// known): `vars` first, since they hide the outer ones of the same name.
    fn quantified(&self, vars: &[TypedName], params: &[TypedName]) -> Result<Vec<TypedName>> {
        for v in vars {
            if !type_known(&self.pddl, &v.ty) {
                let names = self.pddl.types.iter().map(|t| t.name.as_str());
                let hint =
                    closest_name(&v.ty, names).map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
                return hddl_error(v.ty_span, format!("unknown type `{}` of `{}`{hint}", v.ty, v.name));
            }
        }
        Ok(vars.iter().chain(params).cloned().collect())
    }

    /// Checks an action's effect block: its atoms and conditions over the action's
    /// parameters and the variables of the `forall`s around them.
    fn check_effect(&self, params: &[TypedName], action: &str, e: &Effect) -> Result<()> {
        match e {
            Effect::Add(a) | Effect::Del(a) => {
                let c = Condition::Atom(htn_lang_literal(a));
                self.check_condition(params, action, &c)
            }
            Effect::When { condition, effects, .. } => {
                condition.iter().try_for_each(|c| self.check_condition(params, action, c))?;
                effects.iter().try_for_each(|e| self.check_effect(params, action, e))
            }
            Effect::Forall { vars, effects, .. } => {
                let inner = self.quantified(vars, params)?;
                effects.iter().try_for_each(|e| self.check_effect(&inner, action, e))
            }
        }
    }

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
        for (a, x) in self.pddl.actions.iter().zip(&self.extras) {
            let owner = format!("action `{}`", a.name);
            x.conditions.iter().try_for_each(|c| self.check_condition(&a.params, &owner, c))?;
            x.effects.iter().try_for_each(|e| self.check_effect(&a.params, &owner, e))?;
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
        let owner = format!("method `{}`", m.name);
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
                    PddlErrorKind::UnknownType { name: p.ty.clone(), suggestion: closest_name(&p.ty, names) },
                );
            }
        }
        let Some(task) = self.task(&m.task.predicate) else {
            let hint = if self.pddl.action(&m.task.predicate).is_some() {
                "; it is an action: a method refines an abstract task `(:task ...)`".to_string()
            } else {
                closest_name(&m.task.predicate, self.tasks.iter().map(|t| t.name.as_str()))
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default()
            };
            return hddl_error(
                m.task.span,
                format!("method `{}` refines unknown task `{}`{hint}", m.name, m.task.predicate),
            );
        };
        let types: Vec<&str> = task.params.iter().map(|p| p.ty.as_str()).collect();
        self.check_args((&m.params, &owner), (&task.name, &types, task.span), &m.task.args, m.task.span)?;
        for c in &m.precondition {
            self.check_condition(&m.params, &owner, c)?;
        }
        for s in &m.network.subtasks {
            let Some((types, declared)) = self.signature(&s.task.predicate) else {
                let names = self
                    .tasks
                    .iter()
                    .map(|t| t.name.as_str())
                    .chain(self.pddl.actions.iter().map(|a| a.name.as_str()));
                let hint = closest_name(&s.task.predicate, names)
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
                (&m.params, &owner),
                (&s.task.predicate, &types, declared),
                &s.task.args,
                s.task.span,
            )?;
        }
        Ok(())
    }
}

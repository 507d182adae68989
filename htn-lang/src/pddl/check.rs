//! The checks of a domain, and of a problem against its domain: names, arities and
//! types, every error at its position with a did-you-mean where one is close.

use std::collections::{HashMap, HashSet};

use super::ast::{Action, Atom, Domain, Name, OBJECT, PredicateDecl, Problem, Span, TypedName};
use super::error::{PddlError, PddlErrorKind};
use crate::pddl::error::closest_name;

impl Domain {
    fn type_names(&self) -> impl Iterator<Item = &str> {
        std::iter::once(OBJECT).chain(self.types.iter().map(|t| t.name.as_str()))
    }

    fn unknown_type(&self, name: &str, span: Span) -> PddlError {
        PddlError::new(span, PddlErrorKind::UnknownType { name: name.to_string(), suggestion: None })
    }

    fn unknown_predicate(&self, name: &str, span: Span) -> PddlError {
        PddlError::new(span, PddlErrorKind::UnknownPredicate { name: name.to_string(), suggestion: None })
    }

    /// Checks the domain's own consistency and returns the first problem
    /// found: duplicate types, predicates, actions, constants or parameters;
    /// unknown types; atoms in actions with an unknown predicate, the wrong
    /// arity, an unknown variable or constant, or an argument of the wrong type.
    pub fn check(&self) -> Result<(), PddlError> {
        match self.check_all().into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Like [`Domain::check`], but returns every error, in source order; the
    /// first [`SUGGESTED_ERRORS`] unknown names get a did-you-mean.
    pub fn check_all(&self) -> Vec<PddlError> {
        let mut index = Index::new(self);
        let mut errs = Vec::new();
        let mut seen = HashMap::new();
        for t in &self.types {
            if let Some(first) = seen.insert(t.name.as_str(), t.span) {
                errs.push(duplicate("type", &t.name, t.span, first));
            }
        }
        let mut seen = HashMap::new();
        for c in &self.constants {
            if let Some(first) = seen.insert(c.name.as_str(), c.span) {
                errs.push(duplicate("constant", &c.name, c.span, first));
            }
            if !index.has_type(&c.ty) {
                errs.push(self.unknown_type(&c.ty, c.ty_span));
            }
        }
        let mut seen = HashMap::new();
        for p in &self.predicates {
            if let Some(first) = seen.insert(p.name.as_str(), p.span) {
                errs.push(duplicate("predicate", &p.name, p.span, first));
            }
            self.check_params(&index, &p.params, &mut errs);
        }
        let mut seen = HashMap::new();
        for a in &self.actions {
            if let Some(first) = seen.insert(a.name.as_str(), a.span) {
                errs.push(duplicate("action", &a.name, a.span, first));
            }
            self.check_params(&index, &a.params, &mut errs);
            let atoms = a.precondition.iter().map(|l| &l.atom).chain(a.add.iter()).chain(a.del.iter());
            for atom in atoms {
                self.check_schema_atom(&mut index, a, atom, &mut errs);
            }
        }
        errs.sort_by_key(|e| e.span);
        let constants: Vec<&str> = self.constants.iter().map(|c| c.name.as_str()).collect();
        self.suggest(&mut errs, &constants);
        errs
    }

    /// Fills in the did-you-mean of the first [`SUGGESTED_ERRORS`] errors
    /// about unknown names. Only the first ones: comparing every unknown name
    /// with every known one could take hours on a large hostile file.
    fn suggest(&self, errs: &mut [PddlError], objects: &[&str]) {
        for e in errs.iter_mut().take(SUGGESTED_ERRORS) {
            match &mut *e.kind {
                PddlErrorKind::UnknownType { name, suggestion } => {
                    *suggestion = closest_name(name, self.type_names())
                }
                PddlErrorKind::UnknownPredicate { name, suggestion } => {
                    *suggestion = closest_name(name, self.predicates.iter().map(|p| p.name.as_str()))
                }
                PddlErrorKind::UnknownObject { name, suggestion } => {
                    *suggestion = closest_name(name, objects.iter().copied())
                }
                _ => {}
            }
        }
    }

    fn check_params(&self, index: &Index, params: &[TypedName], errs: &mut Vec<PddlError>) {
        let mut seen = HashMap::new();
        for p in params {
            if let Some(first) = seen.insert(p.name.as_str(), p.span) {
                errs.push(duplicate("parameter", &p.name, p.span, first));
            }
            if !index.has_type(&p.ty) {
                errs.push(self.unknown_type(&p.ty, p.ty_span));
            }
        }
    }

    fn check_schema_atom<'a>(
        &'a self,
        index: &mut Index<'a>,
        action: &'a Action,
        atom: &'a Atom,
        errs: &mut Vec<PddlError>,
    ) {
        let Some(decl) = index.predicate(&atom.predicate) else {
            errs.push(self.unknown_predicate(&atom.predicate, atom.span));
            return;
        };
        if decl.params.len() != atom.args.len() {
            errs.push(wrong_arity(decl, atom.args.len(), atom.span));
            return;
        }
        for (i, (arg, param)) in atom.args.iter().zip(&decl.params).enumerate() {
            let ty = if arg.is_variable() {
                match action.params.iter().find(|p| p.name == arg.name) {
                    Some(p) => &p.ty,
                    None => {
                        errs.push(PddlError::new(
                            arg.span,
                            PddlErrorKind::UnknownVariable {
                                name: arg.name.clone(),
                                action: action.name.clone(),
                            },
                        ));
                        continue;
                    }
                }
            } else {
                match index.constant(&arg.name) {
                    Some(ty) => ty,
                    None => {
                        errs.push(PddlError::new(
                            arg.span,
                            PddlErrorKind::UnknownObject { name: arg.name.clone(), suggestion: None },
                        ));
                        continue;
                    }
                }
            };
            if !index.is_subtype(ty, &param.ty) {
                errs.push(wrong_type(arg, ty, decl, i, param));
            }
        }
    }
}

impl Problem {
    /// Checks the problem against `domain` and returns the first error found
    /// (in source order): the domain name differs; an object's type is
    /// unknown; an object is declared twice (or clashes with a constant); an
    /// atom of `:init` or `:goal` has an unknown predicate, the wrong number
    /// of arguments, an unknown object, or an object whose type does not fit
    /// the predicate's parameter.
    pub fn check(&self, domain: &Domain) -> Result<(), PddlError> {
        match self.check_all(domain).into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Like [`Problem::check`], but returns every error, in source order; the
    /// first [`SUGGESTED_ERRORS`] unknown names get a did-you-mean.
    pub fn check_all(&self, domain: &Domain) -> Vec<PddlError> {
        let mut index = Index::new(domain);
        let mut errs = Vec::new();
        if self.domain.name != domain.name {
            errs.push(PddlError::new(
                self.domain.span,
                PddlErrorKind::DomainMismatch {
                    expected: domain.name.clone(),
                    found: self.domain.name.clone(),
                },
            ));
        }
        let mut types: HashMap<&str, (&str, Span)> =
            domain.constants.iter().map(|c| (c.name.as_str(), (c.ty.as_str(), c.span))).collect();
        for o in &self.objects {
            if let Some((_, first)) = types.get(o.name.as_str()) {
                errs.push(duplicate("object", &o.name, o.span, *first));
            } else {
                types.insert(&o.name, (&o.ty, o.span));
            }
            if !index.has_type(&o.ty) {
                errs.push(domain.unknown_type(&o.ty, o.ty_span));
            }
        }
        let atoms = self.init.iter().chain(self.goal.iter().map(|l| &l.atom));
        for atom in atoms {
            let Some(decl) = index.predicate(&atom.predicate) else {
                errs.push(domain.unknown_predicate(&atom.predicate, atom.span));
                continue;
            };
            if decl.params.len() != atom.args.len() {
                errs.push(wrong_arity(decl, atom.args.len(), atom.span));
                continue;
            }
            for (i, (arg, param)) in atom.args.iter().zip(&decl.params).enumerate() {
                match types.get(arg.name.as_str()) {
                    None => errs.push(PddlError::new(
                        arg.span,
                        PddlErrorKind::UnknownObject { name: arg.name.clone(), suggestion: None },
                    )),
                    Some((ty, _)) => {
                        if !index.is_subtype(ty, &param.ty) {
                            errs.push(wrong_type(arg, ty, decl, i, param));
                        }
                    }
                }
            }
        }
        errs.sort_by_key(|e| e.span);
        let objects: Vec<&str> = types.keys().copied().collect();
        domain.suggest(&mut errs, &objects);
        errs
    }
}

/// How many errors of a `check_all` get a did-you-mean suggestion.
pub const SUGGESTED_ERRORS: usize = 16;

/// Lookups for checking many atoms against a domain in linear time: hash
/// maps instead of the [`Domain`] methods' scans, and remembered answers of
/// [`Domain::is_subtype`] (a hostile hierarchy may be thousands deep).
struct Index<'a> {
    predicates: HashMap<&'a str, &'a PredicateDecl>,
    constants: HashMap<&'a str, &'a str>,
    parents: HashMap<&'a str, &'a str>,
    types: HashSet<&'a str>,
    subtype: HashMap<(&'a str, &'a str), bool>,
}

impl<'a> Index<'a> {
    fn new(d: &'a Domain) -> Self {
        let mut predicates = HashMap::new();
        for p in &d.predicates {
            // The first declaration counts, as in `Domain::predicate`.
            predicates.entry(p.name.as_str()).or_insert(p);
        }
        let mut constants = HashMap::new();
        for c in &d.constants {
            constants.entry(c.name.as_str()).or_insert(c.ty.as_str());
        }
        let mut parents = HashMap::new();
        for t in &d.types {
            parents.entry(t.name.as_str()).or_insert(t.parent.as_str());
        }
        let types = std::iter::once(OBJECT)
            .chain(d.types.iter().flat_map(|t| [t.name.as_str(), t.parent.as_str()]))
            .collect();
        Index { predicates, constants, parents, types, subtype: HashMap::new() }
    }

    fn predicate(&self, name: &str) -> Option<&'a PredicateDecl> {
        self.predicates.get(name).copied()
    }

    fn constant(&self, name: &str) -> Option<&'a str> {
        self.constants.get(name).copied()
    }

    fn has_type(&self, name: &str) -> bool {
        match super::ast::either_members(name) {
            Some(mut members) => members.all(|m| self.types.contains(m)),
            None => self.types.contains(name),
        }
    }

    /// [`Domain::is_subtype`], remembered.
    fn is_subtype(&mut self, ty: &'a str, ancestor: &'a str) -> bool {
        if ancestor == OBJECT {
            return true;
        }
        if let Some(&known) = self.subtype.get(&(ty, ancestor)) {
            return known;
        }
        // Unions (an HDDL variable's `either`): as `Domain::is_subtype` decides them.
        if let Some(mut members) = super::ast::either_members(ty) {
            return members.all(|m| self.is_subtype(m, ancestor));
        }
        if let Some(mut members) = super::ast::either_members(ancestor) {
            return members.any(|m| self.is_subtype(ty, m));
        }
        let mut cur = ty;
        let mut found = false;
        // Bounded walk: a cyclic hierarchy cannot loop forever.
        for _ in 0..=self.parents.len() {
            if cur == ancestor {
                found = true;
                break;
            }
            match self.parents.get(cur) {
                Some(p) => cur = p,
                None => break,
            }
        }
        self.subtype.insert((ty, ancestor), found);
        found
    }
}

fn duplicate(what: &'static str, name: &str, span: Span, first: Span) -> PddlError {
    PddlError::new(span, PddlErrorKind::Duplicate { what, name: name.to_string(), first })
}

fn wrong_arity(decl: &PredicateDecl, found: usize, span: Span) -> PddlError {
    PddlError::new(
        span,
        PddlErrorKind::WrongArity {
            predicate: decl.name.clone(),
            expected: decl.params.len(),
            found,
            declared: decl.span,
        },
    )
}

fn wrong_type(arg: &Name, ty: &str, decl: &PredicateDecl, index: usize, param: &TypedName) -> PddlError {
    PddlError::new(
        arg.span,
        PddlErrorKind::WrongType {
            name: arg.name.clone(),
            found: ty.to_string(),
            predicate: decl.name.clone(),
            position: index + 1,
            expected: param.ty.clone(),
        },
    )
}

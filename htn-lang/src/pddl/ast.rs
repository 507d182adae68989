//! The typed syntax tree of a STRIPS + `:typing` domain and problem, and the lookups
//! of names in it (the checks are in `check`).
//!
//! All names are lowercase (PDDL is case-insensitive). Every element carries
//! the [`Span`] where it starts in the source text.

/// The root type every type descends from.
pub const OBJECT: &str = "object";

/// A position in the source text: 1-based line and column (columns count
/// characters; a tab is one column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Span {
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
}

/// A name with its position: a requirement flag, an object, a constant, or a
/// variable (with its leading `?`).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Name {
    /// The lowercased name.
    pub name: String,
    /// Where it starts.
    pub span: Span,
}

impl Name {
    /// Whether this is a variable (`?x`).
    pub fn is_variable(&self) -> bool {
        self.name.starts_with('?')
    }
}

/// A name with its declared type: a parameter (`?x - rover`), an object or a
/// constant (`rover0 - rover`). Untyped names have type [`OBJECT`].
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TypedName {
    /// The name (variables keep their `?`).
    pub name: String,
    /// Its type.
    pub ty: String,
    /// Where the name is.
    pub span: Span,
    /// Where the type name is (the name's own span when untyped).
    pub ty_span: Span,
}

/// A type declaration: `rover - vehicle`; the parent is [`OBJECT`] when omitted.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TypeDecl {
    /// The type.
    pub name: String,
    /// Its parent type.
    pub parent: String,
    /// Where the type name is.
    pub span: Span,
}

/// A predicate declaration: `(at ?x - rover ?y - waypoint)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct PredicateDecl {
    /// The predicate.
    pub name: String,
    /// Its typed parameters.
    pub params: Vec<TypedName>,
    /// Where the declaration's `(` is.
    pub span: Span,
}

/// An atom in an action schema; its arguments are variables (`?x`) or domain
/// constants.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Atom {
    /// The predicate.
    pub predicate: String,
    /// The arguments.
    pub args: Vec<Name>,
    /// Where the atom's `(` is.
    pub span: Span,
}

/// A possibly negated atom of a precondition: `(at ?x ?y)` or `(not (at ?x ?y))`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Literal {
    /// `false` for `(not ...)`.
    pub positive: bool,
    /// The atom.
    pub atom: Atom,
    /// Where the literal starts (the `(not` when negated).
    pub span: Span,
}

/// A STRIPS action schema.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Action {
    /// The action's name.
    pub name: String,
    /// Its typed parameters.
    pub params: Vec<TypedName>,
    /// The conjunction of literals that must hold.
    pub precondition: Vec<Literal>,
    /// Atoms made true.
    pub add: Vec<Atom>,
    /// Atoms made false (applied before the additions).
    pub del: Vec<Atom>,
    /// Where the `(:action` is.
    pub span: Span,
}

impl Action {
    /// The action `name` declared at `span`, with no parameters, precondition or
    /// effects yet (what a reader fills in as it goes).
    pub fn named(name: String, span: Span) -> Self {
        Action { name, params: Vec::new(), precondition: Vec::new(), add: Vec::new(), del: Vec::new(), span }
    }
}

/// A domain: `(define (domain NAME) ...)`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Domain {
    /// The domain's name.
    pub name: String,
    /// Requirement flags, e.g. `:typing` (with their colon).
    pub requirements: Vec<Name>,
    /// Declared types with their parents.
    pub types: Vec<TypeDecl>,
    /// Typed constants.
    pub constants: Vec<TypedName>,
    /// Predicate declarations.
    pub predicates: Vec<PredicateDecl>,
    /// Action schemas.
    pub actions: Vec<Action>,
    /// Where the `(define` is.
    pub span: Span,
}

/// A ground atom of a problem's `:init` or `:goal`: `(at rover0 waypoint3)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GroundAtom {
    /// The predicate.
    pub predicate: String,
    /// The objects (or domain constants).
    pub args: Vec<Name>,
    /// Where the atom's `(` is.
    pub span: Span,
}

/// A numeric fluent's initial value (PDDL 2.1): `(= (energy rover0) 50)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GroundValue {
    /// The function's name.
    pub function: String,
    /// The objects.
    pub args: Vec<Name>,
    /// The number as written (checked to be one: see [`GroundValue::number`]).
    pub value: String,
    /// Where the `(=` is.
    pub span: Span,
}

impl GroundValue {
    /// The value.
    pub fn number(&self) -> f64 {
        self.value.parse().unwrap_or(f64::NAN)
    }
}

/// A possibly negated ground atom of a goal.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GroundLiteral {
    /// `false` for `(not ...)`.
    pub positive: bool,
    /// The atom.
    pub atom: GroundAtom,
    /// Where the literal starts (the `(not` when negated).
    pub span: Span,
}

/// A problem: `(define (problem NAME) (:domain D) ...)`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Problem {
    /// The problem's name.
    pub name: String,
    /// The domain it is for, as written in `(:domain ...)`.
    pub domain: Name,
    /// Requirement flags, when the problem lists any.
    pub requirements: Vec<Name>,
    /// Typed objects.
    pub objects: Vec<TypedName>,
    /// The initial state.
    pub init: Vec<GroundAtom>,
    /// The numeric fluents' initial values (PDDL 2.1 `(= (f o) v)` in `:init`).
    pub values: Vec<GroundValue>,
    /// The goal: a conjunction of literals.
    pub goal: Vec<GroundLiteral>,
    /// The plan metric, when the problem gives `(:metric ...)`. It is read
    /// and kept for the caller; the planner itself does not optimise it.
    pub metric: Option<Metric>,
    /// Where the `(define` is.
    pub span: Span,
}

/// Whether a [`Metric`] is to be made small or large.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Optimization {
    /// `minimize`
    Minimize,
    /// `maximize`
    Maximize,
}

/// A problem's `(:metric minimize (total-cost))`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Metric {
    /// Minimise or maximise.
    pub optimization: Optimization,
    /// The expression as normalised text (lowercase, single spaces), e.g.
    /// `(total-cost)` or `(+ (* 2 (fuel-used)) (total-time))`.
    pub expression: String,
    /// Where the `(:metric` is.
    pub span: Span,
}

impl Domain {
    /// The predicate declaration named `name`.
    pub fn predicate(&self, name: &str) -> Option<&PredicateDecl> {
        self.predicates.iter().find(|p| p.name == name)
    }

    /// The action schema named `name`.
    pub fn action(&self, name: &str) -> Option<&Action> {
        self.actions.iter().find(|a| a.name == name)
    }

    /// Whether `name` is a known type: [`OBJECT`], a declared type, or a type
    /// named as some declared type's parent.
    pub fn has_type(&self, name: &str) -> bool {
        has_type(self.types.iter().map(|t| (t.name.as_str(), t.parent.as_str())), name)
    }

    /// Whether `ty` is `ancestor` or descends from it.
    pub fn is_subtype(&self, ty: &str, ancestor: &str) -> bool {
        is_subtype(self.types.iter().map(|t| (t.name.as_str(), t.parent.as_str())), ty, ancestor)
    }
}

/// Whether `name` is a known type of a hierarchy of `(type, parent)` pairs: [`OBJECT`],
/// a declared type, or a type named as some declared type's parent.
pub fn has_type<'a>(types: impl Iterator<Item = (&'a str, &'a str)> + Clone, name: &str) -> bool {
    if let Some(mut members) = either_members(name) {
        return members.all(|m| has_type(types.clone(), m));
    }
    name == OBJECT || types.clone().any(|(t, parent)| t == name || parent == name)
}

/// The member types of a union type `(either a b ..)` (as the HDDL reader writes a
/// variable's `either` type); `None` for a plain type name.
pub fn either_members(ty: &str) -> Option<impl Iterator<Item = &str> + Clone> {
    ty.strip_prefix("(either ").and_then(|t| t.strip_suffix(')')).map(|t| t.split(' '))
}

/// Whether `ty` is `ancestor` or descends from it in a hierarchy of `(type, parent)`
/// pairs (the first pair of a type counts). The walk is bounded by the number of pairs,
/// so that a cyclic hierarchy cannot loop forever.
pub fn is_subtype<'a>(
    types: impl ExactSizeIterator<Item = (&'a str, &'a str)> + Clone,
    ty: &str,
    ancestor: &str,
) -> bool {
    if ancestor == OBJECT {
        return true;
    }
    // A union is below `ancestor` if each member is; below a union is what is below a member.
    if let Some(mut members) = either_members(ty) {
        return members.all(|m| is_subtype(types.clone(), m, ancestor));
    }
    if let Some(mut members) = either_members(ancestor) {
        return members.any(|m| is_subtype(types.clone(), ty, m));
    }
    let mut cur = ty;
    for _ in 0..=types.len() {
        if cur == ancestor {
            return true;
        }
        match types.clone().find(|&(t, _)| t == cur) {
            Some((_, parent)) => cur = parent,
            None => return false,
        }
    }
    false
}

impl Problem {
    /// The declared type of an object of this problem or a constant of
    /// `domain`.
    pub fn object_type<'a>(&'a self, domain: &'a Domain, name: &str) -> Option<&'a str> {
        self.objects.iter().chain(domain.constants.iter()).find(|o| o.name == name).map(|o| o.ty.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decl(name: &str, parent: &str) -> TypeDecl {
        TypeDecl { name: name.into(), parent: parent.into(), span: Span::default() }
    }

    #[test]
    fn subtyping_follows_parents_and_survives_cycles() {
        let d = Domain {
            types: vec![decl("rover", "vehicle"), decl("vehicle", OBJECT), decl("a", "b"), decl("b", "a")],
            ..Domain::default()
        };
        assert!(d.is_subtype("rover", "vehicle"));
        assert!(d.is_subtype("rover", OBJECT));
        assert!(!d.is_subtype("vehicle", "rover"));
        assert!(!d.is_subtype("a", "rover"));
        assert!(d.has_type("vehicle") && !d.has_type("lander"));
        assert!(d.is_subtype("rover", "(either lander vehicle)"));
        assert!(!d.is_subtype("vehicle", "(either lander rover)"));
        assert!(d.is_subtype("(either rover vehicle)", "vehicle"));
        assert!(!d.is_subtype("(either rover a)", "vehicle"));
        assert!(d.has_type("(either rover a)") && !d.has_type("(either rover lander)"));
    }
}

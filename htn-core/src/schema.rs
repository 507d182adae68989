//! The static vocabulary of a domain: object types and predicates.
//!
//! A [`Schema`] is a `static` value, written by the `domain!` macro (or by hand): the dense
//! ids below are array indices into it, so generated code names predicates by constants.

use crate::vocabulary::Concept;

/// The type of an object (`rover`, `waypoint`): an index into [`Schema::types`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectType(pub u16);

impl ObjectType {
    /// The dense index of this type.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// A predicate: an index into [`Schema::predicates`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PredId(pub u16);

impl PredId {
    /// The dense index of this predicate.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// A numeric fluent (`energy(Rover)`): an index into the domain's function declarations
/// (the `FUNCTIONS` static `domain!` writes beside its `SCHEMA`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FunId(pub u16);

impl FunId {
    /// The dense index of this fluent.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// The declaration of a numeric fluent with typed parameters.
#[derive(Debug)]
pub struct FunctionDecl {
    /// The fluent's name, as problems spell it.
    pub name: &'static str,
    /// The type of each argument.
    pub params: &'static [ObjectType],
}

/// The declaration of an object type.
#[derive(Debug)]
pub struct TypeDecl {
    /// The type's name, as problems spell it.
    pub name: &'static str,
    /// The supertype, if any: an object of this type may stand where the parent is expected.
    pub parent: Option<ObjectType>,
    /// The geometric concept objects of this type are, if the path planner knows them.
    pub concept: Option<Concept>,
}

/// The declaration of a predicate with typed parameters.
#[derive(Debug)]
pub struct PredicateDecl {
    /// The predicate's name, as problems spell it.
    pub name: &'static str,
    /// The type of each argument.
    pub params: &'static [ObjectType],
}

impl PredicateDecl {
    /// Number of arguments.
    pub const fn arity(&self) -> usize {
        self.params.len()
    }
}

/// The vocabulary of a domain: its types and predicates.
#[derive(Debug)]
pub struct Schema {
    /// The domain's name.
    pub name: &'static str,
    /// Object types, indexed by [`ObjectType`].
    pub types: &'static [TypeDecl],
    /// Predicates, indexed by [`PredId`].
    pub predicates: &'static [PredicateDecl],
    /// The domain's constants: objects every problem has, first, in this order (so
    /// constant `i` is `Sym(i)`, which generated code names as a typed `const`).
    pub constants: &'static [ConstantDecl],
}

/// The declaration of a domain constant: a named object of every problem.
#[derive(Debug)]
pub struct ConstantDecl {
    /// The object's name, as problems spell it.
    pub name: &'static str,
    /// Its type.
    pub ty: ObjectType,
}

impl Schema {
    /// The declaration of `pred`.
    ///
    /// # Panics
    /// If `pred` does not belong to this schema (ids come from the schema itself, so
    /// this is a programming error, not bad input).
    pub fn predicate(&self, pred: PredId) -> &PredicateDecl {
        &self.predicates[pred.index()]
    }

    /// The predicate called `name`.
    pub fn predicate_named(&self, name: &str) -> Option<PredId> {
        self.predicates.iter().position(|p| p.name == name).map(|i| PredId(i as u16))
    }

    /// The type called `name`.
    pub fn type_named(&self, name: &str) -> Option<ObjectType> {
        self.types.iter().position(|t| t.name == name).map(|i| ObjectType(i as u16))
    }

    /// The name of `ty` (`"?"` for a type of another schema).
    pub fn type_name(&self, ty: ObjectType) -> &'static str {
        self.types.get(ty.index()).map_or("?", |t| t.name)
    }

    /// Whether an object of type `ty` may stand where `expected` is declared.
    pub fn is_subtype(&self, ty: ObjectType, expected: ObjectType) -> bool {
        let mut current = Some(ty);
        // A parent chain longer than the number of types is a cycle: stop there.
        for _ in 0..=self.types.len() {
            match current {
                Some(t) if t == expected => return true,
                Some(t) => current = self.types.get(t.index()).and_then(|d| d.parent),
                None => return false,
            }
        }
        false
    }

    /// The concept of objects of type `ty`, inherited from the nearest ancestor that has one.
    pub fn concept_of(&self, ty: ObjectType) -> Option<Concept> {
        let mut current = Some(ty);
        for _ in 0..=self.types.len() {
            let decl = self.types.get(current?.index())?;
            if decl.concept.is_some() {
                return decl.concept;
            }
            current = decl.parent;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static TYPES: &[TypeDecl] = &[
        TypeDecl { name: "locatable", parent: None, concept: Some(Concept::Place) },
        TypeDecl { name: "robot", parent: Some(ObjectType(0)), concept: Some(Concept::Robot) },
        TypeDecl { name: "rover", parent: Some(ObjectType(1)), concept: None },
        TypeDecl { name: "store", parent: None, concept: None },
    ];
    static SCHEMA: Schema = Schema {
        constants: &[],
        name: "t",
        types: TYPES,
        predicates: &[PredicateDecl { name: "at", params: &[ObjectType(1), ObjectType(0)] }],
    };

    #[test]
    fn subtypes_follow_parent_chain() {
        assert!(SCHEMA.is_subtype(ObjectType(2), ObjectType(0)));
        assert!(SCHEMA.is_subtype(ObjectType(2), ObjectType(2)));
        assert!(!SCHEMA.is_subtype(ObjectType(0), ObjectType(2)));
        assert!(!SCHEMA.is_subtype(ObjectType(3), ObjectType(0)));
    }

    #[test]
    fn concepts_are_inherited() {
        assert_eq!(SCHEMA.concept_of(ObjectType(2)), Some(Concept::Robot));
        assert_eq!(SCHEMA.concept_of(ObjectType(3)), None);
        assert_eq!(SCHEMA.predicate_named("at"), Some(PredId(0)));
        assert_eq!(SCHEMA.type_named("rover"), Some(ObjectType(2)));
    }
}

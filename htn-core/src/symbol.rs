//! Interned object symbols and their types.

use rustc_hash::FxHashMap;

use crate::error::ProblemError;
use crate::schema::{ObjectType, Schema};

/// An interned object of a problem (`rover0`, `waypoint3`, ...).
///
/// A `Sym` is a dense index into the problem's [`Objects`]: copying and comparing it is as
/// cheap as a `u32`, and facts are arrays of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
#[serde(transparent)]
pub struct Sym(pub u32);

impl Sym {
    /// Marks an unused slot in a [`Fact`](crate::state::Fact); never a real object.
    pub const NONE: Sym = Sym(u32::MAX);

    /// The dense index of this object.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// The objects of a problem: names, types, and the name -> symbol index.
#[derive(Clone, Debug, Default)]
pub struct Objects {
    names: Vec<Box<str>>,
    types: Vec<ObjectType>,
    by_name: FxHashMap<Box<str>, Sym>,
}

impl Objects {
    /// An empty object table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an object of type `ty`; a name may be declared once.
    pub fn add(&mut self, name: &str, ty: ObjectType) -> Result<Sym, ProblemError> {
        if self.by_name.contains_key(name) {
            return Err(ProblemError::DuplicateObject { name: name.to_owned() });
        }
        let sym = Sym(u32::try_from(self.names.len()).map_err(|_| ProblemError::TooManyObjects)?);
        self.names.push(name.into());
        self.types.push(ty);
        self.by_name.insert(name.into(), sym);
        Ok(sym)
    }

    /// The object called `name`, if declared.
    pub fn get(&self, name: &str) -> Option<Sym> {
        self.by_name.get(name).copied()
    }

    /// The name of `sym` (`"?"` for a symbol of another table).
    pub fn name(&self, sym: Sym) -> &str {
        self.names.get(sym.index()).map_or("?", |n| n)
    }

    /// The type of `sym`.
    #[inline]
    pub fn type_of(&self, sym: Sym) -> Option<ObjectType> {
        self.types.get(sym.index()).copied()
    }

    /// Number of objects.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether no object is declared.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// All objects in declaration order.
    pub fn iter(&self) -> impl Iterator<Item = Sym> + '_ {
        (0..self.names.len() as u32).map(Sym)
    }

    /// The objects whose type is `ty` or a subtype of it, in declaration order.
    pub fn of_type<'a>(&'a self, schema: &'a Schema, ty: ObjectType) -> impl Iterator<Item = Sym> + 'a {
        self.iter().filter(move |&s| self.type_of(s).is_some_and(|t| schema.is_subtype(t, ty)))
    }
}

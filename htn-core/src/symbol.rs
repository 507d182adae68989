//! Interned object symbols and their types.

use std::collections::hash_map::Entry;
use std::fmt;
use std::sync::Arc;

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

/// A task's arguments, inline up to six.
pub type Args = smallvec::SmallVec<[Sym; 6]>;

/// The objects of a problem: names, types, and the name -> symbol index.
#[derive(Clone, Default)]
pub struct Objects {
    /// Each name once, shared by the list and the index.
    names: Vec<Arc<str>>,
    types: Vec<ObjectType>,
    by_name: FxHashMap<Arc<str>, Sym>,
}

impl fmt::Debug for Objects {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The index is the list's: its order is the hash map's, which depends on how
        // the table grew.
        f.debug_struct("Objects").field("names", &self.names).field("types", &self.types).finish()
    }
}

impl Objects {
    /// An empty object table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Makes room for `additional` more objects.
    pub fn reserve(&mut self, additional: usize) {
        self.names.reserve(additional);
        self.types.reserve(additional);
        self.by_name.reserve(additional);
    }

    /// Adds an object of type `ty`; a name may be declared once.
    pub fn add(&mut self, name: &str, ty: ObjectType) -> Result<Sym, ProblemError> {
        let sym = Sym(u32::try_from(self.names.len()).map_err(|_| ProblemError::TooManyObjects)?);
        match self.by_name.entry(name.into()) {
            Entry::Occupied(_) => return Err(ProblemError::DuplicateObject { name: name.to_owned() }),
            Entry::Vacant(slot) => {
                self.names.push(Arc::clone(slot.key()));
                slot.insert(sym);
            }
        }
        self.types.push(ty);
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

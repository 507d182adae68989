//! One argument position's index of a predicate's facts: a bucket per value.

use std::collections::BTreeMap;

use super::fact::Fact;
use crate::symbol::Sym;

/// Values below this are slots of an [`Index`]'s vector (a problem's objects are
/// numbered densely from 0); the rest (symbols of no table, [`Sym::NONE`] padding an
/// argument list shorter than its predicate) are kept in its map.
pub(super) const DENSE: usize = 1 << 16;

/// The facts of one predicate with a given value at one argument position, sorted.
#[derive(Clone, Debug)]
pub(super) struct Index {
    /// By value: a symbol's facts are at its number.
    pub(super) dense: Vec<Vec<Fact>>,
    /// No slot below this was ever filled (so a scan of every fact starts here).
    pub(super) low: usize,
    /// Values from [`DENSE`] on, in order, after every dense one.
    pub(super) sparse: BTreeMap<Sym, Vec<Fact>>,
}

impl Default for Index {
    fn default() -> Self {
        Self { dense: Vec::new(), low: DENSE, sparse: BTreeMap::new() }
    }
}

impl Index {
    #[inline]
    pub(super) fn get(&self, value: Sym) -> &[Fact] {
        match self.dense.get(value.index()) {
            Some(bucket) => bucket,
            None => self.get_sparse(value),
        }
    }

    #[cold]
    pub(super) fn get_sparse(&self, value: Sym) -> &[Fact] {
        self.sparse.get(&value).map_or(EMPTY, Vec::as_slice)
    }

    /// The bucket of `value`, to insert into.
    #[inline]
    pub(super) fn bucket_mut(&mut self, value: Sym) -> &mut Vec<Fact> {
        let i = value.index();
        if i < self.dense.len() {
            self.low = self.low.min(i);
            return &mut self.dense[i];
        }
        self.grow(value)
    }

    #[cold]
    pub(super) fn grow(&mut self, value: Sym) -> &mut Vec<Fact> {
        let i = value.index();
        if i < DENSE {
            self.dense.resize_with(i + 1, Vec::new);
            self.low = self.low.min(i);
            &mut self.dense[i]
        } else {
            self.sparse.entry(value).or_default()
        }
    }

    /// Makes the dense slots reach `value` at once (when filling).
    pub(super) fn slots(&mut self, value: Sym) {
        let i = value.index();
        if i < DENSE && self.dense.len() <= i {
            self.dense.resize_with(i + 1, Vec::new);
        }
    }

    /// The bucket of `value` if it has one, to remove from.
    #[inline]
    pub(super) fn existing_mut(&mut self, value: Sym) -> Option<&mut Vec<Fact>> {
        match self.dense.get_mut(value.index()) {
            Some(bucket) => Some(bucket),
            None => self.sparse.get_mut(&value),
        }
    }

    /// Every fact, by value then within a bucket: sorted when indexing position 0.
    pub(super) fn iter(&self) -> impl Iterator<Item = &Fact> + Clone + '_ {
        let dense = self.dense.get(self.low..).unwrap_or_default();
        dense.iter().flatten().chain(self.sparse.values().flatten())
    }
}

/// An empty bucket.
pub(super) static EMPTY: &[Fact] = &[];

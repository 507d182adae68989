//! The facts of one predicate: a sorted index per argument position, and for a large
//! relation a lookup of every fact.

use std::hash::{Hash, Hasher};

use rustc_hash::FxHashSet;

use super::bits::Bits;
use super::fact::{Fact, order, pair, same};
use super::hash::fact_seed;
use super::index::{DENSE, Index};
use crate::symbol::Sym;

/// Buckets this short are scanned, not searched.
const SHORT: usize = 6;

/// The facts of one predicate.
///
/// Every fact is in one bucket per argument position (by its value there), each sorted:
/// position 0's buckets in order of value are then every fact in sorted order, so that
/// iteration order does not depend on the history of the search, and a fact holds when
/// it is in one of its buckets. A predicate without arguments keeps its fact in the
/// first index, under the padding value.
#[derive(Clone, Debug)]
pub(super) struct Relation {
    pub(super) arity: usize,
    pub(super) len: usize,
    /// Where [`fact_hash`](super::hash::fact_hash) starts for this predicate's facts (worked out once).
    pub(super) seed: u64,
    /// By the value at position 0.
    pub(super) first: Index,
    /// By the value at positions 1, 2, ...
    pub(super) rest: Vec<Index>,
    /// Every fact, once the relation has had [`HASHED`] (a lookup there instead of a
    /// search in a long bucket: the large relations are mostly the static ones, which
    /// never pay for keeping it).
    pub(super) set: Option<Lookup>,
}

/// Every fact of a large relation.
#[derive(Clone, Debug)]
pub(super) enum Lookup {
    /// One bit per point of the box the facts' values span.
    Bits(Bits),
    /// The facts, where the box is too large or a fact is outside it.
    Hash(FxHashSet<Key>),
}

/// A relation this large keeps its facts in a hash set too.
pub(super) const HASHED: usize = 64;

/// A fact as a hash set's key, hashed and compared as three words.
#[derive(Clone, Copy, Debug, Eq)]
pub(super) struct Key(Fact);

impl PartialEq for Key {
    #[inline]
    fn eq(&self, other: &Self) -> bool {
        same(&self.0, &other.0)
    }
}

impl Hash for Key {
    #[inline]
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_u64(pair(&self.0, 0));
        state.write_u64(pair(&self.0, 2));
        state.write_u64(pair(&self.0, 4));
    }
}

impl Relation {
    pub(super) fn new(pred: usize, arity: usize) -> Self {
        Self {
            arity,
            len: 0,
            seed: fact_seed(pred),
            first: Index::default(),
            rest: vec![Index::default(); arity.saturating_sub(1)],
            set: None,
        }
    }

    /// The index of position `pos` (below the arity, or 0).
    #[inline]
    pub(super) fn index(&self, pos: usize) -> &Index {
        if pos == 0 { &self.first } else { &self.rest[pos - 1] }
    }

    #[inline]
    pub(super) fn contains(&self, fact: &Fact) -> bool {
        let bucket = self.first.get(fact.0[0]);
        if bucket.len() <= SHORT {
            return bucket.iter().any(|f| same(f, fact));
        }
        self.contains_long(fact, bucket)
    }

    /// [`Relation::contains`] where the first bucket is long.
    #[inline(never)]
    pub(super) fn contains_long(&self, fact: &Fact, first: &[Fact]) -> bool {
        match &self.set {
            Some(Lookup::Bits(bits)) => return bits.contains(fact),
            Some(Lookup::Hash(set)) => return set.contains(&Key(*fact)),
            None => {}
        }
        let mut best = first;
        for (index, &value) in self.rest.iter().zip(&fact.0[1..]) {
            let bucket = index.get(value);
            if bucket.len() < best.len() {
                best = bucket;
            }
        }
        best.binary_search_by(|f| order(f, fact)).is_ok()
    }

    pub(super) fn insert(&mut self, fact: Fact) -> bool {
        let bucket = self.first.bucket_mut(fact.0[0]);
        match bucket.binary_search_by(|f| order(f, &fact)) {
            Ok(_) => return false,
            Err(at) => bucket.insert(at, fact),
        }
        for (index, &value) in self.rest.iter_mut().zip(&fact.0[1..]) {
            let bucket = index.bucket_mut(value);
            let at = bucket.binary_search_by(|f| order(f, &fact)).unwrap_or_else(|at| at);
            bucket.insert(at, fact);
        }
        self.len += 1;
        match &mut self.set {
            Some(Lookup::Bits(bits)) => match bits.at(&fact) {
                Some(at) => bits.words[at / 64] |= 1 << (at % 64),
                None => self.hash_all(),
            },
            Some(Lookup::Hash(set)) => {
                set.insert(Key(fact));
            }
            None if self.len >= HASHED => self.hash_all(),
            None => {}
        }
        true
    }

    pub(super) fn remove(&mut self, fact: &Fact) -> bool {
        let Some(bucket) = self.first.existing_mut(fact.0[0]) else { return false };
        let Ok(at) = bucket.binary_search_by(|f| order(f, fact)) else { return false };
        bucket.remove(at);
        for (index, &value) in self.rest.iter_mut().zip(&fact.0[1..]) {
            if let Some(bucket) = index.existing_mut(value)
                && let Ok(at) = bucket.binary_search_by(|f| order(f, fact))
            {
                bucket.remove(at);
            }
        }
        self.len -= 1;
        match &mut self.set {
            Some(Lookup::Bits(bits)) => {
                // Present, so inside the box.
                if let Some(at) = bits.at(fact) {
                    bits.words[at / 64] &= !(1 << (at % 64));
                }
            }
            Some(Lookup::Hash(set)) => {
                set.remove(&Key(*fact));
            }
            None => {}
        }
        true
    }

    /// Makes the lookup of every fact: the bits of their box when it is small enough
    /// and was not outgrown before, else a hash set.
    #[cold]
    pub(super) fn hash_all(&mut self) {
        if self.set.is_none()
            && let Some(bits) = Bits::new(self.arity, self.first.iter())
        {
            self.set = Some(Lookup::Bits(bits));
            return;
        }
        let mut set = FxHashSet::default();
        set.reserve(self.len);
        set.extend(self.first.iter().map(|&f| Key(f)));
        self.set = Some(Lookup::Hash(set));
    }

    /// Fills an empty relation with `facts`, sorted and without duplicates: each bucket
    /// allocated once at its size and filled in order.
    pub(super) fn fill(&mut self, facts: &[Fact], counts: &mut Vec<u32>) {
        debug_assert_eq!(self.len, 0);
        self.len = facts.len();
        // Position 0: the facts of one value are consecutive, the largest value last.
        if let Some(last) = facts.last() {
            self.first.slots(last.0[0]);
        }
        for run in facts.chunk_by(|a, b| a.0[0] == b.0[0]) {
            // One fact (every run of a unary predicate's): no copy of a length.
            *self.first.bucket_mut(run[0].0[0]) = if let [one] = run { vec![*one] } else { run.to_vec() };
        }
        // `counts` is all zeros between calls, and grows to the largest value seen.
        for (pos, index) in self.rest.iter_mut().enumerate() {
            let pos = pos + 1;
            // One past the largest dense value (0: none).
            let mut end = 0;
            for f in facts {
                let i = f.0[pos].index();
                if i < DENSE {
                    if counts.len() <= i {
                        counts.resize(i + 1, 0);
                    }
                    counts[i] += 1;
                    end = end.max(i + 1);
                }
            }
            if let Some(top) = end.checked_sub(1) {
                index.slots(Sym(top as u32));
                for (i, n) in counts[..=top].iter_mut().enumerate() {
                    if *n > 0 {
                        *index.bucket_mut(Sym(i as u32)) = Vec::with_capacity(*n as usize);
                        *n = 0;
                    }
                }
            }
            // Every dense bucket now at its size, and `low` set.
            for f in facts {
                let value = f.0[pos];
                match index.dense.get_mut(value.index()) {
                    Some(bucket) => bucket.push(*f),
                    None => index.bucket_mut(value).push(*f),
                }
            }
        }
        if self.len >= HASHED || self.set.is_some() {
            // Whatever was there held no fact: made anew (from the sorted slice, quicker
            // to walk than the buckets).
            self.set = match Bits::of_facts(self.arity, facts) {
                Some(bits) => Some(Lookup::Bits(bits)),
                None => Some(Lookup::Hash(facts.iter().map(|&f| Key(f)).collect())),
            };
        }
    }
}

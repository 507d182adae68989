//! The symbolic state: facts indexed by predicate and by argument position, with an undo
//! trail so that backtracking costs what the node changed, not a copy of the state.

use std::collections::BTreeSet;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::schema::{FunId, PredId, Schema};
use crate::symbol::Sym;

/// The largest arity a predicate may have.
pub const MAX_ARITY: usize = 6;

/// A ground atom's arguments, padded with [`Sym::NONE`] up to [`MAX_ARITY`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Fact(pub [Sym; MAX_ARITY]);

impl Fact {
    /// The fact with these arguments (at most [`MAX_ARITY`]; extra ones are ignored, and
    /// schemas with larger arities are refused when a [`State`] is made).
    #[inline]
    pub fn new(args: &[Sym]) -> Self {
        let mut slots = [Sym::NONE; MAX_ARITY];
        let n = args.len().min(MAX_ARITY);
        slots[..n].copy_from_slice(&args[..n]);
        Fact(slots)
    }

    /// Argument `i`.
    #[inline]
    pub fn arg(&self, i: usize) -> Sym {
        self.0[i]
    }
}

/// One change recorded on the trail.
#[derive(Clone, Copy, Debug)]
enum Change {
    Added(PredId, Fact),
    Removed(PredId, Fact),
    /// A fluent's value changed; its previous value is on `State::old_values` (kept
    /// apart so that a change stays as small as a fact's).
    Value(FunId, Fact),
}

/// The facts of one predicate.
#[derive(Clone, Debug, Default)]
struct Relation {
    arity: usize,
    set: FxHashSet<Fact>,
    /// Sorted, so that iteration order does not depend on the history of the search.
    ordered: BTreeSet<Fact>,
    /// For each argument position, the facts with a given value there, sorted.
    by_arg: Vec<FxHashMap<Sym, Vec<Fact>>>,
}

impl Relation {
    fn new(arity: usize) -> Self {
        Self { arity, by_arg: vec![FxHashMap::default(); arity], ..Self::default() }
    }

    fn insert(&mut self, fact: Fact) -> bool {
        if !self.set.insert(fact) {
            return false;
        }
        self.ordered.insert(fact);
        for (pos, index) in self.by_arg.iter_mut().enumerate() {
            let bucket = index.entry(fact.0[pos]).or_default();
            let at = bucket.binary_search(&fact).unwrap_or_else(|at| at);
            bucket.insert(at, fact);
        }
        true
    }

    fn remove(&mut self, fact: &Fact) -> bool {
        if !self.set.remove(fact) {
            return false;
        }
        self.ordered.remove(fact);
        for (pos, index) in self.by_arg.iter_mut().enumerate() {
            if let Some(bucket) = index.get_mut(&fact.0[pos])
                && let Ok(at) = bucket.binary_search(fact)
            {
                bucket.remove(at);
            }
        }
        true
    }
}

/// A point of the trail to come back to with [`State::undo_to`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Checkpoint(usize);

/// The symbolic state of a problem.
///
/// Queries with a bound argument are index lookups ([`State::with_arg`]); a query with
/// every argument bound is a hash lookup ([`State::holds`]). Every change is recorded on
/// a trail, so that [`State::undo_to`] restores an earlier state in time proportional to
/// the changes since.
#[derive(Clone, Debug)]
pub struct State {
    relations: Vec<Relation>,
    trail: Vec<Change>,
    /// Numeric fluents' values (`energy(rover0) = 50`); an absent one is undefined.
    values: FxHashMap<(FunId, Fact), f64>,
    /// The value each [`Change::Value`] on the trail replaced, in trail order.
    old_values: Vec<Option<f64>>,
    /// The XOR of the hashes of every fact and fluent value held, kept as they change:
    /// equal states have equal fingerprints, whatever the order of the changes.
    fingerprint: u64,
}

static EMPTY: &[Fact] = &[];

/// The facts a [`State::select`] filters: one index bucket, or the whole relation.
enum Candidates<'a> {
    Bucket(std::slice::Iter<'a, Fact>),
    All(std::collections::btree_set::Iter<'a, Fact>),
}

impl<'a> Iterator for Candidates<'a> {
    type Item = &'a Fact;

    #[inline]
    fn next(&mut self) -> Option<&'a Fact> {
        match self {
            Candidates::Bucket(it) => it.next(),
            Candidates::All(it) => it.next(),
        }
    }
}

impl State {
    /// An empty state for the predicates of `schema`.
    ///
    /// Returns `None` if a predicate has more than [`MAX_ARITY`] arguments.
    pub fn new(schema: &Schema) -> Option<Self> {
        let relations = schema
            .predicates
            .iter()
            .map(|p| (p.arity() <= MAX_ARITY).then(|| Relation::new(p.arity())))
            .collect::<Option<Vec<_>>>()?;
        Some(Self {
            relations,
            trail: Vec::new(),
            values: FxHashMap::default(),
            old_values: Vec::new(),
            fingerprint: 0,
        })
    }

    /// Whether the ground atom `pred(args)` holds.
    #[inline]
    pub fn holds(&self, pred: PredId, args: &[Sym]) -> bool {
        self.relations[pred.index()].set.contains(&Fact::new(args))
    }

    /// Whether `fact` of `pred` holds.
    #[inline]
    pub fn holds_fact(&self, pred: PredId, fact: &Fact) -> bool {
        self.relations[pred.index()].set.contains(fact)
    }

    /// The facts of `pred` whose argument `pos` is `value`, in sorted order.
    #[inline]
    pub fn with_arg(&self, pred: PredId, pos: usize, value: Sym) -> &[Fact] {
        self.relations[pred.index()]
            .by_arg
            .get(pos)
            .and_then(|index| index.get(&value))
            .map_or(EMPTY, Vec::as_slice)
    }

    /// Every fact of `pred`, in sorted order.
    pub fn facts(&self, pred: PredId) -> impl Iterator<Item = &Fact> + '_ {
        self.relations[pred.index()].ordered.iter()
    }

    /// Number of facts of `pred`.
    pub fn count(&self, pred: PredId) -> usize {
        self.relations[pred.index()].set.len()
    }

    /// The facts of `pred` matching `pattern` (`None` = any value), in sorted order.
    ///
    /// Uses the smallest index among the bound positions, so generated code can call it
    /// for any mix of bound and free arguments.
    pub fn select<'a>(
        &'a self,
        pred: PredId,
        pattern: &'a [Option<Sym>],
    ) -> impl Iterator<Item = &'a Fact> + 'a {
        let relation = &self.relations[pred.index()];
        let smallest = pattern
            .iter()
            .enumerate()
            .filter_map(|(pos, v)| v.map(|v| self.with_arg(pred, pos, v)))
            .min_by_key(|bucket| bucket.len());
        let candidates = match smallest {
            Some(bucket) => Candidates::Bucket(bucket.iter()),
            None => Candidates::All(relation.ordered.iter()),
        };
        candidates
            .filter(move |fact| pattern.iter().enumerate().all(|(pos, v)| v.is_none_or(|v| fact.0[pos] == v)))
    }

    /// Makes `pred(args)` true; returns whether it was false before.
    pub fn add(&mut self, pred: PredId, args: &[Sym]) -> bool {
        let fact = Fact::new(args);
        let changed = self.relations[pred.index()].insert(fact);
        if changed {
            self.fingerprint ^= fact_hash(pred.index(), &fact);
            self.trail.push(Change::Added(pred, fact));
        }
        changed
    }

    /// Makes every fact of `facts` true, as [`State::add`] one by one would (trail and
    /// fingerprint included), in one pass per predicate: sorted once, so that an empty
    /// relation's indexes are built in order instead of by shifting insertions. The sort
    /// merges the runs already in order (facts generated in order cost one pass).
    pub fn add_all(&mut self, mut facts: Vec<(PredId, Fact)>) {
        facts.sort();
        facts.dedup();
        for group in facts.chunk_by(|a, b| a.0 == b.0) {
            let pred = group[0].0;
            let relation = &mut self.relations[pred.index()];
            if !relation.set.is_empty() {
                for &(_, fact) in group {
                    self.add(pred, &fact.0[..MAX_ARITY]);
                }
                continue;
            }
            relation.set.reserve(group.len());
            relation.ordered = group.iter().map(|&(_, f)| f).collect();
            for &(_, fact) in group {
                relation.set.insert(fact);
                for (pos, index) in relation.by_arg.iter_mut().enumerate() {
                    // In sorted order: each bucket stays sorted by pushing.
                    index.entry(fact.0[pos]).or_default().push(fact);
                }
                self.fingerprint ^= fact_hash(pred.index(), &fact);
                self.trail.push(Change::Added(pred, fact));
            }
        }
    }

    /// Makes `pred(args)` false; returns whether it was true before.
    pub fn remove(&mut self, pred: PredId, args: &[Sym]) -> bool {
        let fact = Fact::new(args);
        let changed = self.relations[pred.index()].remove(&fact);
        if changed {
            self.fingerprint ^= fact_hash(pred.index(), &fact);
            self.trail.push(Change::Removed(pred, fact));
        }
        changed
    }

    /// The current point of the trail.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint(self.trail.len())
    }

    /// Restores the state as it was at `checkpoint`.
    pub fn undo_to(&mut self, checkpoint: Checkpoint) {
        while self.trail.len() > checkpoint.0 {
            match self.trail.pop() {
                Some(Change::Added(pred, fact)) => {
                    self.relations[pred.index()].remove(&fact);
                    self.fingerprint ^= fact_hash(pred.index(), &fact);
                }
                Some(Change::Removed(pred, fact)) => {
                    self.relations[pred.index()].insert(fact);
                    self.fingerprint ^= fact_hash(pred.index(), &fact);
                }
                Some(Change::Value(fun, fact)) => {
                    let old = self.old_values.pop().flatten();
                    let now = match old {
                        Some(old) => self.values.insert((fun, fact), old),
                        None => self.values.remove(&(fun, fact)),
                    };
                    self.fingerprint ^= value_hash(fun, &fact, now) ^ value_hash(fun, &fact, old);
                }
                None => break,
            }
        }
    }

    /// Forgets the trail: the current state becomes the one [`Checkpoint`]s start from.
    pub fn commit(&mut self) {
        self.trail.clear();
        self.old_values.clear();
    }

    /// The value of fluent `fun` at `args`, if defined.
    #[inline]
    pub fn value(&self, fun: FunId, args: &[Sym]) -> Option<f64> {
        self.values.get(&(fun, Fact::new(args))).copied()
    }

    /// The value of fluent `fun` at `fact`'s arguments, if defined.
    #[inline]
    pub fn value_of(&self, fun: FunId, fact: &Fact) -> Option<f64> {
        self.values.get(&(fun, *fact)).copied()
    }

    /// Sets fluent `fun` at `args` to `value` (recorded on the trail).
    pub fn set_value(&mut self, fun: FunId, args: &[Sym], value: f64) {
        let fact = Fact::new(args);
        let old = self.values.insert((fun, fact), value);
        if old != Some(value) {
            self.fingerprint ^= value_hash(fun, &fact, old) ^ value_hash(fun, &fact, Some(value));
            self.trail.push(Change::Value(fun, fact));
            self.old_values.push(old);
        }
    }

    /// Every defined fluent value, in no particular order.
    pub fn values(&self) -> impl Iterator<Item = (FunId, &Fact, f64)> + '_ {
        self.values.iter().map(|((fun, fact), v)| (*fun, fact, *v))
    }

    /// A hash of the state's facts and fluent values, independent of how the state was
    /// reached (kept as it changes, so free to read): equal states have equal
    /// fingerprints; unequal ones collide with probability about 2^-64.
    pub fn fingerprint(&self) -> u64 {
        self.fingerprint
    }

    /// Number of changes on the trail (memory held for backtracking).
    pub fn trail_len(&self) -> usize {
        self.trail.len()
    }

    /// Number of predicates.
    pub fn predicate_count(&self) -> usize {
        self.relations.len()
    }

    /// The arity of `pred`.
    pub fn arity(&self, pred: PredId) -> usize {
        self.relations[pred.index()].arity
    }
}

/// A 64-bit mix (splitmix64's finaliser): spreads nearby inputs over all bits, so that
/// XORs of fact hashes do not cancel by structure.
pub(crate) fn mix(mut x: u64) -> u64 {
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The hash of `syms` in order, from `seed`: a fact's arguments, a task's.
pub(crate) fn hash_syms(seed: u64, syms: &[Sym]) -> u64 {
    syms.iter().fold(seed, |h, s| mix(h ^ u64::from(s.0)))
}

/// The hash of fact `fact` of predicate number `pred`.
fn fact_hash(pred: usize, fact: &Fact) -> u64 {
    hash_syms(mix(pred as u64 + 1), &fact.0)
}

/// The hash of fluent `fun` at `fact` having `value` (0 when undefined).
fn value_hash(fun: FunId, fact: &Fact, value: Option<f64>) -> u64 {
    match value {
        Some(v) => mix(fact_hash(fun.index(), fact) ^ 0x9e37_79b9_7f4a_7c15 ^ v.to_bits()),
        None => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::{ObjectType, PredicateDecl, TypeDecl};

    const T: ObjectType = ObjectType(0);
    static SCHEMA: Schema = Schema {
        name: "s",
        types: &[TypeDecl { name: "thing", parent: None, concept: None }],
        predicates: &[
            PredicateDecl { name: "on", params: &[T, T] },
            PredicateDecl { name: "clear", params: &[T] },
        ],
    };
    const ON: PredId = PredId(0);
    const CLEAR: PredId = PredId(1);

    fn s(i: u32) -> Sym {
        Sym(i)
    }

    #[test]
    fn add_all_is_add_one_by_one() {
        // Unsorted, with a duplicate, and into a relation that already has a fact.
        let facts = [(ON, [3, 2]), (CLEAR, [5, 0]), (ON, [1, 2]), (ON, [2, 4]), (ON, [1, 2]), (ON, [1, 4])];
        let (mut one, mut all) = (State::new(&SCHEMA).unwrap(), State::new(&SCHEMA).unwrap());
        for st in [&mut one, &mut all] {
            st.add(CLEAR, &[s(9)]);
        }
        let args = |p: PredId, a: [u32; 2]| if p == CLEAR { vec![s(a[0])] } else { vec![s(a[0]), s(a[1])] };
        for (p, a) in facts {
            one.add(p, &args(p, a));
        }
        all.add_all(facts.iter().map(|&(p, a)| (p, Fact::new(&args(p, a)))).collect());
        assert_eq!(one.fingerprint(), all.fingerprint());
        for p in [ON, CLEAR] {
            assert_eq!(one.facts(p).collect::<Vec<_>>(), all.facts(p).collect::<Vec<_>>());
            for pos in 0..SCHEMA.predicates[p.index()].arity() {
                for v in 0..10 {
                    assert_eq!(one.with_arg(p, pos, s(v)), all.with_arg(p, pos, s(v)), "{p:?} {pos} {v}");
                }
            }
        }
        let mark = all.checkpoint();
        all.undo_to(Checkpoint(0));
        assert!(mark > Checkpoint(1));
        assert_eq!(all.count(ON), 0);
        assert_eq!(all.count(CLEAR), 0);
    }

    #[test]
    fn indexed_queries() {
        let mut st = State::new(&SCHEMA).unwrap();
        st.add(ON, &[s(1), s(2)]);
        st.add(ON, &[s(3), s(2)]);
        st.add(ON, &[s(2), s(4)]);
        assert!(st.holds(ON, &[s(1), s(2)]));
        assert!(!st.holds(ON, &[s(2), s(1)]));
        let below_2: Vec<_> = st.with_arg(ON, 1, s(2)).iter().map(|f| f.arg(0)).collect();
        assert_eq!(below_2, vec![s(1), s(3)]);
        let sel: Vec<_> = st.select(ON, &[None, Some(s(4))]).map(|f| f.arg(0)).collect();
        assert_eq!(sel, vec![s(2)]);
        assert_eq!(st.select(ON, &[None, None]).count(), 3);
        assert_eq!(st.select(ON, &[Some(s(1)), Some(s(4))]).count(), 0);
    }

    #[test]
    fn undo_restores_exactly() {
        let mut st = State::new(&SCHEMA).unwrap();
        st.add(CLEAR, &[s(1)]);
        st.add(ON, &[s(1), s(2)]);
        let cp = st.checkpoint();
        assert!(st.remove(CLEAR, &[s(1)]));
        assert!(!st.remove(CLEAR, &[s(1)]), "removing an absent fact is no change");
        st.add(ON, &[s(3), s(1)]);
        assert!(!st.add(ON, &[s(3), s(1)]), "adding a present fact is no change");
        st.remove(ON, &[s(1), s(2)]);
        st.set_value(crate::schema::FunId(0), &[s(1)], 5.0);
        st.undo_to(cp);
        assert_eq!(
            st.value(crate::schema::FunId(0), &[s(1)]),
            None,
            "a value set after the checkpoint is undone"
        );
        assert!(st.holds(CLEAR, &[s(1)]));
        assert!(st.holds(ON, &[s(1), s(2)]));
        assert!(!st.holds(ON, &[s(3), s(1)]));
        assert_eq!(st.with_arg(ON, 1, s(1)), &[] as &[Fact]);
        assert_eq!(st.trail_len(), cp.0);
    }

    #[test]
    fn equal_states_have_equal_fingerprints_however_reached() {
        let f = crate::schema::FunId(0);
        let mut a = State::new(&SCHEMA).unwrap();
        let empty = a.fingerprint();
        a.add(CLEAR, &[s(1)]);
        a.add(ON, &[s(1), s(2)]);
        let mut b = State::new(&SCHEMA).unwrap();
        b.add(ON, &[s(1), s(2)]);
        b.add(CLEAR, &[s(3)]);
        b.add(CLEAR, &[s(1)]);
        assert_ne!(a.fingerprint(), b.fingerprint());
        b.remove(CLEAR, &[s(3)]);
        assert_eq!(a.fingerprint(), b.fingerprint(), "added in another order");
        let cp = a.checkpoint();
        let before = a.fingerprint();
        a.set_value(f, &[s(1)], 2.0);
        a.set_value(f, &[s(1)], 3.0);
        let three = a.fingerprint();
        assert_ne!(three, before);
        a.set_value(f, &[s(1)], 2.0);
        assert_ne!(a.fingerprint(), three, "the value is part of it");
        a.remove(ON, &[s(1), s(2)]);
        a.undo_to(cp);
        assert_eq!(a.fingerprint(), before, "undone");
        a.undo_to(Checkpoint(0));
        assert_eq!(a.fingerprint(), empty);
    }
}

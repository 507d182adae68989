//! The symbolic state: facts indexed by predicate and by argument position, with an undo
//! trail so that backtracking costs what the node changed, not a copy of the state.

mod bits;
mod fact;
mod hash;
mod index;
mod relation;
mod sort;

use rustc_hash::FxHashMap;

pub use fact::{Fact, MAX_ARITY};
use hash::value_hash;
pub(crate) use hash::{hash_syms, mix};
use index::EMPTY;
use relation::Relation;

use std::sync::Arc;

use crate::schema::{FunId, ObjectType, PredId, Schema};
use crate::symbol::Objects;
use crate::symbol::Sym;
use crate::watch::Watch;

/// One change recorded on the trail.
#[derive(Clone, Copy, Debug)]
enum Change {
    Added(PredId, Fact),
    Removed(PredId, Fact),
    /// A fluent's value changed; its previous value is on `State::old_values` (kept
    /// apart so that a change stays as small as a fact's).
    Value(FunId, Fact),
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
    /// What descent ordering's explorations read, and which facts changed since.
    pub(crate) watch: Watch,
    /// The objects of each type, subtypes' included, by [`ObjectType`] index: what
    /// `forall(x: T, ..)` and `exists(x: T, ..)` range over. Fixed for a problem, so
    /// shared by every clone of its state.
    universe: Arc<[Box<[Sym]>]>,
}

/// The facts a [`State::select`] filters: one index bucket, or the whole relation.
enum Candidates<'a, I> {
    Bucket(std::slice::Iter<'a, Fact>),
    All(I),
}

impl<'a, I: Iterator<Item = &'a Fact>> Iterator for Candidates<'a, I> {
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
            .enumerate()
            .map(|(i, p)| (p.arity() <= MAX_ARITY).then(|| Relation::new(i, p.arity())))
            .collect::<Option<Vec<_>>>()?;
        Some(Self {
            relations,
            trail: Vec::new(),
            values: FxHashMap::default(),
            old_values: Vec::new(),
            fingerprint: 0,
            watch: Watch::default(),
            universe: Arc::from(Vec::new()),
        })
    }

    /// Whether the ground atom `pred(args)` holds.
    #[inline]
    pub fn holds(&self, pred: PredId, args: &[Sym]) -> bool {
        self.holds_fact(pred, &Fact::new(args))
    }

    /// Whether `fact` of `pred` holds.
    #[inline(always)]
    pub fn holds_fact(&self, pred: PredId, fact: &Fact) -> bool {
        // A ground fact is in its first argument's bucket.
        self.watch.read(pred, 0, fact.0[0]);
        self.relations[pred.index()].contains(fact)
    }

    /// The facts of `pred` whose argument `pos` is `value`, in sorted order.
    #[inline(always)]
    pub fn with_arg(&self, pred: PredId, pos: usize, value: Sym) -> &[Fact] {
        self.watch.read(pred, pos, value);
        let relation = &self.relations[pred.index()];
        if pos < relation.arity { relation.index(pos).get(value) } else { EMPTY }
    }

    /// Every fact of `pred`, in sorted order.
    pub fn facts(&self, pred: PredId) -> impl Iterator<Item = &Fact> + '_ {
        self.watch.read_all(pred);
        self.relations[pred.index()].first.iter()
    }

    /// Number of facts of `pred`.
    pub fn count(&self, pred: PredId) -> usize {
        self.watch.read_all(pred);
        self.relations[pred.index()].len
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
        let smallest = pattern
            .iter()
            .enumerate()
            .filter_map(|(pos, v)| v.map(|v| self.with_arg(pred, pos, v)))
            .min_by_key(|bucket| bucket.len());
        let candidates = match smallest {
            Some(bucket) => Candidates::Bucket(bucket.iter()),
            None => Candidates::All(self.facts(pred)),
        };
        candidates
            .filter(move |fact| pattern.iter().enumerate().all(|(pos, v)| v.is_none_or(|v| fact.0[pos] == v)))
    }

    /// Makes `pred(args)` true; returns whether it was false before.
    pub fn add(&mut self, pred: PredId, args: &[Sym]) -> bool {
        let fact = Fact::new(args);
        let relation = &mut self.relations[pred.index()];
        let changed = relation.insert(fact);
        if changed {
            self.fingerprint ^= hash_syms(relation.seed, &fact.0);
            self.watch.changed(pred, relation.arity, &fact);
            self.trail.push(Change::Added(pred, fact));
        }
        changed
    }

    /// Makes every fact of `facts` true, as [`State::add`] one by one would (trail and
    /// fingerprint included), in one pass per predicate: sorted once, so that an empty
    /// relation's indexes are built in order, each bucket allocated once at its size,
    /// instead of by shifting insertions.
    pub fn add_all(&mut self, facts: Vec<(PredId, Fact)>) {
        self.add_sorted(facts, None, true);
    }

    /// [`State::add_all`] then [`State::commit`], without recording on the trail the
    /// changes that the commit forgets.
    /// `counts`: how many of `facts` each predicate has, each padded with [`Sym::NONE`]
    /// past its arity (as [`Fact::new`] of as many arguments does).
    /// `below`: a bound of every argument of `facts` (the objects' number).
    pub(crate) fn add_all_committed(&mut self, facts: Vec<(PredId, Fact)>, counts: &[u32], below: usize) {
        self.add_sorted(facts, Some((counts, below)), false);
        self.commit();
    }

    /// Makes `pred(args)` false; returns whether it was true before.
    pub fn remove(&mut self, pred: PredId, args: &[Sym]) -> bool {
        let fact = Fact::new(args);
        let relation = &mut self.relations[pred.index()];
        let changed = relation.remove(&fact);
        if changed {
            self.fingerprint ^= hash_syms(relation.seed, &fact.0);
            self.watch.changed(pred, relation.arity, &fact);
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
                    let relation = &mut self.relations[pred.index()];
                    relation.remove(&fact);
                    self.fingerprint ^= hash_syms(relation.seed, &fact.0);
                    self.watch.changed(pred, relation.arity, &fact);
                }
                Some(Change::Removed(pred, fact)) => {
                    let relation = &mut self.relations[pred.index()];
                    relation.insert(fact);
                    self.fingerprint ^= hash_syms(relation.seed, &fact.0);
                    self.watch.changed(pred, relation.arity, &fact);
                }
                Some(Change::Value(fun, fact)) => {
                    let old = self.old_values.pop().flatten();
                    let now = match old {
                        Some(old) => self.values.insert((fun, fact), old),
                        None => self.values.remove(&(fun, fact)),
                    };
                    self.fingerprint ^= value_hash(fun, &fact, now) ^ value_hash(fun, &fact, old);
                    self.watch.fluent_changed(fun);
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
        self.value_of(fun, &Fact::new(args))
    }

    /// The value of fluent `fun` at `fact`'s arguments, if defined.
    #[inline]
    pub fn value_of(&self, fun: FunId, fact: &Fact) -> Option<f64> {
        self.watch.read_fluent(fun);
        self.values.get(&(fun, *fact)).copied()
    }

    /// Sets fluent `fun` at `args` to `value` (recorded on the trail).
    pub fn set_value(&mut self, fun: FunId, args: &[Sym], value: f64) {
        let fact = Fact::new(args);
        let old = self.values.insert((fun, fact), value);
        if old != Some(value) {
            self.fingerprint ^= value_hash(fun, &fact, old) ^ value_hash(fun, &fact, Some(value));
            self.watch.fluent_changed(fun);
            self.trail.push(Change::Value(fun, fact));
            self.old_values.push(old);
        }
    }

    /// Every defined fluent value, in no particular order.
    pub fn values(&self) -> impl Iterator<Item = (FunId, &Fact, f64)> + '_ {
        self.watch.read_every_fluent();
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

    /// The objects of type `ty` or of one of its subtypes, in declaration order (none
    /// before [`State::set_universe`]; a problem's state has them).
    #[inline]
    pub fn objects_of(&self, ty: ObjectType) -> &[Sym] {
        self.universe.get(ty.index()).map_or(&[], |objects| objects)
    }

    /// Records the objects of each type of `schema` (subtypes' included), which
    /// quantified conditions range over.
    pub fn set_universe(&mut self, schema: &Schema, objects: &Objects) {
        let n = schema.types.len();
        let mut per_type: Vec<Vec<Sym>> = vec![Vec::new(); n];
        // Each object into its type's list and its ancestors': one pass over the objects
        // (a parent chain longer than the types is a cycle, cut there).
        for o in objects.iter() {
            let mut ty = objects.type_of(o);
            for _ in 0..n {
                let Some(t) = ty.filter(|t| t.index() < n) else { break };
                per_type[t.index()].push(o);
                ty = schema.types[t.index()].parent;
            }
        }
        self.universe = Arc::from(per_type.into_iter().map(Vec::into_boxed_slice).collect::<Vec<_>>());
    }

    /// The arity of `pred`.
    pub fn arity(&self, pred: PredId) -> usize {
        self.relations[pred.index()].arity
    }
}

#[cfg(test)]
mod tests;

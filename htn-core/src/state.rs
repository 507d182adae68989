//! The symbolic state: facts indexed by predicate and by argument position, with an undo
//! trail so that backtracking costs what the node changed, not a copy of the state.

use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};

use rustc_hash::{FxHashMap, FxHashSet};

use crate::schema::{FunId, PredId, Schema};
use crate::symbol::Sym;
use crate::watch::Watch;

pub use htn_lang::MAX_ARITY;

/// A ground atom's arguments, padded with [`Sym::NONE`] up to [`MAX_ARITY`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Fact(pub [Sym; MAX_ARITY]);

impl Fact {
    /// The fact with these arguments (at most [`MAX_ARITY`]; extra ones are ignored, and
    /// schemas with larger arities are refused when a [`State`] is made).
    #[inline(always)]
    pub fn new(args: &[Sym]) -> Self {
        // Slot by slot: a copy of a length known only at run time would be a call.
        Fact(std::array::from_fn(|i| args.get(i).copied().unwrap_or(Sym::NONE)))
    }

    /// Argument `i`.
    #[inline]
    pub fn arg(&self, i: usize) -> Sym {
        self.0[i]
    }
}

/// Buckets this short are scanned, not searched.
const SHORT: usize = 6;

/// Two arguments as one word whose order is theirs in order (`i` is even).
#[inline(always)]
fn pair(fact: &Fact, i: usize) -> u64 {
    (u64::from(fact.0[i].0) << 32) | u64::from(fact.0[i + 1].0)
}

/// `a.cmp(b)`, three word comparisons instead of six.
#[inline(always)]
fn order(a: &Fact, b: &Fact) -> std::cmp::Ordering {
    (pair(a, 0), pair(a, 2), pair(a, 4)).cmp(&(pair(b, 0), pair(b, 2), pair(b, 4)))
}

/// `a == b` without a branch per argument.
#[inline(always)]
fn same(a: &Fact, b: &Fact) -> bool {
    ((pair(a, 0) ^ pair(b, 0)) | (pair(a, 2) ^ pair(b, 2)) | (pair(a, 4) ^ pair(b, 4))) == 0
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

/// Values below this are slots of an [`Index`]'s vector (a problem's objects are
/// numbered densely from 0); the rest (symbols of no table, [`Sym::NONE`] padding an
/// argument list shorter than its predicate) are kept in its map.
const DENSE: usize = 1 << 16;

/// The facts of one predicate with a given value at one argument position, sorted.
#[derive(Clone, Debug)]
struct Index {
    /// By value: a symbol's facts are at its number.
    dense: Vec<Vec<Fact>>,
    /// No slot below this was ever filled (so a scan of every fact starts here).
    low: usize,
    /// Values from [`DENSE`] on, in order, after every dense one.
    sparse: BTreeMap<Sym, Vec<Fact>>,
}

impl Default for Index {
    fn default() -> Self {
        Self { dense: Vec::new(), low: DENSE, sparse: BTreeMap::new() }
    }
}

impl Index {
    #[inline]
    fn get(&self, value: Sym) -> &[Fact] {
        match self.dense.get(value.index()) {
            Some(bucket) => bucket,
            None => self.get_sparse(value),
        }
    }

    #[cold]
    fn get_sparse(&self, value: Sym) -> &[Fact] {
        self.sparse.get(&value).map_or(EMPTY, Vec::as_slice)
    }

    /// The bucket of `value`, to insert into.
    #[inline]
    fn bucket_mut(&mut self, value: Sym) -> &mut Vec<Fact> {
        let i = value.index();
        if i < self.dense.len() {
            self.low = self.low.min(i);
            return &mut self.dense[i];
        }
        self.grow(value)
    }

    #[cold]
    fn grow(&mut self, value: Sym) -> &mut Vec<Fact> {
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
    fn slots(&mut self, value: Sym) {
        let i = value.index();
        if i < DENSE && self.dense.len() <= i {
            self.dense.resize_with(i + 1, Vec::new);
        }
    }

    /// The bucket of `value` if it has one, to remove from.
    #[inline]
    fn existing_mut(&mut self, value: Sym) -> Option<&mut Vec<Fact>> {
        match self.dense.get_mut(value.index()) {
            Some(bucket) => Some(bucket),
            None => self.sparse.get_mut(&value),
        }
    }

    /// Every fact, by value then within a bucket: sorted when indexing position 0.
    fn iter(&self) -> impl Iterator<Item = &Fact> + Clone + '_ {
        let dense = self.dense.get(self.low..).unwrap_or_default();
        dense.iter().flatten().chain(self.sparse.values().flatten())
    }
}

/// The facts of one predicate.
///
/// Every fact is in one bucket per argument position (by its value there), each sorted:
/// position 0's buckets in order of value are then every fact in sorted order, so that
/// iteration order does not depend on the history of the search, and a fact holds when
/// it is in one of its buckets. A predicate without arguments keeps its fact in the
/// first index, under the padding value.
#[derive(Clone, Debug)]
struct Relation {
    arity: usize,
    len: usize,
    /// Where [`fact_hash`] starts for this predicate's facts (worked out once).
    seed: u64,
    /// By the value at position 0.
    first: Index,
    /// By the value at positions 1, 2, ...
    rest: Vec<Index>,
    /// Every fact, once the relation has had [`HASHED`] (a lookup there instead of a
    /// search in a long bucket: the large relations are mostly the static ones, which
    /// never pay for keeping it).
    set: Option<Lookup>,
}

/// Every fact of a large relation.
#[derive(Clone, Debug)]
enum Lookup {
    /// One bit per point of the box the facts' values span.
    Bits(Bits),
    /// The facts, where the box is too large or a fact is outside it.
    Hash(FxHashSet<Key>),
}

/// The largest box of [`Lookup::Bits`], in bits (8 KiB).
const MAX_BITS: usize = 1 << 16;

/// One bit per tuple of values within `low[pos]..low[pos] + span[pos]`, position by
/// position: beyond the arity, the box is the padding [`Sym::NONE`] alone.
#[derive(Clone, Debug)]
struct Bits {
    low: [u32; MAX_ARITY],
    span: [u32; MAX_ARITY],
    /// How far apart the bits of consecutive values at each position are.
    stride: [usize; MAX_ARITY],
    words: Vec<u64>,
}

impl Bits {
    /// The box of `facts`, if it has at most [`MAX_BITS`] and every fact is padded.
    /// Inlined, so that a caller's constant arity unrolls its loops.
    #[inline(always)]
    fn new<'a>(arity: usize, facts: impl Iterator<Item = &'a Fact> + Clone) -> Option<Self> {
        let (mut low, mut high) = ([Sym::NONE.0; MAX_ARITY], [Sym::NONE.0; MAX_ARITY]);
        low[..arity].fill(u32::MAX);
        high[..arity].fill(0);
        for f in facts.clone() {
            for pos in 0..arity {
                low[pos] = low[pos].min(f.0[pos].0);
                high[pos] = high[pos].max(f.0[pos].0);
            }
        }
        let (mut span, mut stride) = ([1u32; MAX_ARITY], [0usize; MAX_ARITY]);
        let mut size: usize = 1;
        for pos in (0..arity).rev() {
            span[pos] = high[pos].checked_sub(low[pos])?.checked_add(1)?;
            stride[pos] = size;
            size = size.checked_mul(span[pos] as usize).filter(|&n| n <= MAX_BITS)?;
        }
        let mut bits = Self { low, span, stride, words: vec![0; size.div_ceil(64)] };
        for f in facts {
            let at = bits.at(f)?;
            bits.words[at / 64] |= 1 << (at % 64);
        }
        Some(bits)
    }

    /// [`Bits::new`] of `facts` (a fill's): for the arities of most predicates, with
    /// the arity a constant (its loops unrolled).
    fn of_facts(arity: usize, facts: &[Fact]) -> Option<Self> {
        match arity {
            1 => Self::new(1, facts.iter()),
            2 => Self::new(2, facts.iter()),
            3 => Self::new(3, facts.iter()),
            _ => Self::new(arity, facts.iter()),
        }
    }

    /// The bit of `fact`, if inside the box (and so padded).
    #[inline(always)]
    fn at(&self, fact: &Fact) -> Option<usize> {
        let mut at = 0usize;
        let mut inside = true;
        for pos in 0..MAX_ARITY {
            let v = fact.0[pos].0.wrapping_sub(self.low[pos]);
            inside &= v < self.span[pos];
            at = at.wrapping_add((v as usize).wrapping_mul(self.stride[pos]));
        }
        inside.then_some(at)
    }

    #[inline]
    fn contains(&self, fact: &Fact) -> bool {
        self.at(fact).is_some_and(|at| self.words[at / 64] & (1 << (at % 64)) != 0)
    }
}

/// A relation this large keeps its facts in a hash set too.
const HASHED: usize = 64;

/// A fact as a hash set's key, hashed and compared as three words.
#[derive(Clone, Copy, Debug, Eq)]
struct Key(Fact);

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
    fn new(pred: usize, arity: usize) -> Self {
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
    fn index(&self, pos: usize) -> &Index {
        if pos == 0 { &self.first } else { &self.rest[pos - 1] }
    }

    #[inline]
    fn contains(&self, fact: &Fact) -> bool {
        let bucket = self.first.get(fact.0[0]);
        if bucket.len() <= SHORT {
            return bucket.iter().any(|f| same(f, fact));
        }
        self.contains_long(fact, bucket)
    }

    /// [`Relation::contains`] where the first bucket is long.
    #[inline(never)]
    fn contains_long(&self, fact: &Fact, first: &[Fact]) -> bool {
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

    fn insert(&mut self, fact: Fact) -> bool {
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

    fn remove(&mut self, fact: &Fact) -> bool {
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
    fn hash_all(&mut self) {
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
    fn fill(&mut self, facts: &[Fact], counts: &mut Vec<u32>) {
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

/// The facts of one predicate in [`State::add_sorted`].
struct Group {
    arity: usize,
    count: usize,
    /// Every fact has [`Sym::NONE`] past the arity.
    padded: bool,
    /// Every argument is below `1 << 16` (for an arity of 3 or 4).
    small: bool,
}

/// A fact's first arguments as one number whose order is the facts' ([`order`]): for a
/// predicate of at most [`SortKey::ARITY`] whose facts are padded, a fact is its key (the
/// rest is padding), cheaper to compare and move.
trait SortKey: Copy + Ord + Default {
    /// How many arguments a key holds: the padding starts there.
    const ARITY: usize;

    /// Whether the keys of group `g` are these: the narrowest that holds its facts.
    fn mine(g: &Group) -> bool;
    fn of(fact: &Fact) -> Self;
    fn fact(self, arity: usize) -> Fact;

    /// Whether `fact`, of a predicate of `arity`, is padded past its key (and its arity).
    #[inline(always)]
    fn padded(fact: &Fact, arity: usize) -> bool {
        arity <= Self::ARITY && fact.0[Self::ARITY..].iter().all(|s| *s == Sym::NONE)
    }
}

/// Arity up to 2: the two arguments as they are.
impl SortKey for u64 {
    const ARITY: usize = 2;

    #[inline(always)]
    fn mine(g: &Group) -> bool {
        g.padded && g.arity <= 2
    }

    #[inline(always)]
    fn of(fact: &Fact) -> Self {
        pair(fact, 0)
    }

    #[inline(always)]
    fn fact(self, _: usize) -> Fact {
        let n = Sym::NONE;
        Fact([Sym((self >> 32) as u32), Sym(self as u32), n, n, n, n])
    }
}

/// Arity 3 or 4, every argument below `1 << 16` (a problem's objects are numbered
/// densely from 0): 16 bits each (a fourth of arity 3, the padding, 16 bits of it).
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
struct Quad(u64);

impl SortKey for Quad {
    const ARITY: usize = 4;

    #[inline(always)]
    fn mine(g: &Group) -> bool {
        g.padded && g.arity > 2 && g.arity <= 4 && g.small
    }

    #[inline(always)]
    fn of(fact: &Fact) -> Self {
        let f = |i: usize| u64::from(fact.0[i].0 & 0xffff);
        Quad((f(0) << 48) | (f(1) << 32) | (f(2) << 16) | f(3))
    }

    #[inline(always)]
    fn fact(self, arity: usize) -> Fact {
        let f = |i: u32| Sym(((self.0 >> (48 - 16 * i)) & 0xffff) as u32);
        Fact([f(0), f(1), f(2), if arity == 4 { f(3) } else { Sym::NONE }, Sym::NONE, Sym::NONE])
    }
}

/// Arity 3 or 4 otherwise: the four arguments as they are.
impl SortKey for u128 {
    const ARITY: usize = 4;

    #[inline(always)]
    fn mine(g: &Group) -> bool {
        g.padded && g.arity > 2 && g.arity <= 4 && !g.small
    }

    #[inline(always)]
    fn of(fact: &Fact) -> Self {
        (u128::from(pair(fact, 0)) << 64) | u128::from(pair(fact, 2))
    }

    #[inline(always)]
    fn fact(self, _: usize) -> Fact {
        let (a, b) = ((self >> 64) as u64, self as u64);
        let n = Sym::NONE;
        Fact([Sym((a >> 32) as u32), Sym(a as u32), Sym((b >> 32) as u32), Sym(b as u32), n, n])
    }
}

/// The keys of the groups sorted as `K`, grouped by predicate.
struct Keys<K> {
    keys: Vec<K>,
    /// Where each predicate's keys start (and the next one's, its end).
    starts: Vec<usize>,
    next: Vec<usize>,
}

impl<K: SortKey> Keys<K> {
    fn new(groups: &[Group]) -> Self {
        let mut starts = Vec::with_capacity(groups.len() + 1);
        starts.push(0);
        for g in groups {
            starts.push(starts[starts.len() - 1] + if K::mine(g) { g.count } else { 0 });
        }
        Self { keys: vec![K::default(); starts[groups.len()]], next: starts.clone(), starts }
    }

    /// `fact` as a key of group `pred`, if its keys are `K`s.
    #[inline(always)]
    fn place(&mut self, pred: PredId, g: &Group, fact: &Fact) -> bool {
        if !K::mine(g) {
            return false;
        }
        let at = &mut self.next[pred.index()];
        self.keys[*at] = K::of(fact);
        *at += 1;
        true
    }

    /// Group `p`'s facts, sorted and each once, into `out`, if its keys are `K`s.
    fn take(&mut self, p: usize, g: &Group, out: &mut Vec<Fact>) -> bool {
        if !K::mine(g) {
            return false;
        }
        let keys = &mut self.keys[self.starts[p]..self.starts[p + 1]];
        keys.sort_unstable();
        let mut last = None;
        for &k in keys.iter() {
            if last != Some(k) {
                out.push(k.fact(g.arity));
                last = Some(k);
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
    /// What descent ordering's explorations read, and which facts changed since.
    pub(crate) watch: Watch,
}

static EMPTY: &[Fact] = &[];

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

    /// `counts` as in [`State::add_all_committed`], or none (worked out here).
    fn add_sorted(&mut self, facts: Vec<(PredId, Fact)>, counts: Option<(&[u32], usize)>, record: bool) {
        // Grouped by predicate in one pass, each group sorted as keys (see `SortKey`):
        // cheaper than sorting the facts. The facts of a predicate past `u128`'s arity,
        // or one whose padding is not `Sym::NONE`, are sorted as facts.
        let mut groups: Vec<Group> = self
            .relations
            .iter()
            .map(|r| Group { arity: r.arity, count: 0, padded: r.arity <= 4, small: true })
            .collect();
        match counts {
            // Padded past the arity: past a key's arguments.
            Some((counts, below)) => {
                for (g, &n) in groups.iter_mut().zip(counts) {
                    g.count = n as usize;
                    g.small = below <= 1 << 16;
                }
            }
            None => {
                for (pred, fact) in &facts {
                    let g = &mut groups[pred.index()];
                    g.count += 1;
                    if g.arity <= u64::ARITY {
                        g.padded &= u64::padded(fact, g.arity);
                    } else {
                        g.padded &= u128::padded(fact, g.arity);
                        g.small &= fact.0[..g.arity.min(4)].iter().all(|s| s.0 < 1 << 16);
                    }
                }
            }
        }
        let mut narrow = Keys::<u64>::new(&groups);
        let mut quad = Keys::<Quad>::new(&groups);
        let mut wide = Keys::<u128>::new(&groups);
        let mut unpacked = Vec::new();
        for (pred, fact) in facts {
            let g = &groups[pred.index()];
            if !(narrow.place(pred, g, &fact) || quad.place(pred, g, &fact) || wide.place(pred, g, &fact)) {
                unpacked.push((pred, fact));
            }
        }
        unpacked.sort_unstable_by(|a, b| a.0.cmp(&b.0).then_with(|| order(&a.1, &b.1)));
        unpacked.dedup_by(|a, b| a.0 == b.0 && same(&a.1, &b.1));
        let mut unpacked = unpacked.as_slice();
        if record {
            self.trail.reserve(narrow.keys.len() + quad.keys.len() + wide.keys.len() + unpacked.len());
        }
        let mut group: Vec<Fact> = Vec::with_capacity(groups.iter().map(|g| g.count).max().unwrap_or(0));
        let mut counts = Vec::new();
        for (p, g) in groups.iter().enumerate() {
            let pred = PredId(p as u16);
            group.clear();
            if !(narrow.take(p, g, &mut group) || quad.take(p, g, &mut group) || wide.take(p, g, &mut group))
            {
                let n = unpacked.iter().take_while(|(q, _)| *q == pred).count();
                group.extend(unpacked[..n].iter().map(|(_, f)| *f));
                unpacked = &unpacked[n..];
            }
            if group.is_empty() {
                continue;
            }
            let relation = &mut self.relations[p];
            if relation.len != 0 {
                for fact in &group {
                    self.add(pred, &fact.0[..MAX_ARITY]);
                }
                continue;
            }
            relation.fill(&group, &mut counts);
            for fact in &group {
                self.fingerprint ^= hash_syms(relation.seed, &fact.0);
                self.watch.changed(pred, relation.arity, fact);
                if record {
                    self.trail.push(Change::Added(pred, *fact));
                }
            }
        }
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
    hash_syms(fact_seed(pred), &fact.0)
}

/// Where [`fact_hash`] starts for predicate number `pred`.
fn fact_seed(pred: usize) -> u64 {
    mix(pred as u64 + 1)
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
    fn a_query_of_the_state_is_watched_and_its_facts_changes_seen() {
        let mut st = State::new(&SCHEMA).unwrap();
        st.add(ON, &[s(1), s(2)]);
        st.add(CLEAR, &[s(3)]);
        st.watch.prepare(st.predicate_count());
        st.watch.enable();
        // Both predicates change once (their first change is seen by every read).
        st.remove(ON, &[s(1), s(2)]);
        st.add(CLEAR, &[s(4)]);
        // A hand-written binding function reads through the query methods.
        let read = |st: &State| {
            assert!(st.watch.start());
            let on = st.with_arg(ON, 0, s(1)).len();
            let clear = st.holds(CLEAR, &[s(3)]);
            let mut reads = Vec::new();
            st.watch.stop(&mut reads);
            (on, clear, reads)
        };
        let (_, _, reads) = read(&st);
        st.add(ON, &[s(5), s(6)]);
        st.add(CLEAR, &[s(7)]);
        assert!(st.watch.unchanged(&reads), "facts it could not see");
        st.add(ON, &[s(1), s(6)]);
        assert!(!st.watch.unchanged(&reads), "a fact of the bucket it scanned");
        let (_, _, reads) = read(&st);
        let mark = st.checkpoint();
        st.remove(CLEAR, &[s(3)]);
        st.undo_to(mark);
        assert!(!st.watch.unchanged(&reads), "undone, but changed in between: stale");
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
    fn add_all_sorts_every_arity_and_padding_as_add_does() {
        add_all_sorts_as_add_does(true);
        add_all_sorts_as_add_does(false);
    }

    /// Keys of one word (arity up to 2; 3 and 4 of small values), of two (3 and 4, with
    /// `large` values past 16 bits and the dense slots), none (5); a fact whose padding
    /// is not `Sym::NONE`; duplicates.
    fn add_all_sorts_as_add_does(large: bool) {
        static WIDE: Schema = Schema {
            name: "w",
            types: &[TypeDecl { name: "thing", parent: None, concept: None }],
            predicates: &[
                PredicateDecl { name: "p0", params: &[] },
                PredicateDecl { name: "p1", params: &[T] },
                PredicateDecl { name: "p3", params: &[T, T, T] },
                PredicateDecl { name: "p4", params: &[T, T, T, T] },
                PredicateDecl { name: "p5", params: &[T, T, T, T, T] },
            ],
        };
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut facts = Vec::new();
        for i in 0..600u32 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let p = (x % 5) as usize;
            let arity = WIDE.predicates[p].arity();
            let v = |k: u32| {
                if large && (x >> (k + 20)).is_multiple_of(50) {
                    70_000 + k
                } else {
                    ((x >> (3 * k)) % 9) as u32
                }
            };
            let mut fact = Fact::new(&(0..arity as u32).map(|k| s(v(k))).collect::<Vec<_>>());
            if p == 1 && i == 300 {
                fact.0[3] = s(4);
            }
            facts.push((PredId(p as u16), fact));
        }
        let (mut one, mut all) = (State::new(&WIDE).unwrap(), State::new(&WIDE).unwrap());
        for &(p, f) in &facts {
            one.add(p, &f.0);
        }
        all.add_all(facts.clone());
        assert_eq!(one.fingerprint(), all.fingerprint());
        for p in 0..5 {
            let p = PredId(p);
            assert_eq!(one.facts(p).collect::<Vec<_>>(), all.facts(p).collect::<Vec<_>>(), "{p:?}");
            assert_eq!(one.count(p), all.count(p));
            for &(q, f) in &facts {
                if q == p {
                    assert!(all.holds_fact(p, &f));
                    for pos in 0..WIDE.predicates[p.index()].arity() {
                        assert_eq!(one.with_arg(p, pos, f.0[pos]), all.with_arg(p, pos, f.0[pos]));
                    }
                }
            }
        }
    }

    #[test]
    fn matches_a_sorted_set_through_adds_removes_and_undos() {
        // Enough facts for the bits of a small box; then values beyond the box (the hash
        // set) and beyond the dense slots.
        matches_a_sorted_set(&[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
        matches_a_sorted_set(&[3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 40]);
        matches_a_sorted_set(&[0, 1, 2, 3, 5, 8, 13, 21, 40, 70_000, u32::MAX - 1]);
    }

    fn matches_a_sorted_set(values: &[u32; 11]) {
        let mut st = State::new(&SCHEMA).unwrap();
        let mut model = std::collections::BTreeSet::new();
        let mut marks = Vec::new();
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        for step in 0..4000u32 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let (a, b) = (s(values[(x % 11) as usize]), s(values[((x >> 8) % 11) as usize]));
            let fact = Fact::new(&[a, b]);
            if (x >> 20).is_multiple_of(3) {
                assert_eq!(st.remove(ON, &[a, b]), model.remove(&fact));
            } else {
                assert_eq!(st.add(ON, &[a, b]), model.insert(fact));
            }
            if step.is_multiple_of(500) {
                marks.push((st.checkpoint(), model.clone(), st.fingerprint()));
            }
            if step % 700 == 699 {
                let (cp, m, fp) = marks.pop().unwrap();
                st.undo_to(cp);
                model = m;
                assert_eq!(st.fingerprint(), fp);
            }
            assert_eq!(st.count(ON), model.len());
            assert!(st.holds(ON, &[a, b]) == model.contains(&fact));
        }
        assert!(model.len() > HASHED, "the hash set was used");
        assert_eq!(st.facts(ON).copied().collect::<Vec<_>>(), model.iter().copied().collect::<Vec<_>>());
        for pos in 0..2 {
            for &v in values {
                let want: Vec<Fact> = model.iter().filter(|f| f.0[pos] == s(v)).copied().collect();
                assert_eq!(st.with_arg(ON, pos, s(v)), want.as_slice());
            }
        }
        for f in &model {
            assert!(st.holds_fact(ON, f));
        }
    }

    #[test]
    fn a_fact_outside_the_bits_box_moves_the_relation_to_a_hash_set() {
        let mut st = State::new(&SCHEMA).unwrap();
        for a in 0..8 {
            for b in 0..8 {
                st.add(ON, &[s(a), s(b)]);
            }
        }
        assert!(matches!(st.relations[0].set, Some(Lookup::Bits(_))));
        assert!(st.holds(ON, &[s(7), s(7)]) && !st.holds(ON, &[s(8), s(7)]));
        st.add(ON, &[s(8), s(100)]);
        assert!(matches!(st.relations[0].set, Some(Lookup::Hash(_))));
        assert!(st.holds(ON, &[s(8), s(100)]) && st.holds(ON, &[s(3), s(4)]));
        assert!(st.remove(ON, &[s(3), s(4)]) && !st.holds(ON, &[s(3), s(4)]));
        assert_eq!(st.count(ON), 64);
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

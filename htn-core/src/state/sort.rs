//! Loading many facts at once: grouped by predicate and sorted as packed keys (cheaper to
//! compare and move than facts), each empty relation filled in order.

use super::fact::{Fact, order, pair, same};
use super::hash::hash_syms;
use super::{Change, MAX_ARITY, State};
use crate::schema::PredId;
use crate::symbol::Sym;

/// The facts of one predicate in [`State::add_sorted`].
pub(super) struct Group {
    pub(super) arity: usize,
    pub(super) count: usize,
    /// Every fact has [`Sym::NONE`] past the arity.
    pub(super) padded: bool,
    /// Every argument is below `1 << 16` (for an arity of 3 or 4).
    pub(super) small: bool,
}

/// A fact's first arguments as one number whose order is the facts' ([`order`]): for a
/// predicate of at most [`SortKey::ARITY`] whose facts are padded, a fact is its key (the
/// rest is padding), cheaper to compare and move.
pub(super) trait SortKey: Copy + Ord + Default {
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
pub(super) struct Quad(u64);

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
pub(super) struct Keys<K> {
    pub(super) keys: Vec<K>,
    /// Where each predicate's keys start (and the next one's, its end).
    pub(super) starts: Vec<usize>,
    pub(super) next: Vec<usize>,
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

impl State {
    /// `counts` as in [`State::add_all_committed`], or none (worked out here).
    pub(super) fn add_sorted(
        &mut self,
        facts: Vec<(PredId, Fact)>,
        counts: Option<(&[u32], usize)>,
        record: bool,
    ) {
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
}

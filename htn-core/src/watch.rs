//! What a computation read of the [`State`](crate::state::State), and whether it has
//! changed since: so that a result worked out in one state can serve in a later one that
//! differs only in facts it never read (see descent ordering's kept explorations).
//!
//! The facts are grouped in *buckets*: those of one predicate with one value at one
//! argument position, every fact of a predicate, or every value of a fluent. Each bucket
//! hashes to a slot of a fixed table of version counters, and every change of a fact
//! bumps the slots of all its buckets (one per argument, and its predicate's). A read
//! notes the slot of a bucket that holds every fact it could see (a scan with a bound
//! argument: that argument's bucket; a test of a ground fact: its first argument's), so
//! when none of the slots it noted has moved, none of the facts it could see has changed,
//! and the read would see what it saw. Two buckets sharing a slot only make a result
//! look stale when it is not; undoing a change bumps again, for the same reason.
//!
//! Reads are noted where the state answers them (its query methods), so a search's own
//! matching code and a hand-written binding function are both seen.
//!
//! A predicate that has not changed since versions were kept (a road map, a rover's
//! equipment) is not noted: most reads are of those, and noting them would only fill
//! the lists and the table. Its first change bumps a slot that every list holds, so
//! every result read before looks stale then.

use std::sync::atomic::Ordering::Relaxed;
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU64};

use crate::schema::{FunId, PredId};
use crate::state::{Fact, mix};
use crate::symbol::Sym;

/// The table's slots (a power of two). Far more than the buckets of changing predicates
/// that a result reads, times those a change bumps, so that unrelated ones rarely share
/// a slot.
const SLOTS: usize = 1 << 10;

/// The slot bumped when a predicate changes for the first time, held by every list.
const FIRST_CHANGE: Slot = 0;

/// The slot bumped when any fluent changes (a read of them all).
const EVERY_FLUENT: Slot = 1;

/// The argument position that stands for every fact of a predicate.
const WHOLE: u32 = 0xff;

/// Marks a fluent's buckets apart from a predicate's of the same number.
const FLUENT: u32 = 1 << 16;

/// A slot of the table.
pub(crate) type Slot = u16;

/// A read: the slot noted, and its version then.
pub(crate) type Read = (Slot, u32);

/// How far a predicate has been watched: not changed since versions were kept (its
/// reads are not noted).
const UNCHANGED: u8 = 0;
/// Changed, but none of its reads was noted since: its changes need bump nothing.
const CHANGING: u8 = 1;
/// Changed, and read since: its changes bump their slots.
const READ: u8 = 2;

/// The version table and the reads being noted.
///
/// Off until [`Watch::enable`] (after [`Watch::prepare`]), and after [`Watch::disable`]:
/// a state nobody watches bumps nothing and notes nothing, and every read looks stale.
/// Versions are 32 bits: a slot would have to change 2^32 times between a read and its
/// check to look unchanged, far past any search's limits.
///
/// The flags and bits are atomics so that a [`State`](crate::state::State) stays `Sync`;
/// they are only ever written by the one search that holds the state mutably, so plain
/// (relaxed) loads and stores serve, without read-modify-write instructions.
#[derive(Debug)]
pub(crate) struct Watch {
    /// Whether versions are kept.
    on: AtomicBool,
    /// By slot; empty until prepared.
    versions: Vec<u32>,
    /// By predicate: [`UNCHANGED`], [`CHANGING`] or [`READ`].
    predicates: Vec<AtomicU8>,
    /// Whether reads are being noted.
    noting: AtomicBool,
    /// The slots read since noting began, one bit each (a read is a bit set: no list to
    /// grow or sort).
    noted: [AtomicU64; SLOTS / 64],
}

#[inline(always)]
fn slot(id: u32, pos: u32, value: Sym) -> Slot {
    let x = (u64::from(id) << 40) ^ (u64::from(pos) << 32) ^ u64::from(value.0);
    (mix(x) >> (64 - SLOTS.trailing_zeros())) as Slot
}

impl Default for Watch {
    fn default() -> Self {
        Self {
            on: AtomicBool::new(false),
            versions: Vec::new(),
            predicates: Vec::new(),
            noting: AtomicBool::new(false),
            noted: std::array::from_fn(|_| AtomicU64::new(0)),
        }
    }
}

impl Clone for Watch {
    fn clone(&self) -> Self {
        Self {
            on: AtomicBool::new(self.on.load(Relaxed)),
            versions: self.versions.clone(),
            predicates: self.predicates.iter().map(|p| AtomicU8::new(p.load(Relaxed))).collect(),
            noting: AtomicBool::new(self.noting.load(Relaxed)),
            noted: std::array::from_fn(|i| AtomicU64::new(self.noted[i].load(Relaxed))),
        }
    }
}

#[inline]
fn bump(versions: &mut [u32], s: Slot) {
    if let Some(v) = versions.get_mut(usize::from(s)) {
        *v = v.wrapping_add(1);
    }
}

impl Watch {
    /// Notes the read of slot `s`.
    #[inline]
    fn note(&self, s: Slot) {
        let word = &self.noted[usize::from(s) / 64];
        word.store(word.load(Relaxed) | 1 << (s % 64), Relaxed);
    }

    /// Gets ready to keep versions, off, for a state of `predicates` predicates: a read
    /// noted before must not be checked again (a search's reads die with it).
    pub(crate) fn prepare(&mut self, predicates: usize) {
        self.on.store(false, Relaxed);
        self.versions.clear();
        self.versions.resize(SLOTS, 0);
        self.predicates.clear();
        self.predicates.resize_with(predicates, || AtomicU8::new(UNCHANGED));
    }

    /// Starts keeping versions (when prepared): from now on every change is seen, and a
    /// predicate counts as unchanged until its next change.
    pub(crate) fn enable(&self) {
        if !self.versions.is_empty() {
            self.on.store(true, Relaxed);
        }
    }

    /// Stops keeping versions: every read looks stale.
    pub(crate) fn disable(&self) {
        self.on.store(false, Relaxed);
    }

    /// Fact `fact` of `pred` (of `arity` arguments) was added or removed.
    #[inline]
    pub(crate) fn changed(&mut self, pred: PredId, arity: usize, fact: &Fact) {
        if !*self.on.get_mut() {
            return;
        }
        let Some(watched) = self.predicates.get_mut(usize::from(pred.0)) else { return };
        let watched = watched.get_mut();
        let versions = &mut self.versions;
        match *watched {
            READ => {}
            UNCHANGED => {
                *watched = CHANGING;
                bump(versions, FIRST_CHANGE);
                return;
            }
            _ => return,
        }
        let id = u32::from(pred.0);
        bump(versions, slot(id, WHOLE, Sym::NONE));
        // An arity-0 fact is in its first "argument"'s bucket too (padding), which is
        // where a test of it looks.
        for (pos, &value) in fact.0.iter().enumerate().take(arity.max(1)) {
            bump(versions, slot(id, pos as u32, value));
        }
    }

    /// A value of fluent `fun` changed.
    #[inline]
    pub(crate) fn fluent_changed(&mut self, fun: FunId) {
        if *self.on.get_mut() {
            bump(&mut self.versions, slot(FLUENT | u32::from(fun.0), WHOLE, Sym::NONE));
            bump(&mut self.versions, EVERY_FLUENT);
        }
    }

    /// Notes a read of the facts of `pred` with `value` at `pos`.
    #[inline(always)]
    pub(crate) fn read(&self, pred: PredId, pos: usize, value: Sym) {
        if self.noting.load(Relaxed) {
            self.note_fact(pred, pos as u32, value);
        }
    }

    /// Notes a read of every fact of `pred`.
    #[inline(always)]
    pub(crate) fn read_all(&self, pred: PredId) {
        if self.noting.load(Relaxed) {
            self.note_fact(pred, WHOLE, Sym::NONE);
        }
    }

    /// Out of line: the test of `noting` is all that the matching code inlines.
    #[inline(never)]
    fn note_fact(&self, pred: PredId, pos: u32, value: Sym) {
        let Some(watched) = self.predicates.get(usize::from(pred.0)) else { return };
        if watched.load(Relaxed) != UNCHANGED {
            watched.store(READ, Relaxed);
            self.note(slot(u32::from(pred.0), pos, value));
        }
    }

    /// Notes a read of fluent `fun`.
    #[inline(always)]
    pub(crate) fn read_fluent(&self, fun: FunId) {
        if self.noting.load(Relaxed) {
            self.note_fluent(fun);
        }
    }

    #[inline(never)]
    fn note_fluent(&self, fun: FunId) {
        self.note(slot(FLUENT | u32::from(fun.0), WHOLE, Sym::NONE));
    }

    /// Notes a read of every fluent's values.
    #[inline]
    pub(crate) fn read_every_fluent(&self) {
        if self.noting.load(Relaxed) {
            self.note(EVERY_FLUENT);
        }
    }

    /// Starts noting reads (false, noting nothing, while versions are off).
    pub(crate) fn start(&self) -> bool {
        if !self.on.load(Relaxed) {
            return false;
        }
        self.noting.store(true, Relaxed);
        self.note(FIRST_CHANGE);
        true
    }

    /// Stops noting, and appends to `out` each slot read since [`Watch::start`], once,
    /// in order, with its version now.
    pub(crate) fn stop(&self, out: &mut Vec<Read>) {
        self.noting.store(false, Relaxed);
        for (w, word) in self.noted.iter().enumerate() {
            let mut bits = word.load(Relaxed);
            word.store(0, Relaxed);
            while bits != 0 {
                let s = (w * 64) as Slot + bits.trailing_zeros() as Slot;
                out.push((s, self.versions.get(usize::from(s)).copied().unwrap_or(0)));
                bits &= bits - 1;
            }
        }
    }

    /// Whether no slot of `reads` has changed since it was read.
    #[inline]
    pub(crate) fn unchanged(&self, reads: &[Read]) -> bool {
        self.on.load(Relaxed) && reads.iter().all(|&(s, v)| self.versions.get(usize::from(s)) == Some(&v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(args: &[u32]) -> Fact {
        Fact::new(&args.iter().map(|&a| Sym(a)).collect::<Vec<_>>())
    }

    /// A watch kept on, for eight predicates.
    fn on() -> Watch {
        let mut w = Watch::default();
        w.prepare(8);
        w.enable();
        w
    }

    /// The reads `read` notes on `w`.
    fn reads_of(w: &Watch, read: impl FnOnce(&Watch)) -> Vec<Read> {
        assert!(w.start());
        read(w);
        let mut reads = Vec::new();
        w.stop(&mut reads);
        reads
    }

    #[test]
    fn a_read_is_stale_once_a_fact_it_could_see_changes() {
        let (at, road) = (PredId(0), PredId(1));
        let mut w = on();
        w.changed(at, 2, &fact(&[3, 1]));
        w.changed(road, 2, &fact(&[7, 1]));
        let reads = reads_of(&w, |w| {
            w.read(at, 0, Sym(3));
            w.read(road, 1, Sym(7));
        });
        assert!(w.unchanged(&reads));
        // A change elsewhere: another vehicle moves, a road's other end is read.
        w.changed(at, 2, &fact(&[4, 9]));
        assert!(w.unchanged(&reads) || slot(0, 0, Sym(4)) == slot(0, 0, Sym(3)));
        // A fact in a bucket read: vehicle 3 moves.
        w.changed(at, 2, &fact(&[3, 9]));
        assert!(!w.unchanged(&reads));
    }

    #[test]
    fn a_read_of_a_whole_predicate_sees_every_change_of_it() {
        let p = PredId(2);
        let mut w = on();
        w.changed(p, 3, &fact(&[4, 5, 6]));
        let reads = reads_of(&w, |w| w.read_all(p));
        w.changed(p, 3, &fact(&[1, 2, 3]));
        assert!(!w.unchanged(&reads));
    }

    #[test]
    fn an_arity_zero_fact_is_seen_by_a_test_of_it() {
        let p = PredId(5);
        let mut w = on();
        w.changed(p, 0, &fact(&[]));
        let reads = reads_of(&w, |w| w.read(p, 0, Sym::NONE));
        w.changed(p, 0, &fact(&[]));
        assert!(!w.unchanged(&reads));
    }

    #[test]
    fn a_predicate_that_never_changed_is_not_noted_until_it_does() {
        let (road, at) = (PredId(1), PredId(0));
        let mut w = on();
        w.changed(at, 2, &fact(&[3, 1]));
        let reads = reads_of(&w, |w| w.read(road, 0, Sym(7)));
        assert_eq!(reads.len(), 1, "only the first-change slot: {reads:?}");
        w.changed(at, 2, &fact(&[3, 2]));
        assert!(w.unchanged(&reads), "a changing predicate it did not read");
        w.changed(road, 2, &fact(&[9, 8]));
        assert!(!w.unchanged(&reads), "the road map's first change");
    }

    #[test]
    fn a_state_stays_shareable_between_threads() {
        fn sync<T: Sync + Send>() {}
        sync::<Watch>();
        sync::<crate::state::State>();
    }

    #[test]
    fn nothing_is_noted_or_unchanged_while_off() {
        let w = Watch::default();
        assert!(!w.start());
        w.read(PredId(0), 0, Sym(1));
        assert!(w.noted.iter().all(|b| b.load(Relaxed) == 0));
        assert!(!w.unchanged(&[]));
    }

    #[test]
    fn every_read_is_stale_once_disabled() {
        let w = on();
        let reads = reads_of(&w, |_| {});
        assert!(w.unchanged(&reads));
        w.disable();
        assert!(!w.unchanged(&reads));
        assert!(!w.start());
    }
}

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

use std::cell::{Cell, RefCell};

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

/// How far a predicate has been watched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Watched {
    /// Not changed since versions were kept: its reads are not noted.
    Unchanged,
    /// Changed, but none of its reads was noted since: its changes need bump nothing.
    Changing,
    /// Changed, and read since: its changes bump their slots.
    Read,
}

/// The version table and the reads being noted.
///
/// Off until [`Watch::enable`], and after [`Watch::disable`]: a state nobody
/// watches bumps nothing and notes nothing, and every read looks stale. Versions are 32
/// bits: a slot would have to change 2^32 times between a read and its check to look
/// unchanged, far past any search's limits.
#[derive(Clone, Debug)]
pub(crate) struct Watch {
    /// Whether versions are kept.
    on: Cell<bool>,
    /// By slot (a cell, so that a search may start keeping them when it finds it pays;
    /// changes, made through `&mut`, reach it without a borrow).
    versions: RefCell<Vec<u32>>,
    /// By predicate.
    predicates: RefCell<Vec<Watched>>,
    /// Whether reads are being noted.
    noting: Cell<bool>,
    /// The slots read since noting began, one bit each (a read is a bit set: no list to
    /// grow or sort).
    noted: [Cell<u64>; SLOTS / 64],
}

#[inline(always)]
fn slot(id: u32, pos: u32, value: Sym) -> Slot {
    let x = (u64::from(id) << 40) ^ (u64::from(pos) << 32) ^ u64::from(value.0);
    (mix(x) >> (64 - SLOTS.trailing_zeros())) as Slot
}

impl Default for Watch {
    fn default() -> Self {
        Self {
            on: Cell::new(false),
            versions: RefCell::default(),
            predicates: RefCell::default(),
            noting: Cell::new(false),
            noted: std::array::from_fn(|_| Cell::new(0)),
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
    /// Notes the read of slot `s` (out of line, from the generated matching code: the
    /// test of `noting` is all it inlines).
    #[inline]
    fn note(&self, s: Slot) {
        let word = &self.noted[usize::from(s) / 64];
        word.set(word.get() | 1 << (s % 64));
    }

    /// Starts keeping versions afresh, for a state of `predicates` predicates: a read
    /// noted before must not be checked again (a search's reads die with it).
    pub(crate) fn enable(&self, predicates: usize) {
        let mut versions = self.versions.borrow_mut();
        versions.clear();
        versions.resize(SLOTS, 0);
        let mut watched = self.predicates.borrow_mut();
        watched.clear();
        watched.resize(predicates, Watched::Unchanged);
        self.on.set(true);
    }

    /// Stops keeping versions until the next [`Watch::enable`]: every read looks stale.
    pub(crate) fn disable(&self) {
        self.on.set(false);
    }

    /// Fact `fact` of `pred` (of `arity` arguments) was added or removed.
    #[inline]
    pub(crate) fn changed(&mut self, pred: PredId, arity: usize, fact: &Fact) {
        if !self.on.get() {
            return;
        }
        let versions = self.versions.get_mut();
        let Some(watched) = self.predicates.get_mut().get_mut(usize::from(pred.0)) else { return };
        match *watched {
            Watched::Read => {}
            Watched::Changing => return,
            Watched::Unchanged => {
                *watched = Watched::Changing;
                bump(versions, FIRST_CHANGE);
                return;
            }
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
        if self.on.get() {
            let versions = self.versions.get_mut();
            bump(versions, slot(FLUENT | u32::from(fun.0), WHOLE, Sym::NONE));
            bump(versions, EVERY_FLUENT);
        }
    }

    /// Notes a read of the facts of `pred` with `value` at `pos`.
    #[inline(always)]
    pub(crate) fn read(&self, pred: PredId, pos: usize, value: Sym) {
        if self.noting.get() {
            self.note_fact(pred, pos as u32, value);
        }
    }

    /// Notes a read of every fact of `pred`.
    #[inline(always)]
    pub(crate) fn read_all(&self, pred: PredId) {
        if self.noting.get() {
            self.note_fact(pred, WHOLE, Sym::NONE);
        }
    }

    #[inline(never)]
    fn note_fact(&self, pred: PredId, pos: u32, value: Sym) {
        let mut predicates = self.predicates.borrow_mut();
        let Some(watched) = predicates.get_mut(usize::from(pred.0)) else { return };
        if *watched != Watched::Unchanged {
            *watched = Watched::Read;
            self.note(slot(u32::from(pred.0), pos, value));
        }
    }

    /// Notes a read of fluent `fun`.
    #[inline(always)]
    pub(crate) fn read_fluent(&self, fun: FunId) {
        if self.noting.get() {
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
        if self.noting.get() {
            self.note(EVERY_FLUENT);
        }
    }

    /// Starts noting reads (false, noting nothing, while versions are off).
    pub(crate) fn start(&self) -> bool {
        if !self.on.get() {
            return false;
        }
        self.noting.set(true);
        self.note(FIRST_CHANGE);
        true
    }

    /// Stops noting, and appends to `out` each slot read since [`Watch::start`], once,
    /// in order, with its version now.
    pub(crate) fn stop(&self, out: &mut Vec<Read>) {
        self.noting.set(false);
        let versions = self.versions.borrow();
        for (w, word) in self.noted.iter().enumerate() {
            let mut bits = word.replace(0);
            while bits != 0 {
                let s = (w * 64) as Slot + bits.trailing_zeros() as Slot;
                out.push((s, versions.get(usize::from(s)).copied().unwrap_or(0)));
                bits &= bits - 1;
            }
        }
    }

    /// Whether no slot of `reads` has changed since it was read.
    #[inline]
    pub(crate) fn unchanged(&self, reads: &[Read]) -> bool {
        let versions = self.versions.borrow();
        self.on.get() && reads.iter().all(|&(s, v)| versions.get(usize::from(s)) == Some(&v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(args: &[u32]) -> Fact {
        Fact::new(&args.iter().map(|&a| Sym(a)).collect::<Vec<_>>())
    }

    #[test]
    fn a_read_is_stale_once_a_fact_it_could_see_changes() {
        let (at, road) = (PredId(0), PredId(1));
        let mut w = Watch::default();
        w.enable(8);
        w.changed(at, 2, &fact(&[3, 1]));
        w.changed(road, 2, &fact(&[7, 1]));
        assert!(w.start());
        w.read(at, 0, Sym(3));
        w.read(road, 1, Sym(7));
        let mut reads = Vec::new();
        w.stop(&mut reads);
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
        let mut w = Watch::default();
        w.enable(8);
        w.changed(p, 3, &fact(&[4, 5, 6]));
        w.start();
        w.read_all(p);
        let mut reads = Vec::new();
        w.stop(&mut reads);
        w.changed(p, 3, &fact(&[1, 2, 3]));
        assert!(!w.unchanged(&reads));
    }

    #[test]
    fn an_arity_zero_fact_is_seen_by_a_test_of_it() {
        let p = PredId(5);
        let mut w = Watch::default();
        w.enable(8);
        w.changed(p, 0, &fact(&[]));
        w.start();
        w.read(p, 0, Sym::NONE);
        let mut reads = Vec::new();
        w.stop(&mut reads);
        w.changed(p, 0, &fact(&[]));
        assert!(!w.unchanged(&reads));
    }

    #[test]
    fn a_predicate_that_never_changed_is_not_noted_until_it_does() {
        let (road, at) = (PredId(1), PredId(0));
        let mut w = Watch::default();
        w.enable(8);
        w.changed(at, 2, &fact(&[3, 1]));
        w.start();
        w.read(road, 0, Sym(7));
        let mut reads = Vec::new();
        w.stop(&mut reads);
        assert_eq!(reads.len(), 1, "only the first-change slot: {reads:?}");
        w.changed(at, 2, &fact(&[3, 2]));
        assert!(w.unchanged(&reads), "a changing predicate it did not read");
        w.changed(road, 2, &fact(&[9, 8]));
        assert!(!w.unchanged(&reads), "the road map's first change");
    }

    #[test]
    fn nothing_is_noted_or_unchanged_while_off() {
        let w = Watch::default();
        assert!(!w.start());
        w.read(PredId(0), 0, Sym(1));
        assert!(w.noted.iter().all(|b| b.get() == 0));
        assert!(!w.unchanged(&[]));
    }

    #[test]
    fn every_read_is_stale_once_disabled() {
        let w = Watch::default();
        w.enable(8);
        w.start();
        let mut reads = Vec::new();
        w.stop(&mut reads);
        assert!(w.unchanged(&reads));
        w.disable();
        assert!(!w.unchanged(&reads));
        assert!(!w.start());
    }
}

//! Replaying one binding ([`Replay`]): its precondition's scans yield the facts the
//! binding implies and its tests pass, so the innermost point runs once, typed; the
//! wrappers evaluate fluents in a state or record what the precondition reads.

use std::borrow::Borrow;

use super::source::{Source, Term};
use crate::schema::{FunId, PredId};
use crate::state::{Fact, State};
use crate::symbol::Sym;
use crate::timing::Key;

/// One binding, replayed: every scan yields the single fact the binding implies and
/// every test passes.
pub struct Replay<'a> {
    row: &'a [Sym],
}

impl<'a> Replay<'a> {
    /// Replays the binding `row`.
    #[inline]
    pub fn new(row: &'a [Sym]) -> Self {
        Self { row }
    }
}

impl Source for Replay<'_> {
    #[inline]
    fn scan<'a>(&'a self, _: PredId, terms: &'a [Term]) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        std::iter::once(implied(self.row, terms))
    }

    #[inline]
    fn scan_all<'a>(
        &'a self,
        _: PredId,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        std::iter::once(implied(self.row, terms))
    }

    #[inline]
    fn scan_by<'a>(
        &'a self,
        _: PredId,
        _: usize,
        _: Sym,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        std::iter::once(implied(self.row, terms))
    }

    #[inline]
    fn holds(&self, _: PredId, _: &Fact) -> bool {
        true
    }

    #[inline]
    fn absent(&self, _: PredId, _: &Fact) -> bool {
        true
    }

    #[inline]
    fn none(&self, _: PredId, _: &[Term]) -> bool {
        true
    }

    #[inline]
    fn any(&self, _: PredId, _: &[Term]) -> bool {
        true
    }

    #[inline]
    fn compare(&self, _: Sym, _: Sym, _: bool) -> bool {
        true
    }
}

/// One binding, replayed in a state: scans yield the binding's facts and tests pass, as
/// for a [`Replay`], but fluents have their values (durations, numeric effects).
pub struct Evaluate<'a> {
    replay: Replay<'a>,
    state: &'a State,
}

impl<'a> Evaluate<'a> {
    /// Replays the binding `row` in `state`.
    #[inline]
    pub fn new(row: &'a [Sym], state: &'a State) -> Self {
        Self { replay: Replay::new(row), state }
    }
}

/// One binding, replayed to record what its precondition reads: each fact it tests or
/// matches, each predicate it tests for absence with `_`, each fluent it compares.
pub struct Reads<'a> {
    replay: Replay<'a>,
    keys: std::cell::RefCell<&'a mut Vec<Key>>,
}

impl<'a> Reads<'a> {
    /// Records the reads of binding `row` into `out` (appended).
    #[inline]
    pub fn new(row: &'a [Sym], out: &'a mut Vec<Key>) -> Self {
        Self { replay: Replay::new(row), keys: std::cell::RefCell::new(out) }
    }

    #[inline]
    fn seen(&self, key: Key) {
        self.keys.borrow_mut().push(key);
    }

    #[inline]
    fn fluent(&self, _: FunId, _: &Fact) -> f64 {
        f64::NAN
    }
}

impl Evaluate<'_> {
    #[inline]
    fn seen(&self, _: Key) {}

    #[inline]
    fn fluent(&self, fun: FunId, fact: &Fact) -> f64 {
        Source::value(self.state, fun, fact)
    }
}

/// `Source` for a wrapper of [`Replay`]: scans and tests as the replay, with the type's
/// own `fluent` values and its `seen` hook on each fact, predicate and fluent read, and
/// `$state` the state it evaluates in (if any).
macro_rules! replay_source {
    ($ty:ident, $state:expr) => {
        impl Source for $ty<'_> {
            #[inline]
            fn scan<'a>(
                &'a self,
                pred: PredId,
                terms: &'a [Term],
            ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
                let fact = implied(self.replay.row, terms);
                self.seen(Key::Fact(pred, fact));
                std::iter::once(fact)
            }

            #[inline]
            fn scan_all<'a>(
                &'a self,
                pred: PredId,
                terms: &'a [Term],
            ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
                self.scan(pred, terms)
            }

            #[inline]
            fn scan_by<'a>(
                &'a self,
                pred: PredId,
                _: usize,
                _: Sym,
                terms: &'a [Term],
            ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
                self.scan(pred, terms)
            }

            #[inline]
            fn holds(&self, pred: PredId, fact: &Fact) -> bool {
                self.seen(Key::Fact(pred, *fact));
                true
            }

            #[inline]
            fn absent(&self, pred: PredId, fact: &Fact) -> bool {
                self.seen(Key::Fact(pred, *fact));
                true
            }

            #[inline]
            fn none(&self, pred: PredId, _: &[Term]) -> bool {
                self.seen(Key::Any(pred));
                true
            }

            #[inline]
            fn any(&self, pred: PredId, _: &[Term]) -> bool {
                self.seen(Key::Any(pred));
                true
            }

            #[inline]
            fn compare(&self, _: Sym, _: Sym, _: bool) -> bool {
                true
            }

            #[inline]
            fn value(&self, fun: FunId, fact: &Fact) -> f64 {
                self.seen(Key::Value(fun, *fact));
                self.fluent(fun, fact)
            }

            #[inline]
            fn state(&self) -> Option<&State> {
                let state: fn(&Self) -> Option<&State> = $state;
                state(self)
            }
        }
    };
}

replay_source!(Evaluate, |s| Some(s.state));
replay_source!(Reads, |_s| None);

/// The fact a binding `row` implies for `terms`.
#[inline]
fn implied(row: &[Sym], terms: &[Term]) -> Fact {
    let mut fact = Fact::new(&[]);
    for (pos, t) in terms.iter().enumerate() {
        fact.0[pos] = match *t {
            Term::Bound(s) => s,
            Term::Bind(slot) => row.get(slot).copied().unwrap_or(Sym::NONE),
            Term::Same(other) => fact.0[other],
            Term::Any => Sym::NONE,
        };
    }
    fact
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsl::source::matches;

    #[test]
    fn replay_implies_the_binding_fact() {
        let row = [Sym(1), Sym(2), Sym(7)];
        let f = implied(&row, &[Term::Bound(Sym(1)), Term::Bind(2), Term::Same(1), Term::Any]);
        assert_eq!(&f.0[..4], &[Sym(1), Sym(7), Sym(7), Sym::NONE]);
        assert!(matches(&f, &[Term::Bound(Sym(1)), Term::Bind(2), Term::Same(1)]));
        assert!(!matches(&f, &[Term::Bound(Sym(2))]));
    }
}

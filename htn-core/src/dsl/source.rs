//! Where a generated precondition function reads facts ([`Source`]): the state when
//! matching, a probe of it when explaining a dead end, a replay of one binding otherwise.

use std::borrow::Borrow;
use std::cell::Cell;

use crate::schema::{FunId, ObjectType, PredId};
use crate::state::{Fact, State};
use crate::symbol::Sym;

/// What a precondition literal says of one argument position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// Bound to this object by a parameter or an earlier literal.
    Bound(Sym),
    /// A new variable, binding slot `.0` of the binding row.
    Bind(usize),
    /// A new variable already bound at position `.0` of this literal.
    Same(usize),
    /// `_`: any object.
    Any,
}

#[inline]
pub(super) fn matches(fact: &Fact, terms: &[Term]) -> bool {
    terms.iter().enumerate().all(|(pos, t)| match *t {
        Term::Bound(s) => fact.0[pos] == s,
        Term::Same(other) => fact.0[pos] == fact.0[other],
        Term::Bind(_) | Term::Any => true,
    })
}

enum Either<A, B> {
    Left(A),
    Right(B),
}

impl<T, A: Iterator<Item = T>, B: Iterator<Item = T>> Iterator for Either<A, B> {
    type Item = T;

    #[inline]
    fn next(&mut self) -> Option<T> {
        match self {
            Either::Left(a) => a.next(),
            Either::Right(b) => b.next(),
        }
    }
}

/// Where a generated precondition function reads facts: the [`State`] when matching,
/// a [`Replay`](super::Replay) of one binding otherwise.
pub trait Source {
    /// The facts of `pred` matching `terms`.
    fn scan<'a>(
        &'a self,
        pred: PredId,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a;
    /// The facts of `pred` matching `terms`, where no term is bound or repeated: every
    /// fact of the predicate.
    fn scan_all<'a>(
        &'a self,
        pred: PredId,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a;
    /// The facts of `pred` matching `terms`, where the only bound term is `value` at
    /// `pos` and none is repeated: one index bucket, unfiltered.
    fn scan_by<'a>(
        &'a self,
        pred: PredId,
        pos: usize,
        value: Sym,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a;
    /// Whether the ground `fact` of `pred` holds (positive literal).
    fn holds(&self, pred: PredId, fact: &Fact) -> bool;
    /// Whether the ground `fact` of `pred` does not hold (negative literal).
    fn absent(&self, pred: PredId, fact: &Fact) -> bool;
    /// Whether no fact of `pred` matches `terms` (negative literal with `_`).
    fn none(&self, pred: PredId, terms: &[Term]) -> bool;
    /// Whether some fact of `pred` matches `terms` (positive literal binding nothing new,
    /// with `_`: tested once, not enumerated).
    fn any(&self, pred: PredId, terms: &[Term]) -> bool;
    /// Whether two objects are the same (`eq`) or differ (`!eq`).
    fn compare(&self, a: Sym, b: Sym, eq: bool) -> bool;
    /// The first `depth` literals hold together for the current partial binding (called
    /// on entering each literal's body). A no-op except for a [`Probe`].
    #[inline(always)]
    fn reached(&self, _depth: usize) {}
    /// The value of fluent `fun` at `fact` (NaN if undefined, or when replaying a binding
    /// without a state: then no comparison holds, and [`Source::test`] passes anyway).
    #[inline(always)]
    fn value(&self, _fun: FunId, _fact: &Fact) -> f64 {
        f64::NAN
    }
    /// Whether a numeric comparison that evaluated to `holds` passes: itself when
    /// matching against a state; always when replaying a binding already matched.
    #[inline(always)]
    fn test(&self, _holds: bool) -> bool {
        true
    }
    /// Whether a condition that binds nothing outside itself (`or(..)`, `forall(..)`,
    /// `exists(..)`, `imply(..)`, a negated one) holds: `test` run against the state
    /// when matching or probing; when replaying a binding already matched, it passes
    /// without running (its own variables are in no binding row).
    #[inline(always)]
    fn check(&self, _test: impl FnOnce() -> bool) -> bool {
        true
    }
    /// The objects of type `ty`, subtypes' included, which a quantifier ranges over
    /// (only called from [`Source::check`]'s test, so a replay has none).
    #[inline(always)]
    fn objects(&self, _ty: ObjectType) -> &[Sym] {
        &[]
    }
    /// The state a binding is evaluated in, if any ([`Evaluate`](super::Evaluate)'s):
    /// what conditional and universal effects read.
    #[inline(always)]
    fn state(&self) -> Option<&State> {
        None
    }
}

impl Source for State {
    #[inline]
    fn scan<'a>(
        &'a self,
        pred: PredId,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        // The smallest index bucket among the bound arguments (every bucket is sorted,
        // so the matches come in the same order whichever is filtered), or every fact of
        // the predicate. The first bound one scanned all of a rover's `next_hop` facts
        // to find the one of a (from, to) pair.
        let smallest = terms
            .iter()
            .enumerate()
            .filter_map(|(pos, t)| match *t {
                Term::Bound(s) => Some(self.with_arg(pred, pos, s)),
                _ => None,
            })
            .min_by_key(|bucket| bucket.len());
        let facts = match smallest {
            Some(bucket) => Either::Left(bucket.iter()),
            None => Either::Right(self.facts(pred)),
        };
        facts.filter(move |f| matches(f, terms))
    }

    #[inline]
    fn scan_all<'a>(
        &'a self,
        pred: PredId,
        _: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        self.facts(pred)
    }

    #[inline]
    fn scan_by<'a>(
        &'a self,
        pred: PredId,
        pos: usize,
        value: Sym,
        _: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        self.with_arg(pred, pos, value).iter()
    }

    #[inline(always)]
    fn holds(&self, pred: PredId, fact: &Fact) -> bool {
        self.holds_fact(pred, fact)
    }

    #[inline(always)]
    fn absent(&self, pred: PredId, fact: &Fact) -> bool {
        !self.holds_fact(pred, fact)
    }

    #[inline]
    fn none(&self, pred: PredId, terms: &[Term]) -> bool {
        self.scan(pred, terms).next().is_none()
    }

    #[inline]
    fn any(&self, pred: PredId, terms: &[Term]) -> bool {
        self.scan(pred, terms).next().is_some()
    }

    #[inline]
    fn compare(&self, a: Sym, b: Sym, eq: bool) -> bool {
        (a == b) == eq
    }

    #[inline]
    fn value(&self, fun: FunId, fact: &Fact) -> f64 {
        self.value_of(fun, fact).unwrap_or(f64::NAN)
    }

    #[inline]
    fn test(&self, holds: bool) -> bool {
        holds
    }

    #[inline(always)]
    fn check(&self, test: impl FnOnce() -> bool) -> bool {
        test()
    }

    #[inline(always)]
    fn objects(&self, ty: ObjectType) -> &[Sym] {
        self.objects_of(ty)
    }
}

/// The state, probed for a precondition that has no binding: matches like the [`State`]
/// and records how many leading literals some partial binding satisfied (the
/// [`DiagnoseFn`](crate::task::DiagnoseFn) of generated code). Used only to explain a dead
/// end; matching itself never goes through it.
pub struct Probe<'a> {
    state: &'a State,
    depth: Cell<usize>,
}

impl<'a> Probe<'a> {
    /// Probes `state`.
    #[inline]
    pub fn new(state: &'a State) -> Self {
        Self { state, depth: Cell::new(0) }
    }

    /// The most leading literals satisfied together so far.
    #[inline]
    pub fn depth(&self) -> usize {
        self.depth.get()
    }
}

/// Methods of [`Source`] that a [`Probe`] answers as its state does: each calls the
/// state's own, written once here rather than once per method.
macro_rules! as_the_state {
    (scans: $($scan:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[inline]
        fn $scan<'a>(
            &'a self,
            pred: PredId,
            $($arg: $ty,)*
            terms: &'a [Term],
        ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
            Source::$scan(self.state, pred, $($arg,)* terms)
        }
    )*};
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {$(
        #[inline]
        fn $name(&self, $($arg: $ty),*) -> $ret {
            Source::$name(self.state, $($arg),*)
        }
    )*};
}

impl Source for Probe<'_> {
    as_the_state!(scans: scan(); scan_all(); scan_by(pos: usize, value: Sym););
    as_the_state!(
        holds(pred: PredId, fact: &Fact) -> bool;
        absent(pred: PredId, fact: &Fact) -> bool;
        none(pred: PredId, terms: &[Term]) -> bool;
        any(pred: PredId, terms: &[Term]) -> bool;
        value(fun: FunId, fact: &Fact) -> f64;
    );

    #[inline]
    fn compare(&self, a: Sym, b: Sym, eq: bool) -> bool {
        (a == b) == eq
    }

    #[inline]
    fn reached(&self, depth: usize) {
        if depth > self.depth.get() {
            self.depth.set(depth);
        }
    }

    #[inline]
    fn test(&self, holds: bool) -> bool {
        holds
    }

    #[inline]
    fn check(&self, test: impl FnOnce() -> bool) -> bool {
        test()
    }

    #[inline]
    fn objects(&self, ty: ObjectType) -> &[Sym] {
        self.state.objects_of(ty)
    }
}

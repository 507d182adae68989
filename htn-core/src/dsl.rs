//! Support for the code the domain language generates. Not a stable API.
//!
//! `operator!` and `method!` compile each precondition into *one* generic function: nested
//! loops over the [`State`]'s indexes that bind the precondition's variables left to
//! right, with the typed effects, constraints and subtasks at the innermost point. That
//! function is generic over where it reads facts ([`Source`]) and what it writes at its
//! innermost point ([`Sink`]):
//!
//! - matching (the [`BindingsFn`](crate::task::BindingsFn)): the source is the [`State`]
//!   (`with_arg` on the first bound argument, `holds_fact` when every argument is bound)
//!   and the sink the [`Bindings`], which records each binding;
//! - replaying one binding (effects, attitude, behaviour, subtasks, order key): the source
//!   is a [`Replay`], whose scans yield the single fact the binding implies and whose
//!   tests pass, so the innermost point runs once with the binding's variables, typed;
//!   the sink is [`Effects`], [`Attitude`], [`Behaviour`], a [`NetworkBuilder`] or an
//!   order key;
//! - explaining a precondition without binding (the
//!   [`DiagnoseFn`](crate::task::DiagnoseFn), run only when the search records a new
//!   deepest dead end): the source is a [`Probe`] of the state, which matches like the
//!   state and counts how many leading literals some partial binding satisfied (each
//!   literal's body calls [`Source::reached`], a no-op for the other sources), and the
//!   sink [`Discard`].
//!
//! Writing each user token once, in one function, lets rustc check the whole operator
//! with one set of types and report every mistake once, at the user's span.

use std::borrow::Borrow;
use std::cell::Cell;

use crate::network::NetworkBuilder;
use crate::object::{Atom, Fluent, HasHeading, HasMaxSpeed, HasPosition, HasSpeed, Object, Robot};
use crate::request::Constraints;
use crate::schedule::Key;
use crate::schema::{FunId, ObjectType, PredId};
use crate::state::{Fact, State};
use crate::symbol::Sym;
use crate::task::{Bindings, Effects};

use crate::vocabulary::{Property, PropertyRef, Quantity};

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
fn matches(fact: &Fact, terms: &[Term]) -> bool {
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
/// a [`Replay`] of one binding otherwise.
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
}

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

impl Source for Probe<'_> {
    #[inline]
    fn scan<'a>(
        &'a self,
        pred: PredId,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        Source::scan(self.state, pred, terms)
    }

    #[inline]
    fn scan_all<'a>(
        &'a self,
        pred: PredId,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        Source::scan_all(self.state, pred, terms)
    }

    #[inline]
    fn scan_by<'a>(
        &'a self,
        pred: PredId,
        pos: usize,
        value: Sym,
        terms: &'a [Term],
    ) -> impl Iterator<Item = impl Borrow<Fact> + 'a> + 'a {
        Source::scan_by(self.state, pred, pos, value, terms)
    }

    #[inline]
    fn holds(&self, pred: PredId, fact: &Fact) -> bool {
        Source::holds(self.state, pred, fact)
    }

    #[inline]
    fn absent(&self, pred: PredId, fact: &Fact) -> bool {
        Source::absent(self.state, pred, fact)
    }

    #[inline]
    fn none(&self, pred: PredId, terms: &[Term]) -> bool {
        Source::none(self.state, pred, terms)
    }

    #[inline]
    fn any(&self, pred: PredId, terms: &[Term]) -> bool {
        Source::any(self.state, pred, terms)
    }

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
    fn value(&self, fun: FunId, fact: &Fact) -> f64 {
        Source::value(self.state, fun, fact)
    }

    #[inline]
    fn test(&self, holds: bool) -> bool {
        holds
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
/// own `fluent` values and its `seen` hook on each fact, predicate and fluent read.
macro_rules! replay_source {
    ($ty:ident) => {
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
        }
    };
}

replay_source!(Evaluate);
replay_source!(Reads);

/// A sink that keeps nothing (probing).
pub struct Discard;

impl Sink for Discard {}

/// What a generated precondition function writes at its innermost point.
pub trait Sink {
    /// Records a binding (matching).
    #[inline]
    fn push(&mut self, _row: &[Sym]) {}
    /// The effects being replayed.
    #[inline]
    fn effects(&mut self) -> Option<&mut Effects> {
        None
    }
    /// The attitude constraints being replayed.
    #[inline]
    fn attitude(&mut self) -> Option<&mut Constraints> {
        None
    }
    /// The behaviour constraints being replayed.
    #[inline]
    fn behaviour(&mut self) -> Option<&mut Constraints> {
        None
    }
    /// The subtasks being replayed.
    #[inline]
    fn subtasks(&mut self) -> Option<&mut NetworkBuilder> {
        None
    }
    /// The order key being replayed.
    #[inline]
    fn order_by(&mut self) -> Option<&mut Option<Quantity>> {
        None
    }
    /// The numeric effects being evaluated.
    #[inline]
    fn numeric(&mut self) -> Option<&mut Effects> {
        None
    }
    /// The duration being evaluated.
    #[inline]
    fn duration(&mut self) -> Option<&mut f64> {
        None
    }
}

/// The numeric effects of a binding, evaluated in a state.
pub struct Numeric<'a>(pub &'a mut Effects);

impl Sink for Numeric<'_> {
    #[inline]
    fn numeric(&mut self) -> Option<&mut Effects> {
        Some(self.0)
    }
}

/// The duration of a binding, evaluated in a state.
pub struct DurationOf(pub f64);

impl Sink for DurationOf {
    #[inline]
    fn duration(&mut self) -> Option<&mut f64> {
        Some(&mut self.0)
    }
}

/// The id and fact of a typed fluent (names the user's fluent once, checks it is one).
#[inline(always)]
pub fn fluent<F: Fluent>(f: &F) -> (FunId, Fact) {
    (F::ID, f.fact())
}

/// Sets a typed fluent to `value` among numeric effects.
#[inline(always)]
pub fn assign<F: Fluent>(effects: &mut Effects, f: &F, value: f64) {
    effects.assign.push((F::ID, f.fact(), value));
}

/// The value of a typed fluent in the source.
#[inline(always)]
pub fn value<S: Source + ?Sized, F: Fluent>(source: &S, f: &F) -> f64 {
    source.value(F::ID, &f.fact())
}

impl Sink for Bindings {
    #[inline]
    fn push(&mut self, row: &[Sym]) {
        Bindings::push(self, row);
    }
}

impl Sink for Effects {
    #[inline]
    fn effects(&mut self) -> Option<&mut Effects> {
        Some(self)
    }
}

impl Sink for NetworkBuilder {
    #[inline]
    fn subtasks(&mut self) -> Option<&mut NetworkBuilder> {
        Some(self)
    }
}

impl Sink for Option<Quantity> {
    #[inline]
    fn order_by(&mut self) -> Option<&mut Option<Quantity>> {
        Some(self)
    }
}

/// The attitude constraints of a binding.
pub struct Attitude<'a>(pub &'a mut Constraints);

impl Sink for Attitude<'_> {
    #[inline]
    fn attitude(&mut self) -> Option<&mut Constraints> {
        Some(self.0)
    }
}

/// The behaviour constraints of a binding.
pub struct Behaviour<'a>(pub &'a mut Constraints);

impl Sink for Behaviour<'_> {
    #[inline]
    fn behaviour(&mut self) -> Option<&mut Constraints> {
        Some(self.0)
    }
}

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

/// The fact the closure of a literal is first called with, to learn its predicate.
pub static NO_FACT: Fact = Fact([Sym::NONE; crate::state::MAX_ARITY]);

/// The fact a scan yields, by reference.
#[inline(always)]
pub fn fact<F: Borrow<Fact>>(f: &F) -> &Fact {
    f.borrow()
}

/// The predicate of a typed atom (names the user's predicate once, checks it is one).
#[inline(always)]
pub fn id<A: Atom>(_: &A) -> PredId {
    A::ID
}

/// The predicate and fact of a typed ground atom.
#[inline(always)]
pub fn ground<A: Atom>(atom: &A) -> (PredId, Fact) {
    (A::ID, atom.fact())
}

/// The symbols of two objects of one type (`a == b`, `a != b`).
#[inline(always)]
pub fn pair<T: Object>(a: T, b: T) -> (Sym, Sym) {
    (a.sym(), b.sym())
}

/// `x.sym()`, for any object (trait call: no method lookup on inferred types).
#[inline(always)]
pub fn sym<T: Object>(x: T) -> Sym {
    x.sym()
}

/// The object `sym`, of the type inference asks for.
#[inline(always)]
pub fn obj<T: Object>(sym: Sym) -> T {
    T::from_sym(sym)
}

/// `x.pos`.
#[inline(always)]
pub fn pos<T: HasPosition>(x: T) -> PropertyRef {
    PropertyRef::new(x.sym(), Property::Position)
}

/// `x.heading`.
#[inline(always)]
pub fn heading<T: HasHeading>(x: T) -> PropertyRef {
    PropertyRef::new(x.sym(), Property::Heading)
}

/// `x.speed`.
#[inline(always)]
pub fn speed<T: HasSpeed>(x: T) -> PropertyRef {
    PropertyRef::new(x.sym(), Property::Speed)
}

/// `x.max_speed`.
#[inline(always)]
pub fn max_speed<T: HasMaxSpeed>(x: T) -> PropertyRef {
    PropertyRef::new(x.sym(), Property::MaxSpeed)
}

/// Checks that the operator's agent is a robot.
#[inline(always)]
pub fn agent<T: Robot>(_: T) {}

/// Checks that an object type of a domain is one.
pub const fn object_type<T: Object>() -> ObjectType {
    T::TYPE
}

macro_rules! param_types {
    ($($name:ident: $n:literal ($($t:ident),*);)*) => {$(
        /// The object types of a typed task's parameters, from its constructor.
        pub const fn $name<$($t: Object,)* R>(_: &impl Fn($($t),*) -> R) -> [ObjectType; $n] {
            [$($t::TYPE),*]
        }
    )*};
}

param_types! {
    params0: 0 ();
    params1: 1 (A);
    params2: 2 (A, B);
    params3: 3 (A, B, C);
    params4: 4 (A, B, C, D);
    params5: 5 (A, B, C, D, E);
    params6: 6 (A, B, C, D, E, F);
    params7: 7 (A, B, C, D, E, F, G);
    params8: 8 (A, B, C, D, E, F, G, H);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replay_implies_the_binding_fact() {
        let row = [Sym(1), Sym(2), Sym(7)];
        let f = implied(&row, &[Term::Bound(Sym(1)), Term::Bind(2), Term::Same(1), Term::Any]);
        assert_eq!(&f.0[..4], &[Sym(1), Sym(7), Sym(7), Sym::NONE]);
        assert!(matches(&f, &[Term::Bound(Sym(1)), Term::Bind(2), Term::Same(1)]));
        assert!(!matches(&f, &[Term::Bound(Sym(2))]));
    }
}

//! Support for the code the domain language generates. Not a stable API.
//!
//! `operator!` and `method!` compile each precondition into *one* generic function: nested
//! loops over the [`State`](crate::State)'s indexes that bind the precondition's variables left to
//! right, with the typed effects, constraints and subtasks at the innermost point. That
//! function is generic over where it reads facts ([`Source`]) and what it writes at its
//! innermost point ([`Sink`]):
//!
//! - matching (the [`BindingsFn`](crate::task::BindingsFn)): the source is the [`State`](crate::State)
//!   (`with_arg` on the first bound argument, `holds_fact` when every argument is bound)
//!   and the sink the [`Bindings`](crate::Bindings), which records each binding;
//! - replaying one binding (effects, attitude, behaviour, subtasks, order key): the source
//!   is a [`Replay`], whose scans yield the single fact the binding implies and whose
//!   tests pass, so the innermost point runs once with the binding's variables, typed;
//!   the sink is [`Effects`], [`Attitude`], [`Behaviour`], a [`NetworkBuilder`](crate::NetworkBuilder) or an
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

mod replay;
mod sink;
mod source;

use std::borrow::Borrow;

pub use replay::{Evaluate, Reads, Replay};
pub use sink::{Attitude, Behaviour, Discard, DurationOf, Numeric, Sink};
pub use source::{Probe, Source, Term};

use crate::object::{Atom, Fluent, HasHeading, HasMaxSpeed, HasPosition, HasSpeed, IsA, Object, Robot};
use crate::schema::{FunId, ObjectType, PredId};
use crate::state::Fact;
use crate::symbol::Sym;
use crate::task::Effects;
use crate::vocabulary::{Property, PropertyRef};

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

/// `x` where its type or a supertype is expected (an argument of a predicate, a
/// fluent or a task): the type expected is the one inference asks for, and `T` must be
/// it or one of its subtypes.
#[inline(always)]
pub fn up<T: IsA<U>, U: Object>(x: T) -> U {
    U::from_sym(x.sym())
}

/// The object `sym`, of the type inference asks for.
#[inline(always)]
pub fn obj<T: Object>(sym: Sym) -> T {
    T::from_sym(sym)
}

/// `forall(x: T, test)`: whether `test` holds of every object of type `T` (subtypes'
/// included) in the source.
#[inline(always)]
pub fn forall<S: Source + ?Sized, T: Object>(source: &S, mut test: impl FnMut(T) -> bool) -> bool {
    source.objects(T::TYPE).iter().all(|&o| test(T::from_sym(o)))
}

/// `exists(x: T, test)`: whether `test` holds of some object of type `T` (subtypes'
/// included) in the source.
#[inline(always)]
pub fn exists<S: Source + ?Sized, T: Object>(source: &S, mut test: impl FnMut(T) -> bool) -> bool {
    source.objects(T::TYPE).iter().any(|&o| test(T::from_sym(o)))
}

/// `forall(x: T) { .. }` in effects: `body` for every object of type `T` (subtypes'
/// included) in the source.
#[inline(always)]
pub fn each<S: Source + ?Sized, T: Object>(source: &S, mut body: impl FnMut(T)) {
    for &o in source.objects(T::TYPE) {
        body(T::from_sym(o));
    }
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
    // HDDL tasks and methods take more (Woodworking's 12, Minecraft's 10).
    params9: 9 (A, B, C, D, E, F, G, H, I);
    params10: 10 (A, B, C, D, E, F, G, H, I, J);
    params11: 11 (A, B, C, D, E, F, G, H, I, J, K);
    params12: 12 (A, B, C, D, E, F, G, H, I, J, K, L);
    params13: 13 (A, B, C, D, E, F, G, H, I, J, K, L, M);
    params14: 14 (A, B, C, D, E, F, G, H, I, J, K, L, M, N);
    params15: 15 (A, B, C, D, E, F, G, H, I, J, K, L, M, N, O);
    params16: 16 (A, B, C, D, E, F, G, H, I, J, K, L, M, N, O, P);
}

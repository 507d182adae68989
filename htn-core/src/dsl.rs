//! Support for the code the domain language generates. Not a stable API.
//!
//! `operator!` and `method!` compile each precondition into *one* generic function: nested
//! loops over the [`State`]'s indexes that bind the precondition's variables left to
//! right, with the typed effects, constraints and subtasks at the innermost point. That
//! function runs in several passes ([`Pass`]):
//!
//! - [`Match`]: enumerate the bindings ([`BindingsFn`](crate::task::BindingsFn)); scans
//!   read the state, the innermost point pushes a binding;
//! - the replay passes ([`ReplayEffects`], [`ReplayAttitude`], ...): given one binding,
//!   every scan yields the single fact that binding implies and every test passes, so
//!   the innermost point runs once with the binding's variables, typed, and writes the
//!   effects, constraints, subtasks or order key.
//!
//! Writing each user token once, in one function, lets rustc check the whole operator
//! with one set of types and report every mistake once, at the user's span.

use crate::network::NetworkBuilder;
use crate::object::{Atom, HasHeading, HasMaxSpeed, HasPosition, HasSpeed, Object, Robot};
use crate::request::Constraints;
use crate::schema::{ObjectType, PredId};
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

/// One run of a generated precondition function.
pub trait Pass {
    /// The facts of `pred` matching `terms`.
    fn scan<'a>(&'a self, pred: PredId, terms: &'a [Term]) -> impl Iterator<Item = Fact> + 'a;
    /// Whether the ground `fact` of `pred` holds (positive literal).
    fn holds(&self, pred: PredId, fact: &Fact) -> bool;
    /// Whether the ground `fact` of `pred` does not hold (negative literal).
    fn absent(&self, pred: PredId, fact: &Fact) -> bool;
    /// Whether no fact of `pred` matches `terms` (negative literal with `_`).
    fn none(&self, pred: PredId, terms: &[Term]) -> bool;
    /// Whether two objects differ (`a != b`).
    fn differ(&self, a: Sym, b: Sym) -> bool;
    /// Whether two objects are the same (`a == b`).
    fn same(&self, a: Sym, b: Sym) -> bool;
    /// At the innermost point, matching: records the binding.
    #[inline]
    fn push(&mut self, _row: &[Sym]) {}
    /// At the innermost point, replaying the effects.
    #[inline]
    fn effects(&mut self) -> Option<&mut Effects> {
        None
    }
    /// At the innermost point, replaying the attitude constraints.
    #[inline]
    fn attitude(&mut self) -> Option<&mut Constraints> {
        None
    }
    /// At the innermost point, replaying the behaviour constraints.
    #[inline]
    fn behaviour(&mut self) -> Option<&mut Constraints> {
        None
    }
    /// At the innermost point, replaying the subtasks.
    #[inline]
    fn subtasks(&mut self) -> Option<&mut NetworkBuilder> {
        None
    }
    /// At the innermost point, replaying the order key.
    #[inline]
    fn order_by(&mut self) -> Option<&mut Option<Quantity>> {
        None
    }
}

/// The matching pass: bindings from the state.
pub struct Match<'a> {
    state: &'a State,
    out: &'a mut Bindings,
}

impl<'a> Match<'a> {
    /// Matches against `state`, into `out`.
    #[inline]
    pub fn new(state: &'a State, out: &'a mut Bindings) -> Self {
        Self { state, out }
    }
}

impl Pass for Match<'_> {
    #[inline]
    fn scan<'a>(&'a self, pred: PredId, terms: &'a [Term]) -> impl Iterator<Item = Fact> + 'a {
        // The index of the first bound argument, or every fact of the predicate.
        let first = terms.iter().enumerate().find_map(|(pos, t)| match *t {
            Term::Bound(s) => Some((pos, s)),
            _ => None,
        });
        let facts = match first {
            Some((pos, s)) => Either::Left(self.state.with_arg(pred, pos, s).iter()),
            None => Either::Right(self.state.facts(pred)),
        };
        facts.filter(move |f| matches(f, terms)).copied()
    }

    #[inline]
    fn holds(&self, pred: PredId, fact: &Fact) -> bool {
        self.state.holds_fact(pred, fact)
    }

    #[inline]
    fn absent(&self, pred: PredId, fact: &Fact) -> bool {
        !self.state.holds_fact(pred, fact)
    }

    #[inline]
    fn none(&self, pred: PredId, terms: &[Term]) -> bool {
        self.scan(pred, terms).next().is_none()
    }

    #[inline]
    fn differ(&self, a: Sym, b: Sym) -> bool {
        a != b
    }

    #[inline]
    fn same(&self, a: Sym, b: Sym) -> bool {
        a == b
    }

    #[inline]
    fn push(&mut self, row: &[Sym]) {
        self.out.push(row);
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

macro_rules! replay {
    ($(#[$doc:meta])* $name:ident, $out:ty, $method:ident) => {
        $(#[$doc])*
        pub struct $name<'a> {
            row: &'a [Sym],
            out: &'a mut $out,
        }

        impl<'a> $name<'a> {
            /// Replays the binding `row`, writing into `out`.
            #[inline]
            pub fn new(row: &'a [Sym], out: &'a mut $out) -> Self {
                Self { row, out }
            }
        }

        impl Pass for $name<'_> {
            #[inline]
            fn scan<'a>(&'a self, _: PredId, terms: &'a [Term]) -> impl Iterator<Item = Fact> + 'a {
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
            fn differ(&self, _: Sym, _: Sym) -> bool {
                true
            }
            #[inline]
            fn same(&self, _: Sym, _: Sym) -> bool {
                true
            }
            #[inline]
            fn $method(&mut self) -> Option<&mut $out> {
                Some(self.out)
            }
        }
    };
}

replay!(
    /// Replays a binding for its effects.
    ReplayEffects, Effects, effects
);
replay!(
    /// Replays a binding for its attitude constraints.
    ReplayAttitude, Constraints, attitude
);
replay!(
    /// Replays a binding for its behaviour constraints.
    ReplayBehaviour, Constraints, behaviour
);
replay!(
    /// Replays a binding for its subtasks.
    ReplaySubtasks, NetworkBuilder, subtasks
);
replay!(
    /// Replays a binding for its order key.
    ReplayOrder, Option<Quantity>, order_by
);

/// The predicate of the atoms a literal's closure builds (names the predicate once).
#[inline(always)]
pub fn pred_of<A: Atom, T>(_: &impl Fn(Fact) -> (A, T)) -> PredId {
    A::ID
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

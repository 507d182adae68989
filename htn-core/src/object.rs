//! Typed objects, atoms and tasks: the Rust items the domain language generates.
//!
//! `domain!` turns each object type into a newtype over [`Sym`] implementing [`Object`],
//! each predicate into a tuple struct implementing [`Atom`] (`at(r, w)` is a typed fact),
//! and `operator!` / `method!` turn each task into a tuple struct implementing
//! [`TypedTask`] (`deliver(p, dest)` is a typed task). Because they are ordinary Rust
//! items, the compiler checks names, arities and argument types wherever they are used,
//! and problems can be built without strings:
//!
//! ```ignore
//! let r1 = problem.add_object::<Robot>("r1")?;
//! problem.add_fact(free(r1))?;
//! problem.add_task(deliver(p1, b))?;
//! ```
//!
//! The concept traits ([`HasPosition`], [`HasHeading`], [`HasSpeed`], [`HasMaxSpeed`],
//! [`Robot`]) say which properties an object type has, so that `o.heading` of a zone is a
//! compile error in an operator's geometric preconditions.

use std::fmt::Debug;
use std::hash::Hash;

use crate::error::ProblemError;
use crate::network::{Network, NetworkBuilder};
use crate::problem::ProblemBuilder;
use crate::schema::{FunId, ObjectType, PredId};
use crate::state::{Fact, State};
use crate::symbol::Sym;
use crate::task::{Args, Effects, Task, TaskDef};
use crate::vocabulary::Concept;

/// An object type of a domain: a typed handle on a problem's [`Sym`].
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not an object type of a domain",
    label = "expected a type declared in the `types` of `domain!`"
)]
pub trait Object: Copy + Eq + Ord + Hash + Debug + 'static {
    /// The type's id in its schema.
    const TYPE: ObjectType;
    /// The type's name, as problems spell it.
    const NAME: &'static str;
    /// The geometric concept of the type's objects, if any.
    const CONCEPT: Option<Concept>;

    /// The object `sym`, taken to be of this type (unchecked: the search only gives
    /// generated code symbols of the right type).
    fn from_sym(sym: Sym) -> Self;

    /// The object's symbol.
    fn sym(self) -> Sym;
}

/// `Self` is `T` or a subtype of it (`Rover: Vehicle` in `domain!`'s types): an object
/// of `Self` may stand where a `T` is expected, in a predicate, a fluent or a task.
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not a `{T}`",
    label = "expected a `{T}` (or an object of one of its subtypes), found a `{Self}`",
    note = "a subtype is declared in `domain!`'s types: `Rover: Vehicle`"
)]
pub trait IsA<T: Object>: Object {}

impl<T: Object> IsA<T> for T {}

/// A typed ground atom: a predicate applied to typed objects (`at(r1, w3)`).
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not a predicate",
    label = "expected a predicate declared in the `predicates` of `domain!`",
    note = "preconditions and effects are predicates; operators and methods go in a method's `tasks`"
)]
pub trait Atom: Copy {
    /// The predicate's id in its schema.
    const ID: PredId;
    /// The predicate's name.
    const NAME: &'static str;
    /// The predicate's number of arguments.
    const ARITY: usize;

    /// The atom's arguments as a fact.
    fn fact(&self) -> Fact;

    /// [`Atom::ID`], from a value.
    #[inline]
    fn id(&self) -> PredId {
        Self::ID
    }
}

/// A typed numeric fluent applied to typed objects (`energy(r)`): what `domain!` writes
/// for each entry of `functions:`.
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not a numeric fluent",
    label = "not declared in the domain's `functions:`",
    note = "numeric expressions (comparisons, `increase`, `decrease`, `assign`, `duration:`) read fluents declared in `functions: {{ .. }}`"
)]
pub trait Fluent: Copy {
    /// The fluent's id in its domain.
    const ID: FunId;
    /// The fluent's name.
    const NAME: &'static str;
    /// The fluent's arguments as a fact.
    fn fact(&self) -> Fact;
}

/// A typed task: an operator or method applied to typed objects (`deliver(p1, b)`).
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not an operator or a method",
    label = "expected a task defined with `operator!` or `method!`",
    note = "a method's `tasks` and a domain's `tasks` list operators and methods; predicates go in `pre`, `add` and `del`"
)]
pub trait TypedTask {
    /// The task's compiled definition.
    const DEF: &'static TaskDef;

    /// The task's arguments.
    fn args(&self) -> Args;

    /// The untyped task.
    fn task(&self) -> Task {
        Task { def: Self::DEF, args: self.args() }
    }
}

/// Objects with a position (`x.pos`): every robot, place and zone.
#[diagnostic::on_unimplemented(
    message = "`{Self}` has no property `pos`",
    label = "`{Self}` has no geometric concept",
    note = "give the type a concept in `domain!` (`{Self}: robot`, `{Self}: place` or `{Self}: zone`) to use its position"
)]
pub trait HasPosition: Object {}

/// Objects with a heading (`x.heading`): robots.
#[diagnostic::on_unimplemented(
    message = "`{Self}` has no property `heading`",
    label = "not a robot: only robots have a heading",
    note = "places and zones have only `pos`; robots have `pos`, `heading`, `speed` and `max_speed`"
)]
pub trait HasHeading: Object {}

/// Objects with a speed (`x.speed`): robots.
#[diagnostic::on_unimplemented(
    message = "`{Self}` has no property `speed`",
    label = "not a robot: only robots have a speed",
    note = "places and zones have only `pos`; robots have `pos`, `heading`, `speed` and `max_speed`"
)]
pub trait HasSpeed: Object {}

/// Objects with a maximum speed (`x.max_speed`): robots.
#[diagnostic::on_unimplemented(
    message = "`{Self}` has no property `max_speed`",
    label = "not a robot: only robots have a maximum speed",
    note = "places and zones have only `pos`; robots have `pos`, `heading`, `speed` and `max_speed`"
)]
pub trait HasMaxSpeed: Object {}

/// Robots: the objects that move, the agents of geometric operators.
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not a robot, so it cannot be the agent of a geometric operator",
    label = "the agent (the object that moves) must be of a `robot` type",
    note = "declare the type as `{Self}: robot` in `domain!`, or name another parameter with `agent:`"
)]
pub trait Robot: HasPosition + HasHeading + HasSpeed + HasMaxSpeed {}

impl ProblemBuilder {
    /// Declares an object of the typed object type `T`.
    pub fn add_object<T: Object>(&mut self, name: &str) -> Result<T, ProblemError> {
        self.object(name, T::TYPE).map(T::from_sym)
    }

    /// Adds the initial fact `atom` (types are checked against the objects' types).
    pub fn add_fact<A: Atom>(&mut self, atom: A) -> Result<(), ProblemError> {
        let fact = atom.fact();
        self.fact(A::ID, &fact.0[..A::ARITY])
    }

    /// Sets the initial value of the typed fluent `fluent` (`energy(r)`) to `value`.
    pub fn set_value<F: Fluent>(&mut self, fluent: F, value: f64) {
        self.value(F::ID, &fluent.fact().0, value);
    }

    /// Appends the typed task `task` to the problem's task network.
    pub fn add_task<T: TypedTask>(&mut self, task: T) -> Result<(), ProblemError> {
        self.task(T::DEF, &task.args())
    }
}

impl NetworkBuilder {
    /// Appends the typed task `task` to the current list.
    #[inline]
    pub fn push<T: TypedTask>(&mut self, task: T) -> &mut Self {
        self.push_task(task.task())
    }
}

impl Network {
    /// The network of one typed task.
    pub fn of<T: TypedTask>(task: T) -> Self {
        Network::Task(task.task())
    }
}

impl Effects {
    /// Makes `atom` true.
    #[inline]
    pub fn add_atom<A: Atom>(&mut self, atom: A) {
        self.add.push((A::ID, atom.fact()));
    }

    /// Makes `atom` false.
    #[inline]
    pub fn delete_atom<A: Atom>(&mut self, atom: A) {
        self.delete.push((A::ID, atom.fact()));
    }
}

impl State {
    /// Whether the typed atom holds.
    #[inline]
    pub fn holds_atom<A: Atom>(&self, atom: A) -> bool {
        self.holds_fact(A::ID, &atom.fact())
    }

    /// Makes the typed atom true; returns whether it was false before.
    pub fn add_atom<A: Atom>(&mut self, atom: A) -> bool {
        let fact = atom.fact();
        self.add(A::ID, &fact.0[..A::ARITY])
    }

    /// Makes the typed atom false; returns whether it was true before.
    pub fn remove_atom<A: Atom>(&mut self, atom: A) -> bool {
        let fact = atom.fact();
        self.remove(A::ID, &fact.0[..A::ARITY])
    }
}

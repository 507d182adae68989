//! Errors in problems given to the planner.

use thiserror::Error;

/// A problem that does not fit its domain: what is wrong, and where.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// Two objects share a name.
    #[error("object `{name}` is declared twice; give each object its own name")]
    DuplicateObject {
        /// The repeated name.
        name: String,
    },
    /// More than `u32::MAX` objects.
    #[error("too many objects (at most {})", u32::MAX)]
    TooManyObjects,
    /// A name that is not an object of the problem.
    #[error("unknown object `{name}`; declare it among the problem's objects")]
    UnknownObject {
        /// The name.
        name: String,
    },
    /// A name that is not a predicate of the domain.
    #[error("unknown predicate `{name}`; the domain declares: {known}")]
    UnknownPredicate {
        /// The name.
        name: String,
        /// The domain's predicates, comma-separated.
        known: String,
    },
    /// A name that is not a type of the domain.
    #[error("unknown type `{name}`; the domain declares: {known}")]
    UnknownType {
        /// The name.
        name: String,
        /// The domain's types, comma-separated.
        known: String,
    },
    /// A name that is not a task of the domain.
    #[error("unknown task `{name}`; the domain declares: {known}")]
    UnknownTask {
        /// The name.
        name: String,
        /// The domain's tasks, comma-separated.
        known: String,
    },
    /// A predicate or task used with the wrong number of arguments.
    #[error("`{name}` takes {expected} argument(s), {found} given")]
    Arity {
        /// The predicate or task.
        name: String,
        /// Declared arity.
        expected: usize,
        /// Arity used.
        found: usize,
    },
    /// An argument of the wrong type.
    #[error("argument {position} of `{name}` must be a `{expected}`, but `{object}` is a `{found}`")]
    WrongType {
        /// The predicate or task.
        name: String,
        /// 1-based argument position.
        position: usize,
        /// The declared type.
        expected: String,
        /// The object given.
        object: String,
        /// Its type.
        found: String,
    },
    /// A predicate with more arguments than a [`Fact`](crate::state::Fact) holds.
    #[error("predicate `{name}` has {arity} arguments; at most {max} are supported", max = crate::state::MAX_ARITY)]
    ArityTooLarge {
        /// The predicate.
        name: String,
        /// Its arity.
        arity: usize,
    },
}

//! The checks rustc cannot make: duplicate names, variables used before any parameter or
//! precondition binds them, properties and units of geometric constraints, and which
//! section a constraint may appear in. Every error is recorded (see
//! [`Errors`](crate::ctxt::Errors)); the result is the checked form the expansion works
//! from.
//!
//! Names, arities and argument types of predicates, operators, methods and object types
//! are left to rustc: the expansion writes each as an ordinary Rust item use, once, at
//! the user's tokens.

mod agent;
mod arity;
mod constraints;
mod effects;
mod formulas;
pub mod numeric;
mod preconditions;
mod scope;
#[cfg(test)]
mod tests;

pub use agent::{agent, own_motion, uses_robot_property};
pub use arity::{effects_over_arity, pre_over_arity};
pub use constraints::{C, Num, Prop, Q, Section, constraint, durations, order_by};
pub use effects::{Atom, Block, Body, blocks, effects};
pub use formulas::Cond;
pub use preconditions::{Lit, Task, Term, preconditions, tasks};
#[cfg(test)]
pub use scope::Scope;
pub use scope::{labels, params};

//! The two-robot delivery domain, by hand against `htn-core`'s traits and in the domain
//! language, and a path planner that refuses chosen places.

pub mod hand;
pub mod jumps;
pub mod macros;

//! Independent plan checkers: they share no code with the planner (their own readers and
//! states), so a plan they accept is checked against the PDDL semantics, not the search's.

pub mod strips;
pub mod temporal;

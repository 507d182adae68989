//! A reader for PDDL domains and problems: STRIPS with `:typing`.
//!
//! Scope: `(:requirements ...)` with `:strips`, `:typing` and
//! `:negative-preconditions`; `(:types ...)` with parents; `(:constants ...)`;
//! `(:predicates ...)`; `(:action ...)` whose precondition is a conjunction of
//! atoms and negated atoms and whose effect is a conjunction of added and
//! deleted atoms. Problems: `(:domain ...)`, `(:objects ...)`, `(:init ...)`,
//! a `(:goal ...)` that is a conjunction of ground literals, and a
//! `(:metric ...)`, which is kept in [`Problem::metric`] for the caller.
//! Anything beyond (disjunctions, quantifiers, equality, conditional effects,
//! numeric fluents, durative actions...) is reported as
//! [`PddlErrorKind::Unsupported`] at its position.
//!
//! Hostile input is an error, never a crash: files are decoded with
//! [`decode`](crate::sexpr::decode) (UTF-8, byte order mark skipped, a bad byte
//! reported at its line and column) and lists may nest at most
//! [`MAX_NESTING`](crate::sexpr::MAX_NESTING) deep.
//!
//! PDDL is case-insensitive: all names are lowercased. Every element of the
//! tree carries its [`Span`]; every error carries file, line and column and
//! says what was expected:
//!
//! ```text
//! p01.pddl:12:5: expected `(:objects`, found `(:object` (the sections are ...)
//! ```
//!
//! Parsing checks syntax only; [`Domain::check`] and [`Problem::check`] check
//! names, arities and types.

mod ast;
mod check;

pub(crate) mod error;
pub(crate) mod parse;

pub use ast::{
    Action, Atom, Domain, GroundAtom, GroundLiteral, GroundValue, Literal, Metric, Name, OBJECT,
    Optimization, PredicateDecl, Problem, Span, TypeDecl, TypedName, either_members, has_type, is_subtype,
};
pub use check::SUGGESTED_ERRORS;
pub use error::{PddlError, PddlErrorKind};
pub use parse::{SUPPORTED_REQUIREMENTS, UNSUPPORTED_FORMULAS, parse_domain, parse_problem};

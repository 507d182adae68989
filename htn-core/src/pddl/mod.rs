//! A reader for PDDL domains and problems: STRIPS with `:typing`. The syntax (trees,
//! readers, checks, errors) is `htn_lang`'s, re-exported here; this module reads files
//! and loads the trees into the model ([`load_into`]).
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
//! [`decode`] (UTF-8, byte order mark skipped, a bad byte reported at its
//! line and column) and lists may nest at most [`MAX_NESTING`] deep.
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

pub mod hddl;
mod to_htn;

use std::path::Path;

pub use htn_lang::pddl::{
    Action, Atom, Domain, GroundAtom, GroundLiteral, GroundValue, Literal, Metric, Name, OBJECT,
    Optimization, PddlError, PddlErrorKind, PredicateDecl, Problem, SUGGESTED_ERRORS, SUPPORTED_REQUIREMENTS,
    Span, TypeDecl, TypedName, parse_domain, parse_problem,
};
pub use htn_lang::sexpr;
pub use htn_lang::sexpr::{MAX_NESTING, decode};
pub use to_htn::{Skipped, load_into, load_values};

/// The bytes of `path`; the text is decoded by the caller with [`decode`], so
/// that a bad byte is reported at its line and column.
fn read(path: &Path) -> Result<Vec<u8>, PddlError> {
    std::fs::read(path).map_err(|e| {
        PddlError::new(Span { line: 1, col: 1 }, PddlErrorKind::Io { message: e.to_string() }).with_file(path)
    })
}

/// Decodes ([`decode`]), parses and checks ([`Domain::check`]) the bytes of
/// a domain file: what [`load_domain`] does after reading the file.
pub fn domain_from_bytes(bytes: &[u8]) -> Result<Domain, PddlError> {
    let d = parse_domain(decode(bytes)?)?;
    d.check()?;
    Ok(d)
}

/// Decodes ([`decode`]), parses and checks ([`Problem::check`]) the bytes of
/// a problem file against `domain`: what [`load_problem`] does after reading
/// the file.
pub fn problem_from_bytes(bytes: &[u8], domain: &Domain) -> Result<Problem, PddlError> {
    let p = parse_problem(decode(bytes)?)?;
    p.check(domain)?;
    Ok(p)
}

/// Reads, parses and checks a domain file ([`domain_from_bytes`]); errors
/// name the file.
pub fn load_domain(path: impl AsRef<Path>) -> Result<Domain, PddlError> {
    let path = path.as_ref();
    domain_from_bytes(&read(path)?).map_err(|e| e.with_file(path))
}

/// Reads, parses and checks a problem file against `domain`
/// ([`problem_from_bytes`]); errors name the file.
pub fn load_problem(path: impl AsRef<Path>, domain: &Domain) -> Result<Problem, PddlError> {
    let path = path.as_ref();
    problem_from_bytes(&read(path)?, domain).map_err(|e| e.with_file(path))
}

#[cfg(test)]
mod tests;

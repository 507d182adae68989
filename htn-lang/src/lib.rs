//! The language of `htn`: the syntax of PDDL and HDDL (s-expressions with their
//! positions, typed syntax trees, readers, and the checks of names, arities and types,
//! every error at its line and column), and the names of the geometric vocabulary and
//! its units. It reads and checks; it does not plan (`htn-core` loads these trees into
//! its model and searches).
//!
//! ```
//! use htn_lang::pddl::{Domain, parse_domain};
//!
//! let src = "(define (domain d) (:requirements :strips)
//!              (:predicates (at ?x))
//!              (:action go :parameters (?x) :precondition (not (at ?x)) :effect (at ?x)))";
//! let domain: Domain = parse_domain(src)?;
//! domain.check()?;
//! assert_eq!(domain.actions[0].name, "go");
//!
//! let typo = parse_domain("(define (domain d) (:predicate (at ?x)))").unwrap_err();
//! assert!(typo.to_string().starts_with("line 1, column 20: "), "{typo}");
//! # Ok::<(), htn_lang::pddl::PddlError>(())
//! ```

#![warn(missing_docs)]

pub mod did_you_mean;
pub mod hddl;
pub mod pddl;
pub mod sexpr;
pub mod units;
pub mod vocabulary;

/// The most arguments a predicate may have: a fact is stored as this many symbols.
pub const MAX_ARITY: usize = 6;

//! What the examples, tests and benches of `htn` share: the example domains, their file
//! readers and reports, problem generators, the command-line plumbing, and the
//! independent checkers the tests hold plans to. Never published.
//!
//! ```
//! use htn_support::rovers::generate::{generate, preset};
//!
//! // A seeded IPC-2002 Rovers problem, the same text for the same parameters.
//! let text = generate(&preset(1));
//! assert!(text.contains("(:goal"));
//! assert_eq!(text, generate(&preset(1)));
//! ```
#![warn(missing_docs)]

pub mod check;
pub mod cli;
pub mod couplings;
pub mod delivery;
pub mod example_bin;
pub mod hddl;
pub mod mission;
pub mod path_check;
pub mod pddl_inputs;
pub mod repair;
pub mod rovers;

/// The repository's root folder (this crate's parent), where the data and the examples are.
pub const REPO_ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

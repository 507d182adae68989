//! Helpers shared by the integration tests, one module per helper.
//!
//! Every file directly in `tests/` is its own test binary, so shared code lives here, and
//! each binary includes only the helpers it uses, so that what one binary leaves unused
//! is not dead code in it: `mod common;` brings this module (the STRIPS checker, for the
//! Rovers tests), and `mod common { pub mod jumps; }` brings one helper alone.

pub mod strips;

//! The hybrid Rovers domain written by hand against `htn-core`, the baseline its domain
//! language version is held equal to and benchmarked against.

pub mod hybrid;
pub mod schema;

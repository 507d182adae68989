//! Any bytes as a PDDL problem file for the IPC-2002 Rovers domain, read as
//! `htn_core::pddl::load_problem` reads a file's bytes. No input may panic,
//! and every error must name a position.
#![no_main]

use std::sync::LazyLock;

use htn_core::pddl::{Domain, domain_from_bytes, problem_from_bytes};
use libfuzzer_sys::fuzz_target;

static DOMAIN: LazyLock<Option<Domain>> =
    LazyLock::new(|| domain_from_bytes(include_bytes!("../rovers-domain.pddl")).ok());

fuzz_target!(|data: &[u8]| {
    let Some(domain) = DOMAIN.as_ref() else { return };
    if let Err(e) = problem_from_bytes(data, domain) {
        assert!(e.line() >= 1 && e.column() >= 1, "error without a position: {e}");
    }
});

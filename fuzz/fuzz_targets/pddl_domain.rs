//! Any bytes as a PDDL domain file, read as `htn_core::pddl::load_domain`
//! reads a file's bytes. No input may panic, and every error must name a
//! position.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = htn_core::pddl::domain_from_bytes(data) {
        assert!(e.line() >= 1 && e.column() >= 1, "error without a position: {e}");
    }
});

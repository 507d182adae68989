//! Any text as a TOML world (`geo_planner::World::from_toml`): it either
//! loads or is refused, never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = geo_planner::World::from_toml(text);
    }
});

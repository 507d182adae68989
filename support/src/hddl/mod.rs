//! The HDDL domains the `hddl` example compiles in: `compiled_hddl_domains!()` declares
//! one `hddl_domain!` per `domain*.hddl` file under `HTN_HDDL_BENCHMARKS` (default
//! `../shared/benchmarks/hddl-ipc2020`, relative to the repository's root) when this
//! crate was built, with `COMPILED` (folder, domain) and `SEARCHED` (the folder). The
//! macro expands in its caller, so only the example pays for compiling the domains.

include!(concat!(env!("OUT_DIR"), "/hddl_domains.rs"));

pub mod on_demand;
pub mod run;

//! Plans an HDDL problem (IPC 2020 HTN track) and writes the plan in the IPC format that
//! `pandaPIparser -V` verifies:
//!
//! ```sh
//! cargo run --release --example hddl -- DOMAIN PROBLEM [--out PLAN] [--anytime MS] [--time-limit S] [--node-limit N]
//! cargo run --release --example hddl -- PROBLEM [..]   # its domain found beside it
//! ```
//!
//! HDDL domains become compiled Rust (the point: one code generator, checked at build
//! time). htn-support's build script compiles in every domain file under
//! `HTN_HDDL_BENCHMARKS` (default `../shared/benchmarks/hddl-ipc2020`; `domain*.hddl`
//! and `NAME-domain.hddl`, each distinct text once) and the example picks the one whose
//! text equals DOMAIN's. Any other domain is compiled on demand, once, into a binary
//! cached under the target folder (`htn_support::hddl::on_demand`), which then plans
//! with the same search. Problems are read at run time. Exit codes: 0 planned, 1 no plan
//! or a bad input, 2 usage (101 a panic, as for any Rust program).

use std::process::ExitCode;

use htn_support::hddl::run::{NotCompiled, main as hddl_main};

htn_support::compiled_hddl_domains!();

fn main() -> ExitCode {
    hddl_main(COMPILED, SEARCHED, NotCompiled::CompileOnDemand)
}

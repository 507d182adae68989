//! Plans an HDDL problem (IPC 2020 HTN track) with a domain compiled in by `hddl_domain!`
//! and writes the plan in the IPC format that `pandaPIparser -V` verifies:
//!
//! ```sh
//! cargo run --release --example hddl -- DOMAIN PROBLEM [--out PLAN] [--anytime MS] [--time-limit S] [--node-limit N]
//! ```
//!
//! HDDL domains become compiled Rust (the point: one code generator, checked at build
//! time), so DOMAIN must be one of the domains compiled into this binary: htn-support's
//! build script lists every `domain*.hddl` under `HTN_HDDL_BENCHMARKS` (default
//! `../shared/benchmarks/hddl-ipc2020`) and the example picks the one whose text equals
//! DOMAIN's. Problems are read at run time. Exit codes: 0 planned, 1 no plan or a bad
//! input, 2 usage (101 a panic, as for any Rust program).

use htn_support::cli;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Result, bail};
use clap::Parser;
use htn::pddl::hddl::{self, Compiled};
use htn::{Failure, FailureKind, Improvement, NoGeometry, Planner, SearchConfig};

htn_support::compiled_hddl_domains!();

/// Plans an HDDL problem with a compiled-in domain; prints the IPC plan.
#[derive(Parser, Debug)]
#[command(about)]
struct Args {
    /// The HDDL domain file (must be one compiled in: see the error if it is not).
    domain: PathBuf,
    /// The HDDL problem file.
    problem: PathBuf,
    /// Write the plan here (atomically) instead of the standard output.
    #[arg(long, value_name = "PLAN")]
    out: Option<PathBuf>,
    /// Anytime: after the first plan, search MS milliseconds more for shorter ones
    /// (branch and bound on the number of actions, restarting with perturbed orders), in
    /// the stage that found it; the shortest plan found is written.
    #[arg(long, value_name = "MS")]
    anytime: Option<u64>,
    #[command(flatten)]
    limits: cli::Limits,
}

/// Nodes between restarts of an anytime search (the interval then grows by half each time).
const RESTART_NODES: u64 = 2_000;

/// The search stages, in turn while none finds a plan: what is searched, then
/// [`Pruning::sequential`](htn::Pruning::sequential) and
/// [`Pruning::commit_candidate`](htn::Pruning::commit_candidate).
const STAGES: [(&str, bool, bool); 3] = [
    ("unordered tasks one after another, committed to in turn", true, true),
    ("interleaved unordered tasks, committed to in turn", false, true),
    ("every interleaving", false, false),
];

const DEFAULTS: cli::SearchDefaults =
    cli::SearchDefaults { nodes: 50_000_000, time: Duration::from_secs(300) };

fn compiled(domain: &Path, text: &str) -> Result<&'static Compiled> {
    if let Some((_, c)) = COMPILED.iter().find(|(_, c)| c.source == text) {
        return Ok(c);
    }
    let list = if COMPILED.is_empty() {
        "none".to_string()
    } else {
        COMPILED.iter().map(|(l, _)| format!("`{l}`")).collect::<Vec<_>>().join(", ")
    };
    bail!(
        "{} is not a domain compiled into this binary (HDDL domains are compiled Rust; compiled in, from {SEARCHED}: {list}). \
         Put it in a folder of its own below a directory and rebuild with that directory: \
         HTN_HDDL_BENCHMARKS=/path/to/dir cargo build --release --example hddl",
        domain.display()
    )
}

fn run(args: &Args, console: &mut cli::Console) -> Result<bool> {
    let budget = args.limits.budget();
    let text = cli::read_text(&args.domain)?;
    let domain = compiled(&args.domain, &text)?;
    let src = cli::read_text(&args.problem)?;
    let mut loaded =
        hddl::load_problem(domain, &src).map_err(|e| anyhow::anyhow!("{}", e.with_file(&args.problem)))?;
    // Left recursions (Transport's get_to) need the loop check; nodes that failed are
    // not searched again when another path reaches them. Unordered tasks are searched in
    // stages, each searching more orders than the one before (see `STAGES`): one after
    // another, the first that can progress committed to, as a linearising planner orders
    // them; then interleaved, still committed; then every interleaving.
    let config = budget.search_config(
        DEFAULTS,
        SearchConfig::hddl(),
        format!("planning {}", args.problem.display()),
    )?;
    let whole = config.limits.time_limit;
    let mut planner = Planner::new(NoGeometry).with_config(config);
    let mut result = None;
    for (stage, &(what, sequential, commit_candidate)) in STAGES.iter().enumerate() {
        // Only a stage that found no plan in its space or its time hands over.
        if result.as_ref().is_some_and(|r: &Result<_, Failure>| {
            !matches!(r, Err(f) if matches!(f.kind, FailureKind::NoPlan | FailureKind::TimeLimit(_)))
        }) {
            break;
        }
        if stage > 0 {
            eprintln!(
                "{}: no plan in the stage before ({:.3} s): searching {what}",
                args.problem.display(),
                budget.elapsed().as_secs_f64()
            );
        }
        // Each stage gets an equal share of the time left, so a stage that times out
        // leaves the later ones theirs.
        let left = whole.saturating_sub(budget.elapsed());
        planner.config.limits.time_limit = left / (STAGES.len() - stage) as u32;
        planner.config.pruning.sequential = sequential;
        planner.config.pruning.commit_candidate = commit_candidate;
        // On the problem's own state (undone after each search), not a copy of it.
        result = Some(planner.plan_in_place(&mut loaded.problem, ()));
    }
    let Some(result) = result else { bail!("no search stage ran") };
    let mut solution = match result {
        Ok(s) => s,
        Err(f) => {
            eprintln!("no plan for {}: {}", args.problem.display(), budget.failure_message(&f));
            return Ok(false);
        }
    };
    if let Some(ms) = args.anytime {
        // Branch and bound starts again from the root (without the failure memory: a
        // bound makes a node's outcome depend on the path).
        planner.config.improvement = Improvement::restarting(RESTART_NODES);
        planner.config.pruning.memo_failures = false;
        planner.config.limits.time_limit =
            Duration::from_millis(ms).min(whole.saturating_sub(budget.elapsed()));
        if let Ok(better) = planner.plan_in_place(&mut loaded.problem, ())
            && better.plan.len() < solution.plan.len()
        {
            solution = better;
        }
    }
    // The search returns only plans that reach the problem's `:goal`.
    let plan = hddl::write_plan(&solution.plan, &solution.objects);
    match &args.out {
        Some(path) => cli::write_atomic_unsynced(path, plan.as_bytes())?,
        None => console.line(plan.trim_end())?,
    }
    // Formatted first: the standard error is unbuffered, and `eprintln!` with arguments
    // writes each piece with its own system call.
    let summary = format!(
        "{}: {} actions, {} nodes, {:.3} s\n",
        args.problem.display(),
        solution.plan.len(),
        solution.stats.nodes,
        budget.elapsed().as_secs_f64()
    );
    eprint!("{summary}");
    Ok(true)
}

fn main() -> ExitCode {
    // `RUST_LOG=htn=debug` traces the search (decompositions, steps, backtracks). Without
    // it no subscriber is built: setting one up is a measurable part of a small problem's
    // whole-process time.
    if std::env::var_os("RUST_LOG").is_some() {
        cli::trace_from_env();
    }
    let args = Args::parse();
    let mut console = cli::Console::new();
    let result = run(&args, &mut console);
    cli::finish(result, &mut console)
}

//! The seed's coupling experiment: how many requests the task planner sends the path
//! planner under each coupling (hierarchical, hierarchical with feedback, interleaved,
//! and interleaved with the path planner's advice).
//!
//! ```text
//! cargo run --release --example couplings -- [--log FILE] [--time-limit SECONDS] [--node-limit N]
//! ```
//!
//! Exit codes: 0 every run planned, 1 a run not planned (a limit names its flag), 2 usage.

use htn_support::cli;
use htn_support::couplings as experiment;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Result;
use clap::Parser;
use experiment::{Column, instance, run_with};
use htn::SearchConfig;

/// Command line of the couplings example.
#[derive(Parser, Debug)]
struct Args {
    /// Write every run's message log, as JSON, to FILE.
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
    #[command(flatten)]
    limits: cli::Limits,
}

/// Each run's budget without flags: the experiment's 5,000,000 nodes (hierarchical on
/// Pb16-16 needs 131,070 requests) and the search's default time.
const SEARCH: cli::SearchDefaults = cli::SearchDefaults { nodes: 5_000_000, time: Duration::from_secs(60) };

fn main() -> ExitCode {
    let args = Args::parse();
    let budget = args.limits.budget();
    let mut console = cli::Console::new();
    let result = run(&args, &budget, &mut console);
    cli::finish(result, &mut console)
}

fn run(args: &Args, budget: &cli::Budget, console: &mut cli::Console) -> Result<bool> {
    let mut logs = BTreeMap::new();
    console.line("Task -> path planning requests (and search time) per coupling; in Pb<n>-k, the first")?;
    console.line("viewpoint of the last k of n objectives is blocked by an obstacle.\n")?;
    let mut header = String::from("| problem |");
    let mut rule = String::from("|---|");
    for c in Column::ALL {
        header += &format!(" {} | ms |", c.name());
        rule += "---|---|";
    }
    console.line(format_args!("{header}\n{rule}"))?;
    let problems: Vec<(usize, usize)> = [4usize, 8, 16]
        .into_iter()
        .flat_map(|n| {
            let ks: Vec<usize> =
                if n == 4 { (0..=4).collect() } else { (0..=4).map(|q| q * n / 4).collect() };
            ks.into_iter().map(move |k| (n, k))
        })
        .collect();
    console.start_progress(problems.len() as u64, "couplings");
    let mut failures = Vec::new();
    for (n, k) in problems {
        let name = if n == 4 { format!("Pb1-{k}") } else { format!("Pb{n}-{k}") };
        console.doing(&name);
        let inst = instance(n, k);
        let mut row = format!("| {name} |");
        for c in Column::ALL {
            let doing = format!("{name}, {}", c.name());
            let config = budget.search_config(SEARCH, SearchConfig::default(), &doing)?;
            match run_with(&inst, c, config) {
                Ok(r) => {
                    let info = if r.information_requests > 0 {
                        format!(" (+{} information)", r.information_requests)
                    } else {
                        String::new()
                    };
                    row += &format!(
                        " {}{info} | {} |",
                        r.planning_requests,
                        cli::fixed(r.time.as_secs_f64() * 1e3, 1)
                    );
                    logs.insert(format!("{name}/{}", c.name()), r.log);
                }
                Err(failure) => {
                    row += " no plan | - |";
                    failures.push(format!("{doing}: {}", budget.failure_message(&failure)));
                }
            }
        }
        console.line(row)?;
        console.step("");
    }
    console.finish_progress();
    console.line(
        "\nThe seed's table (Pb1): hierarchical 4, 8, 17, 43, 112; with feedback 4, 8, 11, 13, 14; interleaved 4, 5, 6, 7, 8.",
    )?;
    if let Some(path) = &args.log {
        cli::write_atomic(path, serde_json::to_string(&logs)?.as_bytes())?;
        console.line(format_args!("Message logs written to {}.", path.display()))?;
    }
    if let Some(first) = failures.first() {
        anyhow::bail!("{} of the runs were not planned; the first: {first}", failures.len());
    }
    Ok(true)
}

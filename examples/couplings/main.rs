//! The seed's coupling experiment: how many requests the task planner sends the path
//! planner under each coupling (hierarchical, hierarchical with feedback, interleaved,
//! and interleaved with the path planner's advice).
//!
//! ```text
//! cargo run --release --example couplings -- [--log FILE]
//! ```

mod experiment;

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use experiment::{Column, instance, run};

/// Command line of the couplings example.
#[derive(Parser, Debug)]
struct Args {
    /// Write every run's message log, as JSON, to FILE.
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let mut logs = BTreeMap::new();
    println!("Task -> path planning requests (and search time) per coupling; in Pb<n>-k, the first");
    println!("viewpoint of the last k of n objectives is blocked by an obstacle.\n");
    let mut header = String::from("| problem |");
    let mut rule = String::from("|---|");
    for c in Column::ALL {
        header += &format!(" {} | ms |", c.name());
        rule += "---|---|";
    }
    println!("{header}\n{rule}");
    for n in [4usize, 8, 16] {
        let ks: Vec<usize> = if n == 4 { (0..=4).collect() } else { (0..=4).map(|q| q * n / 4).collect() };
        for k in ks {
            let name = if n == 4 { format!("Pb1-{k}") } else { format!("Pb{n}-{k}") };
            let inst = instance(n, k);
            let mut row = format!("| {name} |");
            for c in Column::ALL {
                let r = run(&inst, c).with_context(|| format!("{name}, {}", c.name()))?;
                let info = if r.information_requests > 0 {
                    format!(" (+{} information)", r.information_requests)
                } else {
                    String::new()
                };
                row += &format!(" {}{info} | {:.1} |", r.planning_requests, r.time.as_secs_f64() * 1e3);
                logs.insert(format!("{name}/{}", c.name()), r.log);
            }
            println!("{row}");
        }
    }
    println!(
        "\nThe seed's table (Pb1): hierarchical 4, 8, 17, 43, 112; with feedback 4, 8, 11, 13, 14; interleaved 4, 5, 6, 7, 8."
    );
    if let Some(path) = args.log {
        let json = serde_json::to_string(&logs)?;
        std::fs::write(&path, json).with_context(|| format!("writing {}", path.display()))?;
        println!("Message logs written to {}.", path.display());
    }
    Ok(())
}

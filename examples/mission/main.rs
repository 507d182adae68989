//! The seed's illustrative mission, planned end to end: one robot, *photo at A*, *photo
//! at B*, *sampling at A* and *sweep zone C* on a map with polygonal obstacles.
//!
//! ```text
//! cargo run --release --example mission -- [MISSION.toml] [--out DIR] [--log FILE]
//! ```
//!
//! Prints the plan as a table and writes `DIR/mission.svg` (the picture) and
//! `DIR/mission.json` (the plan as data, schema in the README). `RUST_LOG=htn=debug`
//! shows the search. A mission without a plan says why and exits with status 1.

mod domain;
mod file;
mod report;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Parser;

/// Command line of the mission example.
#[derive(Parser, Debug)]
struct Args {
    /// The mission file (TOML).
    #[arg(default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mission/seed.toml"))]
    mission: PathBuf,
    /// Where to write mission.svg and mission.json.
    #[arg(long, value_name = "DIR", default_value = "target/mission")]
    out: PathBuf,
    /// Write the interface's message log, as JSON, to FILE.
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
}

fn main() -> Result<ExitCode> {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .with_writer(std::io::stderr)
        .init();
    let args = Args::parse();
    let mission = file::load(&args.mission)?;
    println!("# Mission `{}`\n", mission.name);
    let planned = match report::plan(&mission)? {
        Ok(planned) => planned,
        Err(failure) => {
            println!("No plan: {failure}");
            return Ok(ExitCode::FAILURE);
        }
    };
    for a in &planned.advice {
        println!(
            "Advice taken: swapping {} and {} (steps {} and {}) saves {:.1} m.",
            a.actions[0],
            a.actions[1],
            a.swapped.0 + 1,
            a.swapped.1 + 1,
            a.saves
        );
    }
    if !planned.advice.is_empty() {
        println!();
    }
    print!("{}", report::table(&planned.report));
    let s = &planned.stats;
    println!(
        "\n{} nodes, {} backtracks, {} attitude + {} behaviour + {} information requests, {:.1} ms",
        s.nodes,
        s.backtracks,
        s.attitude_requests,
        s.behaviour_requests,
        s.information_requests,
        s.elapsed.as_secs_f64() * 1e3
    );
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let svg_path = args.out.join("mission.svg");
    std::fs::write(&svg_path, report::svg(&mission, &planned))
        .with_context(|| format!("writing {}", svg_path.display()))?;
    let json_path = args.out.join("mission.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&planned.report)?)
        .with_context(|| format!("writing {}", json_path.display()))?;
    println!("Wrote {} and {}.", svg_path.display(), json_path.display());
    if let Some(path) = &args.log {
        std::fs::write(path, serde_json::to_string_pretty(&planned.log)?)
            .with_context(|| format!("writing {}", path.display()))?;
        println!("Wrote the message log to {}.", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

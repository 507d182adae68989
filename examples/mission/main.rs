//! The seed's illustrative mission, planned end to end: one robot, *photo at A*, *photo
//! at B*, *sampling at A* and *sweep zone C* on a map with polygonal obstacles.
//!
//! ```text
//! cargo run --release --example mission -- [MISSION.toml] [--out DIR] [--log FILE]
//!     [--time-limit SECONDS] [--node-limit N] [--compare-holonomic]
//! ```
//!
//! Prints the plan as a table and writes `DIR/mission.svg` (the picture, with time ticks
//! along the trajectories), `DIR/gantt.svg` (when each robot does what) and
//! `DIR/mission.json` (the plan as data, schema in docs/mission.md). `--compare-holonomic`
//! also plans the mission with every robot turning on the spot and prints how much longer
//! each step's path is for the file's vehicles (`seed_uav.toml`, `seed_car.toml`).
//! `RUST_LOG=htn=debug`
//! shows the search. Exit codes: 0 planned, 1 no plan or a bad input (the message says
//! what, where and how to fix it; a limit names its flag), 2 usage.

use htn_support::cli;
use htn_support::mission::{compare, file, gantt, map, report};

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Result, bail};
use clap::Parser;
use htn::SearchConfig;
use htn::geometric::{GeometricPlanner, PrepareError};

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
    #[command(flatten)]
    limits: cli::Limits,
    /// Also plan the mission with every robot turning on the spot, and print how much
    /// longer each step's path is for the file's vehicles (minimum turning radius).
    #[arg(long)]
    compare_holonomic: bool,
    /// Plans the stress mission on N random squares instead of a file (for the limits).
    #[arg(long, value_name = "N", hide = true)]
    generate_squares: Option<usize>,
}

/// The search's budget without flags: the mission planner's defaults.
const SEARCH: cli::SearchDefaults = cli::SearchDefaults { nodes: 10_000_000, time: Duration::from_secs(60) };

fn main() -> ExitCode {
    cli::trace_from_env();
    let args = Args::parse();
    let budget = args.limits.budget();
    let mut console = cli::Console::new();
    let result = run(&args, &budget, &mut console);
    cli::finish(result, &mut console)
}

/// The output files of a plan.
struct Outputs {
    svg: PathBuf,
    gantt: PathBuf,
    json: PathBuf,
}

impl Outputs {
    /// Removes the plan of an earlier run, now stale; says so in `why`.
    fn unsolved(&self, why: String) -> Result<bool> {
        let mut removed = Vec::new();
        for path in [&self.svg, &self.gantt, &self.json] {
            if cli::remove_stale(path)? {
                removed.push(path.display().to_string());
            }
        }
        if removed.is_empty() {
            bail!("{why}")
        }
        bail!("{why}\n(the earlier plan, now stale, was removed: {})", removed.join(", "))
    }
}

fn run(args: &Args, budget: &cli::Budget, console: &mut cli::Console) -> Result<bool> {
    cli::output_dir("--out", &args.out)?;
    let out = Outputs {
        svg: args.out.join("mission.svg"),
        gantt: args.out.join("gantt.svg"),
        json: args.out.join("mission.json"),
    };
    console.start_progress(4, "mission");
    console.doing("reading");
    let (text, origin) = match args.generate_squares {
        Some(n) => (file::generated_squares(n)?, format!("<{n} generated squares>")),
        None => (cli::read_text(&args.mission)?, args.mission.display().to_string()),
    };
    budget.check(format_args!("reading {origin}"))?;
    let mission = file::parse_from(&text, &origin)?;
    console.line(format_args!("# Mission `{}`\n", mission.name))?;

    console.step("building the visibility graphs");
    budget.check("building the visibility graphs")?;
    // Planning time counts from here: the mission and its map are loaded.
    let loaded = std::time::Instant::now();
    let geo = GeometricPlanner::new(mission.geo_planner(), &mission.problem)?;
    let geometry = budget.geometry();
    match console.watch_graphs(geometry.progress(), || geo.prepare_within(&geometry)) {
        Ok(()) => {}
        Err(PrepareError::Stopped(s)) => {
            return out.unsolved(format!("no plan: {}", budget.stopped_message(&s)));
        }
        Err(e) => return Err(e.into()),
    }

    console.step("searching");
    let base = SearchConfig::first_plan();
    let config = budget.search_config(SEARCH, base, "the search")?;
    let planned = match report::plan_with(&mission, geo, config.clone())? {
        Ok(planned) => planned,
        Err(failure) => return out.unsolved(format!("no plan: {}", budget.failure_message(&failure))),
    };

    let planning = loaded.elapsed();
    console.step("writing");
    for a in &planned.advice {
        console.line(report::advice_line(a))?;
    }
    if !planned.advice.is_empty() {
        console.line("")?;
    }
    console.line(report::table(&planned.report).trim_end())?;
    for w in &planned.report.waits {
        console.line(report::wait_line(w))?;
    }
    for d in &planned.report.detours {
        console.line(report::detour_line(d))?;
    }
    for r in &planned.reposed {
        console.line(report::repose_line(r))?;
    }
    if let Some(e) = &planned.meeting {
        console.line(report::meeting_warning(e, &mission))?;
    }
    if mission.world.robots().len() > 1 {
        let check = report::check_overlaps(&planned, &mission);
        console.line(report::meetings_line(&planned, &check))?;
        for o in check.iter().flatten() {
            console.line(report::overlap_line(o))?;
        }
    }
    console.line(format_args!("\n{}", report::stats_line(&planned.stats)))?;
    if args.compare_holonomic {
        compare_holonomic(&mission, &planned.report, config, console)?;
    }
    console.line(format_args!(
        "Planned in {} ms after loading (path planner: {:?}, prepared and searched).",
        cli::fixed(planning.as_secs_f64() * 1e3, 1),
        geo_backend(&mission)
    ))?;
    let map = gantt::with_time_ticks(&map::svg(&mission, &planned), &mission, &planned, map::MAP_WIDTH);
    cli::write_atomic(&out.svg, map.as_bytes())?;
    let robots: Vec<String> = mission.world.robots().iter().map(|r| r.name.clone()).collect();
    cli::write_atomic(&out.gantt, gantt::gantt(&planned.report, &robots).as_bytes())?;
    cli::write_atomic(&out.json, serde_json::to_string_pretty(&planned.report)?.as_bytes())?;
    console.line(format_args!(
        "Wrote {}, {} and {}.",
        out.svg.display(),
        out.gantt.display(),
        out.json.display()
    ))?;
    if let Some(path) = &args.log {
        cli::write_atomic(path, serde_json::to_string_pretty(&planned.log)?.as_bytes())?;
        console.line(format_args!("Wrote the message log to {}.", path.display()))?;
    }
    Ok(true)
}

/// Plans the mission's holonomic counterpart (same search limits) and prints the table of
/// how much longer the vehicles' paths are.
fn compare_holonomic(
    mission: &file::Mission,
    vehicle: &report::PlanReport,
    config: htn::SearchConfig,
    console: &mut cli::Console,
) -> Result<()> {
    let holonomic = compare::holonomic(mission)?;
    let geo = GeometricPlanner::new(holonomic.geo_planner(), &holonomic.problem)?;
    let planned = match report::plan_with(&holonomic, geo, config)? {
        Ok(planned) => planned,
        Err(failure) => bail!("no holonomic plan to compare with: {failure}"),
    };
    let table = compare::table(&compare::compare(vehicle, &planned.report));
    console.line("\nAgainst the same mission with robots that turn on the spot:\n")?;
    console.line(table.trim_end())
}

/// The path planner the mission runs on (its choice, or the default for the map's size).
fn geo_backend(mission: &file::Mission) -> geo_planner::Backend {
    mission.geo_planner().backend()
}

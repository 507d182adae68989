//! Generated missions with 2 to 32 robots: how planning time and makespan grow with the
//! number of robots, beside the durations done one after the other.
//!
//! ```text
//! cargo run --release --example fleet -- [--robots 2,4,8,16,32] [--seed S] [--objective makespan|cost] [--anytime MS] [--allocate] [--out DIR]
//! ```
//!
//! Each mission is the mission example's domain on a generated map
//! (`htn_support::mission::fleet_mission`): a square world that
//! grows with the robots, a few square obstacles per robot, every robot with a camera and
//! a drill at a random start, three objectives per robot to photograph and one in three
//! to sample too, in any order. It is planned like a mission file (nearest tasks first),
//! allocating each task to the robot probed to finish it first (`--objective makespan`,
//! the default; `cost`: the nearest robot, as a mission file does), robots that would
//! meet wait for each other, and a Markdown table
//! prints: robots, tasks, planning time (from the loaded mission to the resolved plan),
//! makespan, the sequential sum of the steps' durations, the waits and the detours.
//! `--allocate` first allocates every task with `htn::fleet` (regret insertion, local
//! search, large neighbourhood search for half a second, on the path planner's travel
//! times) and plans following it: one route per robot, each task decomposed by the
//! domain's methods with its assigned robot tried first (`htn_support::mission::allocate`).
//! `--out DIR` also writes each mission's `mission-N.json`.

use htn_support::mission::allocate;
use htn_support::mission::file;
use htn_support::mission::fleet::FleetFigures;
use htn_support::mission::fleet_mission;
use htn_support::mission::report;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Parser;
use htn::geometric::GeometricPlanner;
use htn::{Improvement, Objective, SearchConfig};

/// Command line of the fleet example.
#[derive(Parser, Debug)]
struct Args {
    /// The numbers of robots, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "2,4,8,16,32")]
    robots: Vec<usize>,
    /// The generator's seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// What the search minimises: `makespan` (allocation by probed finish time, branch
    /// and bound on the latest end) or `cost` (nearest robot, shortest motions).
    #[arg(long, value_enum, default_value_t = Minimise::Makespan)]
    objective: Minimise,
    /// Anytime: keep improving each mission's plan (branch and bound on the objective,
    /// restarting with perturbed advice) until MS milliseconds of planning have passed,
    /// the first plan's included; the best plan found is reported.
    #[arg(long, value_name = "MS")]
    anytime: Option<u64>,
    /// Allocate the tasks first (`htn::fleet`), and plan following the allocation.
    #[arg(long)]
    allocate: bool,
    /// Where to write each mission's plan as JSON.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// What the search minimises (`SearchConfig::objective`).
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum Minimise {
    /// When the last step ends.
    Makespan,
    /// The sum of the steps' costs.
    Cost,
}

/// The most robots a mission may have: the map grows with them, and so does planning.
const MAX_ROBOTS: usize = 64;

/// Nodes between restarts of an anytime search (the interval then grows by half each time).
const RESTART_NODES: u64 = 2_000;

fn main() -> Result<()> {
    let args = Args::parse();
    if let Some(&n) = args.robots.iter().find(|&&n| n == 0 || n > MAX_ROBOTS) {
        bail!("--robots {n}: give 1 to {MAX_ROBOTS} robots");
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    println!(
        "| robots | tasks | steps | planning (ms) | makespan (s) | sequential sum (s) | sum / makespan | waits (s) | detours |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for &n in &args.robots {
        let mut mission =
            file::parse_from(&fleet_mission::generated(n, args.seed)?, &format!("<{n} generated robots>"))?;
        let tasks = mission.problem.tasks.tasks().len();
        let started = Instant::now();
        let allocated = if args.allocate {
            let limits = htn::fleet::Limits { time: Duration::from_millis(500), ..Default::default() };
            let allocated = allocate::allocate(&mission, &limits)?;
            mission.problem.tasks = allocated.network.clone();
            Some(allocated)
        } else {
            None
        };
        let geo = GeometricPlanner::new(mission.geo_planner(), &mission.problem)?;
        let objective = match args.objective {
            Minimise::Makespan => Objective::Makespan,
            Minimise::Cost => Objective::Cost,
        };
        let mut config = SearchConfig::first_plan().with_objective(objective);
        if let Some(ms) = args.anytime {
            config.improvement = Improvement::restarting(RESTART_NODES);
            config.limits.time_limit = Duration::from_millis(ms);
        }
        if let Some(a) = &allocated {
            config = config.with_allocation(a.allocation.clone());
        }
        let planned = match report::plan_with(&mission, geo, config)? {
            Ok(planned) => planned,
            Err(failure) if args.anytime.is_some() => {
                bail!("{n} robots: no plan within --anytime's budget (give it more milliseconds): {failure}")
            }
            Err(failure) => bail!("{n} robots: no plan: {failure}"),
        };
        let elapsed = started.elapsed();
        if let Some(e) = &planned.meeting {
            eprintln!("warning: {n} robots: {e}");
        }
        let r = &planned.report;
        if let Some(a) = &allocated {
            eprintln!(
                "{n} robots: allocated in {:.1} ms, its routes' makespan {:.1} s (straight to each place, at full speed)",
                a.elapsed.as_secs_f64() * 1e3,
                a.routes.makespan(&a.instance)
            );
        }
        println!("{}", FleetFigures::of(r).row(n, tasks, elapsed));
        if let Some(dir) = &args.out {
            let path = dir.join(format!("mission-{n}.json"));
            std::fs::write(&path, serde_json::to_string_pretty(r)?)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(())
}

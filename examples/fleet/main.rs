//! Generated missions of 2 to 256 robots, 8 tasks each: allocation, planning time and
//! makespan as the fleet grows.
//!
//! ```text
//! cargo run --release --example fleet -- [--robots 2,8,32] [--seed S] [--point-visits] [--anytime MS]
//!     [--allocation fleet|search] [--objective makespan|cost] [--export DIR] [--out DIR]
//! ```
//!
//! Each mission is the mission example's domain on a generated map
//! (`htn_support::mission::fleet_mission`): a square world that grows with the robots,
//! two square obstacles per robot, robots at random starts, 8 tasks per robot in any
//! order: a survey (six objectives per robot to photograph, one in three to sample
//! too), or with `--point-visits` eight objectives per robot to visit (reach it, serve
//! it 5 s). By default (`--allocation fleet`) the travel times between the robots'
//! starts and the tasks' places are measured on the path planner's visibility graph,
//! `htn::fleet` allocates (regret insertion, then its local search for a moment), the
//! mission is planned following that allocation (each task decomposed by the domain's
//! methods, its requests asked, its assigned robot tried first) and the robots that
//! would meet wait or go round: the first plan. The allocation is then improved
//! (large neighbourhood search) for `--anytime MS` milliseconds and planned again: the
//! final plan is the better of the two. `--allocation search` is the older way: the
//! search allocates one task at a time, to the robot probed to finish it first
//! (`--objective makespan`) or the nearest one (`cost`), with branch and bound for
//! `--anytime MS`.
//!
//! A Markdown table prints one row per mission (planning time to the final plan), then
//! one line per mission: `fleet: N robots, M tasks, makespan X s, first plan Y ms,
//! final Z ms, overlaps K`, where K is the number of times two robots' disks overlap in
//! the final plan, found by the independent meeting check
//! (`htn_support::mission::report::check_overlaps`: every pair of robots sampled along
//! time), after the clock.
//! `--export DIR` (point visits, one mission) writes `DIR/instance.json` and
//! `DIR/ours.json` (see `htn_support::mission::fleet_export`); `--out DIR` each
//! mission's plan as `mission-N.json`.

use htn_support::mission::allocate::{self, Measured};
use htn_support::mission::fleet::FleetFigures;
use htn_support::mission::fleet_mission::{self, Tasks};
use htn_support::mission::report::{self, Planned};
use htn_support::mission::{file, fleet_export};

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Parser;
use htn::fleet::{Limits, Routes};
use htn::geometric::GeometricPlanner;
use htn::{Improvement, Objective, SearchConfig};

/// Command line of the fleet example.
#[derive(Parser, Debug)]
struct Args {
    /// The numbers of robots, comma-separated (1 to 256 each).
    #[arg(long, value_delimiter = ',', default_value = "2,8,32")]
    robots: Vec<usize>,
    /// The generator's seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Point visits (reach a place, serve it) instead of photographs and samples.
    #[arg(long)]
    point_visits: bool,
    /// Who allocates the tasks to the robots.
    #[arg(long, value_enum, default_value_t = Allocator::Fleet)]
    allocation: Allocator,
    /// What the search minimises: `makespan` (with `--allocation search`: each task to
    /// the robot probed to finish it first) or `cost` (the nearest robot).
    #[arg(long, value_enum, default_value_t = Minimise::Makespan)]
    objective: Minimise,
    /// Milliseconds of improvement after the first plan: the allocation's large
    /// neighbourhood search (`fleet`; default 2000), or the search's branch and bound,
    /// the first plan's time included (`search`; default none).
    #[arg(long, value_name = "MS")]
    anytime: Option<u64>,
    /// Write the point-visit instance and our routes to DIR (`instance.json`,
    /// `ours.json`); one mission.
    #[arg(long, value_name = "DIR")]
    export: Option<PathBuf>,
    /// Where to write each mission's plan as JSON.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// Who allocates.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Allocator {
    /// `htn::fleet` on the path planner's travel times, then the search follows it.
    Fleet,
    /// The search, one task at a time (`--objective`).
    Search,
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
const MAX_ROBOTS: usize = 256;

/// Nodes between restarts of an anytime search (the interval then grows by half each time).
const RESTART_NODES: u64 = 2_000;

/// The first allocation's local search: a moment, so that the first plan comes soon.
const FIRST_ALLOCATION: Duration = Duration::from_millis(150);

/// The allocation's improvement after the first plan by default.
const IMPROVEMENT_MS: u64 = 2_000;

/// One mission's outcome.
struct Outcome {
    planned: Planned,
    tasks: usize,
    first: Duration,
    last: Duration,
    /// The instance and the final routes, with `--allocation fleet`.
    measured: Option<Measured>,
}

fn main() -> Result<()> {
    let args = Args::parse();
    if let Some(&n) = args.robots.iter().find(|&&n| n == 0 || n > MAX_ROBOTS) {
        bail!("--robots {n}: give 1 to {MAX_ROBOTS} robots");
    }
    if args.export.is_some()
        && (args.robots.len() != 1 || !args.point_visits || args.allocation != Allocator::Fleet)
    {
        bail!(
            "--export writes one point-visit instance: give one --robots N with --point-visits (and --allocation fleet)"
        );
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    println!(
        "| robots | tasks | steps | planning (ms) | makespan (s) | sequential sum (s) | sum / makespan | waits (s) | detours |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut lines = Vec::new();
    for &n in &args.robots {
        let kind = if args.point_visits { Tasks::PointVisits } else { Tasks::Survey };
        let text = fleet_mission::generated_with(n, args.seed, kind)?;
        let mut mission = file::parse_from(&text, &format!("<{n} generated robots>"))?;
        let outcome = match args.allocation {
            Allocator::Fleet => by_fleet(&args, &mut mission, n)?,
            Allocator::Search => by_search(&args, &mission, n)?,
        };
        let Outcome { planned, tasks, first, last, measured } = outcome;
        if let Some(e) = &planned.meeting {
            eprintln!("warning: {n} robots: {e}");
        }
        let r = &planned.report;
        println!("{}", FleetFigures::of(r).row(n, tasks, last));
        // The independent meeting check, after the clock: every pair of robots sampled
        // along time.
        let met = report::check_overlaps(&planned, &mission)
            .with_context(|| format!("{n} robots: checking the plan for overlapping robots"))?;
        lines.push(format!(
            "fleet: {n} robots, {tasks} tasks, makespan {} s, first plan {} ms, final {} ms, overlaps {}",
            htn_support::cli::fixed(r.totals.makespan, 1),
            first.as_millis(),
            last.as_millis(),
            met.len()
        ));
        if let (Some(dir), Some(measured)) = (&args.export, &measured) {
            fleet_export::write(dir, measured, &planned.plan)?;
        }
        if let Some(dir) = &args.out {
            let path = dir.join(format!("mission-{n}.json"));
            std::fs::write(&path, serde_json::to_string_pretty(r)?)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    for line in lines {
        println!("{line}");
    }
    Ok(())
}

/// Plans `mission` following `routes` over `measured` on `geo`.
fn follow(
    mission: &mut file::Mission,
    measured: &Measured,
    routes: &Routes,
    geo: GeometricPlanner,
    n: usize,
) -> Result<Planned> {
    let (allocation, network) = allocate::follow(measured, routes);
    mission.problem.tasks = network;
    let config = SearchConfig::first_plan().with_allocation(allocation);
    match report::plan_advised(mission, geo, config, false)? {
        Ok(planned) => Ok(planned),
        Err(failure) => bail!("{n} robots: no plan following the allocation: {failure}"),
    }
}

/// `--allocation fleet`: measure, allocate, plan; improve the allocation, plan again.
fn by_fleet(args: &Args, mission: &mut file::Mission, n: usize) -> Result<Outcome> {
    let tasks = mission.problem.tasks.tasks().len();
    let started = Instant::now();
    let planner = mission.geo_planner();
    let measured = allocate::measure(mission, &planner)?;
    let instance = &measured.instance;
    let quick = Limits { time: FIRST_ALLOCATION, rounds: 0, ..Limits::default() };
    let routes = htn::fleet::allocate(instance, &quick);
    let geo = GeometricPlanner::new(planner, &mission.problem)?;
    let first_plan = follow(mission, &measured, &routes, geo, n)?;
    let first = started.elapsed();
    // What the anytime result is measured against (the benches' script reads it).
    eprintln!("first plan makespan {} s", htn_support::cli::fixed(first_plan.report.totals.makespan, 1));
    let budget = Duration::from_millis(args.anytime.unwrap_or(IMPROVEMENT_MS));
    let better = htn::fleet::improve(instance, routes.clone(), &Limits { time: budget, ..Limits::default() });
    eprintln!(
        "{n} robots: travel times measured in {} ms; allocation makespan {:.1} s first, {:.1} s improved (straight to each place)",
        measured.elapsed.as_millis(),
        routes.makespan(instance),
        better.makespan(instance)
    );
    if better == routes {
        return Ok(Outcome { planned: first_plan, tasks, first, last: first, measured: Some(measured) });
    }
    // The path planner's graphs and answers serve the second plan too.
    let first_makespan = first_plan.report.totals.makespan;
    let Planned { geo, .. } = first_plan;
    let second = follow(mission, &measured, &better, geo, n)?;
    // The better plan of the two (the allocation's times are shortest paths to the
    // places; the plan's are its real motions, to a pose 3 to 8 m away for a
    // photograph, and its waits): the first one planned again when it was better.
    let planned = if second.report.totals.makespan <= first_makespan {
        second
    } else {
        follow(mission, &measured, &routes, second.geo, n)?
    };
    Ok(Outcome { planned, tasks, first, last: started.elapsed(), measured: Some(measured) })
}

/// `--allocation search`: the search allocates, one task at a time.
fn by_search(args: &Args, mission: &file::Mission, n: usize) -> Result<Outcome> {
    let tasks = mission.problem.tasks.tasks().len();
    let started = Instant::now();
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
    let planned = match report::plan_with(mission, geo, config)? {
        Ok(planned) => planned,
        Err(failure) if args.anytime.is_some() => {
            bail!("{n} robots: no plan within --anytime's budget (give it more milliseconds): {failure}")
        }
        Err(failure) => bail!("{n} robots: no plan: {failure}"),
    };
    let elapsed = started.elapsed();
    Ok(Outcome { planned, tasks, first: elapsed, last: elapsed, measured: None })
}

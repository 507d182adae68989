//! Goal selection on oversubscribed rover missions: more photo and sample goals than the
//! robots' energy, the mission deadline and the distance budget allow.
//!
//! ```text
//! cargo run --release --example oversubscribed                 # the generated missions
//! cargo run --release --example oversubscribed -- MISSION.toml # one mission file's goals
//! ```
//!
//! The generated missions (seeded; 5 to 40 goals, 1 to 4 robots, real geometry from the
//! visibility-graph planner) are solved by `htn::selection::select`; where the goals are
//! few enough, every subset is also planned (`SubsetPlanner`, the same planner and
//! routes) to find the exact optimum, and both are compared with the greedy first
//! selection. The last line sums the instances whose optimum is known.

use htn_support::mission::domain;
use htn_support::mission::file;
use htn_support::mission::oversubscribed as generate;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::Parser;
use htn::Planner;
use htn::geometric::GeometricPlanner;
use htn::selection::{self, Limits, SubsetPlanner};

/// Command line of the oversubscribed example.
#[derive(Parser, Debug)]
struct Args {
    /// A mission file with `[[mission.goals]]` and `[mission.budget]`; without one, the
    /// generated missions are compared with their optimum.
    mission: Option<PathBuf>,
    /// Instances per size.
    #[arg(long, default_value_t = 6)]
    instances: u64,
    /// The largest number of goals whose optimum is found by planning every subset.
    #[arg(long, default_value_t = 16)]
    exhaustive: usize,
    /// Wall time of each selection, milliseconds.
    #[arg(long, default_value_t = 1000)]
    time_ms: u64,
    /// Branch and bound nodes of each selection.
    #[arg(long, default_value_t = Limits::default().nodes)]
    nodes: u64,
    /// Subsets each selection may plan to check the model's proposals.
    #[arg(long, default_value_t = Limits::default().checks)]
    checks: usize,
}

/// The sizes: (goals, robots).
const SIZES: [(usize, usize); 8] = [(5, 1), (8, 2), (10, 1), (12, 3), (16, 2), (20, 4), (30, 3), (40, 4)];

fn main() -> Result<()> {
    let args = Args::parse();
    let limits = Limits { time: Duration::from_millis(args.time_ms), nodes: args.nodes, checks: args.checks };
    match &args.mission {
        Some(path) => one(&file::load(path)?, &limits),
        None => compare(&args, &limits),
    }
}

/// The planner of a mission, its graphs built.
fn planner_of(mission: &file::Mission) -> Result<Planner<GeometricPlanner>> {
    let geo = GeometricPlanner::new(mission.geo_planner(), &mission.problem)?;
    Ok(Planner::for_domain(geo, &domain::DOMAIN)?)
}

/// Selects the goals of one mission file and prints the plan and the dropped goals.
fn one(mission: &file::Mission, limits: &Limits) -> Result<()> {
    anyhow::ensure!(!mission.goals.is_empty(), "the mission has no [[mission.goals]] to choose among");
    let mut planner = planner_of(mission)?;
    let start = planner.path_planner.initial();
    let t = Instant::now();
    let s =
        selection::select(&mut planner, &mission.problem, &start, &mission.goals, &mission.budgets, limits)?;
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let objects = &mission.problem.objects;
    println!(
        "{}: {} goals, chose {} (utility {} of {}) in {ms:.1} ms",
        mission.name,
        mission.goals.len(),
        s.chosen.len(),
        s.utility,
        mission.goals.iter().map(|g| g.utility).sum::<f64>()
    );
    for &g in &s.chosen {
        println!(
            "  chosen {} (utility {})",
            mission.goals[g].task.display(objects),
            mission.goals[g].utility
        );
    }
    if let Some(solution) = &s.solution {
        println!(
            "plan: {} steps, {:.1} m, makespan {:.1} s",
            solution.plan.steps.len(),
            solution.plan.length(),
            solution.plan.makespan()
        );
        print!("{solution}");
    }
    for d in &s.dropped {
        println!("  {d}");
    }
    if let Some(stop) = s.stopped {
        println!("  ({stop}: the best plan found is shown)");
    }
    Ok(())
}

/// One instance's figures.
struct Row {
    ours: f64,
    greedy: f64,
    optimum: Option<f64>,
    ms: f64,
    greedy_ms: f64,
    stopped: bool,
}

fn compare(args: &Args, limits: &Limits) -> Result<()> {
    println!(
        "| goals | robots | instances | utility ours | greedy | optimum | ours / optimum | greedy / optimum | optimum reached | median ms | median greedy ms | stopped at a limit | dropped explained |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut all = Vec::new();
    for (goals, robots) in SIZES {
        let mut rows = Vec::new();
        let mut explained = 0;
        for seed in 1..=args.instances {
            let text = generate::mission(seed, goals, robots)?;
            let mission =
                file::parse(&text).with_context(|| format!("generated mission {seed}, {goals} goals"))?;
            let mut planner = planner_of(&mission)?;
            let start = planner.path_planner.initial();
            // The graphs are built before the clock starts (what every method shares).
            planner.path_planner.prepare_within(&geo_planner::Budget::unlimited())?;
            let t = Instant::now();
            let s = selection::select(
                &mut planner,
                &mission.problem,
                &start,
                &mission.goals,
                &mission.budgets,
                limits,
            )?;
            let ms = t.elapsed().as_secs_f64() * 1e3;
            explained += s.dropped.len();
            let optimum =
                (goals <= args.exhaustive).then(|| exhaustive(&mut planner, &mission, &start)).transpose()?;
            rows.push(Row {
                ours: s.utility,
                greedy: s.greedy_utility,
                optimum,
                ms,
                greedy_ms: s.greedy_time.as_secs_f64() * 1e3,
                stopped: s.stopped.is_some(),
            });
        }
        print_row(goals, robots, &rows, explained);
        all.extend(rows);
    }
    let known: Vec<&Row> = all.iter().filter(|r| r.optimum.is_some()).collect();
    let mean_ratio = mean(known.iter().map(|r| ratio(r.ours, r.optimum)));
    let reached = known.iter().filter(|r| r.optimum.is_some_and(|o| r.ours >= o - 1e-9)).count();
    let median_ms = median(known.iter().map(|r| r.ms).collect());
    println!(
        "all {} instances: median time {:.1} ms, mean utility ours / greedy {:.3}",
        all.len(),
        median(all.iter().map(|r| r.ms).collect()),
        mean(all.iter().map(|r| ratio(r.ours, Some(r.greedy)).max(0.0)))
    );
    println!(
        "selection: {} instances, mean utility ratio {mean_ratio:.3} (ours / optimum), optimum reached {reached}/{}, median time {median_ms:.1} ms",
        known.len(),
        known.len()
    );
    Ok(())
}

/// The best utility over every subset of the goals that are possible alone: subsets by
/// decreasing utility, each planned until the first that keeps every budget.
fn exhaustive(
    planner: &mut Planner<GeometricPlanner>,
    mission: &file::Mission,
    start: &htn::geometric::Poses,
) -> Result<f64> {
    let mut subsets = SubsetPlanner::new(planner, &mission.problem, start, &mission.goals, &mission.budgets)?;
    let possible: Vec<usize> = (0..mission.goals.len()).filter(|&g| subsets.possible(g)).collect();
    let mut all: Vec<(f64, u32)> = (0..1u32 << possible.len())
        .map(|mask| {
            let u = possible
                .iter()
                .enumerate()
                .filter(|(k, _)| mask >> k & 1 == 1)
                .map(|(_, &g)| mission.goals[g].utility)
                .sum();
            (u, mask)
        })
        .collect();
    all.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.count_ones().cmp(&b.1.count_ones())));
    for (u, mask) in all {
        let subset: Vec<usize> =
            possible.iter().enumerate().filter(|(k, _)| mask >> k & 1 == 1).map(|(_, &g)| g).collect();
        if subset.is_empty() || subsets.plan(&subset).is_some() {
            return Ok(u);
        }
    }
    Ok(0.0)
}

fn ratio(ours: f64, of: Option<f64>) -> f64 {
    match of {
        Some(o) if o > 0.0 => ours / o,
        _ => 1.0,
    }
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = values.collect();
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

fn print_row(goals: usize, robots: usize, rows: &[Row], explained: usize) {
    let known: Vec<&Row> = rows.iter().filter(|r| r.optimum.is_some()).collect();
    let opt = if known.is_empty() {
        "-".to_owned()
    } else {
        format!("{:.1}", mean(known.iter().filter_map(|r| r.optimum)))
    };
    let (vs_opt, greedy_opt, reached) = if known.is_empty() {
        ("-".to_owned(), "-".to_owned(), "-".to_owned())
    } else {
        (
            format!("{:.3}", mean(known.iter().map(|r| ratio(r.ours, r.optimum)))),
            format!("{:.3}", mean(known.iter().map(|r| ratio(r.greedy, r.optimum)))),
            format!(
                "{}/{}",
                known.iter().filter(|r| r.optimum.is_some_and(|o| r.ours >= o - 1e-9)).count(),
                known.len()
            ),
        )
    };
    println!(
        "| {goals} | {robots} | {} | {:.1} | {:.1} | {opt} | {vs_opt} | {greedy_opt} | {reached} | {:.1} | {:.1} | {} | {explained} |",
        rows.len(),
        mean(rows.iter().map(|r| r.ours)),
        mean(rows.iter().map(|r| r.greedy)),
        median(rows.iter().map(|r| r.ms).collect()),
        median(rows.iter().map(|r| r.greedy_ms).collect()),
        rows.iter().filter(|r| r.stopped).count(),
    );
}

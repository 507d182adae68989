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
use htn_support::mission::selection_table::{self as table, Row};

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
    let offered = table::offered(&mission.goals);
    println!(
        "{}",
        table::headline(&mission.name, mission.goals.len(), s.chosen.len(), s.utility, offered, ms)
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
            let optimum = (goals <= args.exhaustive)
                .then(|| exhaustive(&mut planner, &mission, &start))
                .transpose()?
                .flatten();
            rows.push(Row {
                ours: s.utility,
                greedy: s.greedy_utility,
                optimum,
                ms,
                greedy_ms: s.greedy_time.as_secs_f64() * 1e3,
                stopped: s.stopped.is_some(),
            });
        }
        println!("{}", table::size_row(goals, robots, &rows, explained));
        all.extend(rows);
    }
    for line in table::summary(&all) {
        println!("{line}");
    }
    Ok(())
}

/// The best utility over every subset of the goals that are possible alone: subsets by
/// decreasing utility, each planned until the first that keeps every budget; `None` when
/// too many goals are possible alone to plan every subset (`table::MAX_EXHAUSTIVE`).
fn exhaustive(
    planner: &mut Planner<GeometricPlanner>,
    mission: &file::Mission,
    start: &htn::geometric::Poses,
) -> Result<Option<f64>> {
    let mut subsets = SubsetPlanner::new(planner, &mission.problem, start, &mission.goals, &mission.budgets)?;
    let possible: Vec<usize> = (0..mission.goals.len()).filter(|&g| subsets.possible(g)).collect();
    let utilities: Vec<f64> = mission.goals.iter().map(|g| g.utility).collect();
    Ok(table::best_subset(&utilities, &possible, |subset| subsets.plan(subset).is_some()))
}

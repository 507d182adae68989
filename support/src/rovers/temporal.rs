//! `--temporal`: IPC-2002 Rovers, temporal track. Reads PDDL 2.1 problems (`:functions`
//! values in `:init`, `:metric`), plans them with the temporal domain
//! ([`temporal_domain`](super::temporal_domain)) minimising makespan on the timelines,
//! and writes plans in the IPC temporal format
//! (`0.000: (navigate rover0 waypoint1 waypoint2) [5.000]`).

use std::collections::VecDeque;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use htn::pddl;
use htn::prelude::*;
use htn::{Network, Objective, Plan, Problem};
use rustc_hash::FxHashMap;

use super::load::goal_tasks;
use super::temporal_domain::goal_task;
use super::vocabulary::{FUNCTIONS, Rover, SCHEMA, can_traverse, next_hop, visible};

/// The gap between a step and a step it waits for: VAL's default tolerance.
pub const SEPARATION: f64 = 0.01;

/// A temporal problem ready to plan.
#[derive(Clone)]
pub struct Loaded {
    /// Objects, initial facts and fluents, one task per goal (in order).
    pub problem: Problem,
    /// Number of goals.
    pub goals: usize,
}

/// How a problem's goals are given to the search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goals {
    /// In the problem's order: one goal after the other in the plan's sequence (each
    /// still overlaps others in time), which is quick to plan but orders the lander's
    /// channel as the goals are listed.
    Ordered,
    /// The search picks which goal goes next (earliest finish first), which orders the
    /// channel by when the data is ready; its first plan can take longer to find.
    Unordered,
}

/// Reads the PDDL 2.1 problem at `path`, goals in order.
pub fn load(path: &Path) -> Result<Loaded> {
    load_goals(path, Goals::Ordered)
}

/// Reads the PDDL 2.1 problem at `path`, its goals given as `goals` says.
pub fn load_goals(path: &Path, goals: Goals) -> Result<Loaded> {
    let src = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let parsed = pddl::parse_problem(&src).map_err(|e| e.with_file(path))?;
    let (mut builder, _) = pddl::load_into(&SCHEMA, &parsed, Some(path), &[])?;
    pddl::load_values(&mut builder, &parsed, FUNCTIONS, Some(path))?;
    let mut tasks = Vec::new();
    for (goal, def) in parsed.goal.iter().zip(goal_tasks(&parsed, path, goal_task)?) {
        let args = goal.atom.args.iter().map(|a| builder.sym(&a.name)).collect::<Result<Vec<_>, _>>()?;
        tasks.push(Network::Task(builder.make_task(def, &args)?));
    }
    let count = tasks.len();
    add_next_hops(&mut builder, &parsed)?;
    builder.network(match goals {
        Goals::Ordered => Network::Ordered(tasks),
        Goals::Unordered => Network::Unordered(tasks),
    })?;
    Ok(Loaded { problem: builder.build(), goals: count })
}

impl Loaded {
    /// The same problem with its goals given as `goals` says: reading and loading it
    /// again (`next_hop` above all) took a seventh of the 20 Rovers problems' time.
    fn with_goals(mut self, goals: Goals) -> Self {
        // `load_goals` builds `Ordered([goals])` (the builder's top level around the one
        // network it was given).
        if let Network::Ordered(top) = &mut self.problem.tasks
            && let [Network::Ordered(tasks) | Network::Unordered(tasks)] = top.as_mut_slice()
        {
            let tasks = std::mem::take(tasks);
            top[0] = match goals {
                Goals::Ordered => Network::Ordered(tasks),
                Goals::Unordered => Network::Unordered(tasks),
            };
        }
        self
    }
}

/// Nodes per goal a first plan with unordered goals may take before the goals in order
/// are tried: the 19 Rovers problems that find one take at most 290 per goal (p19: 4,938
/// for 17 goals), and p20's failure spent a fifth of the 20 problems' work at a flat
/// 10,000 (now 7,000).
const UNORDERED_FIRST_NODES_PER_GOAL: u64 = 350;

/// Plans the problem at `path`: goals unordered ([`Goals`]), then in order; a first plan
/// (`!base.improve`) is the first way's that finds one, improving (`base.improve`) tries
/// both, each with an equal share of the time left (so the second gets what a quick
/// failure of the first leaves), keeping the plan of least makespan. Unordered first
/// plans are better (2,595.5 against 2,684.8 of makespan on the 19 Rovers problems where
/// both find one) and, since the timelines fill the channel's gaps, as quick to find;
/// unordered finds none on p20 within [`UNORDERED_FIRST_NODES_PER_GOAL`] per goal (a
/// rover runs out of energy), and the goals in order are planned instead.
/// Returns the problem as loaded (both ways name objects alike) and the result (the
/// last way's failure if neither found a plan).
pub fn solve(path: &Path, base: &SearchConfig) -> Result<(Loaded, Result<htn::Solution<()>, htn::Failure>)> {
    let mut best: Option<(Loaded, Result<htn::Solution<()>, htn::Failure>)> = None;
    let ways = [Goals::Unordered, Goals::Ordered];
    let started = Instant::now();
    for (i, &goals) in ways.iter().enumerate() {
        if !base.improvement.improves() && best.as_ref().is_some_and(|(_, r)| r.is_ok()) {
            break;
        }
        let mut limits = base.clone();
        if base.improvement.improves() {
            let left = base.limits.time_limit.saturating_sub(started.elapsed());
            limits.limits.time_limit = left / (ways.len() - i) as u32;
        }
        let loaded = match best.take() {
            // A failure is replaced by whatever this way gives: its problem is not kept.
            Some((prev, Err(_))) => prev.with_goals(goals),
            Some(kept) => {
                let loaded = kept.0.clone().with_goals(goals);
                best = Some(kept);
                loaded
            }
            None => load_goals(path, goals)?,
        };
        if !base.improvement.improves() && goals == Goals::Unordered {
            // Unordered goals give the better first plans, but where the robots' energy
            // runs short (p20) the search wanders among goal orders: past this many nodes
            // the goals in order are quicker to plan.
            let per_goal = UNORDERED_FIRST_NODES_PER_GOAL.saturating_mul(loaded.goals as u64);
            limits.limits.node_limit = limits.limits.node_limit.min(per_goal);
        }
        let result = Planner::new(NoGeometry).with_config(config(limits)).plan(&loaded.problem, ());
        let better = match (&best, &result) {
            (None, _) => true,
            (Some((_, Ok(b))), Ok(s)) => s.plan.makespan() < b.plan.makespan(),
            (Some((_, Err(_))), _) => true,
            (Some(_), Err(_)) => false,
        };
        if better {
            best = Some((loaded, result));
        }
    }
    best.context("no way of giving the goals was tried")
}

/// `next_hop(r, from, to, mid)` for every rover and pair of waypoints it can drive
/// between: breadth first from each destination over `can_traverse` and `visible`.
fn add_next_hops(builder: &mut ProblemBuilder, parsed: &pddl::Problem) -> Result<()> {
    let mut edges: FxHashMap<Sym, Vec<(Sym, Sym)>> = FxHashMap::default();
    let mut visible_pairs = rustc_hash::FxHashSet::default();
    let sym = |b: &ProblemBuilder, n: &str| b.sym(n);
    for atom in &parsed.init {
        let args: Vec<Sym> = atom.args.iter().map(|a| sym(builder, &a.name)).collect::<Result<_, _>>()?;
        if atom.predicate == <visible as htn::Atom>::NAME {
            visible_pairs.insert((args[0], args[1]));
        }
    }
    for atom in &parsed.init {
        if atom.predicate == <can_traverse as htn::Atom>::NAME {
            let args: Vec<Sym> = atom.args.iter().map(|a| sym(builder, &a.name)).collect::<Result<_, _>>()?;
            if visible_pairs.contains(&(args[1], args[2])) {
                edges.entry(args[0]).or_default().push((args[1], args[2]));
            }
        }
    }
    let mut rovers: Vec<_> = edges.into_iter().collect();
    rovers.sort_by_key(|(r, _)| *r);
    for (rover, mut edges) in rovers {
        edges.sort();
        edges.dedup();
        let mut into: FxHashMap<Sym, Vec<Sym>> = FxHashMap::default();
        for &(a, b) in &edges {
            into.entry(b).or_default().push(a);
        }
        let mut hops = rustc_hash::FxHashSet::default();
        let mut found: Vec<[Sym; 3]> = Vec::new();
        let mut targets: Vec<Sym> = edges.iter().flat_map(|&(a, b)| [a, b]).collect();
        targets.sort();
        targets.dedup();
        for &to in &targets {
            let mut dist: FxHashMap<Sym, u32> = FxHashMap::default();
            dist.insert(to, 0);
            let mut queue = VecDeque::from([to]);
            while let Some(w) = queue.pop_front() {
                for &prev in into.get(&w).map_or(&[][..], Vec::as_slice) {
                    if !dist.contains_key(&prev) {
                        dist.insert(prev, dist[&w] + 1);
                        queue.push_back(prev);
                    }
                }
            }
            for &(from, mid) in &edges {
                if from != to && dist.get(&mid).is_some_and(|&d| d + 1 == dist[&from]) {
                    // The first such neighbour (edges are sorted): one hop per pair.
                    if hops.insert((from, to)) {
                        found.push([from, to, mid]);
                    }
                }
            }
        }
        // In the state's order (rover, from, to): the problem is built from sorted runs.
        found.sort_unstable();
        for [from, to, mid] in found.drain(..) {
            builder.fact(next_hop::ID, &[rover, from, to, mid])?;
        }
    }
    Ok(())
}

/// The search's limits for temporal problems.
pub fn config(base: SearchConfig) -> SearchConfig {
    base.with_objective(Objective::Makespan).with_separation(SEPARATION).with_rank_candidates(true)
}

/// The plan in the IPC temporal format, by start time.
pub fn format(plan: &Plan<()>, objects: &htn::Objects) -> String {
    let mut steps: Vec<_> = plan.steps.iter().collect();
    steps.sort_by(|a, b| a.start.total_cmp(&b.start));
    let mut out = String::new();
    for s in steps {
        let _ = writeln!(out, "{}: {} [{}]", time(s.start), s.display(objects), time(s.end - s.start));
    }
    out
}

/// Seconds with 3 decimals when that is exact, else 6: a recharge lasts as long as the
/// energy it restores, which a validator recomputes from the durations written.
fn time(t: f64) -> String {
    if ((t * 1e3).round() - t * 1e3).abs() < 1e-6 { format!("{t:.3}") } else { format!("{t:.6}") }
}

/// One problem's result.
pub struct Outcome {
    /// The problem's stem (`p01`).
    pub name: String,
    /// Makespan, steps, or why there is no plan.
    pub result: Result<(f64, usize), String>,
    /// Loading and search time.
    pub time: Duration,
}

/// Plans each problem, writes DIR/pNN.plan, returns the results.
pub fn run(problems: &[PathBuf], out: Option<&Path>, base: &SearchConfig) -> Result<Vec<Outcome>> {
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut outcomes = Vec::new();
    for path in problems {
        let started = Instant::now();
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let (loaded, solved) = solve(path, base)?;
        let rovers = loaded.problem.objects.of_type(&SCHEMA, <Rover as htn::Object>::TYPE).count();
        let time = started.elapsed();
        let result = match solved {
            Ok(s) => {
                if let Some(dir) = out {
                    let file = dir.join(format!("{name}.plan"));
                    std::fs::write(&file, format(&s.plan, &loaded.problem.objects))
                        .with_context(|| format!("writing {}", file.display()))?;
                }
                Ok((s.plan.makespan(), s.plan.len()))
            }
            Err(f) => {
                if let Some(dir) = out {
                    let _ = std::fs::remove_file(dir.join(format!("{name}.plan")));
                }
                Err(format!("{f} ({rovers} rovers, {} goals)", loaded.goals))
            }
        };
        outcomes.push(Outcome { name, result, time });
    }
    Ok(outcomes)
}

/// The results as a table, with totals.
pub fn table(outcomes: &[Outcome]) -> String {
    let mut out = String::from("| problem | makespan | steps | time |\n|---|---:|---:|---:|\n");
    let (mut total, mut solved, mut time) = (0.0, 0, Duration::ZERO);
    for o in outcomes {
        time += o.time;
        let ms = o.time.as_secs_f64() * 1e3;
        match &o.result {
            Ok((makespan, steps)) => {
                total += makespan;
                solved += 1;
                let _ = writeln!(out, "| {} | {makespan:.2} | {steps} | {ms:.1} ms |", o.name);
            }
            Err(why) => {
                let _ = writeln!(out, "| {} | no plan: {why} | | {ms:.1} ms |", o.name);
            }
        }
    }
    let _ = writeln!(
        out,
        "| total ({solved}/{}) | {total:.2} | | {:.1} ms |",
        outcomes.len(),
        time.as_secs_f64() * 1e3
    );
    out
}

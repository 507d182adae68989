//! The main job: the IPC-2002 Rovers problems planned by an HTN whose navigation is
//! delegated to a path planner (hybrid), compared with navigation as a recursive method
//! (task-only), then larger generated problems.
//!
//! ```text
//! cargo run --release --example rover -- [PROBLEM.pddl ...] [--variant hybrid|task-only|both] [--out DIR]
//!     [--domain FILE] [--time-limit SECONDS] [--node-limit N] [--anytime MS]
//! ```
//!
//! `--anytime MS` improves each plan for MS milliseconds (branch and bound with an
//! admissible bound and restarts) and writes the best found.
//!
//! With no problem, the 20 problems of the repository's `data/rovers-ipc2002/` are planned.
//! `--out DIR` writes `DIR/<stem>.plan` (hybrid) and `DIR/<stem>.task-only.plan` in the IPC
//! plan format, each atomically; the old plan of a problem left unsolved is removed. Exit
//! code 0 when every problem asked is solved, 1 when one is not or an input is bad, 2 for
//! usage errors (see docs/cli.md).

use htn_support::cli;
use htn_support::rovers::{bound, generate, hybrid, ipc, load, survey, table, task_only, temporal};

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::{Parser, ValueEnum};
use htn::{Improvement, Planner, SearchConfig, pddl};

use cli::{Budget, Console, SearchDefaults};
use load::Variant;

/// Default budget of a hybrid search (nodes, time without `--time-limit`).
const HYBRID: SearchDefaults = SearchDefaults { nodes: 1_000_000, time: Duration::from_secs(20) };
/// Default budget of a task-only search.
const TASK_ONLY: SearchDefaults = SearchDefaults { nodes: 2_000_000, time: Duration::from_secs(2) };
/// Default budget of each search of the seed's comparison.
const COMPARISON: SearchDefaults = SearchDefaults { nodes: 2_000_000, time: Duration::from_secs(5) };

/// Command line of the rover example.
#[derive(Parser, Debug)]
#[command(about = "Plan IPC Rovers problems with the hybrid HTN planner")]
struct Args {
    /// Problem files (IPC Rovers STRIPS); default: the 20 problems of data/rovers-ipc2002/.
    problems: Vec<PathBuf>,
    /// Which domain variant(s) to run.
    #[arg(long, value_enum, default_value_t = Which::Both)]
    variant: Which,
    /// Write each plan to DIR/<problem stem>.plan (and .task-only.plan), and the generated
    /// problems to DIR/generated-x<scale>.pddl; the old plan of a problem left unsolved is
    /// removed.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// The PDDL domain file (checked against the compiled Rovers domain); default:
    /// data/rovers-ipc2002/domain.pddl.
    #[arg(long, value_name = "FILE")]
    domain: Option<PathBuf>,
    /// Branch-and-bound node budget per problem after the first plan (0: first plan only).
    #[arg(long, default_value_t = 0)]
    improve_nodes: u64,
    /// Anytime: after the first plan, improve each problem's plan for MS milliseconds
    /// (branch and bound on plan length, or on makespan with --temporal, restarting with
    /// perturbed advice), then write the best plan found.
    #[arg(long, value_name = "MS", value_parser = clap::value_parser!(u64).range(1..))]
    anytime: Option<u64>,
    /// IPC-2002 Rovers, temporal track: plan the PDDL 2.1 problems given (durations,
    /// energy, the lander's channel) minimising makespan; writes DIR/pNN.plan in the IPC
    /// temporal format with `--out DIR`.
    #[arg(long)]
    temporal: bool,
    /// Skip the generated large problems.
    #[arg(long)]
    no_scale: bool,
    /// Skip the seed's comparison on a visibility-graph map.
    #[arg(long)]
    no_geometric: bool,
    /// Limits (defaults per search: hybrid 1,000,000 nodes and 20 s, task-only 2,000,000
    /// nodes and 2 s, the seed's comparison 2,000,000 nodes and 5 s).
    #[command(flatten)]
    limits: cli::Limits,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Which {
    Hybrid,
    TaskOnly,
    Both,
}

impl Which {
    fn variants(self) -> Vec<Variant> {
        match self {
            Which::Hybrid => vec![Variant::Hybrid],
            Which::TaskOnly => vec![Variant::TaskOnly],
            Which::Both => vec![Variant::Hybrid, Variant::TaskOnly],
        }
    }
}

/// The result of one variant on one problem.
struct Outcome {
    solved: bool,
    length: usize,
    time: Duration,
    /// The search alone (`time` includes loading).
    search: Duration,
    nodes: u64,
    requests: u64,
    note: String,
    plan: Option<String>,
    /// The problem could not be loaded (a bad input, not a hard problem).
    bad_input: bool,
}

impl Outcome {
    /// Not solved, no search run: `note` says why.
    fn unsolved(note: String, time: Duration, bad_input: bool) -> Outcome {
        Outcome {
            solved: false,
            length: 0,
            time,
            search: Duration::ZERO,
            nodes: 0,
            requests: 0,
            note,
            plan: None,
            bad_input,
        }
    }
}

/// The repository's IPC-2002 Rovers set.
fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/rovers-ipc2002")
}

/// The output file of `variant`'s plan for the problem `path`.
fn plan_file(dir: &Path, path: &Path, variant: Variant) -> PathBuf {
    let stem = stem(path);
    let suffix = if variant == Variant::Hybrid { "plan" } else { "task-only.plan" };
    dir.join(format!("{stem}.{suffix}"))
}

fn stem(path: &Path) -> String {
    path.file_stem().map_or_else(|| "problem".to_owned(), |s| s.to_string_lossy().into_owned())
}

/// Loads and plans one problem with one variant, within `budget`.
fn run(
    domain: &pddl::Domain,
    path: &Path,
    src: &str,
    variant: Variant,
    improve: Improve,
    budget: &Budget,
) -> Result<Outcome> {
    let started = Instant::now();
    let doing = format!("planning {} ({})", path.display(), variant_name(variant));
    let goal_task = if variant == Variant::Hybrid { hybrid::goal_task } else { task_only::goal_task };
    let loaded = load::load_str(domain, src, path, variant, goal_task)?;
    if !loaded.unreachable.is_empty() {
        return Ok(Outcome::unsolved(loaded.unreachable.join("; "), started.elapsed(), false));
    }
    // `--improve-nodes` is the hybrid variant's (as before `--anytime`); `--anytime` both's.
    let improve = if variant == Variant::Hybrid { improve } else { Improve { nodes: 0, ..improve } };
    let base = improve.config().with_rank_candidates(variant == Variant::Hybrid);
    let defaults = if variant == Variant::Hybrid { HYBRID } else { TASK_ONLY };
    let config = budget.search_config(defaults, base, &doing).map(|c| improve.limit(c));
    let config = match config {
        Ok(c) => c,
        Err(e) => return Ok(Outcome::unsolved(format!("not attempted: {e}"), started.elapsed(), false)),
    };
    let outcome = match variant {
        Variant::Hybrid => {
            let bound = bound::lower_bound(&loaded.problem, &loaded.planner);
            let mut planner = Planner::new(loaded.planner).with_config(config);
            if improve.on() {
                planner = planner.with_lower_bound(bound);
            }
            let result = planner.plan(&loaded.problem, loaded.positions.clone());
            outcome(result, &loaded.problem.objects, domain, started, budget)
        }
        Variant::TaskOnly => {
            let result = Planner::new(htn::NoGeometry).with_config(config).plan(&loaded.problem, ());
            outcome(result, &loaded.problem.objects, domain, started, budget)
        }
    };
    Ok(outcome)
}

/// Nodes between restarts of an anytime search (the interval then grows by half each time).
const RESTART_NODES: u64 = 2_000;

/// How a search improves on its first plan: `--improve-nodes`, `--anytime`.
#[derive(Clone, Copy, Debug, Default)]
struct Improve {
    /// Node budget of branch and bound (0: none).
    nodes: u64,
    /// Time budget of the anytime search.
    anytime: Option<Duration>,
}

impl Improve {
    fn of(args: &Args) -> Self {
        Improve { nodes: args.improve_nodes, anytime: args.anytime.map(Duration::from_millis) }
    }

    fn on(self) -> bool {
        self.nodes > 0 || self.anytime.is_some()
    }

    /// The search's options (limits set apart).
    fn config(self) -> SearchConfig {
        SearchConfig::default().with_improvement(if self.anytime.is_some() {
            Improvement::restarting(RESTART_NODES)
        } else if self.on() {
            Improvement::BranchAndBound
        } else {
            Improvement::FirstPlan
        })
    }

    /// `config`'s limits cut to the improvement's budgets.
    fn limit(self, mut config: SearchConfig) -> SearchConfig {
        if self.nodes > 0 {
            config.limits.node_limit = self.nodes.min(config.limits.node_limit);
        }
        if let Some(t) = self.anytime {
            config.limits.time_limit = t.min(config.limits.time_limit);
        }
        config
    }
}

fn variant_name(variant: Variant) -> &'static str {
    if variant == Variant::Hybrid { "hybrid" } else { "task-only" }
}

/// What a search gave, as a table row's worth of figures and the IPC plan.
fn outcome<Path: ipc::Hops>(
    result: Result<htn::Solution<Path>, htn::Failure>,
    objects: &htn::Objects,
    domain: &pddl::Domain,
    started: Instant,
    budget: &Budget,
) -> Outcome {
    match result {
        Ok(s) => {
            let (text, length) = ipc::format(&s.plan, objects, domain);
            Outcome {
                solved: true,
                length,
                time: started.elapsed(),
                search: s.stats.elapsed,
                nodes: s.stats.nodes,
                requests: s.stats.planning_requests(),
                note: String::new(),
                plan: Some(text),
                bad_input: false,
            }
        }
        Err(e) => Outcome {
            solved: false,
            length: 0,
            time: started.elapsed(),
            search: e.stats.elapsed,
            nodes: e.stats.nodes,
            requests: e.stats.planning_requests(),
            note: budget.failure_message(&e),
            plan: None,
            bad_input: false,
        },
    }
}

use table::ms;

/// The figures of a table cell.
fn cell(o: &Outcome) -> table::Cell {
    table::Cell { solved: o.solved, length: o.length, time: o.time, nodes: o.nodes, requests: o.requests }
}

fn main() -> ExitCode {
    cli::trace_from_env();
    let args = Args::parse();
    let budget = args.limits.budget();
    let mut console = Console::new();
    if args.temporal {
        return cli::finish(run_temporal(&args), &mut console);
    }
    let result = run_all(&args, &budget, &mut console);
    cli::finish(result, &mut console)
}

/// `--temporal`: the table of makespans; fails if a problem has no plan.
fn run_temporal(args: &Args) -> Result<bool> {
    check_problem_paths(&args.problems)?;
    let improve = Improve::of(args);
    let base = improve
        .config()
        .with_node_limit(args.limits.node_limit.unwrap_or(TASK_ONLY.nodes))
        .with_time_limit(args.limits.time_limit.or(improve.anytime).unwrap_or(TASK_ONLY.time));
    let base = improve.limit(base);
    let outcomes = temporal::run(&args.problems, args.out.as_deref(), &base)?;
    print!("{}", temporal::table(&outcomes));
    Ok(outcomes.iter().all(|o| o.result.is_ok()))
}

/// Every problem file given names a readable file (not a folder), checked before any work.
fn check_problem_paths(problems: &[PathBuf]) -> Result<()> {
    for path in problems {
        match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => bail!(
                "problem `{}` is a folder, not a problem file: name the .pddl files in it (e.g. {})",
                path.display(),
                path.join("p01.pddl").display()
            ),
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                bail!("problem file `{}` does not exist: check the path", path.display())
            }
            Err(e) => bail!("cannot read the problem file `{}`: {e}", path.display()),
        }
    }
    Ok(())
}

/// Writes the plan of a solved problem, or removes the stale plan of an unsolved one
/// (saying so in `note`).
fn save(file: &Path, outcome: &mut Outcome) -> Result<()> {
    match &outcome.plan {
        Some(plan) => cli::write_atomic(file, plan.as_bytes()),
        None => {
            if cli::remove_stale(file)? {
                outcome.note += &format!(" (its old plan {} was removed)", file.display());
            }
            Ok(())
        }
    }
}

/// The whole run; `Ok(true)` when every problem asked was solved.
fn run_all(args: &Args, budget: &Budget, console: &mut Console) -> Result<bool> {
    let problems: Vec<PathBuf> = if args.problems.is_empty() {
        (1..=20).map(|i| data_dir().join(format!("p{i:02}.pddl"))).collect()
    } else {
        args.problems.clone()
    };
    let variants = args.variant.variants();
    check_problem_paths(&problems)?;
    if let Some(dir) = &args.out {
        cli::distinct_outputs(
            problems.iter().flat_map(|p| variants.iter().map(|&v| (plan_file(dir, p, v), p.clone()))),
        )?;
        cli::output_dir("--out", dir)?;
    }
    budget.check("reading the domain")?;
    let domain_path = args.domain.clone().unwrap_or_else(|| data_dir().join("domain.pddl"));
    let domain = load::domain(&domain_path)?;
    // Every problem is read and checked before any search: a bad one stops the run here.
    let mut sources = Vec::with_capacity(problems.len());
    for path in &problems {
        budget.check(format_args!("reading {}", path.display()))?;
        let src = cli::read_text(path)?;
        let parsed = load::parse(&domain, &src, path)?;
        load::goal_tasks(&parsed, path, hybrid::goal_task)?;
        sources.push((src, parsed.goal.len()));
    }

    let scale = !args.no_scale && args.problems.is_empty();
    let geometric = !args.no_geometric && args.problems.is_empty();
    let steps = problems.len() * variants.len()
        + if scale { SCALES.len() } else { 0 }
        + if geometric { 7 } else { 0 };
    console.start_progress(steps as u64, "rover");
    let mut all_solved = true;
    console.line("## IPC-2002 Rovers (STRIPS)\n")?;
    let mut header = String::from("| problem | goals |");
    let mut rule = String::from("|---|---|");
    for v in &variants {
        header += &format!(" {} solved | length | ms | nodes | path requests |", variant_name(*v));
        rule += "---|---|---|---|---|";
    }
    console.line(format_args!("{header}\n{rule}"))?;
    let mut totals = vec![table::Total::default(); variants.len()];
    let mut notes = Vec::new();
    for (path, (src, goals)) in problems.iter().zip(&sources) {
        if console.closed() && args.out.is_none() {
            // Nobody reads the table and no file is asked for: stop quietly.
            return Ok(all_solved);
        }
        let stem = stem(path);
        let mut row = format!("| {stem} | {goals} |");
        for (i, &variant) in variants.iter().enumerate() {
            console.doing(format_args!("{stem} ({})", variant_name(variant)));
            let mut o = match run(&domain, path, src, variant, Improve::of(args), budget) {
                Ok(o) => o,
                Err(e) => Outcome::unsolved(format!("{e:#}"), Duration::ZERO, true),
            };
            console.step("");
            if let Some(dir) = &args.out {
                save(&plan_file(dir, path, variant), &mut o)?;
            }
            all_solved &= o.solved;
            row += &format!(" {} |", cell(&o).text());
            totals[i].add(&cell(&o));
            if !o.note.is_empty() {
                let kind = if o.bad_input { "bad input: " } else { "" };
                notes.push(format!("{stem} ({variant:?}): {kind}{}", o.note));
            }
        }
        console.line(&row)?;
    }
    let mut row = format!("| **total** | {} |", problems.len());
    for t in &totals {
        row += &t.text(problems.len());
    }
    console.line(format_args!("{row}\n"))?;
    for n in &notes {
        console.line(format_args!("- {n}"))?;
    }

    if scale {
        all_solved &= scaled_problems(args, &domain, budget, console)?;
    }
    if geometric && !(console.closed() && args.out.is_none()) {
        all_solved &= seed_comparison(budget, console)?;
    }
    Ok(all_solved)
}

/// Scale factors of the generated problems, times p20's size.
const SCALES: [u32; 5] = [1, 2, 4, 8, 16];

/// The generated problems, hybrid; whether all were solved.
fn scaled_problems(
    args: &Args,
    domain: &pddl::Domain,
    budget: &Budget,
    console: &mut Console,
) -> Result<bool> {
    console.line("\n## Generated problems, several times p20's size (hybrid)\n")?;
    console.line(
        "| scale | rovers | waypoints | goals | solved | length | ms (load + search) | search ms | nodes |",
    )?;
    console.line("|---|---|---|---|---|---|---|---|---|")?;
    let mut scale_notes = Vec::new();
    let mut all_solved = true;
    for scale in SCALES {
        if console.closed() && args.out.is_none() {
            return Ok(all_solved);
        }
        console.doing(format_args!("generated x{scale}"));
        let params = generate::preset(scale);
        let src = generate::generate(&params);
        if let Some(dir) = &args.out {
            cli::write_atomic(&dir.join(format!("generated-x{scale}.pddl")), src.as_bytes())?;
        }
        let name = PathBuf::from(format!("generated-x{scale}.pddl"));
        let goals = pddl::parse_problem(&src).map(|p| p.goal.len()).unwrap_or(0);
        let o = run(domain, &name, &src, Variant::Hybrid, Improve::default(), budget)?;
        console.step("");
        all_solved &= o.solved;
        console.line(format_args!(
            "| {scale}x | {} | {} | {goals} | {} | {} | {} | {} | {} |",
            params.rovers,
            params.waypoints,
            if o.solved { "yes" } else { "no" },
            o.length,
            ms(o.time),
            ms(o.search),
            o.nodes
        ))?;
        if !o.solved {
            scale_notes.push(format!("generated x{scale}: {}", o.note));
        }
    }
    for n in &scale_notes {
        console.line(format_args!("\n- {n}"))?;
    }
    Ok(all_solved)
}

/// The seed's comparison: task-only vs hybrid, one rover, a map with obstacles. Its
/// task-only searches that stop at their limit are part of the measurement (shown as
/// "(limit)"), not unsolved problems; `false` only if the run's `--time-limit` cut it short.
fn seed_comparison(budget: &Budget, console: &mut Console) -> Result<bool> {
    console.line("\n## The seed's comparison on a map with polygonal obstacles (one rover)\n")?;
    console.line("Task-only: depth-first walks over a roadmap of free points (loop marking). Hybrid: the")?;
    console.line(
        "visibility-graph planner answers \"be at the objective\" (Dijkstra), goals in the same order;",
    )?;
    console.line("hybrid + advice: the path planner also orders the goals, nearest first.\n")?;
    console
        .line("Times are search times; building the visibility graph (once per map) is shown apart, as")?;
    console.line("building the roadmap is for task-only.\n")?;
    console.line(
        "| objectives | task-only ms | task-only m | hybrid ms | hybrid m | hybrid + advice ms | hybrid + advice m | visibility graph ms | distance task-only / hybrid + advice |",
    )?;
    console.line("|---|---|---|---|---|---|---|---|---|")?;
    let mut picture = None;
    for n in [2, 4, 8, 16, 32, 64, 128] {
        console.doing(format_args!("comparison, {n} objectives"));
        let limits = match budget.search_config(
            COMPARISON,
            SearchConfig::default(),
            format_args!("the comparison's {n}-objective map"),
        ) {
            Ok(limits) => limits,
            Err(e) => {
                console.line(format_args!("\n- not attempted: {e}"))?;
                return Ok(false);
            }
        };
        let inst = survey::instance(n, 2008 + n as u64);
        let t = survey::task_only(&inst, &limits);
        let h = survey::hybrid(&inst, &limits, false);
        let a = survey::hybrid(&inst, &limits, true);
        console.step("");
        let cell = table::comparison_cell;
        let ratio = table::distance_ratio(&t, &a);
        console.line(format_args!(
            "| {} | {} | {} | {} | {} | {ratio} |",
            inst.objectives.len(),
            cell(&t),
            cell(&h),
            cell(&a),
            ms(a.preprocessing)
        ))?;
        if n == 8 && t.solved && a.solved {
            let dir = Path::new("target/rover");
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            let file = dir.join("comparison.svg");
            cli::write_atomic(&file, survey::svg(&inst, &a, &t).as_bytes())?;
            picture = Some((inst.objectives.len(), file));
        }
    }
    if let Some((n, file)) = picture {
        console.line(format_args!(
            "\nThe {n}-objective map, hybrid + advice (red) and task-only (blue): {}",
            file.display()
        ))?;
    }
    Ok(true)
}

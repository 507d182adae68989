//! The main job: the IPC-2002 Rovers problems planned by an HTN whose navigation is
//! delegated to a path planner (hybrid), compared with navigation as a recursive method
//! (task-only), then larger generated problems.
//!
//! ```text
//! cargo run --release --example rover -- [PROBLEM.pddl ...] [--variant hybrid|task-only|both] [--out DIR]
//! ```
//!
//! With no problem, all 20 problems of `../shared/benchmarks/rovers-ipc2002/` are planned.
//! `--out DIR` writes `DIR/<stem>.plan` (hybrid) and `DIR/<stem>.task-only.plan` in the IPC
//! plan format.

mod generate;
mod hybrid;
mod ipc;
mod load;
mod survey;
mod task_only;
mod vocabulary;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::{Parser, ValueEnum};
use htn::{Planner, SearchConfig, pddl};

use load::Variant;

/// Command line of the rover example.
#[derive(Parser, Debug)]
#[command(about = "Plan IPC Rovers problems with the hybrid HTN planner")]
struct Args {
    /// Problem files (IPC Rovers STRIPS); default: the 20 shared problems.
    problems: Vec<PathBuf>,
    /// Which domain variant(s) to run.
    #[arg(long, value_enum, default_value_t = Which::Both)]
    variant: Which,
    /// Write each plan to DIR/<problem stem>.plan (and .task-only.plan), and the generated
    /// problems to DIR/generated-x<scale>.pddl.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// The PDDL domain file.
    #[arg(long, value_name = "FILE")]
    domain: Option<PathBuf>,
    /// Branch-and-bound node budget per problem after the first plan (0: first plan only).
    #[arg(long, default_value_t = 0)]
    improve_nodes: u64,
    /// Skip the generated large problems.
    #[arg(long)]
    no_scale: bool,
    /// Skip the seed's comparison on a visibility-graph map.
    #[arg(long)]
    no_geometric: bool,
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
}

fn shared_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/rovers-ipc2002")
}

fn run(
    domain: &pddl::Domain,
    path: &Path,
    src: &str,
    variant: Variant,
    improve_nodes: u64,
) -> Result<Outcome> {
    let started = Instant::now();
    let outcome = match variant {
        Variant::Hybrid => {
            let loaded = load::load_str(domain, src, path, variant, hybrid::goal_task)?;
            let config = SearchConfig {
                improve: improve_nodes > 0,
                node_limit: if improve_nodes > 0 { improve_nodes } else { 1_000_000 },
                time_limit: Duration::from_secs(20),
                rank_candidates: true,
                ..SearchConfig::default()
            };
            let mut planner = Planner::new(loaded.planner).with_config(config);
            let result = planner.plan(&loaded.problem, loaded.positions.clone());
            outcome(result, &loaded.problem.objects, domain, started)
        }
        Variant::TaskOnly => {
            let loaded = load::load_str(domain, src, path, variant, task_only::goal_task)?;
            let config = SearchConfig {
                node_limit: 2_000_000,
                time_limit: Duration::from_secs(2),
                ..SearchConfig::default()
            };
            let result = Planner::new(htn::NoGeometry).with_config(config).plan(&loaded.problem, ());
            outcome(result, &loaded.problem.objects, domain, started)
        }
    };
    Ok(outcome)
}

/// What a search gave, as a table row's worth of figures and the IPC plan.
fn outcome<Path: ipc::Hops>(
    result: Result<htn::Solution<Path>, htn::Failure>,
    objects: &htn::Objects,
    domain: &pddl::Domain,
    started: Instant,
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
            }
        }
        Err(e) => Outcome {
            solved: false,
            length: 0,
            time: started.elapsed(),
            search: e.stats.elapsed,
            nodes: e.stats.nodes,
            requests: e.stats.planning_requests(),
            note: e.to_string(),
            plan: None,
        },
    }
}

fn cell(o: &Outcome) -> String {
    if o.solved {
        format!("yes | {} | {:.1} | {} | {}", o.length, o.time.as_secs_f64() * 1e3, o.nodes, o.requests)
    } else {
        format!("no | - | {:.1} | {} | {}", o.time.as_secs_f64() * 1e3, o.nodes, o.requests)
    }
}

fn main() -> Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .with_writer(std::io::stderr)
        .init();
    let args = Args::parse();
    let domain_path = args.domain.clone().unwrap_or_else(|| shared_dir().join("domain.pddl"));
    let domain = load::domain(&domain_path)?;
    let problems: Vec<PathBuf> = if args.problems.is_empty() {
        (1..=20).map(|i| shared_dir().join(format!("p{i:02}.pddl"))).collect()
    } else {
        args.problems.clone()
    };
    let variants = args.variant.variants();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }

    println!("## IPC-2002 Rovers (STRIPS)\n");
    let mut header = String::from("| problem | goals |");
    let mut rule = String::from("|---|---|");
    for v in &variants {
        let name = if *v == Variant::Hybrid { "hybrid" } else { "task-only" };
        header += &format!(" {name} solved | length | ms | nodes | path requests |");
        rule += "---|---|---|---|---|";
    }
    println!("{header}\n{rule}");
    let mut totals = vec![(0usize, 0usize, Duration::ZERO, 0u64, 0u64); variants.len()];
    let mut notes = Vec::new();
    for path in &problems {
        let src = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let goals = pddl::parse_problem(&src).map(|p| p.goal.len()).unwrap_or(0);
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("problem");
        let mut row = format!("| {stem} | {goals} |");
        for (i, &variant) in variants.iter().enumerate() {
            let o = run(&domain, path, &src, variant, args.improve_nodes)?;
            row += &format!(" {} |", cell(&o));
            let t = &mut totals[i];
            t.0 += usize::from(o.solved);
            t.1 += o.length;
            t.2 += o.time;
            t.3 += o.nodes;
            t.4 += o.requests;
            if !o.note.is_empty() {
                notes.push(format!("{stem} ({variant:?}): {}", o.note));
            }
            if let (Some(dir), Some(plan)) = (&args.out, &o.plan) {
                let suffix = if variant == Variant::Hybrid { "plan" } else { "task-only.plan" };
                let file = dir.join(format!("{stem}.{suffix}"));
                std::fs::write(&file, plan).with_context(|| format!("writing {}", file.display()))?;
            }
        }
        println!("{row}");
    }
    let mut row = format!("| **total** | {} |", problems.len());
    for t in &totals {
        row += &format!(
            " {}/{} | {} | {:.1} | {} | {} |",
            t.0,
            problems.len(),
            t.1,
            t.2.as_secs_f64() * 1e3,
            t.3,
            t.4
        );
    }
    println!("{row}\n");
    for n in &notes {
        println!("- {n}");
    }

    if !args.no_scale && args.problems.is_empty() {
        println!("\n## Generated problems, several times p20's size (hybrid)\n");
        println!(
            "| scale | rovers | waypoints | goals | solved | length | ms (load + search) | search ms | nodes |"
        );
        println!("|---|---|---|---|---|---|---|---|---|");
        let mut scale_notes = Vec::new();
        for scale in [1, 2, 4, 8, 16] {
            let params = generate::preset(scale);
            let src = generate::generate(&params);
            if let Some(dir) = &args.out {
                let file = dir.join(format!("generated-x{scale}.pddl"));
                std::fs::write(&file, &src).with_context(|| format!("writing {}", file.display()))?;
            }
            let name = PathBuf::from(format!("generated-x{scale}.pddl"));
            let goals = pddl::parse_problem(&src).map(|p| p.goal.len()).unwrap_or(0);
            let o = run(&domain, &name, &src, Variant::Hybrid, 0)?;
            println!(
                "| {scale}x | {} | {} | {goals} | {} | {} | {:.1} | {:.1} | {} |",
                params.rovers,
                params.waypoints,
                if o.solved { "yes" } else { "no" },
                o.length,
                o.time.as_secs_f64() * 1e3,
                o.search.as_secs_f64() * 1e3,
                o.nodes
            );
            if !o.solved {
                scale_notes.push(format!("generated x{scale}: {}", o.note));
            }
        }
        for n in &scale_notes {
            println!("\n- {n}");
        }
    }
    if !args.no_geometric && args.problems.is_empty() {
        seed_comparison()?;
    }
    Ok(())
}

/// The seed's comparison: task-only vs hybrid, one rover, a map with obstacles.
fn seed_comparison() -> Result<()> {
    println!("\n## The seed's comparison on a map with polygonal obstacles (one rover)\n");
    println!("Task-only: depth-first walks over a roadmap of free points (loop marking). Hybrid: the");
    println!("visibility-graph planner answers \"be at the objective\" (Dijkstra), goals in the same order;");
    println!("hybrid + advice: the path planner also orders the goals, nearest first.\n");
    println!("Times are search times; building the visibility graph (once per map) is shown apart, as");
    println!("building the roadmap is for task-only.\n");
    println!(
        "| objectives | task-only ms | task-only m | hybrid ms | hybrid m | hybrid + advice ms | hybrid + advice m | visibility graph ms | distance task-only / hybrid + advice |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let limits =
        SearchConfig { node_limit: 2_000_000, time_limit: Duration::from_secs(5), ..SearchConfig::default() };
    let mut picture = None;
    for n in [2, 4, 8, 16, 32, 64, 128] {
        let inst = survey::instance(n, 2008 + n as u64);
        let t = survey::task_only(&inst, &limits);
        let h = survey::hybrid(&inst, &limits, false);
        let a = survey::hybrid(&inst, &limits, true);
        let cell = |o: &survey::Outcome| {
            if o.solved {
                format!("{:.1} | {:.0}", o.time.as_secs_f64() * 1e3, o.distance)
            } else {
                format!("{:.1} (limit) | -", o.time.as_secs_f64() * 1e3)
            }
        };
        let ratio =
            if t.solved && a.solved { format!("{:.1}x", t.distance / a.distance) } else { "-".into() };
        println!(
            "| {} | {} | {} | {} | {:.1} | {ratio} |",
            inst.objectives.len(),
            cell(&t),
            cell(&h),
            cell(&a),
            a.preprocessing.as_secs_f64() * 1e3
        );
        if n == 8 && t.solved && a.solved {
            let dir = Path::new("target/rover");
            std::fs::create_dir_all(dir)?;
            let file = dir.join("comparison.svg");
            std::fs::write(&file, survey::svg(&inst, &a, &t))?;
            picture = Some((inst.objectives.len(), file));
        }
    }
    if let Some((n, file)) = picture {
        println!("\nThe {n}-objective map, hybrid + advice (red) and task-only (blue): {}", file.display());
    }
    Ok(())
}

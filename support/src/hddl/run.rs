//! The `hddl` example's command line and search: plans an HDDL problem with a domain
//! compiled in by `hddl_domain!` and writes the plan in the IPC format that
//! `pandaPIparser -V` verifies. Shared by the example and by the binaries
//! [`on_demand`](super::on_demand) compiles for a domain that is not compiled in, so that
//! both plan alike.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Result, bail};
use clap::Parser;
use htn::pddl::hddl::{self, Compiled};
use htn::{Failure, FailureKind, Improvement, NoGeometry, Planner, SearchConfig};

use crate::cli;

/// Plans an HDDL problem; prints the IPC plan.
#[derive(Parser, Debug)]
#[command(name = "hddl", about)]
pub struct Args {
    /// The HDDL domain file; or, alone, the problem file, whose domain is then found
    /// beside it: `NAME-domain.hddl` for `NAME.hddl`, else `domain.hddl`.
    domain: PathBuf,
    /// The HDDL problem file.
    problem: Option<PathBuf>,
    /// Write the plan here (atomically) instead of the standard output.
    #[arg(long, value_name = "PLAN")]
    out: Option<PathBuf>,
    /// Anytime: after the first plan, search MS milliseconds more for shorter ones
    /// (branch and bound on the number of actions, restarting with perturbed orders), in
    /// the stage that found it; the shortest plan found is written.
    #[arg(long, value_name = "MS")]
    anytime: Option<u64>,
    /// Only make the domain ready (compile it on demand if it is not compiled in, once)
    /// and exit, without reading the problem: so that a benchmark times the planning
    /// alone, and the compilation apart.
    #[arg(long)]
    prepare: bool,
    #[command(flatten)]
    limits: cli::Limits,
}

/// Nodes between restarts of an anytime search (the interval then grows by half each time).
const RESTART_NODES: u64 = 2_000;

/// The search stages, in turn while none finds a plan: what is searched, then
/// [`Pruning::sequential`](htn::Pruning::sequential) and
/// [`Pruning::commit_candidate`](htn::Pruning::commit_candidate).
const STAGES: [(&str, bool, bool); 3] = [
    ("unordered tasks one after another, committed to in turn", true, true),
    ("interleaved unordered tasks, committed to in turn", false, true),
    ("every interleaving", false, false),
];

const DEFAULTS: cli::SearchDefaults =
    cli::SearchDefaults { nodes: 50_000_000, time: Duration::from_secs(300) };

fn run(args: &Args, domain: &'static Compiled, console: &mut cli::Console) -> Result<bool> {
    let budget = args.limits.budget();
    let problem = args.problem();
    let src = cli::read_text(problem)?;
    let mut loaded =
        hddl::load_problem(domain, &src).map_err(|e| anyhow::anyhow!("{}", e.with_file(problem)))?;
    // Left recursions (Transport's get_to) need the loop check; nodes that failed are
    // not searched again when another path reaches them. Unordered tasks are searched in
    // stages, each searching more orders than the one before (see `STAGES`): one after
    // another, the first that can progress committed to, as a linearising planner orders
    // them; then interleaved, still committed; then every interleaving.
    let config =
        budget.search_config(DEFAULTS, SearchConfig::hddl(), format!("planning {}", problem.display()))?;
    let whole = config.limits.time_limit;
    let mut planner = Planner::new(NoGeometry).with_config(config);
    let mut result = None;
    for (stage, &(what, sequential, commit_candidate)) in STAGES.iter().enumerate() {
        // Only a stage that found no plan in its space or its time hands over.
        if result.as_ref().is_some_and(|r: &Result<_, Failure>| {
            !matches!(r, Err(f) if matches!(f.kind, FailureKind::NoPlan | FailureKind::TimeLimit(_)))
        }) {
            break;
        }
        if stage > 0 {
            eprintln!(
                "{}: no plan in the stage before ({:.3} s): searching {what}",
                problem.display(),
                budget.elapsed().as_secs_f64()
            );
        }
        // Each stage gets an equal share of the time left, so a stage that times out
        // leaves the later ones theirs.
        let left = whole.saturating_sub(budget.elapsed());
        planner.config.limits.time_limit = left / (STAGES.len() - stage) as u32;
        planner.config.pruning.sequential = sequential;
        planner.config.pruning.commit_candidate = commit_candidate;
        // On the problem's own state (undone after each search), not a copy of it.
        result = Some(planner.plan_in_place(&mut loaded.problem, ()));
    }
    let Some(result) = result else { bail!("no search stage ran") };
    let mut solution = match result {
        Ok(s) => s,
        Err(f) => {
            eprintln!("no plan for {}: {}", problem.display(), budget.failure_message(&f));
            return Ok(false);
        }
    };
    if let Some(ms) = args.anytime {
        // Branch and bound starts again from the root (without the failure memory: a
        // bound makes a node's outcome depend on the path).
        planner.config.improvement = Improvement::restarting(RESTART_NODES);
        planner.config.pruning.memo_failures = false;
        planner.config.limits.time_limit =
            Duration::from_millis(ms).min(whole.saturating_sub(budget.elapsed()));
        if let Ok(better) = planner.plan_in_place(&mut loaded.problem, ())
            && better.plan.len() < solution.plan.len()
        {
            solution = better;
        }
    }
    // The search returns only plans that reach the problem's `:goal`.
    let plan = hddl::write_plan_as_written(&solution.plan, &solution.objects, &[domain.source, &src]);
    match &args.out {
        Some(path) => cli::write_atomic_unsynced(path, plan.as_bytes())?,
        None => console.line(plan.trim_end())?,
    }
    // Formatted first: the standard error is unbuffered, and `eprintln!` with arguments
    // writes each piece with its own system call.
    let summary = format!(
        "{}: {} actions, {} nodes, {:.3} s\n",
        problem.display(),
        solution.plan.len(),
        solution.stats.nodes,
        budget.elapsed().as_secs_f64()
    );
    eprint!("{summary}");
    Ok(true)
}

impl Args {
    /// The problem file.
    fn problem(&self) -> &Path {
        self.problem.as_deref().unwrap_or(&self.domain)
    }

    /// The domain file: as given, or the one beside the problem.
    fn domain_file(&self) -> Result<PathBuf> {
        match &self.problem {
            Some(_) => Ok(self.domain.clone()),
            None => domain_beside(&self.domain),
        }
    }
}

/// The domain file of `problem`: `NAME-domain.hddl` beside `NAME.hddl` (Entertainment,
/// Monroe and PCP keep one domain per problem), else `domain.hddl` in its folder.
pub fn domain_beside(problem: &Path) -> Result<PathBuf> {
    let dir = problem.parent().unwrap_or(Path::new("."));
    let stem = problem.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let own = dir.join(format!("{stem}-domain.hddl"));
    let shared = dir.join("domain.hddl");
    match (own.is_file(), shared.is_file()) {
        (true, _) => Ok(own),
        (false, true) => Ok(shared),
        _ => bail!(
            "no domain beside {}: looked for {} and {}; name it: hddl DOMAIN PROBLEM",
            problem.display(),
            own.display(),
            shared.display()
        ),
    }
}

/// What to do with a domain that is not among the compiled ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotCompiled {
    /// Compile it on demand into a cached binary and run that ([`super::on_demand`]).
    CompileOnDemand,
    /// Refuse it (the on-demand binary itself, which has its one domain).
    Refuse,
}

/// The `hddl` command: parses the arguments, finds the domain among `compiled`
/// (folder, domain) by its text (`searched`: where they were found, for the message),
/// and plans; a domain not compiled in goes as `not_compiled` says.
pub fn main(
    compiled: &'static [(&'static str, &'static Compiled)],
    searched: &str,
    not_compiled: NotCompiled,
) -> ExitCode {
    // `RUST_LOG=htn=debug` traces the search (decompositions, steps, backtracks). Without
    // it no subscriber is built: setting one up is a measurable part of a small problem's
    // whole-process time.
    if std::env::var_os("RUST_LOG").is_some() {
        cli::trace_from_env();
    }
    let args = Args::parse();
    let mut console = cli::Console::new();
    let found = args.domain_file().and_then(|file| {
        let text = cli::read_text(&file)?;
        Ok((compiled.iter().find(|(_, c)| c.source == text).map(|(_, c)| *c), file, text))
    });
    let result = match found {
        Ok((Some(_), file, _)) if args.prepare => {
            eprintln!("{}: ready", file.display());
            Ok(true)
        }
        Ok((Some(domain), _, _)) => run(&args, domain, &mut console),
        Ok((None, file, text)) if not_compiled == NotCompiled::CompileOnDemand => {
            match super::on_demand::exec(&file, &text) {
                Ok(code) => return code,
                Err(e) => Err(e),
            }
        }
        Ok((None, file, _)) => {
            let list = if compiled.is_empty() {
                "none".to_string()
            } else {
                compiled.iter().map(|(l, _)| format!("`{l}`")).collect::<Vec<_>>().join(", ")
            };
            Err(anyhow::anyhow!(
                "{} is not a domain compiled into this binary (compiled in, from {searched}: {list})",
                file.display()
            ))
        }
        Err(e) => Err(e),
    };
    cli::finish(result, &mut console)
}

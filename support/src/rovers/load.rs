//! Loading an IPC Rovers problem file into the HTN domain and the waypoint planner.

use std::path::Path;

use anyhow::{Context, Result, bail};
use htn::pddl::{self, PddlError, PddlErrorKind};
use htn::prelude::*;
use htn::waypoints::{Positions, WaypointPlanner};
use htn::{Network, Problem, TaskDef};

use super::vocabulary::{Rover, SCHEMA, can_traverse, visible};
use super::{domain_check, reach};

/// Which domain the problem is loaded for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// Navigation delegated to the path planner: `at` facts become the rovers' positions.
    Hybrid,
    /// Navigation as a recursive method: `at` stays a fact.
    TaskOnly,
}

/// A problem ready to plan.
pub struct Loaded {
    /// The HTN problem: objects, initial state, one task per goal.
    pub problem: Problem,
    /// Each rover's graph (hybrid).
    pub planner: WaypointPlanner,
    /// Each rover's initial waypoint (hybrid).
    pub positions: Positions,
    /// Number of goals.
    pub goals: usize,
    /// The goals no plan can reach, each as `file:line:col: goal ... cannot be reached: why`
    /// (found before any search; see [`reach`]).
    pub unreachable: Vec<String>,
}

/// Loads `path` (checked against the PDDL `domain`) for `variant`; `goal_task` maps a
/// goal predicate to the task that achieves it.
pub fn load(
    domain: &pddl::Domain,
    path: &Path,
    variant: Variant,
    goal_task: fn(&str) -> Option<&'static TaskDef>,
) -> Result<Loaded> {
    let src = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    load_str(domain, &src, path, variant, goal_task)
}

/// Like [`load`], from the file's text (`path` names it in errors).
pub fn load_str(
    domain: &pddl::Domain,
    src: &str,
    path: &Path,
    variant: Variant,
    goal_task: fn(&str) -> Option<&'static TaskDef>,
) -> Result<Loaded> {
    let parsed = parse(domain, src, path)?;
    let skip: &[&str] = if variant == Variant::Hybrid { &["at"] } else { &[] };
    let (mut builder, skipped) = pddl::load_into(&SCHEMA, &parsed, Some(path), skip)?;
    let mut tasks = Vec::new();
    for (goal, def) in parsed.goal.iter().zip(goal_tasks(&parsed, path, goal_task)?) {
        let at = |message: String| PddlError::new(goal.span, PddlErrorKind::Htn { message }).with_file(path);
        let args = goal
            .atom
            .args
            .iter()
            .map(|a| builder.sym(&a.name))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| at(e.to_string()))?;
        tasks.push(Network::Task(builder.make_task(def, &args).map_err(|e| at(e.to_string()))?));
    }
    let goals = tasks.len();
    // The hybrid search may interleave goals (each action carries its own motion); with
    // navigation as separate tasks, interleaving would let one goal's walk strand
    // another's, so task-only goals go in order, as SHOP2's IPC domains did.
    builder.network(if variant == Variant::Hybrid {
        Network::Unordered(tasks)
    } else {
        Network::Ordered(tasks)
    })?;
    let problem = builder.build();

    let mut planner = WaypointPlanner::new();
    let mut positions = Vec::new();
    if variant == Variant::Hybrid {
        let rovers: Vec<Sym> = problem.objects.of_type(&SCHEMA, <Rover as htn::Object>::TYPE).collect();
        positions.resize(rovers.len(), Sym::NONE);
        for &r in &rovers {
            planner.add_robot(r);
        }
        for f in problem.state.facts(can_traverse::ID) {
            if problem.state.holds(visible::ID, &[f.arg(1), f.arg(2)]) {
                planner.add_edge(f.arg(0), f.arg(1), f.arg(2), 1);
            }
        }
        for (_, args) in &skipped.atoms {
            let (r, w) = (problem.objects.get(&args[0]), problem.objects.get(&args[1]));
            if let (Some(r), Some(w), Some(i)) = (r, w, r.and_then(|r| planner.robot_index(r))) {
                let _ = r;
                positions[i] = w;
            }
        }
        if let Some(i) = positions.iter().position(|&p| p == Sym::NONE) {
            bail!(
                "{}: rover `{}` has no `(at ...)` fact in :init",
                path.display(),
                problem.objects.name(rovers[i])
            );
        }
    }
    let unreachable = reach::unreachable_goals(&parsed)
        .into_iter()
        .map(|u| {
            PddlError::new(u.span, PddlErrorKind::Htn { message: u.to_string() }).with_file(path).to_string()
        })
        .collect();
    Ok(Loaded { problem, planner, positions, goals, unreachable })
}

/// Parses the problem text (read from `path`) and checks it against the PDDL `domain`.
pub fn parse(domain: &pddl::Domain, src: &str, path: &Path) -> Result<pddl::Problem> {
    let parsed = pddl::parse_problem(src).map_err(|e| e.with_file(path))?;
    parsed.check(domain).map_err(|e| e.with_file(path))?;
    Ok(parsed)
}

/// The task achieving each goal of `parsed` (read from `path`), or the first goal that is
/// not a Rovers goal: negated, or of another predicate.
pub fn goal_tasks(
    parsed: &pddl::Problem,
    path: &Path,
    goal_task: fn(&str) -> Option<&'static TaskDef>,
) -> Result<Vec<&'static TaskDef>> {
    parsed
        .goal
        .iter()
        .map(|goal| {
            let at = |message: String| PddlError::new(goal.span, PddlErrorKind::Htn { message }).with_file(path);
            let atom = format!(
                "({}{})",
                goal.atom.predicate,
                goal.atom.args.iter().map(|a| format!(" {}", a.name)).collect::<String>()
            );
            if !goal.positive {
                bail!(at(format!(
                    "negated goal `(not {atom})`: negated goals are not supported (the Rovers HTN achieves goals; it cannot promise that a fact stays false); remove the `not`"
                )));
            }
            goal_task(&goal.atom.predicate).ok_or_else(|| {
                at(format!(
                    "goal `{atom}` is not a Rovers goal: expected communicated_soil_data, communicated_rock_data or communicated_image_data"
                ))
                .into()
            })
        })
        .collect()
}

/// The Rovers domain compiled into the program: the IPC-2002 STRIPS domain the HTN
/// operators were written from (`data/rovers-ipc2002/domain.pddl`).
pub const COMPILED_DOMAIN: &str = include_str!("../../../data/rovers-ipc2002/domain.pddl");

/// Reads the PDDL domain file and checks it against [`COMPILED_DOMAIN`]: a file whose
/// actions, parameters, preconditions or effects differ is refused, the differences
/// spelled out.
pub fn domain(path: &Path) -> Result<pddl::Domain> {
    let found =
        pddl::load_domain(path).with_context(|| format!("reading the Rovers domain {}", path.display()))?;
    let compiled = pddl::parse_domain(COMPILED_DOMAIN).context("the compiled Rovers domain")?;
    domain_check::check(&path.display().to_string(), &found, &compiled).map_err(anyhow::Error::msg)?;
    Ok(found)
}

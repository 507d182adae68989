//! Repair from the current state, keeping the decomposition tree: the smallest subtree
//! that holds the broken step is decomposed again (its task re-planned from the state
//! the steps before it reach), the executed prefix and the other subtrees are kept (their
//! motions re-asked only where the world changed under them); if no subtree mends it,
//! the rest is re-planned from scratch. A repaired plan is then re-checked by replaying
//! it from the current state, every request asked afresh.

use std::time::{Duration, Instant};

use htn_core::replay::{ReplayError, replay};
use htn_core::{Failure, Network, Plan, Planner, Problem, Step, Task, TaskBody, TreeChild, TreeNode};
use thiserror::Error;

use super::monitor::{Finding, Graphs, Watch, graphs, reusable};
use super::{ExecuteError, Executor, planner_like};
use htn_geo::geometric::{InterfaceError, Poses, Trajectory};

/// How a plan was mended.
#[derive(Clone, Debug, PartialEq)]
pub enum Strategy {
    /// Nothing broke: every remaining step kept (motions re-asked where needed).
    Kept,
    /// The subtree of this task was decomposed again: `photo_at(B)`.
    Subtree(String),
    /// New tasks were planned after the remaining steps.
    Appended(String),
    /// The rest was re-planned from scratch.
    Replanned,
    /// Neither repair nor replanning found a plan: the mission stops.
    Impossible,
}

/// Why a plan cannot be mended or does not hold from the current state.
#[derive(Clone, Debug, Error)]
#[non_exhaustive]
pub enum RepairError {
    /// Neither repair nor replanning found a plan.
    #[error("no plan")]
    NoPlan,
    /// The problem and the changed world disagree.
    #[error(transparent)]
    Interface(#[from] InterfaceError),
    /// The path planner of the changed world cannot be made (see [`ExecuteError`]).
    #[error("{0}")]
    Planner(String),
    /// The search found no plan for the tasks to mend.
    #[error(transparent)]
    Search(#[from] Failure),
    /// A step no longer replays from the current state.
    #[error(transparent)]
    Replay(#[from] ReplayError),
    /// A step's motion is no longer free of the world's obstacles, or starts where no
    /// robot is.
    #[error("{step}: {reason}")]
    Motion {
        /// The step, with object names.
        step: String,
        /// Why its motion fails.
        reason: String,
    },
    /// The decomposition tree does not hold every step exactly once.
    #[error("the decomposition tree does not hold every step once")]
    Tree,
    /// A goal has no subtree in the decomposition tree.
    #[error("a goal has no subtree")]
    Goal,
}

impl From<ExecuteError> for RepairError {
    fn from(e: ExecuteError) -> Self {
        match e {
            ExecuteError::Interface(e) => Self::Interface(e),
            // The other refusals hold values that cannot be cloned (a world's error).
            other => Self::Planner(other.to_string()),
        }
    }
}

/// One repair: what broke, what was done, how long it took, how much of the plan stayed.
#[derive(Clone, Debug)]
pub struct Repair {
    /// How.
    pub strategy: Strategy,
    /// The tasks that arrived during execution and were dropped because not all fit
    /// (the least worth first), as plans print tasks: `(photo_at D)`.
    pub dropped: Vec<String>,
    /// The monitor's remarks.
    pub findings: Vec<Finding>,
    /// What broke and what was done, in words.
    pub explanation: String,
    /// Advice from the path planner's history (a viewpoint moved, requests refused).
    pub advice: Vec<String>,
    /// Time spent repairing (the monitor's check not included).
    pub elapsed: Duration,
    /// Share of the remaining steps kept (same action and arguments), 1 when none remained.
    pub stability: f64,
    /// Share of the remaining tasks' robot assignments kept.
    pub assignments: f64,
    /// Whether the repaired plan replays from the current state (every request asked
    /// again on the changed world) and covers every goal; else why not.
    pub valid: Result<(), RepairError>,
    /// Replanning from scratch on the same state, for comparison (when asked).
    pub replan: Option<Replan>,
}

/// Replanning the rest from scratch on the same state.
#[derive(Clone, Debug)]
pub struct Replan {
    /// Time taken.
    pub elapsed: Duration,
    /// Its stability (as [`Repair::stability`]), if it found a plan.
    pub stability: Option<f64>,
}

/// The step indices below `child`.
pub(crate) fn steps(child: &TreeChild) -> Vec<usize> {
    let mut v = Vec::new();
    child.steps_into(&mut v);
    v
}

/// The paths (child indices from the roots) of the nodes holding `step`, innermost first.
fn ancestors(tree: &[TreeChild], step: usize) -> Vec<Vec<usize>> {
    fn walk(children: &[TreeChild], step: usize, path: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        for (i, c) in children.iter().enumerate() {
            if let TreeChild::Node(n) = c
                && steps(c).contains(&step)
            {
                path.push(i);
                out.push(path.clone());
                walk(&n.children, step, path, out);
                path.pop();
            }
        }
    }
    let mut out = Vec::new();
    walk(tree, step, &mut Vec::new(), &mut out);
    out.reverse();
    out
}

fn node_at<'t>(tree: &'t [TreeChild], path: &[usize]) -> Option<&'t TreeNode> {
    let (first, rest) = path.split_first()?;
    match tree.get(*first)? {
        TreeChild::Node(n) if rest.is_empty() => Some(n),
        TreeChild::Node(n) => node_at(&n.children, rest),
        TreeChild::Step(_) => None,
    }
}

/// `tree` with step indices mapped (a step mapped to `None` is dropped, and a node left
/// empty with it) and the node at `at` replaced by `with`.
pub(crate) fn rebuild(
    tree: &[TreeChild],
    map: &dyn Fn(usize) -> Option<usize>,
    at: Option<&[usize]>,
    with: &[TreeChild],
) -> Vec<TreeChild> {
    let mut out = Vec::new();
    for (i, c) in tree.iter().enumerate() {
        let here = at.and_then(|p| p.split_first()).filter(|(f, _)| **f == i).map(|(_, rest)| rest);
        match c {
            TreeChild::Step(s) => out.extend(map(*s).map(TreeChild::Step)),
            TreeChild::Node(_) if here.is_some_and(<[usize]>::is_empty) => out.extend(with.iter().cloned()),
            TreeChild::Node(n) => {
                let children = rebuild(&n.children, map, here, with);
                if !children.is_empty() {
                    out.push(TreeChild::Node(Box::new(TreeNode { children, ..(**n).clone() })));
                }
            }
        }
    }
    out
}

/// The task a tree child stands for.
fn task_of(child: &TreeChild, plan: &Plan<Trajectory>) -> Option<Task> {
    match child {
        TreeChild::Node(n) => Some(n.task.clone()),
        TreeChild::Step(i) => plan.steps.get(*i).map(|s| Task { def: s.def, args: s.args.clone() }),
    }
}

/// The goals with no subtree in the plan yet (tasks that arrived).
fn pending(ex: &Executor<'_>) -> Vec<Task> {
    let mut roots: Vec<Task> = ex.plan.tree.iter().filter_map(|c| task_of(c, &ex.plan)).collect();
    ex.goals
        .iter()
        .filter(|g| match roots.iter().position(|r| r == *g) {
            Some(i) => {
                roots.swap_remove(i);
                false
            }
            None => true,
        })
        .cloned()
        .collect()
}

/// The unexecuted part of the tree as tasks, in plan order: each subtree none of whose
/// steps ran, and the remaining steps of those under way.
fn frontier(tree: &[TreeChild], plan: &Plan<Trajectory>, done: usize, out: &mut Vec<(usize, Task)>) {
    for c in tree {
        let s = steps(c);
        let Some(&first) = s.iter().min() else { continue };
        if s.iter().all(|&i| i >= done) {
            out.extend(task_of(c, plan).map(|t| (first, t)));
        } else if let TreeChild::Node(n) = c {
            frontier(&n.children, plan, done, out);
        }
    }
}

/// Replays `steps` from `state`/`poses` (both moved on), old motions kept where
/// [`reusable`], the others asked again.
fn replay_kept(
    ex: &mut Executor<'_>,
    graphs: &Graphs,
    state: &mut htn_core::State,
    poses: &mut Poses,
    steps: &[Step<Trajectory>],
) -> Result<Vec<Step<Trajectory>>, ReplayError> {
    let objects = ex.mission().problem.objects.clone();
    super::pinned::replay_pinned(&mut ex.geo, &objects, state, poses, steps, graphs, |_, _| ())
        .map(|r| r.steps)
}

/// Plans `tasks` (in order) from `state`/`poses` on the executor's planner.
fn plan_tasks(
    ex: &mut Executor<'_>,
    state: &htn_core::State,
    poses: &Poses,
    tasks: Vec<Task>,
) -> Result<Plan<Trajectory>, RepairError> {
    let mission = ex.mission();
    let problem = Problem {
        schema: mission.problem.schema,
        objects: mission.problem.objects.clone(),
        state: state.clone(),
        tasks: Network::Ordered(tasks.into_iter().map(Network::Task).collect()),
        // The repaired plan still has to end where the mission's would have.
        goal: mission.problem.goal.clone(),
    };
    // Stands in while the search owns the planner (no graph is built for it).
    let placeholder =
        htn_geo::geometric::GeometricPlanner::new(geo_planner::GeoPlanner::new(ex.world.clone()), &problem)?;
    let geo = std::mem::replace(&mut ex.geo, placeholder);
    let mut planner = Planner::new(geo).with_config(ex.config());
    let result = planner.plan(&problem, poses.clone());
    ex.geo = planner.path_planner;
    Ok(result?.plan)
}

/// Share of `old` steps found (same action and arguments) in `new`, each matched once.
pub fn stability(old: &[Step<Trajectory>], new: &[Step<Trajectory>]) -> f64 {
    if old.is_empty() {
        return 1.0;
    }
    let mut left: Vec<&Step<Trajectory>> = new.iter().collect();
    let kept = old
        .iter()
        .filter(|s| match left.iter().position(|n| n.name == s.name && n.args == s.args) {
            Some(i) => {
                left.swap_remove(i);
                true
            }
            None => false,
        })
        .count();
    kept as f64 / old.len() as f64
}

/// (root task, robot) of every remaining step that moves a robot.
fn assignments(plan: &Plan<Trajectory>, from: usize) -> Vec<(Task, htn_core::Sym)> {
    let mut out = Vec::new();
    for root in &plan.tree {
        let Some(task) = task_of(root, plan) else { continue };
        for i in steps(root).into_iter().filter(|&i| i >= from) {
            let s = &plan.steps[i];
            if let TaskBody::Operator(op) = &s.def.body
                && let Some(robot) = op.agent.and_then(|a| s.binding.get(a))
                && !out.contains(&(task.clone(), *robot))
            {
                out.push((task.clone(), *robot));
            }
        }
    }
    out
}

/// The plan `prefix ++ remaining` with `tree`.
fn joined(ex: &Executor<'_>, remaining: Vec<Step<Trajectory>>, tree: Vec<TreeChild>) -> Plan<Trajectory> {
    let mut steps = ex.plan.steps[..ex.done].to_vec();
    steps.extend(remaining);
    Plan { steps, tree }
}

/// The rest of `ex`'s plan re-planned from scratch (every unexecuted subtree and every
/// new goal, in plan order), with the tree's executed part kept.
pub fn replan(ex: &mut Executor<'_>) -> Result<Plan<Trajectory>, RepairError> {
    replan_without(ex, &[])
}

/// [`replan`] leaving out the untouched subtrees of the tasks `without`.
fn replan_without(ex: &mut Executor<'_>, without: &[Task]) -> Result<Plan<Trajectory>, RepairError> {
    let done = ex.done;
    let mut tasks = Vec::new();
    frontier(&ex.plan.tree, &ex.plan, done, &mut tasks);
    tasks.sort_by_key(|(first, _)| *first);
    let mut tasks: Vec<Task> = tasks.into_iter().map(|(_, t)| t).collect();
    // A dropped task's untouched subtree goes with it.
    for gone in without {
        if let Some(i) = tasks.iter().position(|t| t == gone) {
            tasks.remove(i);
        }
    }
    tasks.extend(pending(ex));
    let (state, poses) = (ex.state.clone(), ex.poses.clone());
    let sub = plan_tasks(ex, &state, &poses, tasks)?;
    let mut tree = rebuild(&ex.plan.tree, &|i| (i < done).then_some(i), None, &[]);
    tree.extend(sub.tree.iter().map(|c| c.remapped(&|i| i + done)));
    Ok(joined(ex, sub.steps, tree))
}

/// Re-decomposes the subtree at `path`; `None` if it does not mend the plan.
fn subtree(ex: &mut Executor<'_>, graphs: &Graphs, path: &[usize]) -> Option<(Plan<Trajectory>, String)> {
    let node = node_at(&ex.plan.tree, path)?.clone();
    let done = ex.done;
    let mine = node.steps();
    let first = *mine.iter().min()?;
    if mine.iter().any(|&i| i < done) {
        return None;
    }
    let len = ex.plan.steps.len();
    let before: Vec<usize> = (done..first).filter(|i| !mine.contains(i)).collect();
    let after: Vec<usize> = (first..len).filter(|i| !mine.contains(i)).collect();
    let pick =
        |ids: &[usize]| -> Vec<Step<Trajectory>> { ids.iter().map(|&i| ex.plan.steps[i].clone()).collect() };
    let (old_before, old_after) = (pick(&before), pick(&after));
    let (mut state, mut poses) = (ex.state.clone(), ex.poses.clone());
    let kept_before = replay_kept(ex, graphs, &mut state, &mut poses, &old_before).ok()?;
    let sub = plan_tasks(ex, &state, &poses, vec![node.task.clone()]).ok()?;
    let new_mine = replay_kept(ex, graphs, &mut state, &mut poses, &sub.steps).ok()?;
    let kept_after = replay_kept(ex, graphs, &mut state, &mut poses, &old_after).ok()?;
    // New positions: the prefix, the steps before, the subtree's, the steps after.
    let (nb, ns) = (before.len(), new_mine.len());
    let map = |i: usize| -> Option<usize> {
        if i < done {
            return Some(i);
        }
        if let Some(k) = before.iter().position(|&b| b == i) {
            return Some(done + k);
        }
        after.iter().position(|&a| a == i).map(|k| done + nb + ns + k)
    };
    let with: Vec<TreeChild> = sub.tree.iter().map(|c| c.remapped(&|i| i + done + nb)).collect();
    let tree = rebuild(&ex.plan.tree, &map, Some(path), &with);
    let mut remaining = kept_before;
    remaining.extend(new_mine);
    remaining.extend(kept_after);
    let objects = &ex.mission().problem.objects;
    Some((joined(ex, remaining, tree), node.task.display(objects).to_string()))
}

/// The task that arrived during execution and none of whose steps ran (not planned yet,
/// or planned and untouched) worth least, the latest of equal worth; `None` when there
/// is none.
fn least_worth(ex: &Executor<'_>) -> Option<Task> {
    let mut untouched = Vec::new();
    frontier(&ex.plan.tree, &ex.plan, ex.done, &mut untouched);
    let pending = pending(ex);
    let droppable = |t: &Task| pending.contains(t) || untouched.iter().any(|(_, u)| u == t);
    let worth = |i: usize| ex.arrived[i].1;
    (0..ex.arrived.len())
        .filter(|&i| droppable(&ex.arrived[i].0))
        .min_by(|&a, &b| worth(a).total_cmp(&worth(b)).then(b.cmp(&a)))
        .map(|i| ex.arrived[i].0.clone())
}

/// Mends `ex`'s plan after what `watch` found, installs the result, and says how: when
/// not all tasks that arrived fit, the least worth are dropped ([`Repair::dropped`]).
pub fn repair(ex: &mut Executor<'_>, watch: &Watch) -> Repair {
    let started = Instant::now();
    let old: Vec<Step<Trajectory>> = ex.remaining().to_vec();
    let old_assign = assignments(&ex.plan, ex.done);
    let graphs = graphs(ex);
    let goals = pending(ex);
    let names = |ex: &Executor<'_>, ts: &[Task]| -> String {
        ts.iter().map(|t| t.display(&ex.mission().problem.objects).to_string()).collect::<Vec<_>>().join(", ")
    };
    let mut attempt: Option<(Plan<Trajectory>, Strategy)> = None;
    // Whether the broken step's subtrees were re-decomposed before replanning (not
    // when new tasks wait: they are planned with the rest).
    let mut tried_subtrees = false;
    let mut why = watch.reason.clone().unwrap_or_else(|| "no step broken".to_owned());
    match (watch.broken, &watch.replayed) {
        (None, Some(replayed)) => {
            let tree = ex.plan.tree.clone();
            let plan = joined(ex, replayed.steps.clone(), tree);
            if goals.is_empty() {
                attempt = Some((plan, Strategy::Kept));
            } else {
                // New tasks after the rest: planned from where the rest leaves the robots.
                let (mut state, mut poses) = (ex.state.clone(), ex.poses.clone());
                let kept = replay_kept(ex, &graphs, &mut state, &mut poses, &replayed.steps);
                if let Ok(kept) = kept
                    && let Ok(sub) = plan_tasks(ex, &state, &poses, goals.clone())
                {
                    let offset = ex.done + kept.len();
                    let mut tree = plan.tree.clone();
                    tree.extend(sub.tree.iter().map(|c| c.remapped(&|i| i + offset)));
                    let mut remaining = kept;
                    remaining.extend(sub.steps);
                    let label = names(ex, &goals);
                    attempt = Some((joined(ex, remaining, tree), Strategy::Appended(label)));
                }
            }
        }
        (Some(broken), _) if goals.is_empty() => {
            tried_subtrees = true;
            for path in ancestors(&ex.plan.tree, broken) {
                if let Some((plan, task)) = subtree(ex, &graphs, &path) {
                    attempt = Some((plan, Strategy::Subtree(task)));
                    break;
                }
            }
        }
        _ => {}
    }
    if attempt.is_none() {
        match replan(ex) {
            Ok(plan) => attempt = Some((plan, Strategy::Replanned)),
            Err(e) => why = format!("{why}; replanning the rest from scratch finds no plan: {e}"),
        }
    }
    // New tasks that do not all fit: the least worth first (of equal worth, the latest),
    // dropped one at a time until the rest plans. The mission's own tasks stay.
    let (mut dropped, mut gone) = (Vec::new(), Vec::new());
    while attempt.is_none()
        && let Some(goal) = least_worth(ex)
    {
        dropped.push(goal.display(&ex.mission().problem.objects).to_string());
        if let Some(i) = ex.goals.iter().rposition(|g| *g == goal) {
            ex.goals.remove(i);
        }
        ex.arrived.retain(|(g, _)| *g != goal);
        gone.push(goal);
        match replan_without(ex, &gone) {
            Ok(plan) => attempt = Some((plan, Strategy::Replanned)),
            Err(e) => why = format!("{why}; without {}: no plan either: {e}", dropped.join(", ")),
        }
    }
    let elapsed = started.elapsed();
    let advice = advice(ex, &old, attempt.as_ref().map(|(p, _)| p));
    let Some((plan, strategy)) = attempt else {
        return Repair {
            dropped,
            strategy: Strategy::Impossible,
            findings: watch.findings.clone(),
            explanation: why,
            advice,
            elapsed,
            stability: 0.0,
            assignments: 0.0,
            valid: Err(RepairError::NoPlan),
            replan: None,
        };
    };
    let new = &plan.steps[ex.done..];
    let stability = stability(&old, new);
    let new_assign = assignments(&plan, ex.done);
    let assignments = if old_assign.is_empty() {
        1.0
    } else {
        old_assign.iter().filter(|a| new_assign.contains(a)).count() as f64 / old_assign.len() as f64
    };
    let mut explanation = match &strategy {
        Strategy::Kept => format!("{why}: every remaining step kept"),
        Strategy::Subtree(t) => format!("{why}: re-decomposed {t}, the rest kept"),
        Strategy::Appended(t) => format!("new task {t} planned after the remaining steps"),
        Strategy::Replanned if !dropped.is_empty() => format!("{why}; the rest re-planned from scratch"),
        Strategy::Replanned if tried_subtrees => {
            format!("{why}: no subtree mends it; the rest re-planned from scratch")
        }
        Strategy::Replanned => {
            format!("{why}: the rest re-planned from scratch with the new task {}", names(ex, &goals))
        }
        Strategy::Impossible => why.clone(),
    };
    if !dropped.is_empty() {
        explanation += &format!(" without the new task {}, which did not fit", dropped.join(", "));
    }
    ex.plan = plan;
    let valid = check(ex);
    Repair {
        dropped,
        strategy,
        findings: watch.findings.clone(),
        explanation,
        advice,
        elapsed,
        stability,
        assignments,
        valid,
        replan: None,
    }
}

/// The path planner's advice: where a moved viewpoint went, and which requests it refused.
fn advice(ex: &Executor<'_>, old: &[Step<Trajectory>], new: Option<&Plan<Trajectory>>) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(new) = new {
        for s in old {
            let (Some(a), Some(n)) = (
                &s.approach,
                new.steps[ex.done..]
                    .iter()
                    .find(|n| n.name == s.name && n.args == s.args)
                    .and_then(|n| n.approach.as_ref()),
            ) else {
                continue;
            };
            let (p, q) = (a.path.end.pose.position, n.path.end.pose.position);
            if (p - q).norm() > 0.05 {
                out.push(format!(
                    "{}: pose ({:.1}, {:.1}) replaced by the nearest free one, ({:.1}, {:.1}), {:.1} m away",
                    ex.name(s),
                    p.x,
                    p.y,
                    q.x,
                    q.y,
                    (p - q).norm()
                ));
            }
        }
    }
    for (key, reason) in ex.geo.geo.impossible_requests().into_iter().take(3) {
        out.push(format!("refused now: {key}: {reason}"));
    }
    out
}

/// Re-checks the plan's remaining steps from the current state by replaying them on a
/// fresh path planner of the current world (every request asked again), their motions
/// free of the world's obstacles, and every goal covered by the tree.
pub fn check(ex: &Executor<'_>) -> Result<(), RepairError> {
    let mut fresh = planner_like(&ex.geo, &ex.world, &ex.mission().problem)?;
    let (mut state, mut poses) = (ex.state.clone(), ex.poses.clone());
    let objects = &ex.mission().problem.objects;
    let steps = ex.remaining();
    replay(&mut fresh, objects, &mut state, &mut poses, steps, |_, _, _| None)?;
    let graphs = graphs(ex);
    let mut at = ex.poses.clone();
    for s in steps {
        at = reusable(s, &at, &graphs).map_err(|w| RepairError::Motion {
            step: ex.name(s),
            reason: w.unwrap_or_else(|| "starts where no robot is".to_owned()),
        })?;
    }
    let mut all = Vec::new();
    ex.plan.tree.iter().for_each(|c| c.steps_into(&mut all));
    all.sort_unstable();
    if !all.iter().copied().eq(0..ex.plan.steps.len()) {
        return Err(RepairError::Tree);
    }
    if !pending(ex).is_empty() {
        return Err(RepairError::Goal);
    }
    Ok(())
}

/// Replans from scratch on the executor's current state without installing, timed, with
/// its stability against the current remaining steps (for comparisons).
pub fn measure_replan(ex: &mut Executor<'_>, old: &[Step<Trajectory>]) -> Replan {
    let started = Instant::now();
    let result = replan(ex);
    let elapsed = started.elapsed();
    Replan { elapsed, stability: result.ok().map(|p| stability(old, &p.steps[ex.done..])) }
}

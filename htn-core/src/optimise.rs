//! Optimisation advice: changes of a plan that the path planner's metrics say are
//! cheaper, taken only if the plan stays valid.
//!
//! The path planner knows what each motion costs; the task planner knows which orders are
//! valid. [`swap_adjacent`] tries exchanging neighbouring actions: each candidate order is
//! replayed from the initial state (every precondition re-checked, every geometric
//! request re-sent from the new poses), and kept if it is valid and cheaper. Each change
//! kept is reported as an [`Advice`]: "swapping (photo r1 B) and (sample r1 A) saves
//! 12.4".

use crate::path_planner::PathPlanner;
use crate::plan::{Plan, Step};
use crate::problem::Problem;
use crate::task::DisplayTask;

/// A change of the plan, and what it saves.
#[derive(Clone, Debug, PartialEq)]
pub struct Advice {
    /// The two actions exchanged (positions in the plan before the change).
    pub swapped: (usize, usize),
    /// The actions, with object names: `["(photo r1 B)", "(sample r1 A)"]`.
    pub actions: [String; 2],
    /// The plan's cost before minus after.
    pub saves: f64,
}

/// A plan after optimisation, with the advice that was taken.
#[derive(Clone, Debug)]
pub struct Optimised<Path> {
    /// The plan (the one given, if no change helped).
    pub plan: Plan<Path>,
    /// The changes made, in order.
    pub advice: Vec<Advice>,
}

/// Replays `steps` from the problem's initial state: `None` if some precondition or
/// geometric request fails, else the steps with their new motions and costs.
fn replay<P: PathPlanner>(
    planner: &mut P,
    problem: &Problem,
    steps: &[Step<P::Path>],
    geometry: &P::Geometry,
) -> Option<(Vec<Step<P::Path>>, f64)>
where
    P::Path: Clone,
{
    let mut state = problem.state.clone();
    let mut geometry = geometry.clone();
    let replayed =
        crate::replay::replay(planner, &problem.objects, &mut state, &mut geometry, steps, |_, _, _| None)
            .ok()?;
    Some((replayed.steps, replayed.cost))
}

/// Tries exchanging neighbouring actions, keeping each exchange that leaves the plan
/// valid and cheaper, for at most `passes` passes over the plan (each pass costs about
/// one replay, so `n` geometric requests, per pair).
///
/// Validity is the actions' own: each precondition must hold where the action now
/// stands (the task network's ordering is not re-checked, as a plan validator would not).
/// A plan with an exchange is scheduled again with `separation` (the
/// [`PlanOutput::separation`](crate::PlanOutput::separation) it was planned with); one
/// without keeps its times.
pub fn swap_adjacent<P: PathPlanner>(
    planner: &mut P,
    problem: &Problem,
    plan: &Plan<P::Path>,
    geometry: &P::Geometry,
    (passes, separation): (usize, f64),
) -> Optimised<P::Path> {
    let mut best = plan.steps.clone();
    // Where each step of the plan given now stands, to keep the tree's indices right.
    let mut position: Vec<usize> = (0..best.len()).collect();
    let mut best_cost = plan.cost();
    let mut advice = Vec::new();
    for _ in 0..passes {
        let mut improved = false;
        for i in 0..best.len().saturating_sub(1) {
            let mut order = best.clone();
            order.swap(i, i + 1);
            if let Some((steps, cost)) = replay(planner, problem, &order, geometry)
                && cost < best_cost - 1e-9
            {
                let name = |s: &Step<P::Path>| {
                    DisplayTask { name: s.name, args: &s.args, objects: &problem.objects }.to_string()
                };
                advice.push(Advice {
                    swapped: (i, i + 1),
                    actions: [name(&best[i]), name(&best[i + 1])],
                    saves: best_cost - cost,
                });
                best = steps;
                best_cost = cost;
                for p in &mut position {
                    if *p == i {
                        *p = i + 1;
                    } else if *p == i + 1 {
                        *p = i;
                    }
                }
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
    if !advice.is_empty() {
        crate::schedule::schedule(&mut best, &mut problem.state.clone(), separation);
    }
    let tree = plan.tree.iter().map(|c| c.remapped(&|i| position.get(i).copied().unwrap_or(i))).collect();
    Optimised { plan: Plan { steps: best, tree }, advice }
}

//! The monitor: after an event, the first remaining step whose preconditions no longer
//! hold, and why. Symbolic preconditions are re-bound on the state the steps before it
//! reach; geometric ones are re-checked by the path planner on the changed world: a
//! trajectory or attitude pose the new obstacles touch, or a step that starts elsewhere
//! than planned, has its requests asked again, and a refusal breaks the step.

use std::sync::Arc;

use geo_planner::VisibilityGraph;
use htn_core::replay::Replayed;
use htn_core::{Step, Sym};
use rustc_hash::FxHashMap;

use super::{Executor, Ran};
use htn_geo::geometric::{Poses, Trajectory};

/// Something the monitor saw about one remaining step.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// The step's index in the plan.
    pub step: usize,
    /// The action, with object names.
    pub action: String,
    /// What: `its approach crosses `new rock`; re-planned around it`.
    pub what: String,
}

/// What the monitor found after one event.
#[derive(Clone, Debug)]
pub struct Watch {
    /// The first broken step (index in the plan), if any.
    pub broken: Option<usize>,
    /// Why it broke, in the author's words.
    pub reason: Option<String>,
    /// Every remark, in plan order.
    pub findings: Vec<Finding>,
    /// When nothing broke: the remaining steps as they now run (re-planned motions where
    /// the world changed under them, the others kept).
    pub replayed: Option<Replayed<Trajectory>>,
}

/// Each robot's index in the poses and its visibility graph on the current world.
pub(crate) type Graphs = FxHashMap<Sym, (usize, Arc<VisibilityGraph>)>;

/// The graphs of the executor's current world.
pub(crate) fn graphs(ex: &Executor<'_>) -> Graphs {
    let objects = &ex.mission().problem.objects;
    let mut out = Graphs::default();
    for r in ex.world.robots() {
        if let (Some(sym), Ok(graph)) = (objects.get(&r.name), ex.geo.geo.graph_for(&r.name))
            && let Some(i) = ex.geo.robot_index(sym)
        {
            out.insert(sym, (i, graph));
        }
    }
    out
}

/// Whether `step`'s old motions still serve from `poses` on the world of `graphs`: the
/// poses after them if so; else why not (`None`: it starts elsewhere than planned).
pub(crate) fn reusable(
    step: &Step<Trajectory>,
    poses: &Poses,
    graphs: &Graphs,
) -> Result<Poses, Option<String>> {
    let mut next = poses.clone();
    for (what, m) in [("approach", &step.approach), ("behaviour leg", &step.behaviour)] {
        let Some(m) = m else { continue };
        let Some((i, graph)) = graphs.get(&m.path.robot) else { return Err(None) };
        let (Some(first), Some(now)) = (m.path.points.first(), next.get(*i)) else { return Err(None) };
        if (first - now.pose.position).norm() > 1e-6 {
            return Err(None);
        }
        if m.path.points.windows(2).any(|w| !graph.segment_free(&w[0], &w[1])) {
            return Err(Some(format!("its {what} is blocked")));
        }
        if !graph.is_free(&m.path.end.pose.position) {
            let p = m.path.end.pose.position;
            return Err(Some(format!("its pose at ({:.1}, {:.1}) is blocked", p.x, p.y)));
        }
        next[*i] = m.path.end;
    }
    Ok(next)
}

/// Watches the remaining plan of `ex` after an event.
pub fn watch(ex: &mut Executor<'_>) -> Watch {
    let graphs = graphs(ex);
    let mut findings = Vec::new();
    let done = ex.done;
    let fresh = ex.fresh.join("`, `");
    let names: Vec<String> = ex.remaining().iter().map(|s| ex.name(s)).collect();
    // A step that failed without its effects stays first in the plan, to redo.
    if ex.failure_to_mend
        && let Some(last) = ex.executed_log().last()
        && last.ran == Ran::Failed
        && names.first() == Some(&last.action)
    {
        let reason = format!("{} failed: its effects are missing, so its task is not done", last.action);
        findings.push(Finding { step: done, action: last.action.clone(), what: reason.clone() });
        return Watch { broken: Some(done), reason: Some(reason), findings, replayed: None };
    }
    let mut state = ex.state.clone();
    let mut poses = ex.poses.clone();
    let steps = ex.remaining().to_vec();
    let objects = ex.mission().problem.objects.clone();
    let result = super::pinned::replay_pinned(
        &mut ex.geo,
        &objects,
        &mut state,
        &mut poses,
        &steps,
        &graphs,
        |i, why| {
            let what = match why {
                Some(w) if fresh.is_empty() => format!("{w}; asked again"),
                Some(w) => format!("{w} by `{fresh}`; asked again"),
                None => "it starts elsewhere than planned; asked again".to_owned(),
            };
            findings.push(Finding { step: done + i, action: names[i].clone(), what });
        },
    );
    match result {
        Ok(replayed) => Watch { broken: None, reason: None, findings, replayed: Some(replayed) },
        Err(e) => {
            Watch { broken: Some(done + e.index), reason: Some(e.to_string()), findings, replayed: None }
        }
    }
}

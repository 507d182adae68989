//! The path planner's heuristic advice: bindings ordered, and candidate tasks ranked,
//! by the information requests of the decompositions' `order_by` hints.

use super::Search;
use super::cursor::Cursor;
use crate::network::{Agenda, Route};
use crate::path_planner::{Impossible, ImpossibleKind, PathPlanner};
use crate::plan::Stats;
use crate::request::InformationRequest;
use crate::task::{Bindings, TaskBody};
use crate::vocabulary::Quantity;

/// Measures `order_by` of every binding from `geometry`, one information request each,
/// into `keyed` as `(value, binding index)`, in binding order. A binding whose hint the
/// path planner finds unreachable is left out (in a static world what is unreachable
/// from here stays so from every pose reachable from here), and the last such refusal
/// returned; a binding refused for any other reason gets an infinite value (tried last).
pub(super) fn measure<P: PathPlanner>(
    planner: &mut P,
    stats: &mut Stats,
    geometry: &P::Geometry,
    order_by: fn(&[crate::symbol::Sym]) -> Quantity,
    bindings: &Bindings,
    keyed: &mut Vec<(f64, u32)>,
) -> Option<Impossible> {
    let mut unreachable = None;
    for i in 0..bindings.len() {
        let request = InformationRequest { quantity: order_by(bindings.get(i)) };
        stats.information_requests += 1;
        match planner.information(geometry, &request) {
            Ok(value) => keyed.push((value, i as u32)),
            Err(reason) if reason.kind == ImpossibleKind::Unreachable => unreachable = Some(reason),
            Err(_) => keyed.push((f64::INFINITY, i as u32)),
        }
    }
    unreachable
}

/// Sorts measured keys nearest first, ties in binding (or list) order.
pub(super) fn nearest_first(keyed: &mut [(f64, u32)]) {
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
}

impl<P: PathPlanner> Search<'_, P> {
    /// Orders the cursor's candidates nearest first (see
    /// [`SearchOrder::rank_candidates`](super::SearchOrder::rank_candidates)).
    pub(super) fn rank(&mut self, c: &mut Cursor, agenda: Agenda, geometry: &P::Geometry) {
        self.lanes.fill_candidates(c, agenda, &self.cells);
        c.all_candidates = true;
        let candidates = &mut self.lanes.candidates[c.cands.range()];
        if candidates.len() < 2 {
            return;
        }
        // Primitive candidates go first, in list order; they continue decompositions
        // under way, and starting another task between two of their steps could take a
        // resource they rely on (a calibration, an empty store). The methods' keys only
        // matter once every primitive failed, so they are not measured then.
        let cells = &self.cells;
        let primitive =
            |route: &Route| agenda.task_at(cells, route).is_some_and(|(t, _)| t.def.is_primitive());
        if candidates.iter().any(primitive) {
            candidates.sort_by_key(|route| !primitive(route));
            return;
        }
        // Following an allocation, the candidates are the heads of robots' routes, in
        // any order: ranking them would ask every robot's distance to each of them.
        if self.config.allocation.is_some() {
            return;
        }
        // Nearest first among the first `rank_limit` candidates (a window over the list,
        // bounding the information requests per node); the others follow in list order.
        // A candidate's key is the nearest binding of its first applicable decomposition.
        let count = candidates.len();
        let window = count.min(self.config.order.rank_limit);
        let mut keyed: Vec<(f64, u32)> = Vec::with_capacity(count);
        let mut measured: Vec<(f64, u32)> = Vec::new();
        // The node's rows of the bindings lane, unused until it loads, hold each
        // decomposition's bindings in turn.
        let bindings = &mut self.lanes.bindings;
        bindings.restart_at(bindings.end(), 0);
        for (i, route) in self.lanes.candidates[c.cands.range()].iter().enumerate().take(window) {
            let mut key = 0.0;
            if let Some((task, _)) = agenda.task_at(&self.cells, route)
                && let TaskBody::Method(m) = &task.def.body
            {
                for d in m.decompositions {
                    bindings.reset(d.variables);
                    (d.bindings)(&task.args, self.state, bindings);
                    if bindings.is_empty() {
                        continue;
                    }
                    if let Some(order_by) = d.order_by {
                        measured.clear();
                        measure(self.planner, &mut self.stats, geometry, order_by, bindings, &mut measured);
                        key = measured.iter().map(|k| k.0).fold(f64::INFINITY, f64::min);
                    }
                    break;
                }
            }
            keyed.push((key, i as u32));
        }
        bindings.reset(0);
        self.perturb(&mut keyed);
        nearest_first(&mut keyed);
        keyed.extend((window..count).map(|i| (f64::INFINITY, i as u32)));
        let candidates = self.lanes.candidates(c);
        let ranked = keyed.into_iter().map(|(_, i)| candidates[i as usize].clone()).collect();
        self.lanes.set_candidates(c, ranked);
    }
}

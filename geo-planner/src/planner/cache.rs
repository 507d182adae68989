//! What a [`GeoPlanner`] remembers: one visibility graph per robot radius, the
//! shortest-path trees per source, and the history of answers.

use super::GeoPlanner;
use super::answers::Answer;
use super::validation::invalid;
use crate::error::{Impossible, ImpossibleKind};
use crate::shortest_path::ShortestPathTree;
use crate::visibility::VisibilityGraph;
use nalgebra::Point2;
use serde::Serialize;
use std::sync::{Arc, Mutex, MutexGuard};

/// Locks a cache; a poisoned lock still holds consistent data (every update is one
/// insertion), so it is used as is.
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The history key of a request.
pub(crate) fn key<T: Serialize>(t: &T) -> String {
    serde_json::to_string(t).unwrap_or_default()
}

impl GeoPlanner {
    /// The visibility graph for a disk of `radius` (built once, then shared).
    pub fn graph(&self, radius: f64) -> Result<Arc<VisibilityGraph>, Impossible> {
        let mut graphs = lock(&self.graphs);
        if let Some(g) = graphs.get(&radius.to_bits()) {
            return Ok(g.clone());
        }
        let g = VisibilityGraph::build_with(&self.world, radius, self.config.arc_segments)
            .map_err(|e| invalid(e.to_string()))?;
        let g = Arc::new(g);
        graphs.insert(radius.to_bits(), g.clone());
        lock(&self.history).stats.graph_builds += 1;
        Ok(g)
    }

    /// The visibility graph of a robot.
    pub fn graph_for(&self, robot: &str) -> Result<Arc<VisibilityGraph>, Impossible> {
        let r = self.robot(robot)?;
        self.graph(r.radius)
    }

    pub(crate) fn cached(&self, key: &str) -> Option<Answer> {
        lock(&self.history).get(key, |a| a.impossible().is_some())
    }

    pub(crate) fn store(&self, key: String, a: Answer) {
        let why = a.impossible();
        lock(&self.history).put(key, a, why);
    }

    /// The shortest-path tree of `graph` from `from` (cached).
    pub(crate) fn tree(
        &self,
        graph: &VisibilityGraph,
        from: &Point2<f64>,
    ) -> Result<Arc<ShortestPathTree>, Impossible> {
        let k = (graph.radius().to_bits(), from.x.to_bits(), from.y.to_bits());
        if let Some(t) = lock(&self.history).tree(&k) {
            return Ok(t);
        }
        let t = graph.tree_from(from).ok_or_else(|| {
            Impossible::new(
                ImpossibleKind::StartBlocked,
                format!("start ({}, {}) is inside an inflated obstacle or out of bounds", from.x, from.y),
            )
        })?;
        let t = Arc::new(t);
        lock(&self.history).put_tree(k, t.clone());
        Ok(t)
    }
}

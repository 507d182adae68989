//! What a [`GeoPlanner`] remembers: one visibility graph per robot radius, the
//! shortest-path trees per source, and the history of answers. Work stopped by a budget
//! leaves nothing behind: a half-built graph is dropped and a stopped request is not an
//! answer.

use super::GeoPlanner;
use super::answers::Answer;
use super::validation::invalid;
use crate::cspace::built;
use crate::error::{Impossible, ImpossibleKind};
use crate::limits::{Checkpoint, Refusal, Unlimited};
use crate::shortest_path::ShortestPathTree;
use crate::visibility::VisibilityGraph;
use nalgebra::Point2;
use parry2d_f64::math::Vector;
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
        self.graph_in(radius, &Unlimited).map_err(Refusal::into_impossible)
    }

    /// The visibility graph of a robot.
    pub fn graph_for(&self, robot: &str) -> Result<Arc<VisibilityGraph>, Impossible> {
        self.graph_for_in(robot, &Unlimited).map_err(Refusal::into_impossible)
    }

    pub(crate) fn graph_in<C: Checkpoint>(
        &self,
        radius: f64,
        c: &C,
    ) -> Result<Arc<VisibilityGraph>, Refusal<C::Stop>> {
        let mut graphs = lock(&self.graphs);
        if let Some(g) = graphs.get(&radius.to_bits()) {
            return Ok(g.clone());
        }
        let g = built::<VisibilityGraph, _>(&self.world, radius, self.config.arc_segments, c)
            .map_err(Refusal::Stopped)?
            .map_err(|e| invalid(e.to_string()))?;
        let g = Arc::new(g);
        graphs.insert(radius.to_bits(), g.clone());
        lock(&self.history).stats.graph_builds += 1;
        Ok(g)
    }

    pub(crate) fn graph_for_in<C: Checkpoint>(
        &self,
        robot: &str,
        c: &C,
    ) -> Result<Arc<VisibilityGraph>, Refusal<C::Stop>> {
        let r = self.robot(robot)?;
        self.graph_in(r.radius, c)
    }

    pub(crate) fn cached(&self, key: &str) -> Option<Answer> {
        lock(&self.history).get(key, |a| a.impossible().is_some())
    }

    pub(crate) fn store(&self, key: String, a: Answer) {
        let why = a.impossible();
        lock(&self.history).put(key, a, why);
    }

    /// Stores the answer of a request under `key` (`wrap` names its kind) and returns
    /// it; a stop is passed on, not stored.
    pub(crate) fn remember<T: Clone, S>(
        &self,
        key: String,
        res: Result<T, Refusal<S>>,
        wrap: fn(Result<T, Impossible>) -> Answer,
    ) -> Result<T, Refusal<S>> {
        match res {
            Ok(v) => {
                self.store(key, wrap(Ok(v.clone())));
                Ok(v)
            }
            Err(Refusal::No(e)) => {
                self.store(key, wrap(Err(e.clone())));
                Err(Refusal::No(e))
            }
            Err(stop) => Err(stop),
        }
    }

    /// The shortest-path tree of `graph` from `from` (cached).
    pub(crate) fn tree_in<C: Checkpoint>(
        &self,
        graph: &super::backend::Paths,
        from: &Point2<f64>,
        c: &C,
    ) -> Result<Arc<ShortestPathTree>, Refusal<C::Stop>> {
        let k = (graph.radius().to_bits(), from.x.to_bits(), from.y.to_bits());
        if let Some(t) = lock(&self.history).tree(&k) {
            return Ok(t);
        }
        c.check(|| format!("computing the shortest paths from ({}, {})", from.x, from.y))
            .map_err(Refusal::Stopped)?;
        let t = graph.tree_from(from).ok_or_else(|| start_blocked(from))?;
        let t = Arc::new(t);
        lock(&self.history).put_tree(k, t.clone());
        Ok(t)
    }

    /// The shortest-path tree of `graph` from `from` that a goal in the disc `toward`
    /// needs up to `limit` (see [`crate::navmesh::NavMesh::tree_within`]), and whether it
    /// is whole: the cached whole tree if there is one, else the mesh's search grown to
    /// `limit` (cached only when it came out whole from an undirected search, so a
    /// partial tree never answers another request).
    pub(crate) fn tree_within_in<C: Checkpoint>(
        &self,
        graph: &super::backend::Paths,
        from: &Point2<f64>,
        limit: f64,
        toward: Option<(Vector, f64)>,
        c: &C,
    ) -> Result<(Arc<ShortestPathTree>, bool), Refusal<C::Stop>> {
        let Some(m) = graph.mesh() else { return self.tree_in(graph, from, c).map(|t| (t, true)) };
        let k = (graph.radius().to_bits(), from.x.to_bits(), from.y.to_bits());
        if let Some(t) = lock(&self.history).tree(&k) {
            return Ok((t, true));
        }
        c.check(|| format!("computing the shortest paths from ({}, {}) out to {limit}", from.x, from.y))
            .map_err(Refusal::Stopped)?;
        let (t, whole) = m.tree_within(from, limit, toward).ok_or_else(|| start_blocked(from))?;
        let t = Arc::new(t);
        if whole && toward.is_none() {
            lock(&self.history).put_tree(k, t.clone());
        }
        Ok((t, whole))
    }
}

fn start_blocked(from: &Point2<f64>) -> Impossible {
    Impossible::new(
        ImpossibleKind::StartBlocked,
        format!("start ({}, {}) is inside an inflated obstacle or out of bounds", from.x, from.y),
    )
}

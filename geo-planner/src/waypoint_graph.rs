//! A simple planner over a weighted directed graph of named waypoints, with per-agent
//! edge sets (each robot may traverse different edges, like the IPC Rovers
//! `can_traverse` facts). Shortest paths by Dijkstra (`pathfinding`), with one cached
//! shortest-path tree per (agent, source).
//!
//! ```
//! use geo_planner::waypoint_graph::WaypointGraph;
//! let mut g = WaypointGraph::new();
//! for w in ["w0", "w1", "w2"] {
//!     g.add_waypoint(w, None);
//! }
//! g.add_undirected_edge("rover0", "w0", "w1", None).unwrap();
//! g.add_undirected_edge("rover0", "w1", "w2", None).unwrap();
//! let route = g.shortest_path("rover0", "w0", "w2").unwrap().unwrap();
//! assert_eq!(route.hops, 2);
//! assert_eq!(route.waypoints, ["w0", "w1", "w2"]);
//! // Another rover has no edges: unreachable.
//! assert!(g.shortest_path("rover1", "w0", "w2").unwrap().is_none());
//! ```

use crate::shortest_path::Cost;
use nalgebra::Point2;
use pathfinding::directed::dijkstra::dijkstra_all;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use thiserror::Error;

/// Errors of the waypoint graph.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WaypointError {
    /// No waypoint of that name.
    #[error("unknown waypoint {0:?}")]
    UnknownWaypoint(String),
    /// An edge weight that is negative, NaN or infinite.
    #[error("edge {from:?} -> {to:?}: weight {weight} must be finite and >= 0")]
    BadWeight {
        /// Edge origin.
        from: String,
        /// Edge end.
        to: String,
        /// The weight.
        weight: f64,
    },
    /// Waypoint coordinates that are NaN or infinite.
    #[error("waypoint {0:?}: non-finite coordinates")]
    NonFinite(String),
}

/// A route between waypoints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Route {
    /// Waypoint names from the source to the destination.
    pub waypoints: Vec<String>,
    /// Number of edges.
    pub hops: usize,
    /// Sum of the edge weights.
    pub length: f64,
}

#[derive(Debug)]
struct Tree {
    dist: Vec<f64>,
    parent: Vec<u32>,
}

const NONE: u32 = u32::MAX;

/// Weighted directed graph of named waypoints with per-agent edge sets.
#[derive(Debug, Default)]
pub struct WaypointGraph {
    names: Vec<String>,
    index: HashMap<String, u32>,
    coords: Vec<Option<Point2<f64>>>,
    /// agent -> adjacency (per waypoint: (to, weight)).
    edges: HashMap<String, Vec<Vec<(u32, f64)>>>,
    trees: Mutex<HashMap<(String, u32), Arc<Tree>>>,
    counters: Mutex<(u64, u64)>,
}

impl WaypointGraph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a waypoint (or updates its coordinates) and returns its index.
    pub fn add_waypoint(&mut self, name: &str, coords: Option<Point2<f64>>) -> usize {
        self.invalidate();
        if let Some(&i) = self.index.get(name) {
            if coords.is_some() {
                self.coords[i as usize] = coords;
            }
            return i as usize;
        }
        let i = self.names.len() as u32;
        self.names.push(name.to_string());
        self.index.insert(name.to_string(), i);
        self.coords.push(coords);
        for adj in self.edges.values_mut() {
            adj.push(Vec::new());
        }
        i as usize
    }

    /// Number of waypoints.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Is the graph empty?
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Waypoint names in insertion order.
    pub fn waypoints(&self) -> &[String] {
        &self.names
    }

    /// Coordinates of a waypoint, if known.
    pub fn coords(&self, name: &str) -> Option<Point2<f64>> {
        self.index.get(name).and_then(|&i| self.coords[i as usize])
    }

    fn id(&self, name: &str) -> Result<u32, WaypointError> {
        self.index.get(name).copied().ok_or_else(|| WaypointError::UnknownWaypoint(name.to_string()))
    }

    fn invalidate(&mut self) {
        if let Ok(t) = self.trees.get_mut() {
            t.clear();
        }
    }

    /// Adds a directed edge usable by `agent`. Weight `None`: the Euclidean distance when
    /// both waypoints have coordinates, else 1 (a hop).
    pub fn add_edge(
        &mut self,
        agent: &str,
        from: &str,
        to: &str,
        weight: Option<f64>,
    ) -> Result<(), WaypointError> {
        let (a, b) = (self.id(from)?, self.id(to)?);
        let w = match weight {
            Some(w) => w,
            None => match (self.coords[a as usize], self.coords[b as usize]) {
                (Some(p), Some(q)) => (q - p).norm(),
                _ => 1.0,
            },
        };
        if !w.is_finite() || w < 0.0 {
            return Err(WaypointError::BadWeight { from: from.to_string(), to: to.to_string(), weight: w });
        }
        self.invalidate();
        let n = self.names.len();
        let adj = self.edges.entry(agent.to_string()).or_insert_with(|| vec![Vec::new(); n]);
        if let Some(e) = adj[a as usize].iter_mut().find(|(t, _)| *t == b) {
            e.1 = w;
        } else {
            adj[a as usize].push((b, w));
        }
        Ok(())
    }

    /// Adds edges both ways.
    pub fn add_undirected_edge(
        &mut self,
        agent: &str,
        a: &str,
        b: &str,
        weight: Option<f64>,
    ) -> Result<(), WaypointError> {
        self.add_edge(agent, a, b, weight)?;
        self.add_edge(agent, b, a, weight)
    }

    /// Agents that have at least one edge.
    pub fn agents(&self) -> Vec<String> {
        let mut v: Vec<String> = self.edges.keys().cloned().collect();
        v.sort();
        v
    }

    /// Does `agent` have a direct edge `from -> to`?
    pub fn has_edge(&self, agent: &str, from: &str, to: &str) -> bool {
        match (self.edges.get(agent), self.index.get(from), self.index.get(to)) {
            (Some(adj), Some(&a), Some(&b)) => adj[a as usize].iter().any(|(t, _)| *t == b),
            _ => false,
        }
    }

    fn tree(&self, agent: &str, src: u32) -> Arc<Tree> {
        let k = (agent.to_string(), src);
        let mut trees = self.trees.lock().unwrap_or_else(|e| e.into_inner());
        let mut counters = self.counters.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = trees.get(&k) {
            counters.0 += 1;
            return t.clone();
        }
        counters.1 += 1;
        let n = self.names.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut parent = vec![NONE; n];
        dist[src as usize] = 0.0;
        if let Some(adj) = self.edges.get(agent) {
            let res = dijkstra_all(&src, |&v| {
                adj[v as usize].iter().map(|&(w, c)| (w, Cost(c))).collect::<Vec<_>>()
            });
            for (v, (p, c)) in res {
                if v != src {
                    dist[v as usize] = c.0;
                    parent[v as usize] = p;
                }
            }
        }
        let t = Arc::new(Tree { dist, parent });
        trees.insert(k, t.clone());
        t
    }

    fn route(&self, t: &Tree, src: u32, dst: u32) -> Option<Route> {
        if !t.dist[dst as usize].is_finite() {
            return None;
        }
        let mut ids = vec![dst];
        let mut cur = dst;
        for _ in 0..self.names.len() {
            if cur == src {
                break;
            }
            cur = t.parent[cur as usize];
            if cur == NONE {
                return None;
            }
            ids.push(cur);
        }
        ids.reverse();
        Some(Route {
            hops: ids.len() - 1,
            waypoints: ids.iter().map(|&i| self.names[i as usize].clone()).collect(),
            length: t.dist[dst as usize],
        })
    }

    /// Shortest route for `agent` (`Ok(None)`: unreachable).
    pub fn shortest_path(&self, agent: &str, from: &str, to: &str) -> Result<Option<Route>, WaypointError> {
        let (a, b) = (self.id(from)?, self.id(to)?);
        let t = self.tree(agent, a);
        Ok(self.route(&t, a, b))
    }

    /// Shortest route length (`Ok(None)`: unreachable).
    pub fn distance(&self, agent: &str, from: &str, to: &str) -> Result<Option<f64>, WaypointError> {
        Ok(self.shortest_path(agent, from, to)?.map(|r| r.length))
    }

    /// Hops on the shortest route (`Ok(None)`: unreachable).
    pub fn hops(&self, agent: &str, from: &str, to: &str) -> Result<Option<usize>, WaypointError> {
        Ok(self.shortest_path(agent, from, to)?.map(|r| r.hops))
    }

    /// The nearest reachable candidate and its route (one Dijkstra for all).
    pub fn nearest(
        &self,
        agent: &str,
        from: &str,
        candidates: &[&str],
    ) -> Result<Option<(usize, Route)>, WaypointError> {
        let a = self.id(from)?;
        let t = self.tree(agent, a);
        let mut best: Option<(usize, Route)> = None;
        for (i, c) in candidates.iter().enumerate() {
            let b = self.id(c)?;
            if let Some(r) = self.route(&t, a, b)
                && best.as_ref().is_none_or(|(_, br)| r.length < br.length)
            {
                best = Some((i, r));
            }
        }
        Ok(best)
    }

    /// Waypoints reachable by `agent` from `from` (including itself).
    pub fn reachable(&self, agent: &str, from: &str) -> Result<Vec<String>, WaypointError> {
        let a = self.id(from)?;
        let t = self.tree(agent, a);
        Ok(t.dist
            .iter()
            .enumerate()
            .filter(|(_, d)| d.is_finite())
            .map(|(i, _)| self.names[i].clone())
            .collect())
    }

    /// (tree cache hits, tree cache misses).
    pub fn tree_stats(&self) -> (u64, u64) {
        *self.counters.lock().unwrap_or_else(|e| e.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_agent_and_euclidean() {
        let mut g = WaypointGraph::new();
        g.add_waypoint("a", Some(Point2::new(0.0, 0.0)));
        g.add_waypoint("b", Some(Point2::new(3.0, 4.0)));
        g.add_waypoint("c", Some(Point2::new(6.0, 0.0)));
        g.add_edge("r1", "a", "b", None).unwrap();
        g.add_edge("r1", "b", "c", None).unwrap();
        g.add_edge("r2", "a", "c", None).unwrap();
        let r = g.shortest_path("r1", "a", "c").unwrap().unwrap();
        assert_eq!(r.length, 10.0);
        assert_eq!(g.distance("r2", "a", "c").unwrap(), Some(6.0));
        // Directed: no way back.
        assert_eq!(g.distance("r1", "c", "a").unwrap(), None);
        let (i, _) = g.nearest("r1", "a", &["c", "b"]).unwrap().unwrap();
        assert_eq!(i, 1);
        assert!(g.tree_stats().0 >= 1);
        assert!(matches!(g.distance("r1", "a", "zz"), Err(WaypointError::UnknownWaypoint(_))));
        assert!(g.add_edge("r1", "a", "b", Some(f64::NAN)).is_err());
        assert_eq!(g.reachable("r1", "a").unwrap().len(), 3);
        assert!(g.has_edge("r2", "a", "c"));
    }
}

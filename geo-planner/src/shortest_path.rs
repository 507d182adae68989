//! Paths, path costs and shortest-path trees (Dijkstra from one source, reusable for
//! many targets).

use crate::geom::{angle_of, to_vec, wrap_angle};
use nalgebra::Point2;
use pathfinding::num_traits::Zero;
use serde::{Deserialize, Serialize};
use std::ops::Add;

/// A polyline path with its Euclidean length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Path {
    /// Waypoints, from the start to the goal (at least one).
    pub waypoints: Vec<Point2<f64>>,
    /// Sum of the segment lengths.
    pub length: f64,
}

impl Path {
    /// A path from waypoints (consecutive duplicates dropped, length computed).
    pub fn new(mut waypoints: Vec<Point2<f64>>) -> Self {
        waypoints.dedup();
        // `+ 0.0`: an empty float sum is -0.0, which would print as a `-0.0` length.
        let length = waypoints.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>() + 0.0;
        Self { waypoints, length }
    }

    /// Time to drive the path at constant `speed` (infinite if `speed <= 0`).
    pub fn duration(&self, speed: f64) -> f64 {
        if speed > 0.0 {
            self.length / speed
        } else if self.length == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }

    /// Start point.
    pub fn start(&self) -> Option<Point2<f64>> {
        self.waypoints.first().copied()
    }

    /// End point.
    pub fn end(&self) -> Option<Point2<f64>> {
        self.waypoints.last().copied()
    }

    /// Heading of the last non-degenerate segment (`None` for a point path).
    pub fn final_direction(&self) -> Option<f64> {
        self.waypoints
            .windows(2)
            .rev()
            .find(|w| w[1] != w[0])
            .map(|w| angle_of(to_vec(&w[1]) - to_vec(&w[0])))
    }

    /// Total absolute turning (radians) of a holonomic robot that starts with heading
    /// `initial`, faces along each segment, and ends with heading `final_heading`.
    pub fn turning(&self, initial: f64, final_heading: f64) -> f64 {
        let mut h = initial;
        let mut total = 0.0;
        for w in self.waypoints.windows(2) {
            if w[1] == w[0] {
                continue;
            }
            let a = angle_of(to_vec(&w[1]) - to_vec(&w[0]));
            total += wrap_angle(a - h).abs();
            h = a;
        }
        total + wrap_angle(final_heading - h).abs()
    }
}

/// A non-negative path cost ordered totally (for `pathfinding`).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Cost(pub(crate) f64);

impl PartialEq for Cost {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}

impl Eq for Cost {}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost(self.0 + o.0)
    }
}

impl Zero for Cost {
    fn zero() -> Self {
        Cost(0.0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}

/// Node id of the query source in searches.
pub(crate) const SOURCE: u32 = u32::MAX;
/// Node id of the query target in searches.
pub(crate) const TARGET: u32 = u32::MAX - 1;

/// All shortest paths from one source point to the graph's vertices (one Dijkstra).
/// Query it for any number of targets with
/// [`VisibilityGraph::tree_path`](crate::VisibilityGraph::tree_path) and
/// [`VisibilityGraph::tree_distance`](crate::VisibilityGraph::tree_distance).
#[derive(Debug, Clone)]
pub struct ShortestPathTree {
    pub(crate) source: Point2<f64>,
    /// Distance from the source per graph vertex (`INFINITY` if unreached).
    pub(crate) dist: Vec<f64>,
    /// Parent per vertex (`SOURCE` for direct children of the source).
    pub(crate) parent: Vec<u32>,
}

impl ShortestPathTree {
    /// Dijkstra from `source`, linked to vertices by `links` (vertex, length), over the
    /// vertices of `adjacency` (per vertex: neighbour, length). The vertices are dense
    /// indices, so distances and parents are arrays and the queue holds plain pairs:
    /// `pathfinding`'s generic `dijkstra_all` hashes every vertex it reaches and
    /// allocates a successor list per vertex it expands, which made these trees most of
    /// a live repair's check (one tree per remaining step; `support/benches/revision.rs`).
    pub(crate) fn build(source: Point2<f64>, links: &[(u32, f64)], adjacency: &[Vec<(u32, f64)>]) -> Self {
        use std::cmp::Reverse;
        let n = adjacency.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut parent = vec![SOURCE; n];
        let mut queue = std::collections::BinaryHeap::with_capacity(n);
        for &(w, d) in links {
            if d < dist[w as usize] {
                dist[w as usize] = d;
                queue.push(Reverse((Cost(d), w)));
            }
        }
        while let Some(Reverse((Cost(d), v))) = queue.pop() {
            if d > dist[v as usize] {
                continue; // stale: `v` was reached by a shorter way since
            }
            for &(w, length) in &adjacency[v as usize] {
                let through = d + length;
                if through < dist[w as usize] {
                    dist[w as usize] = through;
                    parent[w as usize] = v;
                    queue.push(Reverse((Cost(through), w)));
                }
            }
        }
        Self { source, dist, parent }
    }

    /// The source point.
    pub fn source(&self) -> Point2<f64> {
        self.source
    }

    /// Number of graph vertices reached from the source.
    pub fn reached(&self) -> usize {
        self.dist.iter().filter(|d| d.is_finite()).count()
    }

    /// Vertex ids from the source's child down to `v` (inclusive).
    pub(crate) fn chain(&self, v: u32) -> Vec<u32> {
        let mut out = vec![v];
        let mut cur = v;
        // Bounded by the vertex count: a tree has no cycle.
        for _ in 0..self.parent.len() {
            let p = self.parent[cur as usize];
            if p == SOURCE {
                break;
            }
            out.push(p);
            cur = p;
        }
        out.reverse();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_basics() {
        let p = Path::new(vec![Point2::new(0.0, 0.0), Point2::new(3.0, 0.0), Point2::new(3.0, 4.0)]);
        assert_eq!(p.length, 7.0);
        assert_eq!(p.duration(2.0), 3.5);
        let t = p.turning(0.0, std::f64::consts::FRAC_PI_2);
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((p.final_direction().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}

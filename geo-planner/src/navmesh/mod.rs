//! The navigation-mesh path planner: the free space of a disk robot (obstacles inflated
//! first, exactly as for the [`VisibilityGraph`]) triangulated once, then searched with
//! Polyanya in f64 for each request. Building is O(n log n) in the obstacle vertices,
//! against O(n² log n) for the visibility graph, and a query expands only the triangles
//! between start and goal.
//!
//! Why our own search rather than the `polyanya` crate: it stores coordinates in f32,
//! which over a kilometre is a step of 6e-5 m (lengths then differ from the visibility
//! graph's by more than 1e-6 relative on large maps); its queries are point-to-point,
//! while requests here need one search for many targets and the distance of every
//! corner from a start (the tree that attitude requests search). The benchmark
//! (`benches/navmesh.rs`) compares the two side by side.
//!
//! ```
//! use geo_planner::navmesh::NavMesh;
//! use geo_planner::VisibilityGraph;
//! use nalgebra::Point2;
//!
//! let world = geo_planner::generate::random_squares(3, 200);
//! let mesh = NavMesh::build(&world, 0.3)?;
//! let graph = VisibilityGraph::build(&world, 0.3)?;
//! let (a, b) = (Point2::new(1.0, 1.0), Point2::new(70.0, 70.0));
//! if let (Some(p), Some(q)) = (mesh.shortest_path(&a, &b), graph.shortest_path(&a, &b)) {
//!     assert!((p.length - q.length).abs() <= 1e-6 * q.length);
//! }
//! # Ok::<(), geo_planner::WorldError>(())
//! ```

mod mesh;
mod search;

use crate::cspace::{CSpace, OnCSpace, built};
use crate::error::WorldError;
use crate::geom::{to_point, to_vec};
use crate::limits::{Checkpoint, Unlimited};
use crate::shortest_path::{Path, SOURCE, ShortestPathTree};
use crate::visibility::VisibilityGraph;
use crate::world::World;
use mesh::{Mesh, NONE};
use nalgebra::Point2;
use parry2d_f64::math::Vector;
use search::{START, Search};

/// Most search nodes one request may pop (a guard: a search ends long before on any
/// mesh this planner can build).
const MAX_POPS: usize = 1 << 26;

/// Work (tree nodes plus half-planes) a straight-segment cast may do before a query
/// falls back to the search.
const CAST_BUDGET: i64 = 64;

/// A navigation mesh for one robot radius, with its Polyanya search.
#[derive(Debug, Clone)]
pub struct NavMesh {
    /// The configuration space and its extremities, without visibility edges: the
    /// tree-based requests (attitude, distances) share the graph's code on it.
    bare: VisibilityGraph,
    mesh: Mesh,
}

impl NavMesh {
    /// Builds the mesh for a robot of `radius` (>= 0) with the default corner
    /// approximation.
    pub fn build(world: &World, radius: f64) -> Result<Self, WorldError> {
        Self::build_with(world, radius, crate::DEFAULT_ARC_SEGMENTS)
    }

    /// Builds the mesh with `arc_segments` segments per full turn of inflated corners.
    pub fn build_with(world: &World, radius: f64, arc_segments: usize) -> Result<Self, WorldError> {
        Unlimited::done(built(world, radius, arc_segments, &Unlimited))
    }
}

/// Built by [`built`], which asks whether to go on while the obstacles are inflated; the
/// mesh asks once more before the triangulation (which runs uninterrupted).
impl OnCSpace for NavMesh {
    fn bad_radius(radius: f64) -> WorldError {
        WorldError::NonFinite { item: "robot radius".into(), field: format!("{radius}") }
    }

    fn on<C: Checkpoint>(
        world: &World,
        radius: f64,
        cs: CSpace,
        c: &C,
    ) -> Result<Result<Self, WorldError>, C::Stop> {
        c.check(|| format!("triangulating the free space of {} obstacle pieces", cs.pieces.len()))?;
        let rings: Vec<Vec<parry2d_f64::math::Vector>> = if radius == 0.0 {
            world.obstacles().iter().map(|o| o.vertices.iter().map(to_vec).collect()).collect()
        } else {
            cs.pieces.iter().map(|p| p.pts.clone()).collect()
        };
        let Some(mesh) = Mesh::build(&cs, &rings) else {
            return Ok(Err(WorldError::Degenerate { item: "navigation mesh".into() }));
        };
        Ok(Ok(Self { bare: VisibilityGraph::bare(cs), mesh }))
    }
}

impl NavMesh {
    /// The robot radius the mesh was built for.
    pub fn radius(&self) -> f64 {
        self.cs().radius
    }

    pub(crate) fn cs(&self) -> &CSpace {
        &self.bare.cs
    }

    /// The graph-less view used by tree-based requests.
    pub(crate) fn bare(&self) -> &VisibilityGraph {
        &self.bare
    }

    /// Number of free triangles.
    pub fn triangle_count(&self) -> usize {
        self.mesh.tris.len()
    }

    /// Number of mesh vertices.
    pub fn vertex_count(&self) -> usize {
        self.mesh.pts.len()
    }

    /// The free triangles (for pictures).
    pub fn triangles(&self) -> Vec<[Point2<f64>; 3]> {
        self.mesh.tris.iter().map(|t| t.map(|v| to_point(self.mesh.pts[v as usize]))).collect()
    }

    /// Can the robot's centre be at `p`?
    pub fn is_free(&self, p: &Point2<f64>) -> bool {
        self.bare.is_free(p)
    }

    fn place(&self, p: &Point2<f64>) -> Option<u32> {
        if !self.is_free(p) {
            return None;
        }
        self.mesh.locate(to_vec(p), 4.0 * self.cs().eps)
    }

    fn search(
        &self,
        from: &Point2<f64>,
        targets: &[Point2<f64>],
        limit: f64,
        toward: Option<(Vector, f64)>,
    ) -> Option<search::Found> {
        let st = self.place(from)?;
        let ts: Vec<_> = targets.iter().map(|t| (to_vec(t), self.place(t).unwrap_or(NONE))).collect();
        Search::run(&self.mesh, to_vec(from), st, ts, self.cs().eps, limit, toward, MAX_POPS)
    }

    fn bends(&self, from: &Point2<f64>, to: &Point2<f64>, bends: &[u32]) -> Path {
        let mut pts = vec![*from];
        pts.extend(bends.iter().map(|&v| to_point(self.mesh.orig[v as usize])));
        pts.push(*to);
        Path::new(pts)
    }

    /// The shortest collision-free path, or `None` if either end is in collision or no
    /// path exists.
    pub fn shortest_path(&self, from: &Point2<f64>, to: &Point2<f64>) -> Option<Path> {
        self.shortest_paths(from, std::slice::from_ref(to)).pop().flatten()
    }

    /// Shortest paths from `from` to every target, from one search.
    pub fn shortest_paths(&self, from: &Point2<f64>, targets: &[Point2<f64>]) -> Vec<Option<Path>> {
        let mut out = vec![None; targets.len()];
        if !self.is_free(from) {
            return out;
        }
        // A short straight-segment cast first (the graph's answer, bit for bit, and
        // cheaper than a search on small maps); given up after `CAST_BUDGET` steps, where
        // a dense map makes the search cheaper: it finds a straight path as one with no bend.
        let mut rest = Vec::new();
        for (i, t) in targets.iter().enumerate() {
            if !self.is_free(t) {
                continue;
            }
            let mut budget = CAST_BUDGET;
            if self.cs().segment_clear_budget(to_vec(from), to_vec(t), &mut budget) == Some(true) {
                out[i] = Some(Path::new(vec![*from, *t]));
            } else {
                rest.push(i);
            }
        }
        if rest.is_empty() {
            return out;
        }
        let pts: Vec<_> = rest.iter().map(|&i| targets[i]).collect();
        if let Some(f) = self.search(from, &pts, f64::INFINITY, None) {
            for (k, r) in f.targets.into_iter().enumerate() {
                out[rest[k]] = r.map(|(_, b)| self.bends(from, &targets[rest[k]], &b));
            }
        }
        out
    }

    /// Shortest path lengths from `from` to every target, from one search.
    pub fn distances(&self, from: &Point2<f64>, targets: &[Point2<f64>]) -> Vec<Option<f64>> {
        self.shortest_paths(from, targets).into_iter().map(|p| p.map(|p| p.length)).collect()
    }

    /// The distance of every extremity (corner where a shortest path may bend) from
    /// `from`, by one exhaustive search: the same tree the visibility graph's Dijkstra
    /// gives, for the requests that search around many points (attitude regions).
    pub fn tree_from(&self, from: &Point2<f64>) -> Option<ShortestPathTree> {
        self.tree_within(from, f64::INFINITY, None).map(|(t, _)| t)
    }

    /// The part of [`NavMesh::tree_from`] a goal in the disc `toward` (centre, radius;
    /// `None`: anywhere) needs, up to `limit`: every extremity whose distance from `from`
    /// plus its distance to the disc is within `limit` (on the search's snapping grid)
    /// has the whole tree's distance and parent; the others may be unreached or too far
    /// (never nearer than their true distance). Also says whether the tree is whole
    /// (the search ran out before the limit).
    pub(crate) fn tree_within(
        &self,
        from: &Point2<f64>,
        limit: f64,
        toward: Option<(Vector, f64)>,
    ) -> Option<(ShortestPathTree, bool)> {
        let f = self.search(from, &[], limit, toward)?;
        let n = self.cs().extremities.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut parent = vec![SOURCE; n];
        for (v, &g) in f.root_g.iter().enumerate() {
            let e = self.mesh.extremity[v];
            if e == NONE || !g.is_finite() {
                continue;
            }
            dist[e as usize] = g;
            // Bends at non-extremities (collinear passes) are skipped up to the next one.
            let mut p = f.root_parent[v];
            for _ in 0..f.root_g.len() {
                if p == START || self.mesh.extremity[p as usize] != NONE {
                    break;
                }
                p = f.root_parent[p as usize];
            }
            parent[e as usize] = if p == START { SOURCE } else { self.mesh.extremity[p as usize] };
        }
        // Distances again along the tree on the unsnapped corners (the search ran on the
        // snapping grid): parents are nearer, so increasing order has them ready.
        let mut order: Vec<usize> = (0..n).filter(|&e| dist[e].is_finite()).collect();
        order.sort_by(|&a, &b| dist[a].total_cmp(&dist[b]));
        let ext = &self.cs().extremities;
        for e in order {
            let (from_p, base) = match parent[e] {
                SOURCE => (to_vec(from), 0.0),
                p => (ext[p as usize].p, dist[p as usize]),
            };
            dist[e] = base + from_p.distance(ext[e].p);
        }
        Some((ShortestPathTree { source: *from, dist, parent }, !f.cut))
    }
}

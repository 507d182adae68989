//! The reduced visibility graph of one robot radius: vertices are the convex
//! ("extremity") vertices of the inflated obstacles, edges only the bitangent segments
//! between them that stay in free space. Start and goal points are joined per query.

mod extend;
mod matrix;

use crate::cspace::{CSpace, OnCSpace, built};
use crate::error::WorldError;
use crate::geom::{to_point, to_vec};
use crate::limits::{Budget, BuildError, Checkpoint, Unlimited, thousands};
use crate::shortest_path::{Cost, Path, SOURCE, ShortestPathTree, TARGET};
use crate::sweep::{Scratch, SweepData, visible_from};
use crate::world::World;
use nalgebra::Point2;
use parry2d_f64::math::Vector;
use pathfinding::directed::astar::astar;

/// Work units (Bvh nodes plus half-planes) a vertex may spend on segment casts, per
/// `k log k`, before its remaining pairs go to the rotational sweep.
const PER_VERTEX_BUDGET: i64 = 4;

/// How [`VisibilityGraph::build_with_strategy`] decides which bitangent pairs see each
/// other. All strategies give identical graphs; they differ only in cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BuildStrategy {
    /// Exact `Bvh` segment cast per pair (the reference; O(n³) worst case).
    AllPairs,
    /// One rotational sweep per vertex for every pair (O(n² α(n) log n)).
    Sweep,
    /// Casts per vertex up to a budget of O(n log n) work, then the sweep (the default;
    /// worst case O(n² α(n) log n), as fast as the casts on spread-out maps).
    #[default]
    Bounded,
}

/// Reduced visibility graph over the configuration space of a disk of given radius.
///
/// Build cost: every pair of extremity vertices is first filtered by the O(1) bitangent
/// test (both neighbours of each end on the same side of the supporting line), and only
/// survivors are checked for collisions with a segment cast through parry's [`Bvh`] of
/// inflated convex pieces (early exit on the first hit). Each vertex may spend
/// O(k log k) work on its casts (`k` = edges of the inflated pieces); past that budget
/// its remaining pairs are answered by one rotational sweep around it, which bounds the
/// build by O(n² α(n) log n) on any map while leaving spread-out maps on the casts
/// ([`BuildStrategy::Bounded`]). See the crate README for measured growth.
///
/// [`Bvh`]: parry2d_f64::partitioning::Bvh
#[derive(Debug, Clone)]
pub struct VisibilityGraph {
    pub(crate) cs: CSpace,
    adj: Vec<Vec<(u32, f64)>>,
    edge_count: usize,
    /// Vertices whose pairs went (partly) to the rotational sweep.
    swept: usize,
}

/// The default builder ([`VisibilityGraph::build_with`], under a budget or not).
impl OnCSpace for VisibilityGraph {
    fn bad_radius(radius: f64) -> WorldError {
        WorldError::NonPositive { item: "visibility graph".into(), field: "radius".into(), value: radius }
    }

    fn on<C: Checkpoint>(_: &World, _: f64, cs: CSpace, c: &C) -> Result<Result<Self, WorldError>, C::Stop> {
        Self::build_bounded(cs, PER_VERTEX_BUDGET, c).map(Ok)
    }
}

impl VisibilityGraph {
    /// Builds the graph for a robot of `radius` (>= 0; 0 is a point robot) with the
    /// default corner approximation ([`DEFAULT_ARC_SEGMENTS`](crate::DEFAULT_ARC_SEGMENTS)).
    pub fn build(world: &World, radius: f64) -> Result<Self, WorldError> {
        Self::build_with(world, radius, crate::DEFAULT_ARC_SEGMENTS)
    }

    /// Builds the graph, approximating round corners with at most `arc_segments`
    /// segments per full turn.
    pub fn build_with(world: &World, radius: f64, arc_segments: usize) -> Result<Self, WorldError> {
        Unlimited::done(built(world, radius, arc_segments, &Unlimited))
    }

    /// [`VisibilityGraph::build_with`] under a [`Budget`]: the deadline and the cancel
    /// flag are checked once per vertex, and the budget's [`Progress`](crate::Progress)
    /// counts the vertices done, so a build that would take too long stops with
    /// [`BuildError::Stopped`] instead.
    pub fn build_within(
        world: &World,
        radius: f64,
        arc_segments: usize,
        budget: &Budget,
    ) -> Result<Self, BuildError> {
        Ok(built(world, radius, arc_segments, budget)??)
    }

    /// Builds the graph with an explicit [`BuildStrategy`]; every strategy yields the
    /// same vertices and edges. [`VisibilityGraph::build_with`] uses
    /// [`BuildStrategy::Bounded`].
    pub fn build_with_strategy(
        world: &World,
        radius: f64,
        arc_segments: usize,
        strategy: BuildStrategy,
    ) -> Result<Self, WorldError> {
        if !radius.is_finite() || radius < 0.0 {
            return Self::build_with(world, radius, arc_segments);
        }
        let cs = CSpace::build(world, radius, arc_segments)?;
        Ok(match strategy {
            BuildStrategy::AllPairs => Self::build_all_pairs(cs),
            BuildStrategy::Sweep => {
                let Ok(g) = Self::build_bounded(cs, 0, &Unlimited);
                g
            }
            BuildStrategy::Bounded => {
                let Ok(g) = Self::build_bounded(cs, PER_VERTEX_BUDGET, &Unlimited);
                g
            }
        })
    }

    /// The reference builder: all pairs, bitangent filter, exact `Bvh` segment cast.
    /// Worst case O(n³) (a cast may visit O(n) pieces).
    fn build_all_pairs(cs: CSpace) -> Self {
        let n = cs.extremities.len();
        let mut adj: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        let mut edge_count = 0;
        for i in 0..n {
            let ei = cs.extremities[i];
            for j in (i + 1)..n {
                let ej = cs.extremities[j];
                if !ei.bitangent(&ej) {
                    continue;
                }
                if cs.segment_clear(ei.p, ej.p) {
                    let d = ei.p.distance(ej.p);
                    adj[i].push((j as u32, d));
                    adj[j].push((i as u32, d));
                    edge_count += 1;
                }
            }
        }
        Self { cs, adj, edge_count, swept: 0 }
    }

    /// The bounded builder. For each vertex `i`, the pairs `(i, j > i)` passing the
    /// bitangent filter are cast as in [`Self::build_all_pairs`] while the casts of `i`
    /// stay within `factor * k log k` units of work (`k` = edges of the pieces plus
    /// split diagonals); once the budget is spent, the remaining pairs of `i` are
    /// answered by one rotational sweep around `i` ([`crate::sweep`], O(k α(k) log k)).
    /// Hence O(n k log k) in the worst case; on spread-out maps no sweep runs at all.
    /// `c` is asked before each vertex whether to go on, and told the progress.
    fn build_bounded<C: Checkpoint>(cs: CSpace, factor: i64, c: &C) -> Result<Self, C::Stop> {
        let n = cs.extremities.len();
        let k: usize = cs.pieces.iter().map(|p| p.planes.len()).sum::<usize>() + cs.diagonals.len() + 2;
        let per_vertex = factor.saturating_mul(k as i64).saturating_mul(i64::from(k.ilog2() + 1));
        let mut data: Option<SweepData> = None;
        let mut scratch = Scratch::default();
        let mut pending: Vec<u32> = Vec::new();
        let mut targets: Vec<Vector> = Vec::new();
        let mut clear: Vec<bool> = Vec::new();
        let mut adj: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        let mut edge_count = 0;
        let mut swept_vertices = 0;
        for i in 0..n {
            c.progress(i, n);
            c.check(|| {
                format!(
                    "building the visibility graph for radius {} m ({} of {} vertices done)",
                    cs.radius,
                    thousands(i),
                    thousands(n)
                )
            })?;
            let ei = cs.extremities[i];
            let mut budget = per_vertex;
            let mut swept = factor == 0;
            pending.clear();
            for j in (i + 1)..n {
                let ej = cs.extremities[j];
                if !ei.bitangent(&ej) {
                    continue;
                }
                if !swept {
                    match cs.segment_clear_budget(ei.p, ej.p, &mut budget) {
                        Some(true) => {
                            let d = ei.p.distance(ej.p);
                            adj[i].push((j as u32, d));
                            adj[j].push((i as u32, d));
                            edge_count += 1;
                            continue;
                        }
                        Some(false) => continue,
                        None => swept = true,
                    }
                }
                pending.push(j as u32);
            }
            if pending.is_empty() {
                continue;
            }
            swept_vertices += 1;
            let data = data.get_or_insert_with(|| SweepData::new(&cs));
            targets.clear();
            targets.extend(pending.iter().map(|&j| cs.extremities[j as usize].p));
            visible_from(&cs, data, ei.p, &targets, &mut clear, &mut scratch);
            for (&j, &c) in pending.iter().zip(&clear) {
                if c {
                    let d = ei.p.distance(cs.extremities[j as usize].p);
                    adj[i].push((j, d));
                    adj[j as usize].push((i as u32, d));
                    edge_count += 1;
                }
            }
        }
        c.progress(n, n);
        c.graph_built();
        Ok(Self { cs, adj, edge_count, swept: swept_vertices })
    }

    /// The configuration space alone, without visibility edges (the navigation mesh
    /// keeps one for the tree-based requests it shares with the graph).
    pub(crate) fn bare(cs: CSpace) -> Self {
        Self { adj: vec![Vec::new(); cs.extremities.len()], edge_count: 0, swept: 0, cs }
    }

    /// Robot radius of this graph.
    pub fn radius(&self) -> f64 {
        self.cs.radius
    }

    /// Number of vertices (extremities).
    pub fn node_count(&self) -> usize {
        self.adj.len()
    }

    /// Number of vertices whose pairs were (partly) answered by the rotational sweep
    /// because their segment casts exceeded the per-vertex budget (0 on spread-out maps
    /// and with [`BuildStrategy::AllPairs`]; every vertex with pairs left for
    /// [`BuildStrategy::Sweep`]).
    pub fn swept_vertex_count(&self) -> usize {
        self.swept
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.edge_count
    }

    /// Neighbours of vertex `v` with edge lengths (the vehicle search follows them).
    pub(crate) fn neighbours(&self, v: u32) -> &[(u32, f64)] {
        self.adj.get(v as usize).map_or(&[], Vec::as_slice)
    }

    /// Vertex positions.
    pub fn nodes(&self) -> Vec<Point2<f64>> {
        self.cs.extremities.iter().map(|e| to_point(e.p)).collect()
    }

    /// Undirected edges as point pairs.
    pub fn edges(&self) -> Vec<(Point2<f64>, Point2<f64>)> {
        let mut out = Vec::with_capacity(self.edge_count);
        for (i, l) in self.adj.iter().enumerate() {
            for &(j, _) in l {
                if (j as usize) > i {
                    out.push((
                        to_point(self.cs.extremities[i].p),
                        to_point(self.cs.extremities[j as usize].p),
                    ));
                }
            }
        }
        out
    }

    /// The inflated convex pieces (configuration-space obstacles), counter-clockwise.
    pub fn inflated_pieces(&self) -> Vec<Vec<Point2<f64>>> {
        self.cs.pieces.iter().map(|p| p.pts.iter().map(|v| to_point(*v)).collect()).collect()
    }

    /// Can the robot's centre be at `p` (inside the shrunk bounds, outside every inflated
    /// obstacle; touching is allowed)?
    pub fn is_free(&self, p: &Point2<f64>) -> bool {
        finite(p) && self.cs.point_free(to_vec(p))
    }

    /// Is the straight segment free for the robot's centre?
    pub fn segment_free(&self, a: &Point2<f64>, b: &Point2<f64>) -> bool {
        finite(a) && finite(b) && self.cs.segment_free(to_vec(a), to_vec(b))
    }

    /// Vertices visible from a free point `p` along a segment tangent to the obstacle at
    /// the vertex (only those can continue a shortest path), with distances.
    pub(crate) fn connect(&self, p: Vector) -> Vec<(u32, f64)> {
        let mut out = Vec::new();
        for (i, e) in self.cs.extremities.iter().enumerate() {
            if e.tangent_towards(p) && self.cs.segment_clear(e.p, p) {
                out.push((i as u32, e.p.distance(p)));
            }
        }
        out
    }

    /// The shortest collision-free path between two points (A* with the Euclidean
    /// heuristic), or `None` if either point is in collision or no path exists.
    pub fn shortest_path(&self, from: &Point2<f64>, to: &Point2<f64>) -> Option<Path> {
        if !self.is_free(from) || !self.is_free(to) {
            return None;
        }
        let (a, b) = (to_vec(from), to_vec(to));
        if self.cs.segment_clear(a, b) {
            return Some(Path::new(vec![*from, *to]));
        }
        let start_links = self.connect(a);
        if start_links.is_empty() {
            return None;
        }
        let goal_links = self.connect(b);
        if goal_links.is_empty() {
            return None;
        }
        let mut to_goal = vec![f64::NAN; self.node_count()];
        for &(v, d) in &goal_links {
            to_goal[v as usize] = d;
        }
        let pos = |v: u32| -> Vector {
            match v {
                SOURCE => a,
                TARGET => b,
                _ => self.cs.extremities[v as usize].p,
            }
        };
        let (ids, _) = astar(
            &SOURCE,
            |&v| {
                let mut succ: Vec<(u32, Cost)> = Vec::new();
                match v {
                    SOURCE => succ.extend(start_links.iter().map(|&(w, d)| (w, Cost(d)))),
                    TARGET => {}
                    _ => {
                        succ.extend(self.adj[v as usize].iter().map(|&(w, d)| (w, Cost(d))));
                        let g = to_goal[v as usize];
                        if !g.is_nan() {
                            succ.push((TARGET, Cost(g)));
                        }
                    }
                }
                succ
            },
            |&v| Cost(pos(v).distance(b)),
            |&v| v == TARGET,
        )?;
        Some(Path::new(ids.into_iter().map(|v| to_point(pos(v))).collect()))
    }

    /// One Dijkstra from a free point to every vertex; `None` if `from` is in collision.
    pub fn tree_from(&self, from: &Point2<f64>) -> Option<ShortestPathTree> {
        if !self.is_free(from) {
            return None;
        }
        let start_links = self.connect(to_vec(from));
        Some(ShortestPathTree::build(*from, &start_links, &self.adj))
    }

    /// Best last vertex (or the source itself, `SOURCE`) and total length to reach `to`.
    fn tree_best(&self, tree: &ShortestPathTree, to: &Point2<f64>) -> Option<(u32, f64)> {
        if !self.is_free(to) {
            return None;
        }
        let b = to_vec(to);
        let a = to_vec(&tree.source);
        if self.cs.segment_clear(a, b) {
            return Some((SOURCE, a.distance(b)));
        }
        self.best_anchor(tree, b, f64::INFINITY)
    }

    /// The vertex `v` minimising `dist(v) + |v b|` with `v` seeing `b` tangentially,
    /// considering only totals below `bound`. Vertices are tried in increasing order of
    /// that total, so the first visible one is optimal.
    pub(crate) fn best_anchor(&self, tree: &ShortestPathTree, b: Vector, bound: f64) -> Option<(u32, f64)> {
        // A heap, not a sort: the first visible vertex is usually among the nearest few,
        // so popping them costs O(n + k log n) against the sort's O(n log n) per query.
        // The tangent test (two orientations) goes first: a vertex that fails it is never
        // the answer, and the heap is then about half as large.
        let ext = &self.cs.extremities;
        let mut cand: std::collections::BinaryHeap<std::cmp::Reverse<(Cost, u32)>> = tree
            .dist
            .iter()
            .enumerate()
            .filter(|(_, d)| d.is_finite())
            .map(|(i, d)| (d + ext[i].p.distance(b), i as u32))
            .filter(|&(t, v)| t < bound && ext[v as usize].tangent_towards(b))
            .map(|(t, v)| std::cmp::Reverse((Cost(t), v)))
            .collect();
        while let Some(std::cmp::Reverse((Cost(total), v))) = cand.pop() {
            if self.cs.segment_clear(ext[v as usize].p, b) {
                return Some((v, total));
            }
        }
        None
    }

    /// Geodesic distance from the tree's source to `to`, if reachable.
    pub fn tree_distance(&self, tree: &ShortestPathTree, to: &Point2<f64>) -> Option<f64> {
        self.tree_best(tree, to).map(|(_, d)| d)
    }

    /// Shortest path from the tree's source to `to`, if reachable.
    pub fn tree_path(&self, tree: &ShortestPathTree, to: &Point2<f64>) -> Option<Path> {
        let (last, _) = self.tree_best(tree, to)?;
        Some(self.path_via(tree, last, to))
    }

    /// Path source -> ... -> `last` -> `to` in the tree.
    pub(crate) fn path_via(&self, tree: &ShortestPathTree, last: u32, to: &Point2<f64>) -> Path {
        let mut pts = vec![tree.source];
        if last != SOURCE {
            pts.extend(tree.chain(last).into_iter().map(|v| to_point(self.cs.extremities[v as usize].p)));
        }
        pts.push(*to);
        Path::new(pts)
    }

    /// Distance of vertex `v` in `tree` and its position.
    pub(crate) fn anchors<'a>(
        &'a self,
        tree: &'a ShortestPathTree,
    ) -> impl Iterator<Item = (u32, Vector, f64)> + 'a {
        tree.dist
            .iter()
            .enumerate()
            .filter(|(_, d)| d.is_finite())
            .map(|(i, d)| (i as u32, self.cs.extremities[i].p, *d))
    }

    /// Position of vertex `v`.
    pub(crate) fn node_pos(&self, v: u32) -> Vector {
        self.cs.extremities[v as usize].p
    }
}

fn finite(p: &Point2<f64>) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    #[test]
    fn around_a_box() {
        let w =
            World::builder(p(0., 0.), p(10., 10.)).rectangle("box", p(4., 2.), p(6., 8.)).build().unwrap();
        let g = VisibilityGraph::build(&w, 0.0).unwrap();
        assert_eq!(g.node_count(), 4);
        let path = g.shortest_path(&p(2., 5.), &p(8., 5.)).unwrap();
        let expected = 2.0 * (2f64.powi(2) + 3f64.powi(2)).sqrt() + 2.0;
        assert!((path.length - expected).abs() < 1e-9, "{}", path.length);
        let tree = g.tree_from(&p(2., 5.)).unwrap();
        assert!((g.tree_distance(&tree, &p(8., 5.)).unwrap() - expected).abs() < 1e-9);
        // Inflated: longer.
        let g1 = VisibilityGraph::build(&w, 0.5).unwrap();
        let p1 = g1.shortest_path(&p(2., 5.), &p(8., 5.)).unwrap();
        assert!(p1.length > expected);
        // Inside: none.
        assert!(g1.shortest_path(&p(5., 5.), &p(8., 5.)).is_none());
    }

    /// On leaning slats the budget runs out part-way for some vertices (casts first,
    /// then the sweep), and the graph is still the reference one.
    #[test]
    fn budget_switches_to_the_sweep_on_a_comb() {
        let mut b = World::builder(p(-1., -1.), p(70., 41.));
        for i in 0..60 {
            let x = 1.0 + i as f64 * 0.5;
            b = b
                .obstacle(format!("s{i}"), vec![p(x, 1.), p(x + 0.3, 1.), p(x + 30., 39.), p(x + 29.7, 39.)]);
        }
        let w = b.build().unwrap();
        for r in [0.0, 0.3] {
            let reference = VisibilityGraph::build_with_strategy(&w, r, 16, BuildStrategy::AllPairs).unwrap();
            let g = VisibilityGraph::build(&w, r).unwrap();
            assert!(g.swept > 0 && g.swept < g.node_count(), "swept {} of {}", g.swept, g.node_count());
            assert_eq!(reference.swept, 0);
            assert_eq!(g.adj.len(), reference.adj.len());
            for (x, y) in g.adj.iter().zip(&reference.adj) {
                let ids = |l: &Vec<(u32, f64)>| l.iter().map(|e| e.0).collect::<Vec<_>>();
                assert_eq!(ids(x), ids(y));
            }
        }
    }

    #[test]
    fn l_shape_point_robot_does_not_cut_diagonal() {
        // U-shaped obstacle; a point robot must not travel along internal diagonals.
        let w = World::builder(p(-5., -5.), p(10., 10.))
            .obstacle("L", vec![p(0., 0.), p(2., 0.), p(2., 1.), p(1., 1.), p(1., 2.), p(0., 2.)])
            .build()
            .unwrap();
        let g = VisibilityGraph::build(&w, 0.0).unwrap();
        // The reflex vertex (1,1) is not a graph vertex.
        assert!(g.nodes().iter().all(|q| *q != p(1., 1.)));
        for (a, b) in g.edges() {
            let m = Point2::from((a.coords + b.coords) / 2.0);
            let inside =
                m.x > 0. && m.x < 2. && m.y > 0. && m.y < 1. || m.x > 0. && m.x < 1. && m.y > 0. && m.y < 2.;
            assert!(!inside, "edge {a:?}-{b:?} crosses the obstacle");
        }
        let path = g.shortest_path(&p(1.0, -1.0), &p(1.0, 3.0)).unwrap();
        assert!(path.length > 4.0);
    }
}

//! Polyanya (Cui, Harabor, Grastien, IJCAI 2017) on the triangle mesh, in f64: search
//! nodes are (root, interval on a triangle edge) pairs; a root is the start or a corner
//! vertex where the path bends. One search serves many targets (each settled when its
//! goal node is popped; the heuristic is the least over the targets still open), and
//! with no target it runs to exhaustion, giving the exact distance of every corner that
//! can be a bend (the shortest-path tree the attitude requests use).

use super::mesh::{Mesh, NONE};
use crate::geom::orient;
use parry2d_f64::math::Vector;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The start as a root.
pub(crate) const START: u32 = u32::MAX - 1;

#[derive(Debug, Clone, Copy)]
struct Node {
    root: u32,
    /// Interval on edge `edge` of `tri`: `a` nearer vertex `edge`, `b` nearer `edge + 1`.
    a: Vector,
    b: Vector,
    a_vertex: bool,
    b_vertex: bool,
    tri: u32,
    edge: u8,
    g: f64,
}

#[derive(Debug, Clone, Copy)]
enum Item {
    Node(Node),
    /// Target `t` reached with its last bend at `root` (then possibly `via`).
    Goal {
        t: u32,
        root: u32,
        via: u32,
    },
}

/// A heap entry: the item lives in the search's arena, so the heap moves 24 bytes per
/// sift step instead of a whole node (the pops were a seventh of a query).
struct Entry {
    f: f64,
    g: f64,
    item: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o).is_eq()
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on f, ties to the larger g (deeper nodes first).
        o.f.total_cmp(&self.f).then(self.g.total_cmp(&o.g))
    }
}

/// What one search found.
#[derive(Debug, Clone)]
pub(crate) struct Found {
    /// Per target: (length, bends from the first to the last, excluding start and target).
    pub(crate) targets: Vec<Option<(f64, Vec<u32>)>>,
    /// Best distance per mesh vertex that became a root (`INFINITY` otherwise).
    pub(crate) root_g: Vec<f64>,
    /// Root from which each root was reached (`START` for the start).
    pub(crate) root_parent: Vec<u32>,
    /// Whether the search stopped at its distance limit with nodes left: then only the
    /// roots at most that far are settled.
    pub(crate) cut: bool,
}

/// Reflects `t` across the line through `a` and `b`.
fn reflect(t: Vector, a: Vector, b: Vector) -> Vector {
    let d = b - a;
    let l2 = d.length_squared();
    if l2 == 0.0 {
        return t;
    }
    let p = a + d * ((t - a).dot(d) / l2);
    p * 2.0 - t
}

/// Lower bound of the length from `r` through the segment `[a, b]` to `t`.
fn h_through(r: Vector, a: Vector, b: Vector, t: Vector) -> f64 {
    let (sr, st) = (orient(a, b, r), orient(a, b, t));
    let t = if (sr > 0.0 && st > 0.0) || (sr < 0.0 && st < 0.0) { reflect(t, a, b) } else { t };
    // Does the segment r-t cross the line segment [a, b]?
    let (o1, o2) = (orient(r, t, a), orient(r, t, b));
    if (o1 <= 0.0 && o2 >= 0.0) || (o1 >= 0.0 && o2 <= 0.0) {
        r.distance(t)
    } else {
        (r.distance(a) + a.distance(t)).min(r.distance(b) + b.distance(t))
    }
}

fn seg_dist(p: Vector, a: Vector, b: Vector) -> f64 {
    crate::geom::dist_point_segment(p, a, b)
}

/// Point where the line from `r` through `p` meets segment `x`-`y` (parameter in [0, 1]).
fn hit(r: Vector, p: Vector, x: Vector, y: Vector) -> f64 {
    let (ox, oy) = (orient(r, p, x), orient(r, p, y));
    let den = ox - oy;
    if den == 0.0 { 0.0 } else { (ox / den).clamp(0.0, 1.0) }
}

thread_local! {
    /// Clean per-vertex arrays (every `root_g` infinite, every parent `START`) left by
    /// the last point query on this thread: a query touches a few roots, and filling
    /// two arrays the size of the mesh each time cost a tenth of a small query.
    static ROOTS: std::cell::RefCell<(Vec<f64>, Vec<u32>)> = const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

/// Clean root arrays for a mesh of `n` vertices (pooled if the pool's fit).
fn take_roots(n: usize) -> (Vec<f64>, Vec<u32>) {
    let (g, p) = ROOTS.with(|r| std::mem::take(&mut *r.borrow_mut()));
    if g.len() == n && p.len() == n { (g, p) } else { (vec![f64::INFINITY; n], vec![START; n]) }
}

/// Returns clean root arrays to the pool.
fn give_roots(g: Vec<f64>, p: Vec<u32>) {
    ROOTS.with(|r| *r.borrow_mut() = (g, p));
}

pub(crate) struct Search<'m> {
    m: &'m Mesh,
    start: Vector,
    targets: Vec<(Vector, u32)>,
    open: Vec<bool>,
    heap: BinaryHeap<Entry>,
    /// The items of the heap's entries (slots are not reused: a search pops what it pushed).
    items: Vec<Item>,
    root_g: Vec<f64>,
    /// Vertices whose `root_g` was set (to clean the pooled arrays after a point query).
    touched: Vec<u32>,
    root_parent: Vec<u32>,
    result: Vec<Option<(f64, u32, u32)>>,
    /// (root, triangle) pairs already seen whole from a root on their edge: the fan
    /// around a root closes on itself, so each is expanded once.
    fans: rustc_hash::FxHashSet<(u32, u32)>,
    /// Successors of the node being expanded, before they go to the heap.
    out: Vec<Node>,
    eps: f64,
    /// With no target: a disc (centre, radius) holding every point the caller will ask
    /// about, so a node is ordered by the least distance to the disc through it.
    toward: Option<(Vector, f64)>,
}

impl<'m> Search<'m> {
    pub(crate) fn root_pos(&self, r: u32) -> Vector {
        if r == START { self.start } else { self.m.pts[r as usize] }
    }

    fn h(&self, r: Vector, a: Vector, b: Vector) -> f64 {
        let mut best = f64::INFINITY;
        let mut any = false;
        for (i, (t, _)) in self.targets.iter().enumerate() {
            if self.open[i] {
                any = true;
                best = best.min(h_through(r, a, b, *t));
            }
        }
        if any {
            best
        } else {
            // Both bound a root below this node plus its distance to the disc.
            let near = seg_dist(r, a, b);
            self.toward.map_or(near, |(t, rho)| near.max(h_through(r, a, b, t) - rho))
        }
    }

    fn push(&mut self, f: f64, g: f64, item: Item) {
        self.items.push(item);
        self.heap.push(Entry { f, g, item: (self.items.len() - 1) as u32 });
    }

    fn push_node(&mut self, n: Node) {
        self.out.push(n);
    }

    fn heap_push(&mut self, n: Node) {
        let r = self.root_pos(n.root);
        let f = n.g + self.h(r, n.a, n.b);
        self.push(f, n.g, Item::Node(n));
    }

    /// Enters the neighbour of `tri` across its edge `e` with the interval from `p` (near
    /// vertex `e`) to `q` (near vertex `e + 1`), given in `tri`'s orientation.
    #[allow(clippy::too_many_arguments)]
    fn succ(&mut self, root: u32, g: f64, tri: u32, e: usize, p: Vector, q: Vector, p_v: bool, q_v: bool) {
        let n = self.m.adj[tri as usize][e];
        // Point intervals are dropped: the cones on either side cover what they see.
        if n == NONE || p.distance(q) <= self.eps {
            return;
        }
        // The shared edge runs the other way in the neighbour (3: the mesh found none).
        let k = self.m.back[tri as usize][e];
        if k >= 3 {
            return;
        }
        self.push_node(Node { root, a: q, b: p, a_vertex: q_v, b_vertex: p_v, tri: n, edge: k, g });
    }

    /// Registers `v` as a root reached at `g` from `parent`; false if no better.
    fn new_root(&mut self, v: u32, g: f64, parent: u32) -> bool {
        let old = self.root_g[v as usize];
        if g < old - self.eps {
            if old == f64::INFINITY {
                self.touched.push(v);
            }
            self.root_g[v as usize] = g;
            self.root_parent[v as usize] = parent;
            true
        } else {
            g <= old + self.eps && self.root_parent[v as usize] == parent
        }
    }

    fn goals_in(&mut self, n: &Node, r: Vector, degenerate: bool) {
        for i in 0..self.targets.len() {
            let (t, tt) = self.targets[i];
            if !self.open[i] || tt != n.tri {
                continue;
            }
            let vis = degenerate || (orient(r, n.a, t) <= self.eps && orient(r, n.b, t) >= -self.eps);
            if vis {
                let g = n.g + r.distance(t);
                self.push(g, g, Item::Goal { t: i as u32, root: n.root, via: NONE });
                continue;
            }
            let tv = self.m.tris[n.tri as usize];
            let (v0, v1) = (tv[n.edge as usize], tv[(n.edge as usize + 1) % 3]);
            let side = if orient(r, n.a, t) > 0.0 { (n.a_vertex, v0, n.a) } else { (n.b_vertex, v1, n.b) };
            if side.0 && self.m.corner[side.1 as usize] {
                let g = n.g + r.distance(side.2) + side.2.distance(t);
                self.push(g, g, Item::Goal { t: i as u32, root: n.root, via: side.1 });
            }
        }
    }

    fn expand(&mut self, n: Node) {
        let tv = self.m.tris[n.tri as usize];
        let e = n.edge as usize;
        let (i0, i1, io) = (tv[e], tv[(e + 1) % 3], tv[(e + 2) % 3]);
        let (v0, v1, o) = (self.m.pts[i0 as usize], self.m.pts[i1 as usize], self.m.pts[io as usize]);
        let r = self.root_pos(n.root);
        let len = v0.distance(v1).max(f64::MIN_POSITIVE);
        let degenerate = orient(v0, v1, r).abs() / len <= self.eps;
        self.goals_in(&n, r, degenerate);
        let (e1, e2) = ((e + 1) % 3, (e + 2) % 3);
        if degenerate {
            // The root is on the entry edge: the whole triangle is seen from it.
            if seg_dist(r, v0, v1) > self.eps || !self.fans.insert((n.root, n.tri)) {
                return;
            }
            self.succ(n.root, n.g, n.tri, e1, v1, o, true, true);
            self.succ(n.root, n.g, n.tri, e2, o, v0, true, true);
            return;
        }
        // Far boundary v1 -> o -> v0, parameter s in [0, 2].
        let at = |s: f64| if s <= 1.0 { v1 + (o - v1) * s } else { o + (v0 - o) * (s - 1.0) };
        let param = |p: Vector| if orient(r, p, o) > 0.0 { hit(r, p, v1, o) } else { 1.0 + hit(r, p, o, v0) };
        let sb = if orient(r, n.b, o) == 0.0 { 1.0 } else { param(n.b) };
        let sa = if orient(r, n.a, o) == 0.0 { 1.0 } else { param(n.a) }.max(sb);
        // Emits the far boundary between s = lo and s = hi as successors with `root`.
        let emit = |me: &mut Self, root: u32, g: f64, lo: f64, hi: f64| {
            if lo < 1.0 {
                let h1 = hi.min(1.0);
                me.succ(root, g, n.tri, e1, at(lo), at(h1), lo == 0.0, h1 == 1.0);
            }
            if hi > 1.0 {
                let l2 = lo.max(1.0);
                me.succ(root, g, n.tri, e2, at(l2), at(hi), l2 == 1.0, hi == 2.0);
            }
        };
        emit(self, n.root, n.g, sb, sa);
        if n.b_vertex && self.m.corner[i1 as usize] && sb > 0.0 {
            let g = n.g + r.distance(v1);
            if self.new_root(i1, g, n.root) {
                emit(self, i1, g, 0.0, sb);
            }
        }
        if n.a_vertex && self.m.corner[i0 as usize] && sa < 2.0 {
            let g = n.g + r.distance(v0);
            if self.new_root(i0, g, n.root) {
                emit(self, i0, g, sa, 2.0);
            }
        }
    }

    /// Runs a search from `start` to `targets` (each with its triangle); with no target,
    /// to exhaustion, or until every node left has f above `limit`: a node's f bounds
    /// the distance of every root below it plus (with `toward`) that root's distance to
    /// the disc, so every root whose distance plus distance to the disc is within `limit`
    /// is then exact. `budget` bounds the nodes popped (`None`: ran out).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run(
        m: &'m Mesh,
        start: Vector,
        start_tri: u32,
        targets: Vec<(Vector, u32)>,
        eps: f64,
        limit: f64,
        toward: Option<(Vector, f64)>,
        budget: usize,
    ) -> Option<Found> {
        let nt = targets.len();
        let (root_g, root_parent) = take_roots(m.pts.len());
        let mut s = Search {
            m,
            start,
            open: vec![true; nt],
            targets,
            heap: BinaryHeap::new(),
            items: Vec::new(),
            root_g,
            touched: Vec::new(),
            root_parent,
            result: vec![None; nt],
            fans: Default::default(),
            out: Vec::new(),
            eps,
            toward,
        };
        let tv = m.tris[start_tri as usize];
        // The start sees its own triangle whole: targets there, and its three edges.
        for i in 0..nt {
            if s.targets[i].1 == start_tri {
                let g = start.distance(s.targets[i].0);
                s.push(g, g, Item::Goal { t: i as u32, root: START, via: NONE });
            }
        }
        for e in 0..3 {
            let (p, q) = (m.pts[tv[e] as usize], m.pts[tv[(e + 1) % 3] as usize]);
            s.succ(START, 0.0, start_tri, e, p, q, true, true);
        }
        while let Some(m) = s.out.pop() {
            s.heap_push(m);
        }
        let mut left = nt;
        for _ in 0..budget {
            if s.heap.peek().is_some_and(|e| e.f > limit) {
                return Some(s.finish(true));
            }
            let Some(Entry { item, g, .. }) = s.heap.pop() else {
                return Some(s.finish(false));
            };
            match s.items[item as usize] {
                Item::Goal { t, root, via } => {
                    if s.open[t as usize] {
                        s.open[t as usize] = false;
                        s.result[t as usize] = Some((g, root, via));
                        left -= 1;
                        if left == 0 {
                            return Some(s.finish(false));
                        }
                    }
                }
                Item::Node(n) => {
                    if n.root != START && s.root_g[n.root as usize] < n.g - s.eps {
                        continue; // a better path to this root exists
                    }
                    // Intermediate pruning (Cui et al.): a node with one successor under
                    // the same root is expanded at once, without a heap round trip (its f
                    // is no smaller, so the order of goals is unchanged).
                    let mut n = n;
                    let mut steps = 0;
                    loop {
                        s.expand(n);
                        steps += 1;
                        if s.out.len() == 1 && s.out[0].root == n.root && steps < budget {
                            n = s.out.pop().unwrap_or(n);
                            continue;
                        }
                        while let Some(m) = s.out.pop() {
                            s.heap_push(m);
                        }
                        break;
                    }
                }
            }
        }
        None
    }

    fn finish(self, cut: bool) -> Found {
        let chain = |root: u32, via: u32| {
            let mut out = Vec::new();
            if via != NONE {
                out.push(via);
            }
            let mut r = root;
            for _ in 0..self.root_g.len() {
                if r == START {
                    break;
                }
                out.push(r);
                r = self.root_parent[r as usize];
            }
            out.reverse();
            out
        };
        let targets = self.result.iter().map(|x| x.map(|(g, root, via)| (g, chain(root, via)))).collect();
        if self.targets.is_empty() {
            // A tree: the caller reads every root.
            return Found { targets, root_g: self.root_g, root_parent: self.root_parent, cut };
        }
        let (mut root_g, mut root_parent) = (self.root_g, self.root_parent);
        for &v in &self.touched {
            root_g[v as usize] = f64::INFINITY;
            root_parent[v as usize] = START;
        }
        give_roots(root_g, root_parent);
        Found { targets, root_g: Vec::new(), root_parent: Vec::new(), cut }
    }
}

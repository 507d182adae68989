//! The navigation mesh: a constrained Delaunay triangulation (spade) of the boundary of
//! the free space, that is the bounds minus the union of the inflated obstacle pieces (the
//! same [`CSpace`] the visibility graph uses). The pieces overlap (inflated neighbours,
//! occupancy pieces cut with a one-row overlap), often along nearly collinear edges:
//! splitting their crossings inside the triangulation trips spade's exactness checks. So
//! the union is taken first by `i_overlay`, on integer coordinates (a power-of-two grid of
//! at most 2^-29 of the map's half extent, exact in f64), whose contours never cross: the
//! triangulation then only inserts them. Bends are reported at the original corners
//! (`orig`), so path lengths are the visibility graph's, not the snapped grid's.

use crate::buckets::Buckets;
use crate::cspace::CSpace;
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay::{Overlay, ShapeType};
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::i_float::int::point::IntPoint;
use parry2d_f64::math::Vector;
use rustc_hash::FxHashMap as HashMap;
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2 as SP, Triangulation};

/// No triangle / no vertex.
pub(crate) const NONE: u32 = u32::MAX;

/// Free triangles with adjacency, corner flags and a point locator.
#[derive(Debug, Clone)]
pub(crate) struct Mesh {
    /// Vertex positions on the snapping grid (what the search runs on).
    pub(crate) pts: Vec<Vector>,
    /// The unsnapped position of each vertex: the obstacle corner it came from, or its
    /// grid position for points made by the union (crossings).
    pub(crate) orig: Vec<Vector>,
    /// Counter-clockwise vertex ids per free triangle.
    pub(crate) tris: Vec<[u32; 3]>,
    /// Free neighbour across edge `i` (from vertex `i` to vertex `i + 1`), or `NONE`.
    pub(crate) adj: Vec<[u32; 3]>,
    /// The edge of `adj[t][i]` that is edge `i` of `t` (run the other way), so a search
    /// entering a neighbour need not look for it.
    pub(crate) back: Vec<[u8; 3]>,
    /// Vertices touching blocked space: the only places a shortest path can bend.
    pub(crate) corner: Vec<bool>,
    /// Extremity index (in `CSpace::extremities`) per vertex, or `NONE`.
    pub(crate) extremity: Vec<u32>,
    grid: Buckets,
}

/// World coordinates to the integer grid of the union and back (a power-of-two scale,
/// so `unsnap` is exact up to the offset's rounding).
struct Snap {
    centre: Vector,
    scale: f64,
}

impl Snap {
    fn new(lo: Vector, hi: Vector) -> Snap {
        let centre = (lo + hi) * 0.5;
        let half = ((hi - lo) * 0.5).max_element().max(f64::MIN_POSITIVE);
        // i_overlay's own float adapter uses the same range: |coordinate| < 2^30.
        let scale = (2.0f64).powi(29 - half.log2().floor() as i32);
        Snap { centre, scale }
    }

    fn snap(&self, p: Vector) -> IntPoint {
        let q = (p - self.centre) * self.scale;
        // Clamped: pieces may stick out of the bounds (they are clipped by the union).
        let c = |v: f64| v.round().clamp(-(1 << 30) as f64, (1 << 30) as f64) as i32;
        IntPoint::new(c(q.x), c(q.y))
    }

    fn unsnap(&self, p: IntPoint) -> Vector {
        Vector::new(p.x as f64, p.y as f64) / self.scale + self.centre
    }
}

/// How far (in grid steps) every obstacle is shrunk before the union: enough for the
/// search's tolerance (`eps`, about 1 step) to see the passages where a shortest path
/// grazes corners on both sides, far below any real feature (16 steps is 3e-8 of the map's
/// half extent).
const SHRINK_STEPS: f64 = 16.0;

/// `ring` (either orientation) counter-clockwise and offset inward by `d` (mitred
/// corners, at most 8 `d` long on spikes), each point with the vertex it came from.
fn shrink(ring: &[Vector], d: f64) -> Vec<(Vector, Vector)> {
    let mut r: Vec<Vector> = Vec::with_capacity(ring.len());
    for &p in ring {
        if r.last() != Some(&p) {
            r.push(p);
        }
    }
    while r.len() > 1 && r.first() == r.last() {
        r.pop();
    }
    let n = r.len();
    let area: f64 = (0..n).map(|i| r[i].perp_dot(r[(i + 1) % n])).sum();
    if area < 0.0 {
        r.reverse();
    }
    let normal = |a: Vector, b: Vector| {
        let e = (b - a).normalize_or_zero();
        Vector::new(-e.y, e.x)
    };
    (0..n)
        .map(|i| {
            let (a, p, b) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
            let (n1, n2) = (normal(a, p), normal(p, b));
            let m = (n1 + n2) / (1.0 + n1.dot(n2)).max(1e-9);
            let m = if m.length() > 8.0 { m.normalize_or_zero() * 8.0 } else { m };
            (p + m * d, p)
        })
        .collect()
}

impl Mesh {
    /// Triangulates the free space of `cs`; `None` if the union's contours could not be
    /// inserted (they never cross: a failure would be a bug, reported, not a panic).
    ///
    /// `rings` are the obstacles as the union should see them: the world's polygons for a
    /// point robot (their convex pieces share diagonals), the inflated pieces otherwise.
    /// Each is first shrunk by a few grid steps: obstacles that only touch (a zero-width
    /// passage that the visibility graph, on open interiors, lets a point robot follow)
    /// then stay apart instead of merging, while real overlaps still merge.
    pub(crate) fn build(cs: &CSpace, rings: &[Vec<Vector>]) -> Option<Mesh> {
        let (lo, hi) = (cs.lo, cs.hi);
        let snap = Snap::new(lo, hi);
        let bounds = [lo, Vector::new(hi.x, lo.y), hi, Vector::new(lo.x, hi.y)].map(|p| snap.snap(p));
        let mut overlay = Overlay::new(cs.pieces.iter().map(|p| p.pts.len()).sum::<usize>() + 4);
        overlay.add_contour(&bounds, ShapeType::Subject);
        let mut orig_of: HashMap<IntPoint, Vector> = HashMap::default();
        let mut ring = Vec::new();
        for r in rings {
            ring.clear();
            for (p, o) in shrink(r, SHRINK_STEPS / snap.scale) {
                let q = snap.snap(p);
                orig_of.entry(q).or_insert(o);
                if ring.last() != Some(&q) && ring.first() != Some(&q) {
                    ring.push(q);
                }
            }
            if ring.len() >= 3 {
                overlay.add_contour(&ring, ShapeType::Clip);
            }
        }
        // Free space: outer contours counter-clockwise, holes clockwise, so the free side
        // of every contour edge is on its left.
        let shapes = overlay.overlay(OverlayRule::Difference, FillRule::NonZero);
        let mut index: HashMap<IntPoint, usize> = HashMap::default();
        let mut verts: Vec<IntPoint> = Vec::new();
        let mut edges: Vec<[usize; 2]> = Vec::new();
        let mut id = |p: IntPoint| {
            *index.entry(p).or_insert_with(|| {
                verts.push(p);
                verts.len() - 1
            })
        };
        for contour in shapes.iter().flatten() {
            let n = contour.len();
            for i in 0..n {
                let (a, b) = (id(contour[i]), id(contour[(i + 1) % n]));
                if a != b {
                    edges.push([a, b]);
                }
            }
        }
        let contour_edges = edges.clone();
        let sp: Vec<SP<f64>> = verts.iter().map(|p| SP::new(p.x as f64, p.y as f64)).collect();
        let mut conflict = false;
        let cdt: ConstrainedDelaunayTriangulation<SP<f64>> =
            ConstrainedDelaunayTriangulation::try_bulk_load_cdt(sp, edges, |_| conflict = true).ok()?;
        if conflict || cdt.num_vertices() != verts.len() {
            return None;
        }
        let pts: Vec<Vector> = verts.iter().map(|&p| snap.unsnap(p)).collect();
        let orig: Vec<Vector> = verts.iter().zip(&pts).map(|(q, p)| *orig_of.get(q).unwrap_or(p)).collect();
        let nf = cdt.num_inner_faces();
        let mut fv = Vec::with_capacity(nf);
        let mut fadj = Vec::with_capacity(nf);
        let mut fcon = Vec::with_capacity(nf);
        let mut face_id = vec![NONE; cdt.num_all_faces()];
        for (k, f) in cdt.inner_faces().enumerate() {
            face_id[f.fix().index()] = k as u32;
        }
        for f in cdt.inner_faces() {
            let es = f.adjacent_edges();
            fv.push(es.map(|e| e.from().fix().index() as u32));
            fadj.push(es.map(|e| e.rev().face().as_inner().map_or(NONE, |g| face_id[g.fix().index()])));
            fcon.push(es.map(|e| cdt.is_constraint_edge(e.as_undirected().fix())));
        }
        // Free space is on the left of every contour edge, and constraints bound the
        // free regions: flood from those left faces without crossing a constraint.
        let mut free = vec![false; nf];
        let mut stack = Vec::new();
        for [a, b] in contour_edges {
            let (a, b) = (FixedVertexHandle::from_index(a), FixedVertexHandle::from_index(b));
            let e = cdt.get_edge_from_neighbors(a, b)?;
            if let Some(f) = e.face().as_inner() {
                let f = face_id[f.fix().index()];
                if !free[f as usize] {
                    free[f as usize] = true;
                    stack.push(f);
                }
            }
        }
        while let Some(f) = stack.pop() {
            let f = f as usize;
            for i in 0..3 {
                let g = fadj[f][i];
                if !fcon[f][i] && g != NONE && !free[g as usize] {
                    free[g as usize] = true;
                    stack.push(g);
                }
            }
        }
        let mut new_id = vec![NONE; nf];
        let mut tris = Vec::new();
        for f in 0..nf {
            if free[f] {
                new_id[f] = tris.len() as u32;
                tris.push(fv[f]);
            }
        }
        let mut corner = vec![false; pts.len()];
        let mut adj = Vec::with_capacity(tris.len());
        for f in 0..nf {
            if !free[f] {
                for v in fv[f] {
                    corner[v as usize] = true;
                }
                continue;
            }
            let mut a = [NONE; 3];
            for i in 0..3 {
                let g = fadj[f][i];
                if g != NONE && free[g as usize] {
                    a[i] = new_id[g as usize];
                } else {
                    corner[fv[f][i] as usize] = true;
                    corner[fv[f][(i + 1) % 3] as usize] = true;
                }
            }
            adj.push(a);
        }
        let ext: HashMap<(u64, u64), u32> = cs
            .extremities
            .iter()
            .enumerate()
            .map(|(i, e)| ((e.p.x.to_bits(), e.p.y.to_bits()), i as u32))
            .collect();
        let extremity =
            orig.iter().map(|p| *ext.get(&(p.x.to_bits(), p.y.to_bits())).unwrap_or(&NONE)).collect();
        let back = tris
            .iter()
            .zip(&adj)
            .map(|(t, a)| {
                std::array::from_fn(|i| match a[i] {
                    NONE => 0,
                    n => {
                        let nv = tris[n as usize];
                        (0..3).find(|&k| nv[k] == t[(i + 1) % 3] && nv[(k + 1) % 3] == t[i]).unwrap_or(3)
                            as u8
                    }
                })
            })
            .collect();
        let boxes: Vec<(Vector, Vector)> = tris
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| pts[v as usize]);
                (a.min(b).min(c), a.max(b).max(c))
            })
            .collect();
        // Padded by a cell: points on a triangle's edge (within the locator's tolerance).
        let grid = Buckets::new(&boxes, 1.0);
        Some(Mesh { pts, orig, tris, adj, back, corner, extremity, grid })
    }

    /// The free triangle containing `p` (boundary included, with tolerance `eps`).
    pub(crate) fn locate(&self, p: Vector, eps: f64) -> Option<u32> {
        let mut best: Option<(f64, u32)> = None;
        for &t in self.grid.at(p) {
            let [a, b, d] = self.tris[t as usize].map(|v| self.pts[v as usize]);
            // The smallest signed distance to an edge line: >= -eps means inside.
            let m = [(a, b), (b, d), (d, a)]
                .iter()
                .map(|(u, v)| crate::geom::orient(*u, *v, p) / (*v - *u).length().max(f64::MIN_POSITIVE))
                .fold(f64::INFINITY, f64::min);
            if m >= -eps && best.is_none_or(|(bm, _)| m > bm) {
                best = Some((m, t));
            }
        }
        best.map(|(_, t)| t)
    }
}

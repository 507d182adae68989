//! The navigation mesh: a constrained Delaunay triangulation (spade, f64) of the bounds
//! and of every edge of the inflated obstacle pieces (crossings split), whose free
//! triangles are the configuration space exactly: the same [`CSpace`] the visibility
//! graph uses, so both planners answer for the same free space.

use crate::cspace::CSpace;
use parry2d_f64::math::Vector;
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2 as SP, Triangulation};
use std::collections::HashMap;

/// No triangle / no vertex.
pub(crate) const NONE: u32 = u32::MAX;

/// Free triangles with adjacency, corner flags and a point locator.
#[derive(Debug, Clone)]
pub(crate) struct Mesh {
    pub(crate) pts: Vec<Vector>,
    /// Counter-clockwise vertex ids per free triangle.
    pub(crate) tris: Vec<[u32; 3]>,
    /// Free neighbour across edge `i` (from vertex `i` to vertex `i + 1`), or `NONE`.
    pub(crate) adj: Vec<[u32; 3]>,
    /// Vertices touching blocked space: the only places a shortest path can bend.
    pub(crate) corner: Vec<bool>,
    /// Extremity index (in `CSpace::extremities`) per vertex, or `NONE`.
    pub(crate) extremity: Vec<u32>,
    grid: Grid,
}

#[derive(Debug, Clone)]
struct Grid {
    lo: Vector,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Mesh {
    /// Triangulates with crossing constraints split (exact free space); if spade's
    /// exactness checks trip on overlapping, nearly collinear outlines (inflated map
    /// pieces), triangulates again with crossing constraints skipped, where the
    /// per-triangle classification keeps only wholly free triangles (conservative).
    pub(crate) fn build(cs: &CSpace) -> Option<Mesh> {
        let split = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| Self::build_split(cs, true)));
        match split {
            Ok(m) => m,
            Err(_) => Self::build_split(cs, false),
        }
    }

    fn build_split(cs: &CSpace, split: bool) -> Option<Mesh> {
        let mut cdt: ConstrainedDelaunayTriangulation<SP<f64>> = ConstrainedDelaunayTriangulation::new();
        let mut ids: HashMap<(u64, u64), FixedVertexHandle> = HashMap::new();
        let mut vid = |cdt: &mut ConstrainedDelaunayTriangulation<SP<f64>>, p: Vector| {
            let k = (p.x.to_bits(), p.y.to_bits());
            if let Some(h) = ids.get(&k) {
                return Some(*h);
            }
            let h = cdt.insert(SP::new(p.x, p.y)).ok()?;
            ids.insert(k, h);
            Some(h)
        };
        let (lo, hi) = (cs.lo, cs.hi);
        let mut rings: Vec<Vec<Vector>> =
            vec![vec![lo, Vector::new(hi.x, lo.y), hi, Vector::new(lo.x, hi.y)]];
        rings.extend(cs.pieces.iter().map(|p| p.pts.clone()));
        let mut edges = Vec::new();
        for r in &rings {
            let hs: Option<Vec<_>> = r.iter().map(|p| vid(&mut cdt, *p)).collect();
            let hs = hs?;
            let n = hs.len();
            for i in 0..n {
                if hs[i] != hs[(i + 1) % n] {
                    edges.push((hs[i], hs[(i + 1) % n]));
                }
            }
        }
        for &(a, b) in &edges {
            if cdt.exists_constraint(a, b) {
                continue;
            }
            if split {
                cdt.add_constraint_and_split(a, b, |v| v);
            } else {
                cdt.try_add_constraint(a, b);
            }
        }
        if split {
            for (a, c, _) in &cs.diagonals {
                if let (Some(a), Some(c)) = (vid(&mut cdt, *a), vid(&mut cdt, *c))
                    && !cdt.exists_constraint(a, c)
                {
                    cdt.add_constraint_and_split(a, c, |v| v);
                }
            }
        }
        let pts: Vec<Vector> = cdt.vertices().map(|v| Vector::new(v.position().x, v.position().y)).collect();
        // All inner faces with neighbours; regions bounded by constraints share one class.
        let nf = cdt.num_inner_faces();
        let mut fv = Vec::with_capacity(nf);
        let mut fadj = Vec::with_capacity(nf);
        let mut fcon = Vec::with_capacity(nf);
        let mut index = HashMap::with_capacity(nf);
        for (k, f) in cdt.inner_faces().enumerate() {
            index.insert(f.fix().index(), k as u32);
        }
        for f in cdt.inner_faces() {
            let es = f.adjacent_edges();
            fv.push(es.map(|e| e.from().fix().index() as u32));
            fadj.push(es.map(|e| e.rev().face().as_inner().map_or(NONE, |g| index[&g.fix().index()])));
            fcon.push(es.map(|e| cdt.is_constraint_edge(e.as_undirected().fix())));
        }
        // A triangle holds no vertex inside, so it is free exactly when its centre is
        // free and no obstacle enters it through an edge. Constraint edges lie on
        // obstacle boundaries and never enter one; the others are cast once.
        let mut edge_clear: HashMap<(u32, u32), bool> = HashMap::new();
        let free: Vec<bool> = (0..nf)
            .map(|f| {
                let [a, b, c] = fv[f].map(|v| pts[v as usize]);
                cs.point_free((a + b + c) / 3.0)
                    && (0..3).all(|i| {
                        let (u, v) = (fv[f][i], fv[f][(i + 1) % 3]);
                        fcon[f][i]
                            || *edge_clear
                                .entry((u.min(v), u.max(v)))
                                .or_insert_with(|| cs.segment_clear(pts[u as usize], pts[v as usize]))
                    })
            })
            .collect();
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
            pts.iter().map(|p| *ext.get(&(p.x.to_bits(), p.y.to_bits())).unwrap_or(&NONE)).collect();
        let grid = Grid::new(&pts, &tris);
        Some(Mesh { pts, tris, adj, corner, extremity, grid })
    }

    /// The free triangle containing `p` (boundary included, with tolerance `eps`).
    pub(crate) fn locate(&self, p: Vector, eps: f64) -> Option<u32> {
        let g = &self.grid;
        let cx = ((p.x - g.lo.x) / g.cell).floor();
        let cy = ((p.y - g.lo.y) / g.cell).floor();
        if !(cx >= 0.0 && cy >= 0.0 && (cx as usize) < g.nx && (cy as usize) < g.ny) {
            return None;
        }
        let c = cy as usize * g.nx + cx as usize;
        let mut best: Option<(f64, u32)> = None;
        for &t in &g.items[g.start[c] as usize..g.start[c + 1] as usize] {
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

impl Grid {
    fn new(pts: &[Vector], tris: &[[u32; 3]]) -> Grid {
        let (mut lo, mut hi) = (Vector::splat(f64::INFINITY), Vector::splat(f64::NEG_INFINITY));
        for t in tris {
            for &v in t {
                lo = lo.min(pts[v as usize]);
                hi = hi.max(pts[v as usize]);
            }
        }
        if tris.is_empty() {
            return Grid { lo: Vector::ZERO, cell: 1.0, nx: 0, ny: 0, start: vec![0], items: vec![] };
        }
        let ext = (hi - lo).max(Vector::splat(1e-9));
        let cell = (ext.x * ext.y / tris.len() as f64).sqrt().max(ext.x.max(ext.y) / 4096.0);
        let nx = ((ext.x / cell).ceil() as usize).max(1);
        let ny = ((ext.y / cell).ceil() as usize).max(1);
        let span = |t: &[u32; 3]| {
            let (mut a, mut b) = (Vector::splat(f64::INFINITY), Vector::splat(f64::NEG_INFINITY));
            for &v in t {
                a = a.min(pts[v as usize]);
                b = b.max(pts[v as usize]);
            }
            let f = |x: f64, n: usize| (x.max(0.0) as usize).min(n - 1);
            (
                f(((a.x - lo.x) / cell).floor() - 1.0, nx),
                f(((b.x - lo.x) / cell).floor() + 1.0, nx),
                f(((a.y - lo.y) / cell).floor() - 1.0, ny),
                f(((b.y - lo.y) / cell).floor() + 1.0, ny),
            )
        };
        let mut count = vec![0u32; nx * ny + 1];
        for t in tris {
            let (x0, x1, y0, y1) = span(t);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    count[y * nx + x + 1] += 1;
                }
            }
        }
        for i in 1..count.len() {
            count[i] += count[i - 1];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0u32; *start.last().unwrap_or(&0) as usize];
        for (i, t) in tris.iter().enumerate() {
            let (x0, x1, y0, y1) = span(t);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * nx + x;
                    items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        Grid { lo, cell, nx, ny, start, items }
    }
}

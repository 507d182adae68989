//! A uniform bucket grid over boxes: each cell lists the boxes that overlap it (widened by
//! a margin of cells), so that locating many points costs one cell's list each, not a
//! tree descent. The navigation mesh locates points in its triangles with it, and the
//! configuration space filters its corners against its pieces.

use parry2d_f64::math::Vector;

/// Boxes bucketed by cell (about one box per cell).
#[derive(Debug, Clone)]
pub(crate) struct Buckets {
    lo: Vector,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Buckets {
    /// Buckets `boxes` (min, max), each also listed in the `pad` cells around it.
    pub(crate) fn new(boxes: &[(Vector, Vector)], pad: f64) -> Buckets {
        let (mut lo, mut hi) = (Vector::splat(f64::INFINITY), Vector::splat(f64::NEG_INFINITY));
        for (a, b) in boxes {
            lo = lo.min(*a);
            hi = hi.max(*b);
        }
        if boxes.is_empty() || !(lo.is_finite() && hi.is_finite()) {
            return Buckets { lo: Vector::ZERO, cell: 1.0, nx: 0, ny: 0, start: vec![0], items: vec![] };
        }
        let ext = (hi - lo).max(Vector::splat(1e-9));
        let cell = (ext.x * ext.y / boxes.len() as f64).sqrt().max(ext.x.max(ext.y) / 4096.0);
        let nx = ((ext.x / cell).ceil() as usize).max(1);
        let ny = ((ext.y / cell).ceil() as usize).max(1);
        let span = |(a, b): &(Vector, Vector)| {
            let f = |x: f64, n: usize| (x.max(0.0) as usize).min(n - 1);
            (
                f(((a.x - lo.x) / cell).floor() - pad, nx),
                f(((b.x - lo.x) / cell).floor() + pad, nx),
                f(((a.y - lo.y) / cell).floor() - pad, ny),
                f(((b.y - lo.y) / cell).floor() + pad, ny),
            )
        };
        let mut count = vec![0u32; nx * ny + 1];
        for bx in boxes {
            let (x0, x1, y0, y1) = span(bx);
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
        for (i, bx) in boxes.iter().enumerate() {
            let (x0, x1, y0, y1) = span(bx);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * nx + x;
                    items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        Buckets { lo, cell, nx, ny, start, items }
    }

    /// The boxes listed in the cell of `p` (none outside the grid).
    pub(crate) fn at(&self, p: Vector) -> &[u32] {
        let cx = ((p.x - self.lo.x) / self.cell).floor();
        let cy = ((p.y - self.lo.y) / self.cell).floor();
        if !(cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.nx && (cy as usize) < self.ny) {
            return &[];
        }
        let c = cy as usize * self.nx + cx as usize;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

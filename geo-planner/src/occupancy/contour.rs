//! From blocked cells to simple polygons that cover them.
//!
//! Steps, each conservative (the obstacles only grow):
//! 1. speckle removal: enclosed free areas smaller than `min_free_cells` are filled;
//!    obstacle components smaller than `min_obstacle_cells` are dropped (off by default:
//!    dropping is the one step that is not conservative);
//! 2. pinches (two blocked cells touching only at a corner) are closed by blocking one
//!    free cell of the 2x2 block, so every outline is a simple polygon;
//! 3. the blocked cells are cut along full-width horizontal lines: the top edge of every
//!    enclosed free area, so that no piece has a hole (a wall around a room becomes two
//!    U-shaped pieces), and every `band_rows` rows, which bounds the size of each piece;
//!    each piece also takes the blocked cells just above its top cut, so that pieces
//!    overlap rather than touch (a point robot cannot slip along a cut);
//! 4. the outline of each piece is traced along cell edges (counter-clockwise);
//! 5. outlines are simplified by shortcuts that leave every removed vertex inside the new
//!    polygon and within `simplify_cells` of the shortcut: the new outline contains the
//!    old one, so no occupied cell is ever uncovered.

use std::collections::BTreeMap;

/// Counters of what the extraction did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct ExtractStats {
    /// Blocked cells before speckle removal.
    pub blocked_cells: usize,
    /// Obstacle components dropped as speckles.
    pub obstacle_speckles: usize,
    /// Enclosed free areas filled as speckles.
    pub free_speckles: usize,
    /// Free cells blocked to close pinches.
    pub pinches: usize,
    /// Enclosed free areas (holes of obstacle components) after speckle removal.
    pub holes: usize,
    /// Polygons produced.
    pub pieces: usize,
    /// Outline vertices before simplification (after merging collinear cell edges).
    pub traced_vertices: usize,
    /// Outline vertices after simplification.
    pub vertices: usize,
}

/// Parameters of [`extract`] (in cells).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extract {
    pub(crate) min_obstacle_cells: usize,
    pub(crate) min_free_cells: usize,
    pub(crate) simplify_cells: f64,
    pub(crate) band_rows: usize,
}

/// 4-connected components of the cells where `member` holds, not crossing `cut` lines
/// (a cut at row `r` separates rows `r - 1` and `r`). Returns the label per cell
/// (`u32::MAX` outside) and, per component, its size and whether it touches the border.
fn components(
    w: usize,
    h: usize,
    member: impl Fn(usize) -> bool,
    cut: &[bool],
) -> (Vec<u32>, Vec<(usize, bool, usize)>) {
    let mut label = vec![u32::MAX; w * h];
    let mut comps = Vec::new();
    let mut stack = Vec::new();
    for s in 0..w * h {
        if label[s] != u32::MAX || !member(s) {
            continue;
        }
        let id = comps.len() as u32;
        let (mut size, mut border, mut top) = (0, false, usize::MAX);
        label[s] = id;
        stack.push(s);
        while let Some(i) = stack.pop() {
            let (r, c) = (i / w, i % w);
            size += 1;
            top = top.min(r);
            border |= r == 0 || c == 0 || r + 1 == h || c + 1 == w;
            let mut visit = |j: usize| {
                if label[j] == u32::MAX && member(j) {
                    label[j] = id;
                    stack.push(j);
                }
            };
            if c > 0 {
                visit(i - 1);
            }
            if c + 1 < w {
                visit(i + 1);
            }
            if r > 0 && !cut[r] {
                visit(i - w);
            }
            if r + 1 < h && !cut[r + 1] {
                visit(i + w);
            }
        }
        comps.push((size, border, top));
    }
    (label, comps)
}

/// Closes every pinch; returns how many cells were blocked. Bounded: each pass blocks at
/// least one cell or ends.
fn fill_pinches(blocked: &mut [bool], w: usize, h: usize) -> usize {
    let mut filled = 0;
    for _ in 0..w * h {
        let mut changed = false;
        for r in 0..h.saturating_sub(1) {
            for c in 0..w.saturating_sub(1) {
                let (a, b, d, e) = (r * w + c, r * w + c + 1, (r + 1) * w + c, (r + 1) * w + c + 1);
                if blocked[a] == blocked[e] && blocked[b] == blocked[d] && blocked[a] != blocked[b] {
                    let free = if blocked[a] { b } else { a };
                    blocked[free] = true;
                    filled += 1;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    filled
}

/// Traced outlines of the blocked cells, in lattice coordinates (x = column, y = rows
/// from the bottom edge), counter-clockwise; [`simplify`] them next.
pub(crate) fn extract(
    blocked: &mut [bool],
    w: usize,
    h: usize,
    p: Extract,
) -> (Vec<Vec<[f64; 2]>>, ExtractStats) {
    let mut st = ExtractStats { blocked_cells: blocked.iter().filter(|&&b| b).count(), ..Default::default() };
    let no_cut = vec![false; h + 1];
    if p.min_obstacle_cells > 1 {
        let (label, comps) = components(w, h, |i| blocked[i], &no_cut);
        for (i, b) in blocked.iter_mut().enumerate() {
            if *b && comps[label[i] as usize].0 < p.min_obstacle_cells {
                *b = false;
            }
        }
        st.obstacle_speckles = comps.iter().filter(|c| c.0 < p.min_obstacle_cells).count();
    }
    {
        let (label, comps) = components(w, h, |i| !blocked[i], &no_cut);
        for (i, b) in blocked.iter_mut().enumerate() {
            if !*b {
                let (size, border, _) = comps[label[i] as usize];
                if !border && size < p.min_free_cells {
                    *b = true;
                }
            }
        }
        st.free_speckles = comps.iter().filter(|c| !c.1 && c.0 < p.min_free_cells).count();
    }
    st.pinches = fill_pinches(blocked, w, h);
    let mut cut = vec![false; h + 1];
    {
        let (_, comps) = components(w, h, |i| !blocked[i], &no_cut);
        for &(_, border, top) in &comps {
            if !border {
                st.holes += 1;
                cut[top] = true;
            }
        }
    }
    if p.band_rows > 0 {
        for r in (p.band_rows..h).step_by(p.band_rows) {
            cut[r] = true;
        }
    }
    let (label, comps) = components(w, h, |i| blocked[i], &cut);
    let in_piece = |r: isize, c: isize, id: u32| -> bool {
        if r < 0 || c < 0 || r as usize >= h || c as usize >= w {
            return false;
        }
        let (r, c) = (r as usize, c as usize);
        let i = r * w + c;
        label[i] == id || (r + 1 < h && cut[r + 1] && blocked[i] && label[i + w] == id)
    };
    // Directed boundary edges per piece, keyed by start lattice point.
    let mut next: Vec<BTreeMap<(i64, i64), (i64, i64)>> = vec![BTreeMap::new(); comps.len()];
    for r in 0..h {
        for c in 0..w {
            let i = r * w + c;
            if !blocked[i] {
                continue;
            }
            let mut owners = vec![label[i]];
            if r + 1 < h && cut[r + 1] && label[i + w] != u32::MAX && label[i + w] != label[i] {
                owners.push(label[i + w]);
            }
            let (ri, ci) = (r as isize, c as isize);
            let (x0, y0) = (c as i64, (h - r - 1) as i64);
            for id in owners {
                let e = &mut next[id as usize];
                if !in_piece(ri + 1, ci, id) {
                    e.insert((x0, y0), (x0 + 1, y0));
                }
                if !in_piece(ri, ci + 1, id) {
                    e.insert((x0 + 1, y0), (x0 + 1, y0 + 1));
                }
                if !in_piece(ri - 1, ci, id) {
                    e.insert((x0 + 1, y0 + 1), (x0, y0 + 1));
                }
                if !in_piece(ri, ci - 1, id) {
                    e.insert((x0, y0 + 1), (x0, y0));
                }
            }
        }
    }
    let mut out = Vec::new();
    for edges in next {
        let mut edges = edges;
        // Bounded by the number of edges: every walk removes the edges it uses.
        while let Some((&s, _)) = edges.iter().next() {
            let mut ring = vec![s];
            let mut cur = s;
            while let Some(n) = edges.remove(&cur) {
                if n == s {
                    break;
                }
                ring.push(n);
                cur = n;
            }
            let ring = drop_collinear(ring);
            if ring.len() >= 3 && area2(&ring) > 0 {
                st.traced_vertices += ring.len();
                let pts: Vec<[f64; 2]> = ring.iter().map(|&(x, y)| [x as f64, y as f64]).collect();
                out.push(pts);
            }
        }
    }
    st.pieces = out.len();
    (out, st)
}

fn area2(ring: &[(i64, i64)]) -> i64 {
    let n = ring.len();
    (0..n).map(|i| ring[i].0 * ring[(i + 1) % n].1 - ring[(i + 1) % n].0 * ring[i].1).sum()
}

fn drop_collinear(ring: Vec<(i64, i64)>) -> Vec<(i64, i64)> {
    let n = ring.len();
    (0..n)
        .filter(|&i| {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0) != 0
        })
        .map(|i| ring[i])
        .collect()
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Longest shortcut tried from one vertex (keeps simplification linear in the ring size).
const WINDOW: usize = 48;

/// Conservative simplification of a counter-clockwise ring: a chain is replaced by its
/// chord only if every vertex of the chain lies on the chord or to its left (inside the
/// new polygon) within `tol`. The result contains the input polygon (when simple; the
/// caller keeps the traced ring otherwise).
pub(crate) fn simplify(ring: &[[f64; 2]], tol: f64) -> Vec<[f64; 2]> {
    let n = ring.len();
    if tol <= 0.0 || n <= 4 {
        return ring.to_vec();
    }
    let at = |i: usize| ring[i % n];
    let ok = |i: usize, k: usize| {
        let (a, b) = (at(i), at(k));
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        len > 0.0
            && (i + 1..k).all(|m| {
                let o = orient(a, b, at(m));
                o >= 0.0 && o / len <= tol
            })
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        out.push(at(i));
        let mut k = i + 1;
        while k < n && k < i + WINDOW && ok(i, k + 1) {
            k += 1;
        }
        i = k;
    }
    if out.len() < 3 { ring.to_vec() } else { out }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: &[&str]) -> (Vec<bool>, usize, usize) {
        let h = rows.len();
        let w = rows[0].len();
        (rows.iter().flat_map(|r| r.chars().map(|c| c == '#')).collect(), w, h)
    }

    const P: Extract =
        Extract { min_obstacle_cells: 0, min_free_cells: 0, simplify_cells: 0.0, band_rows: 0 };

    fn area(r: &[[f64; 2]]) -> f64 {
        let n = r.len();
        (0..n).map(|i| r[i][0] * r[(i + 1) % n][1] - r[(i + 1) % n][0] * r[i][1]).sum::<f64>() / 2.0
    }

    #[test]
    fn a_ring_with_an_island_gives_hole_free_pieces() {
        let (mut b, w, h) = grid(&["#######", "#.....#", "#.###.#", "#.###.#", "#.....#", "#######"]);
        let (rings, st) = extract(&mut b, w, h, P);
        assert_eq!(st.holes, 1);
        // The wall is cut at the room's top edge into two pieces; the island is a third.
        assert_eq!(rings.len(), 3, "{rings:?}");
        // Pieces overlap by one row at the cut: 22 wall cells + 6 island + 2 overlap.
        let total: f64 = rings.iter().map(|r| area(r)).sum();
        assert_eq!(total, 22.0 + 6.0 + 2.0);
        assert!(rings.iter().all(|r| area(r) > 0.0), "counter-clockwise");
    }

    #[test]
    fn pinches_are_closed() {
        let (mut b, w, h) = grid(&["#.", ".#"]);
        let (rings, st) = extract(&mut b, w, h, P);
        assert_eq!(st.pinches, 1);
        assert_eq!(rings.len(), 1);
        assert_eq!(area(&rings[0]), 3.0);
    }

    #[test]
    fn speckles() {
        let (mut b, w, h) = grid(&["....", ".#..", "....", "####", "#.##", "####"]);
        let p = Extract { min_obstacle_cells: 2, min_free_cells: 2, ..P };
        let (rings, st) = extract(&mut b, w, h, p);
        assert_eq!((st.obstacle_speckles, st.free_speckles), (1, 1));
        assert_eq!(rings.len(), 1);
        assert_eq!(area(&rings[0]), 12.0, "the 1-cell room is filled, the 1-cell speck dropped");
    }

    #[test]
    fn simplification_only_grows() {
        // A staircase: the chord may cut the inner corners off the free side only.
        let stair = vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 1.0],
            [3.0, 1.0],
            [3.0, 2.0],
            [2.0, 2.0],
            [2.0, 3.0],
            [1.0, 3.0],
            [1.0, 4.0],
            [0.0, 4.0],
        ];
        let s = simplify(&stair, 1.0);
        assert!(s.len() < stair.len(), "{s:?}");
        assert!(area(&s) >= area(&stair));
        for p in &stair {
            let n = s.len();
            // Every original vertex is inside or on the simplified (convex here) outline.
            assert!((0..n).all(|i| orient(s[i], s[(i + 1) % n], *p) >= -1e-12), "{p:?} outside {s:?}");
        }
    }
}

//! Rotational visibility from one graph vertex, for the worst-case-bounded build.
//!
//! The free-space test of the graph is "the segment enters no inflated piece deeper
//! than `eps`" ([`segment_enters`]), i.e. it avoids the *open* pieces shrunk by `eps`. Pieces overlap (pieces of one obstacle, obstacles closer than two
//! radii), so their edges cross and Lee's ordered sweep structure does not apply
//! directly. Instead, seen from a vertex `v`, the first point of any shrunk piece along
//! the ray at angle `θ` is the *lower envelope* (in polar coordinates around `v`) of the
//! front edges of the shrunk pieces; crossing edges are exactly what an envelope
//! handles. The envelope is built by divide and conquer (each merge is one linear
//! rotational sweep over both halves' breakpoints, splitting at crossings), in
//! O(λ₃(k) log k) = O(k α(k) log k) for `k` front edges, then every candidate `w` is
//! answered by a binary search at its angle: O(log k).
//!
//! Every answer is either *certified* or recomputed with the exact reference test, so
//! the result is identical to [`CSpace::segment_clear`]:
//! * blocked: the envelope's piece at `θ_w` is reached before `w` by a margin and
//!   `segment_enters` confirms it on that one piece (one term of the reference OR);
//! * clear: `w` lies in front of the envelope by a margin `δ = 1e-3 eps`, far from every
//!   envelope breakpoint between different pieces, and the pieces `v` is near to
//!   (within `δ`) or that could not be shrunk cleanly, and the split diagonals collinear
//!   with `v w` (point robots), all pass their exact reference tests;
//! * otherwise (ties at the `δ` scale — never in general position) the reference test
//!   [`CSpace::segment_clear`] decides.
//!
//! [`segment_enters`]: crate::geom::ConvexPiece::segment_enters

use crate::cspace::{CSpace, collinear_overlap};
use crate::geom::{angle_of, dir};
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Vector;
use parry2d_f64::query::{Ray, RayCast};
use std::f64::consts::PI;

const NONE: u32 = u32::MAX;

/// Shrunk pieces, computed once per configuration space.
#[derive(Debug, Clone)]
pub(crate) struct SweepData {
    /// Per piece: the shrunk lines `(n, c')` (`n . x > c'` inside) and the vertices
    /// (`verts[i]` starts edge `i`), or `None` when the piece cannot be shrunk cleanly
    /// (it is then tested exactly against every segment).
    shrunk: Vec<Option<Shrunk>>,
    delta: f64,
}

#[derive(Debug, Clone)]
struct Shrunk {
    lines: Vec<(Vector, f64)>,
    verts: Vec<Vector>,
}

/// One front edge seen from the sweep centre, over an angular interval `[lo, hi]`.
#[derive(Debug, Clone, Copy)]
struct Seg {
    n: Vector,
    /// `c' - n . v > 0`: distance-like numerator, the ray distance is `g / (n . u)`.
    g: f64,
    piece: u32,
    lo: f64,
    hi: f64,
}

/// A piece of the envelope: over `[a, b]`, the first hit is segment `seg` (or none).
#[derive(Debug, Clone, Copy)]
struct Span {
    a: f64,
    b: f64,
    seg: u32,
}

impl SweepData {
    pub(crate) fn new(cs: &CSpace) -> Self {
        let eps = cs.eps;
        let delta = 1e-3 * eps;
        let shrunk: Vec<Option<Shrunk>> = cs.pieces.iter().map(|p| shrink(&p.pts, eps, delta)).collect();
        Self { shrunk, delta }
    }
}

/// The convex piece `{n_i . x - c_i > eps}` as lines and vertices, if every edge
/// survives with a clear length and consecutive lines meet at a clear angle.
///
/// The lines are recomputed from the vertices exactly as [`ConvexPiece::new`] does, so
/// they are bit-identical to the reference test's half-planes; each shrunk vertex is the
/// original vertex `p` plus the small offset `d` solving `n0 . d = n1 . d = eps`, which
/// stays accurate even when the two edges are nearly parallel.
///
/// [`ConvexPiece::new`]: crate::geom::ConvexPiece
fn shrink(pts: &[Vector], eps: f64, delta: f64) -> Option<Shrunk> {
    let m = pts.len();
    // (start vertex, inward normal, offset) of the non-degenerate edges.
    let mut edges: Vec<(Vector, Vector, f64)> = Vec::with_capacity(m);
    for i in 0..m {
        let (a, b) = (pts[i], pts[(i + 1) % m]);
        let e = b - a;
        let l = e.length();
        if l > 0.0 {
            let nrm = Vector::new(-e.y, e.x) / l;
            edges.push((a, nrm, nrm.dot(a)));
        }
    }
    // Merge consecutive edges on one line (collinear input vertices).
    let same = |x: &(Vector, Vector, f64), y: &(Vector, Vector, f64)| {
        x.1.perp_dot(y.1) == 0.0 && x.1.dot(y.1) > 0.0 && (x.2 - y.2).abs() <= delta
    };
    let mut lines: Vec<(Vector, Vector, f64)> = Vec::with_capacity(edges.len());
    for e in edges {
        if let Some(last) = lines.last()
            && same(last, &e)
        {
            continue;
        }
        lines.push(e);
    }
    while lines.len() > 1 && same(&lines[lines.len() - 1], &lines[0]) {
        let last = lines.pop().expect("non-empty");
        lines[0].0 = last.0;
    }
    let k = lines.len();
    if k < 3 {
        return None;
    }
    let mut verts = Vec::with_capacity(k);
    for i in 0..k {
        let (_, n0, _) = lines[(i + k - 1) % k];
        let (p, n1, _) = lines[i];
        let det = n0.perp_dot(n1);
        if det < 1e-9 {
            return None;
        }
        let d = Vector::new(n1.y - n0.y, n0.x - n1.x) * (eps / det);
        verts.push(p + d);
    }
    for i in 0..k {
        let n = lines[i].1;
        let e = Vector::new(n.y, -n.x);
        if (verts[(i + 1) % k] - verts[i]).dot(e) <= 1e3 * delta {
            return None;
        }
    }
    Some(Shrunk { lines: lines.into_iter().map(|(_, n, c)| (n, c + eps)).collect(), verts })
}

#[inline]
fn norm_angle(a: f64) -> f64 {
    if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
}

impl Seg {
    #[inline]
    fn dist(&self, theta: f64) -> f64 {
        let nu = self.n.dot(dir(theta));
        if nu <= 0.0 { f64::INFINITY } else { self.g / nu }
    }
}

/// Lower envelope of `segs[ids]` over `[-π, π]`.
fn envelope(segs: &[Seg], ids: &[u32]) -> Vec<Span> {
    match ids.len() {
        0 => vec![Span { a: -PI, b: PI, seg: NONE }],
        1 => {
            let s = &segs[ids[0] as usize];
            let mut out = Vec::with_capacity(3);
            if s.lo > -PI {
                out.push(Span { a: -PI, b: s.lo, seg: NONE });
            }
            out.push(Span { a: s.lo, b: s.hi, seg: ids[0] });
            if s.hi < PI {
                out.push(Span { a: s.hi, b: PI, seg: NONE });
            }
            out
        }
        m => {
            let (l, r) = ids.split_at(m / 2);
            merge(segs, &envelope(segs, l), &envelope(segs, r))
        }
    }
}

fn push_span(out: &mut Vec<Span>, a: f64, b: f64, seg: u32) {
    if b <= a {
        return;
    }
    if let Some(last) = out.last_mut()
        && last.seg == seg
    {
        last.b = b;
        return;
    }
    out.push(Span { a, b, seg });
}

/// Merges two envelopes by one rotational pass over their breakpoints.
fn merge(segs: &[Seg], e1: &[Span], e2: &[Span]) -> Vec<Span> {
    let mut out = Vec::with_capacity(e1.len() + e2.len());
    let (mut i, mut j) = (0, 0);
    let mut x = -PI;
    while i < e1.len() && j < e2.len() {
        let (s1, s2) = (e1[i], e2[j]);
        let y = s1.b.min(s2.b);
        if y > x {
            if s1.seg == NONE {
                push_span(&mut out, x, y, s2.seg);
            } else if s2.seg == NONE {
                push_span(&mut out, x, y, s1.seg);
            } else {
                let (p, q) = (&segs[s1.seg as usize], &segs[s2.seg as usize]);
                let low_x = p.dist(x) <= q.dist(x);
                let low_y = p.dist(y) <= q.dist(y);
                if low_x == low_y {
                    let mid = 0.5 * (x + y);
                    let w = if p.dist(mid) <= q.dist(mid) { s1.seg } else { s2.seg };
                    push_span(&mut out, x, y, w);
                } else {
                    // The rays where both are equally far are orthogonal to g1 n2 - g2 n1.
                    let m = q.n * p.g - p.n * q.g;
                    let mut phi = norm_angle(angle_of(m) + 0.5 * PI);
                    if !(phi >= x && phi <= y) {
                        phi = norm_angle(phi + PI);
                    }
                    if !(phi >= x && phi <= y) {
                        phi = 0.5 * (x + y);
                    }
                    let (first, second) = if low_x { (s1.seg, s2.seg) } else { (s2.seg, s1.seg) };
                    push_span(&mut out, x, phi, first);
                    push_span(&mut out, phi, y, second);
                }
            }
            x = y;
        }
        if s1.b <= y {
            i += 1;
        }
        if s2.b <= y {
            j += 1;
        }
    }
    out
}

/// Per-sweep scratch buffers.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    segs: Vec<Seg>,
    exact: Vec<usize>,
    order: Vec<(f64, usize)>,
    f: Vec<f64>,
}

/// For the vertex at `a`, decides `cs.segment_clear(a, b)` for every `b` of `targets`,
/// writing the answers to `clear` (same order).
pub(crate) fn visible_from(
    cs: &CSpace,
    data: &SweepData,
    a: Vector,
    targets: &[Vector],
    clear: &mut Vec<bool>,
    scratch: &mut Scratch,
) {
    let delta = data.delta;
    let eps = cs.eps;
    scratch.segs.clear();
    scratch.exact.clear();
    for (pi, sh) in data.shrunk.iter().enumerate() {
        let Some(sh) = sh else {
            scratch.exact.push(pi);
            continue;
        };
        let k = sh.lines.len();
        let f = &mut scratch.f;
        f.clear();
        f.extend(sh.lines.iter().map(|(n, c)| n.dot(a) - c));
        if f.iter().copied().fold(f64::INFINITY, f64::min) >= -delta {
            // Inside, on or within delta of the shrunk piece: exact tests.
            scratch.exact.push(pi);
            continue;
        }
        for (i, &fi) in f.iter().enumerate() {
            if fi >= 0.0 {
                continue;
            }
            let (s0, s1) = (sh.verts[i], sh.verts[(i + 1) % k]);
            // Seen from `a` (outside), the edge runs clockwise from s0 to s1.
            if crate::geom::orient(a, s0, s1) >= 0.0 {
                continue; // edge-on within rounding: zero angular width
            }
            let (lo, hi) = (angle_of(s1 - a), angle_of(s0 - a));
            let (n, _) = sh.lines[i];
            let g = -fi;
            let seg = |lo: f64, hi: f64| Seg { n, g, piece: pi as u32, lo, hi };
            if lo <= hi {
                scratch.segs.push(seg(lo, hi));
            } else if lo - hi > PI {
                // Across the cut at ±π (a front edge subtends less than π).
                scratch.segs.push(seg(lo, PI));
                scratch.segs.push(seg(-PI, hi));
            }
            // else: rounding reversed a sub-ulp arc; zero angular width.
        }
    }
    let ids: Vec<u32> = (0..scratch.segs.len() as u32).collect();
    let env = envelope(&scratch.segs, &ids);

    // Angle order of the targets for the diagonal windows.
    scratch.order.clear();
    if !cs.diagonals.is_empty() {
        scratch.order.extend(targets.iter().enumerate().map(|(k, b)| (angle_of(*b - a), k)));
        scratch.order.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    }

    clear.clear();
    clear.resize(targets.len(), true);
    let mut decided = vec![false; targets.len()];

    // Diagonal terms of the reference test (point robots only), for the targets in each
    // diagonal's window: a segment can only run along a diagonal whose far endpoint is
    // within `eps` of its line, i.e. within `asin(eps / dist)` of its direction.
    if !cs.diagonals.is_empty() {
        for &(u, v, _) in &cs.diagonals {
            let leaf = Aabb::new(u.min(v), u.max(v));
            let (du, dv) = (u.distance(a), v.distance(a));
            let far = if du >= dv { u } else { v };
            let dfar = du.max(dv);
            let test = |k: usize, clear: &mut Vec<bool>, decided: &mut Vec<bool>| {
                if decided[k] {
                    return;
                }
                let b = targets[k];
                let ray = Ray::new(a, b - a);
                let hits_box = leaf.cast_local_ray(&ray, 1.0, true).is_some_and(|t| t <= 1.0);
                if hits_box && collinear_overlap(a, b, u, v, eps) {
                    clear[k] = false;
                    decided[k] = true;
                }
            };
            if dfar <= 4.0 * eps {
                for k in 0..targets.len() {
                    test(k, clear, &mut decided);
                }
                continue;
            }
            let th = angle_of(far - a);
            let tol = (eps / dfar).min(1.0).asin() * 1.01 + 1e-12;
            for centre in [th, norm_angle(th + PI)] {
                for (lo, hi) in window(centre, tol) {
                    let start = scratch.order.partition_point(|x| x.0 < lo);
                    for &(ang, k) in &scratch.order[start..] {
                        if ang > hi {
                            break;
                        }
                        test(k, clear, &mut decided);
                    }
                }
            }
        }
    }

    for (k, &b) in targets.iter().enumerate() {
        if decided[k] {
            continue;
        }
        let ans = decide(cs, a, b, &scratch.segs, &env, &scratch.exact, delta);
        clear[k] = match ans {
            Some(c) => c,
            None => cs.segment_clear(a, b),
        };
    }
}

/// Angular windows `[c - tol, c + tol]` split at ±π.
fn window(c: f64, tol: f64) -> Vec<(f64, f64)> {
    if tol >= PI {
        return vec![(-PI, PI)];
    }
    let (lo, hi) = (c - tol, c + tol);
    let mut out = Vec::with_capacity(2);
    if lo < -PI {
        out.push((lo + 2.0 * PI, PI));
        out.push((-PI, hi));
    } else if hi > PI {
        out.push((lo, PI));
        out.push((-PI, hi - 2.0 * PI));
    } else {
        out.push((lo, hi));
    }
    out
}

/// Certified answer for the pieces, `None` when it must be recomputed exactly.
fn decide(
    cs: &CSpace,
    a: Vector,
    b: Vector,
    segs: &[Seg],
    env: &[Span],
    exact: &[usize],
    delta: f64,
) -> Option<bool> {
    let eps = cs.eps;
    for &pi in exact {
        if cs.pieces[pi].segment_enters(a, b, eps) {
            return Some(false);
        }
    }
    let d = b - a;
    let len = d.length();
    let theta = angle_of(d);
    let k = env.partition_point(|s| s.b < theta).min(env.len() - 1);
    let span = env[k];
    // Breakpoints between different pieces (or piece and nothing) near theta: undecided.
    let tol = 4.0 * delta / len.max(delta) + 1e-12;
    let piece_of = |s: &Span| if s.seg == NONE { NONE } else { segs[s.seg as usize].piece };
    let here = piece_of(&span);
    // Walk the spans within `tol` of theta on both sides (around the cut at ±π, which
    // is a breakpoint only when the pieces differ): any other piece there is a tie.
    let m = env.len();
    let (mut j, mut reach) = (k, span.b - theta);
    while reach < tol {
        j = (j + 1) % m;
        if j == k {
            break;
        }
        if piece_of(&env[j]) != here {
            return None;
        }
        reach += env[j].b - env[j].a;
    }
    let (mut j, mut reach) = (k, theta - span.a);
    while reach < tol {
        j = (j + m - 1) % m;
        if j == k {
            break;
        }
        if piece_of(&env[j]) != here {
            return None;
        }
        reach += env[j].b - env[j].a;
    }
    if span.seg == NONE {
        return Some(true);
    }
    let s = &segs[span.seg as usize];
    // Signed distance of b to the front line: negative in front of it (not reached).
    let fb = s.n.dot(b - a) - s.g;
    if fb < -delta {
        return Some(true);
    }
    if fb > delta && cs.pieces[s.piece as usize].segment_enters(a, b, eps) {
        return Some(false);
    }
    None
}

//! Small exact-ish geometric predicates on parry's glam vectors, and conversions
//! between the public nalgebra types and parry's math types.

use nalgebra::Point2;
use parry2d_f64::math::Vector;

/// Converts a public nalgebra point to parry's vector type.
#[inline]
pub fn to_vec(p: &Point2<f64>) -> Vector {
    Vector::new(p.x, p.y)
}

/// Converts parry's vector type to a public nalgebra point.
#[inline]
pub fn to_point(v: Vector) -> Point2<f64> {
    Point2::new(v.x, v.y)
}

/// Twice the signed area of the triangle `(a, b, c)`: positive when `c` is left of `a -> b`.
#[inline]
pub(crate) fn orient(a: Vector, b: Vector, c: Vector) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Wraps an angle to `(-pi, pi]`.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    let two_pi = std::f64::consts::TAU;
    let mut r = a % two_pi;
    if r <= -std::f64::consts::PI {
        r += two_pi;
    } else if r > std::f64::consts::PI {
        r -= two_pi;
    }
    r
}

/// Angle of the vector `v` (radians, counter-clockwise from +x).
#[inline]
pub(crate) fn angle_of(v: Vector) -> f64 {
    v.y.atan2(v.x)
}

/// Unit vector at angle `a`.
#[inline]
pub(crate) fn dir(a: f64) -> Vector {
    Vector::new(a.cos(), a.sin())
}

/// Signed area of a ring (positive for counter-clockwise).
pub(crate) fn signed_area(ring: &[Vector]) -> f64 {
    let n = ring.len();
    let mut s = 0.0;
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        s += a.perp_dot(b);
    }
    0.5 * s
}

/// Do closed segments `p1p2` and `q1q2` intersect (touching counts)?
pub(crate) fn segments_intersect(p1: Vector, p2: Vector, q1: Vector, q2: Vector) -> bool {
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: Vector, b: Vector, c: Vector, d: f64| {
        d == 0.0 && c.x >= a.x.min(b.x) && c.x <= a.x.max(b.x) && c.y >= a.y.min(b.y) && c.y <= a.y.max(b.y)
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

#[cfg(test)]
/// Even-odd point-in-polygon test for a simple ring (boundary points may go either way).
pub(crate) fn point_in_ring(p: Vector, ring: &[Vector]) -> bool {
    let n = ring.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let a = ring[i];
        let b = ring[j];
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Squared distance from `p` to the closed segment `ab`.
pub(crate) fn dist_point_segment(p: Vector, a: Vector, b: Vector) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let t = if l2 > 0.0 { ((p - a).dot(ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * t).distance(p)
}

/// A convex polygon stored counter-clockwise with precomputed unit inward normals,
/// tested against *open* interiors shrunk by a tolerance (touching is free).
#[derive(Debug, Clone)]
pub(crate) struct ConvexPiece {
    /// Counter-clockwise vertices.
    pub(crate) pts: Vec<Vector>,
    /// Per edge `i` (from `pts[i]` to `pts[i+1]`): unit inward normal and offset so that
    /// `n . p - c` is the signed distance to the edge line, positive inside.
    pub(crate) planes: Vec<(Vector, f64)>,
    pub(crate) min: Vector,
    pub(crate) max: Vector,
}

impl ConvexPiece {
    /// Builds a piece from counter-clockwise vertices. Degenerate edges are skipped.
    pub(crate) fn new(pts: Vec<Vector>) -> Self {
        let n = pts.len();
        let mut planes = Vec::with_capacity(n);
        let mut min = Vector::new(f64::INFINITY, f64::INFINITY);
        let mut max = Vector::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for i in 0..n {
            let a = pts[i];
            let b = pts[(i + 1) % n];
            min = min.min(a);
            max = max.max(a);
            let e = b - a;
            let l = e.length();
            if l > 0.0 {
                let nrm = Vector::new(-e.y, e.x) / l;
                planes.push((nrm, nrm.dot(a)));
            }
        }
        Self { pts, planes, min, max }
    }

    /// Is `p` strictly inside (deeper than `eps`)?
    pub(crate) fn contains(&self, p: Vector, eps: f64) -> bool {
        self.planes.iter().all(|(n, c)| n.dot(p) - c > eps)
    }

    /// Does the segment `ab` pass deeper than `eps` inside the piece?
    pub(crate) fn segment_enters(&self, a: Vector, b: Vector, eps: f64) -> bool {
        let mut lo: f64 = 0.0;
        let mut hi: f64 = 1.0;
        for (n, c) in &self.planes {
            let f0 = n.dot(a) - c - eps;
            let f1 = n.dot(b) - c - eps;
            if f0 <= 0.0 && f1 <= 0.0 {
                return false;
            }
            if f0 > 0.0 && f1 > 0.0 {
                continue;
            }
            let t = f0 / (f0 - f1);
            if f0 < f1 {
                lo = lo.max(t);
            } else {
                hi = hi.min(t);
            }
            if lo >= hi {
                return false;
            }
        }
        lo < hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> ConvexPiece {
        ConvexPiece::new(vec![
            Vector::new(0.0, 0.0),
            Vector::new(1.0, 0.0),
            Vector::new(1.0, 1.0),
            Vector::new(0.0, 1.0),
        ])
    }

    #[test]
    fn piece_contains_and_segments() {
        let s = square();
        assert!(s.contains(Vector::new(0.5, 0.5), 1e-9));
        assert!(!s.contains(Vector::new(1.0, 0.5), 1e-9));
        assert!(s.segment_enters(Vector::new(-1.0, 0.5), Vector::new(2.0, 0.5), 1e-9));
        // Along an edge: touching only.
        assert!(!s.segment_enters(Vector::new(-1.0, 0.0), Vector::new(2.0, 0.0), 1e-9));
        // Through a corner diagonally outside.
        assert!(!s.segment_enters(Vector::new(2.0, 0.0), Vector::new(0.0, 2.0), 1e-9));
        assert!(!s.segment_enters(Vector::new(2.0, 2.0), Vector::new(3.0, 3.0), 1e-9));
    }

    #[test]
    fn wrap() {
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn intersections() {
        let v = Vector::new;
        assert!(segments_intersect(v(0., 0.), v(1., 1.), v(0., 1.), v(1., 0.)));
        assert!(!segments_intersect(v(0., 0.), v(1., 0.), v(0., 1.), v(1., 1.)));
        assert!(segments_intersect(v(0., 0.), v(2., 0.), v(1., 0.), v(3., 0.)));
        assert!(point_in_ring(v(0.5, 0.5), &square().pts));
    }
}

//! Obstacle inflation (the configuration space of a disk robot).
//!
//! A solid polygon `P` inflated by a disk `D(r)` is the Minkowski sum `P + D`. Sums
//! distribute over unions, so a non-convex polygon is first split exactly into convex
//! pieces (ear-clipping triangulation merged by Hertel–Mehlhorn, both from parry) and each
//! piece is offset on its own; the configuration-space obstacle is the union of the
//! offset pieces. Each offset piece is the *circumscribed* polygon of the exact rounded
//! offset: edges are pushed out by exactly `r` and every round corner is replaced by
//! tangent segments spanning at most `2π / arc_segments` each, with vertices at distance
//! `r / cos(Δ/2)`. The result is therefore never smaller than the true Minkowski sum
//! (conservative) and exceeds it by at most `r (1 / cos(π / arc_segments) - 1)`.

use crate::geom::{angle_of, dir, orient, signed_area};
use parry2d_f64::math::Vector;
use parry2d_f64::shape::TriMesh;
use parry2d_f64::transformation::hertel_mehlhorn;

/// Splits a simple counter-clockwise ring into convex counter-clockwise pieces (exact).
/// Returns the ring itself when it is already convex, `None` if triangulation fails.
pub fn convex_pieces(ring: &[Vector]) -> Option<Vec<Vec<Vector>>> {
    let n = ring.len();
    if n < 3 {
        return None;
    }
    let convex = (0..n).all(|i| orient(ring[i], ring[(i + 1) % n], ring[(i + 2) % n]) >= 0.0);
    if convex {
        return Some(vec![ring.to_vec()]);
    }
    let mesh = TriMesh::from_polygon(ring.to_vec())?;
    let pieces = hertel_mehlhorn(mesh.vertices(), mesh.indices());
    let mut out = Vec::with_capacity(pieces.len());
    for mut p in pieces {
        if p.len() < 3 {
            continue;
        }
        let a = signed_area(&p);
        if a == 0.0 {
            continue;
        }
        if a < 0.0 {
            p.reverse();
        }
        out.push(p);
    }
    if out.is_empty() { None } else { Some(out) }
}

/// Offsets a convex counter-clockwise polygon outwards by `r >= 0`, approximating each
/// round corner from outside with at most `arc_segments` segments per full turn
/// (`arc_segments >= 3`). With `r == 0` the polygon is returned unchanged.
pub fn inflate_convex(ring: &[Vector], r: f64, arc_segments: usize) -> Vec<Vector> {
    let n = ring.len();
    if r <= 0.0 || n < 3 {
        return ring.to_vec();
    }
    let max_step = std::f64::consts::TAU / arc_segments.max(3) as f64;
    let mut out = Vec::with_capacity(n * 3);
    for i in 0..n {
        let prev = ring[(i + n - 1) % n];
        let cur = ring[i];
        let next = ring[(i + 1) % n];
        let e0 = cur - prev;
        let e1 = next - cur;
        // Outward normals of a counter-clockwise polygon point to the right of the edges.
        let a0 = angle_of(Vector::new(e0.y, -e0.x));
        let a1 = angle_of(Vector::new(e1.y, -e1.x));
        let mut turn = a1 - a0;
        while turn < 0.0 {
            turn += std::f64::consts::TAU;
        }
        if turn >= std::f64::consts::TAU {
            turn -= std::f64::consts::TAU;
        }
        if turn > std::f64::consts::PI {
            // Reflex (should not happen for convex input): keep the vertex pushed out
            // along the bisector of the two offset lines.
            turn = 0.0;
        }
        let m = ((turn / max_step).ceil() as usize).max(1);
        let step = turn / m as f64;
        let radius = r / (0.5 * step).cos();
        for j in 0..m {
            out.push(cur + dir(a0 + (j as f64 + 0.5) * step) * radius);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_inflation_is_conservative() {
        let sq =
            vec![Vector::new(0.0, 0.0), Vector::new(1.0, 0.0), Vector::new(1.0, 1.0), Vector::new(0.0, 1.0)];
        let inf = inflate_convex(&sq, 0.5, 16);
        // 4 corners x 4 segments each.
        assert_eq!(inf.len(), 16);
        let piece = crate::geom::ConvexPiece::new(inf);
        // Every point at distance < r from the square is inside.
        for k in 0..360 {
            let a = (k as f64).to_radians();
            let p = Vector::new(1.0, 1.0) + dir(a) * 0.4999;
            if a < std::f64::consts::FRAC_PI_2 {
                assert!(piece.contains(p, 0.0), "{p:?}");
            }
        }
        assert!(piece.contains(Vector::new(-0.49, 0.5), 0.0));
        assert!(!piece.contains(Vector::new(-0.51, 0.5), 0.0));
    }

    #[test]
    fn l_shape_splits() {
        let l = vec![
            Vector::new(0., 0.),
            Vector::new(2., 0.),
            Vector::new(2., 1.),
            Vector::new(1., 1.),
            Vector::new(1., 2.),
            Vector::new(0., 2.),
        ];
        let pieces = convex_pieces(&l).unwrap();
        assert_eq!(pieces.len(), 2);
        let total: f64 = pieces.iter().map(|p| signed_area(p)).sum();
        assert!((total - 3.0).abs() < 1e-12);
    }
}

//! Polygon validation and normalisation: finite coordinates, at least three vertices,
//! non-zero area, simple (no self-intersection), counter-clockwise order.

use crate::error::WorldError;
use crate::geom::{orient, segments_intersect, signed_area, to_vec};
use nalgebra::Point2;
use parry2d_f64::math::Vector;

/// Validates a polygon ring given by its vertices (not closed: the last vertex is joined
/// to the first; a repeated closing vertex is accepted and dropped) and returns it
/// normalised: consecutive duplicates and collinear vertices removed, counter-clockwise.
///
/// `item` names the polygon in errors, e.g. `obstacle "rock"`.
///
/// ```
/// use geo_planner::polygon::validate_ring;
/// use nalgebra::Point2;
/// let cw = [Point2::new(0.0, 0.0), Point2::new(0.0, 1.0), Point2::new(1.0, 0.0)];
/// let ccw = validate_ring("triangle", &cw).unwrap();
/// assert_eq!(ccw.len(), 3);
/// let bow_tie = [Point2::new(0.0, 0.0), Point2::new(1.0, 1.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)];
/// assert!(validate_ring("bow tie", &bow_tie).is_err());
/// ```
pub fn validate_ring(item: &str, pts: &[Point2<f64>]) -> Result<Vec<Point2<f64>>, WorldError> {
    for (i, p) in pts.iter().enumerate() {
        if !p.x.is_finite() || !p.y.is_finite() {
            return Err(WorldError::NonFinite { item: item.to_string(), field: format!("vertex {i}") });
        }
    }
    let ring: Vec<Vector> = pts.iter().map(to_vec).collect();
    let ring = normalise(ring);
    if ring.len() < 3 {
        let distinct = dedup(pts.iter().map(to_vec).collect()).len();
        if distinct >= 3 {
            return Err(WorldError::ZeroArea { item: item.to_string() });
        }
        return Err(WorldError::TooFewVertices { item: item.to_string(), count: distinct });
    }
    if let Some((a, b)) = self_intersection(&ring) {
        // Report the edges by the vertices the author wrote, not the normalised ring's.
        let given = |i: usize| pts.iter().position(|q| to_vec(q) == ring[i]).unwrap_or(i);
        return Err(WorldError::SelfIntersecting {
            item: item.to_string(),
            edge_a: given(a),
            edge_b: given(b),
        });
    }
    let area = signed_area(&ring);
    if area == 0.0 || !area.is_finite() {
        return Err(WorldError::ZeroArea { item: item.to_string() });
    }
    let mut ring = ring;
    if area < 0.0 {
        ring.reverse();
    }
    Ok(ring.into_iter().map(crate::geom::to_point).collect())
}

fn dedup(mut ring: Vec<Vector>) -> Vec<Vector> {
    ring.dedup();
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
}

/// Removes duplicates and exactly collinear vertices (bounded: each pass removes one).
fn normalise(ring: Vec<Vector>) -> Vec<Vector> {
    let mut ring = dedup(ring);
    let mut changed = true;
    while changed && ring.len() >= 3 {
        changed = false;
        let n = ring.len();
        let mut keep = Vec::with_capacity(n);
        for i in 0..n {
            let prev = ring[(i + n - 1) % n];
            let next = ring[(i + 1) % n];
            let cur = ring[i];
            // Drop a vertex lying on the segment between its neighbours (a spike back
            // along the same line is kept: it makes the polygon non-simple, reported later).
            let collinear = orient(prev, cur, next) == 0.0 && (cur - prev).dot(next - cur) > 0.0;
            if collinear {
                changed = true;
            } else {
                keep.push(cur);
            }
        }
        ring = dedup(keep);
    }
    ring
}

/// First pair of non-adjacent edges that intersect, if any. O(n^2) with a bounding-box
/// sweep to skip most pairs.
fn self_intersection(ring: &[Vector]) -> Option<(usize, usize)> {
    let n = ring.len();
    let mut order: Vec<usize> = (0..n).collect();
    let edge = |i: usize| (ring[i], ring[(i + 1) % n]);
    order.sort_by(|&a, &b| {
        let (a0, a1) = edge(a);
        let (b0, b1) = edge(b);
        a0.x.min(a1.x).total_cmp(&b0.x.min(b1.x))
    });
    for (k, &i) in order.iter().enumerate() {
        let (p0, p1) = edge(i);
        let max_x = p0.x.max(p1.x);
        for &j in &order[k + 1..] {
            let (q0, q1) = edge(j);
            if q0.x.min(q1.x) > max_x {
                break;
            }
            let adjacent = (i + 1) % n == j || (j + 1) % n == i;
            if adjacent {
                // Consecutive edges may only share their common vertex: reject folding back.
                let (shared, a, b) = if (i + 1) % n == j { (p1, p0, q1) } else { (q1, q0, p1) };
                if n > 3 && orient(a, shared, b) == 0.0 && (shared - a).dot(b - shared) < 0.0 {
                    return Some((i.min(j), i.max(j)));
                }
                continue;
            }
            if segments_intersect(p0, p1, q0, q1) {
                return Some((i.min(j), i.max(j)));
            }
        }
    }
    None
}

/// Is the counter-clockwise ring convex (every turn left or straight)?
pub fn is_convex(ring: &[Point2<f64>]) -> bool {
    let n = ring.len();
    (0..n).all(|i| {
        let a = to_vec(&ring[i]);
        let b = to_vec(&ring[(i + 1) % n]);
        let c = to_vec(&ring[(i + 2) % n]);
        orient(a, b, c) >= 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    #[test]
    fn normalises_orientation_and_collinear() {
        let r = validate_ring("sq", &[p(0., 0.), p(0., 1.), p(1., 1.), p(1., 0.5), p(1., 0.), p(0., 0.)])
            .unwrap();
        assert_eq!(r.len(), 4);
        assert!(is_convex(&r));
    }

    #[test]
    fn errors() {
        assert!(matches!(
            validate_ring("a", &[p(0., 0.), p(1., 0.)]),
            Err(WorldError::TooFewVertices { count: 2, .. })
        ));
        assert!(matches!(
            validate_ring("a", &[p(0., 0.), p(1., 0.), p(2., 0.)]),
            Err(WorldError::ZeroArea { .. }) | Err(WorldError::TooFewVertices { .. })
        ));
        assert!(matches!(
            validate_ring("a", &[p(0., 0.), p(f64::NAN, 0.), p(2., 1.)]),
            Err(WorldError::NonFinite { .. })
        ));
        assert!(matches!(
            validate_ring("a", &[p(0., 0.), p(2., 2.), p(2., 0.), p(0., 2.)]),
            Err(WorldError::SelfIntersecting { .. })
        ));
        // Touching at a vertex (figure eight) is self-intersecting too.
        assert!(matches!(
            validate_ring("a", &[p(0., 0.), p(1., 1.), p(2., 0.), p(2., 2.), p(1., 1.), p(0., 2.)]),
            Err(WorldError::SelfIntersecting { .. })
        ));
    }

    #[test]
    fn non_convex_ok() {
        let l =
            validate_ring("L", &[p(0., 0.), p(2., 0.), p(2., 1.), p(1., 1.), p(1., 2.), p(0., 2.)]).unwrap();
        assert!(!is_convex(&l));
    }
}

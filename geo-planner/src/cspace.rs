//! The configuration space of a disk robot: inflated obstacles as convex pieces in a
//! parry [`Bvh`], with exact segment and point tests against their open interiors.

use crate::buckets::Buckets;
use crate::error::WorldError;
use crate::geom::{ConvexPiece, dist_point_segment, orient, to_vec};
use crate::inflate::{convex_pieces, inflate_convex};
use crate::limits::{Checkpoint, Unlimited};
use crate::world::{World, obstacle_label};
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Vector;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};
use parry2d_f64::query::Ray;

/// Obstacles inflated between two checks of a budget.
const CHECK_EVERY: usize = 256;

/// A convex vertex of the configuration-space obstacles that may lie on a shortest path,
/// with its two neighbours on its polygon (used for the tangent test).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extremity {
    pub(crate) p: Vector,
    pub(crate) prev: Vector,
    pub(crate) next: Vector,
}

impl Extremity {
    /// Is the line through `self.p` towards `q` locally tangent to the obstacle at `p`
    /// (both neighbours on the same side, or on the line)?
    #[inline]
    pub(crate) fn tangent_towards(&self, q: Vector) -> bool {
        let s1 = orient(self.p, q, self.prev);
        let s2 = orient(self.p, q, self.next);
        !((s1 > 0.0 && s2 < 0.0) || (s1 < 0.0 && s2 > 0.0))
    }

    /// May the segment to `other` be a visibility edge: two distinct points, the line
    /// tangent to the obstacle at each end (the bitangent filter)?
    #[inline]
    pub(crate) fn bitangent(&self, other: &Extremity) -> bool {
        self.p != other.p && self.tangent_towards(other.p) && other.tangent_towards(self.p)
    }
}

/// Inflated obstacles of one robot radius.
#[derive(Debug, Clone)]
pub(crate) struct CSpace {
    pub(crate) radius: f64,
    pub(crate) eps: f64,
    pub(crate) pieces: Vec<ConvexPiece>,
    pub(crate) piece_obstacle: Vec<usize>,
    /// Internal diagonals of non-convex obstacles, only when `radius == 0` (they are
    /// interior to the obstacle although on the boundary of two pieces).
    pub(crate) diagonals: Vec<(Vector, Vector, usize)>,
    bvh: Bvh,
    pub(crate) lo: Vector,
    pub(crate) hi: Vector,
    pub(crate) extremities: Vec<Extremity>,
}

/// What is built on a configuration space (the visibility graph, the navigation mesh):
/// [`built`] checks the radius and inflates the world the same way for each.
pub(crate) trait OnCSpace: Sized {
    /// A radius that is negative or not finite, refused in the structure's own words.
    fn bad_radius(radius: f64) -> WorldError;

    /// The structure on `cs` (`world` inflated by `radius`), asking `c` whether to go on.
    fn on<C: Checkpoint>(
        world: &World,
        radius: f64,
        cs: CSpace,
        c: &C,
    ) -> Result<Result<Self, WorldError>, C::Stop>;
}

/// `T` for a disk robot of `radius` on `world` (round corners in `arc_segments` segments
/// per turn), asking `c` whether to go on: `Err` if stopped, `Ok(Err)` if the world or
/// the radius cannot be used.
pub(crate) fn built<T: OnCSpace, C: Checkpoint>(
    world: &World,
    radius: f64,
    arc_segments: usize,
    c: &C,
) -> Result<Result<T, WorldError>, C::Stop> {
    if !radius.is_finite() || radius < 0.0 {
        return Ok(Err(T::bad_radius(radius)));
    }
    match CSpace::build_checked(world, radius, arc_segments, c)? {
        Ok(cs) => T::on(world, radius, cs, c),
        Err(e) => Ok(Err(e)),
    }
}

impl CSpace {
    /// Inflates every obstacle of `world` by `radius` (>= 0).
    pub(crate) fn build(world: &World, radius: f64, arc_segments: usize) -> Result<Self, WorldError> {
        Unlimited::done(Self::build_checked(world, radius, arc_segments, &Unlimited))
    }

    /// [`CSpace::build`], asking `c` every [`CHECK_EVERY`] obstacles whether to go on: on
    /// a large map (20,000 squares) the inflation alone takes a fifth of a second.
    pub(crate) fn build_checked<C: Checkpoint>(
        world: &World,
        radius: f64,
        arc_segments: usize,
        c: &C,
    ) -> Result<Result<Self, WorldError>, C::Stop> {
        let b = world.bounds();
        let scale = 1.0 + b.min.x.abs().max(b.min.y.abs()).max(b.max.x.abs()).max(b.max.y.abs());
        let eps = 1e-9 * scale;
        let mut pieces = Vec::new();
        let mut piece_obstacle = Vec::new();
        let mut diagonals = Vec::new();
        let mut candidates = Vec::new();
        let total = world.obstacles().len();
        for (oi, o) in world.obstacles().iter().enumerate() {
            if oi % CHECK_EVERY == 0 {
                c.check(|| format!("inflating the obstacles ({oi} of {total})"))?;
            }
            let ring: Vec<Vector> = o.vertices.iter().map(to_vec).collect();
            let Some(parts) = convex_pieces(&ring) else {
                return Ok(Err(WorldError::Degenerate { item: obstacle_label(o, oi) }));
            };
            if radius == 0.0 {
                // Extremities: convex vertices of the original ring.
                let n = ring.len();
                for i in 0..n {
                    let prev = ring[(i + n - 1) % n];
                    let next = ring[(i + 1) % n];
                    if orient(prev, ring[i], next) > 0.0 {
                        candidates.push(Extremity { p: ring[i], prev, next });
                    }
                }
                if parts.len() > 1 {
                    let is_edge = |a: Vector, b: Vector| {
                        (0..n).any(|i| {
                            let (u, v) = (ring[i], ring[(i + 1) % n]);
                            (u == a && v == b) || (u == b && v == a)
                        })
                    };
                    for part in &parts {
                        let m = part.len();
                        for i in 0..m {
                            let (a, c) = (part[i], part[(i + 1) % m]);
                            // Each diagonal appears in two pieces: keep one copy.
                            if (a.x, a.y) < (c.x, c.y) && !is_edge(a, c) {
                                diagonals.push((a, c, oi));
                            }
                        }
                    }
                }
            }
            for part in parts {
                let inflated = inflate_convex(&part, radius, arc_segments);
                if radius > 0.0 {
                    let m = inflated.len();
                    for i in 0..m {
                        candidates.push(Extremity {
                            p: inflated[i],
                            prev: inflated[(i + m - 1) % m],
                            next: inflated[(i + 1) % m],
                        });
                    }
                }
                pieces.push(ConvexPiece::new(inflated));
                piece_obstacle.push(oi);
            }
        }
        let mut leaves: Vec<Aabb> = pieces.iter().map(|p| Aabb::new(p.min, p.max)).collect();
        for (a, c, _) in &diagonals {
            leaves.push(Aabb::new(a.min(*c), a.max(*c)));
        }
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
        let lo = Vector::new(b.min.x + radius, b.min.y + radius);
        let hi = Vector::new(b.max.x - radius, b.max.y - radius);
        let mut cs =
            CSpace { radius, eps, pieces, piece_obstacle, diagonals, bvh, lo, hi, extremities: Vec::new() };
        c.check(|| format!("filtering the {} corners of the inflated obstacles", candidates.len()))?;
        cs.extremities = cs.free_corners(candidates, cs.diagonals.is_empty());
        Ok(Ok(cs))
    }

    /// The `candidates` in bounds and outside every inflated obstacle. With `grid`, a
    /// bucket grid over the pieces answers the same containment tests as the Bvh for a
    /// fraction of its cost (a tenth of a 20,000-square mission was here); diagonals
    /// (point robots' non-convex obstacles) need the Bvh's test.
    fn free_corners(&self, candidates: Vec<Extremity>, grid: bool) -> Vec<Extremity> {
        if grid {
            let boxes: Vec<(Vector, Vector)> = self.pieces.iter().map(|p| (p.min, p.max)).collect();
            let g = Buckets::new(&boxes, 0.0);
            let inside = |p: Vector| g.at(p).iter().any(|&k| self.pieces[k as usize].contains(p, self.eps));
            candidates.into_iter().filter(|e| self.in_bounds(e.p) && !inside(e.p)).collect()
        } else {
            candidates
                .into_iter()
                .filter(|e| self.in_bounds(e.p) && self.obstacle_at(e.p).is_none())
                .collect()
        }
    }

    /// Is `p` inside the bounds shrunk by the radius (with tolerance)?
    #[inline]
    pub(crate) fn in_bounds(&self, p: Vector) -> bool {
        p.x >= self.lo.x - self.eps
            && p.x <= self.hi.x + self.eps
            && p.y >= self.lo.y - self.eps
            && p.y <= self.hi.y + self.eps
    }

    /// The obstacle whose inflated interior contains `p`, if any.
    pub(crate) fn obstacle_at(&self, p: Vector) -> Option<usize> {
        let np = self.pieces.len();
        let q = Aabb::new(p, p);
        for leaf in self.bvh.intersect_aabb(&q) {
            let leaf = leaf as usize;
            if leaf < np {
                if self.pieces[leaf].contains(p, self.eps) {
                    return Some(self.piece_obstacle[leaf]);
                }
            } else if let Some((a, c, o)) = self.diagonals.get(leaf - np)
                && dist_point_segment(p, *a, *c) < self.eps
                && p.distance(*a) > self.eps
                && p.distance(*c) > self.eps
            {
                return Some(*o);
            }
        }
        None
    }

    /// Is the point free (in bounds, outside every inflated obstacle)?
    #[inline]
    pub(crate) fn point_free(&self, p: Vector) -> bool {
        self.in_bounds(p) && self.obstacle_at(p).is_none()
    }

    /// Is the whole segment free? Touching obstacle boundaries is allowed.
    pub(crate) fn segment_free(&self, a: Vector, b: Vector) -> bool {
        if !self.in_bounds(a) || !self.in_bounds(b) {
            return false;
        }
        self.segment_clear(a, b)
    }

    /// The segment test ([`Self::segment_clear`]) with a work budget (Bvh nodes visited plus half-planes
    /// tested), decremented as the cast proceeds: `None` when the budget runs out before
    /// the answer is known. The answer, when given, is exactly `segment_clear(a, b)`.
    pub(crate) fn segment_clear_budget(&self, a: Vector, b: Vector, budget: &mut i64) -> Option<bool> {
        let mut blocker = None;
        self.segment_clear_blocker(a, b, budget, &mut blocker)
    }

    /// [`Self::segment_clear_budget`], also naming the Bvh leaf (a piece, or a diagonal
    /// after the pieces) that blocks the segment when one does: segments towards the same
    /// point are often blocked by the same leaf, and [`Self::leaf_blocks`] tests it alone.
    pub(crate) fn segment_clear_blocker(
        &self,
        a: Vector,
        b: Vector,
        budget: &mut i64,
        blocker: &mut Option<usize>,
    ) -> Option<bool> {
        let d = b - a;
        if d.length_squared() == 0.0 {
            return Some(self.obstacle_at(a).is_none());
        }
        let ray = Ray::new(a, d);
        let np = self.pieces.len();
        let mut hit = false;
        let mut out = false;
        self.bvh.traverse(|node| {
            *budget -= 1;
            if *budget < 0 {
                out = true;
                return TraversalAction::EarlyExit;
            }
            if node.cast_ray(&ray, 1.0) > 1.0 {
                return TraversalAction::Prune;
            }
            if let Some(leaf) = node.leaf_data() {
                let leaf = leaf as usize;
                if leaf < np {
                    *budget -= self.pieces[leaf].planes.len() as i64;
                }
                if self.leaf_blocks(leaf, a, b) {
                    hit = true;
                    *blocker = Some(leaf);
                    return TraversalAction::EarlyExit;
                }
            }
            TraversalAction::Continue
        });
        if hit {
            Some(false)
        } else if out {
            None
        } else {
            Some(true)
        }
    }

    /// Does Bvh leaf `leaf` (a piece, or a diagonal after the pieces) block segment `ab`?
    /// Any leaf that does makes [`Self::segment_clear`] false.
    #[inline]
    pub(crate) fn leaf_blocks(&self, leaf: usize, a: Vector, b: Vector) -> bool {
        let np = self.pieces.len();
        if leaf < np {
            self.pieces[leaf].segment_enters(a, b, self.eps)
        } else if let Some((u, v, _)) = self.diagonals.get(leaf - np) {
            collinear_overlap(a, b, *u, *v, self.eps)
        } else {
            false
        }
    }

    /// Segment test against obstacles only (bounds not checked).
    pub(crate) fn segment_clear(&self, a: Vector, b: Vector) -> bool {
        // An unbounded budget never runs out, so the answer is always given.
        let mut unbounded = i64::MAX;
        self.segment_clear_budget(a, b, &mut unbounded) == Some(true)
    }
}

/// Do segments `ab` and `uv` overlap along a common line over a positive length?
pub(crate) fn collinear_overlap(a: Vector, b: Vector, u: Vector, v: Vector, eps: f64) -> bool {
    let d = b - a;
    let l = d.length();
    if l == 0.0 {
        return false;
    }
    let dist = |p: Vector| orient(a, b, p).abs() / l;
    if dist(u) > eps || dist(v) > eps {
        return false;
    }
    let t = |p: Vector| (p - a).dot(d) / l;
    let (t0, t1) = (t(u).min(t(v)), t(u).max(t(v)));
    t1.min(l) - t0.max(0.0) > eps
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// Stops at its `n`-th check, saying what it interrupted.
    struct StopAt {
        n: usize,
        seen: Cell<usize>,
    }

    impl Checkpoint for StopAt {
        type Stop = String;
        fn check(&self, during: impl FnOnce() -> String) -> Result<(), String> {
            self.seen.set(self.seen.get() + 1);
            if self.seen.get() >= self.n { Err(during()) } else { Ok(()) }
        }
        fn progress(&self, _: usize, _: usize) {}
        fn graph_built(&self) {}
    }

    #[test]
    fn the_inflation_is_interrupted_between_obstacles() {
        let world = crate::generate::random_squares(2, 1000);
        let stop = StopAt { n: 3, seen: Cell::new(0) };
        let during = CSpace::build_checked(&world, 0.3, 8, &stop).unwrap_err();
        assert_eq!(during, format!("inflating the obstacles ({} of 1000)", 2 * CHECK_EVERY));
        // Unstopped, the same build as the unbudgeted one.
        let never = StopAt { n: usize::MAX, seen: Cell::new(0) };
        let cs = CSpace::build_checked(&world, 0.3, 8, &never).unwrap().unwrap();
        assert_eq!(cs.pieces.len(), CSpace::build(&world, 0.3, 8).unwrap().pieces.len());
        assert!(never.seen.get() > 1000 / CHECK_EVERY);
    }

    #[test]
    fn the_corner_grid_keeps_the_corners_the_bvh_keeps() {
        let world = crate::generate::random_squares(5, 3000);
        let cs = CSpace::build(&world, 0.4, 8).unwrap();
        // Every piece's corners, free or not: the two broad phases must agree on each.
        let all: Vec<Extremity> = cs
            .pieces
            .iter()
            .flat_map(|p| {
                let m = p.pts.len();
                (0..m).map(move |i| Extremity {
                    p: p.pts[i],
                    prev: p.pts[(i + m - 1) % m],
                    next: p.pts[(i + 1) % m],
                })
            })
            .collect();
        let by_grid: Vec<Vector> = cs.free_corners(all.clone(), true).iter().map(|e| e.p).collect();
        let by_bvh: Vec<Vector> = cs.free_corners(all.clone(), false).iter().map(|e| e.p).collect();
        assert_eq!(by_grid, by_bvh);
        assert!(by_bvh.len() < all.len(), "overlapping squares hide some corners");
    }
}

//! Seeded random maps for tests, benchmarks and comparisons.

use crate::cspace::CSpace;
use crate::geom::to_vec;
use crate::world::{Bounds, Obstacle, Pose, Robot, World, WorldSpec};
use nalgebra::Point2;

/// A small deterministic generator (SplitMix64), so maps are identical on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Seeds the generator.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// Side of one grid cell of [`random_map`] (metres).
pub const CELL: f64 = 10.0;

/// A random map with about `n_vertices` obstacle vertices in total (at least 3).
///
/// Obstacles of 3 to 8 vertices (half of them non-convex star shapes, half convex) sit
/// one per cell of a square grid of [`CELL`]-metre cells, jittered, so they never overlap
/// and at least 1 m of free space separates them from cell borders. The map holds one
/// robot `"r0"` (radius 0.3 m, 1 m/s) in the lower-left corner and no places.
///
/// ```
/// let w = geo_planner::generate::random_map(7, 100);
/// let n: usize = w.obstacles().iter().map(|o| o.vertices.len()).sum();
/// assert!((95..=100).contains(&n));
/// ```
pub fn random_map(seed: u64, n_vertices: usize) -> World {
    let mut rng = SplitMix64::new(seed ^ 0x0005_EED0_F6E0);
    let target = n_vertices.max(3);
    let mut sizes = Vec::new();
    let mut total = 0;
    while total < target {
        let left = target - total;
        let k = if left <= 8 {
            left
        } else {
            let k = 3 + (rng.next_u64() % 6) as usize;
            // Never leave fewer than 3 vertices for the last obstacle.
            if left - k < 3 { left - 3 } else { k }
        };
        sizes.push(k);
        total += k;
    }
    let g = (sizes.len() as f64).sqrt().ceil().max(1.0) as usize;
    let mut obstacles = Vec::with_capacity(sizes.len());
    for (idx, &k) in sizes.iter().enumerate() {
        let (cx, cy) = ((idx % g) as f64, (idx / g) as f64);
        let centre = Point2::new(
            cx * CELL + CELL / 2.0 + rng.range(-1.0, 1.0),
            cy * CELL + CELL / 2.0 + rng.range(-1.0, 1.0),
        );
        let r = rng.range(1.5, 3.0);
        let convex = rng.unit() < 0.5;
        let phase = rng.range(0.0, std::f64::consts::TAU);
        let mut vertices = Vec::with_capacity(k);
        for j in 0..k {
            // Stratified angles: strictly increasing, every gap < pi.
            let a = phase + std::f64::consts::TAU * (j as f64 + rng.range(0.15, 0.85)) / k as f64;
            let rr = if convex || k == 3 { r } else { r * rng.range(0.35, 1.0) };
            vertices.push(Point2::new(centre.x + rr * a.cos(), centre.y + rr * a.sin()));
        }
        obstacles.push(Obstacle { name: Some(format!("o{idx}")), vertices });
    }
    let side = g as f64 * CELL;
    let spec = WorldSpec {
        bounds: Bounds::new(Point2::new(0.0, 0.0), Point2::new(side, side)),
        obstacles,
        robots: vec![Robot::new("r0", 0.3, 1.0, Pose::new(Point2::new(0.5, 0.5), 0.0))],
        places: vec![],
    };
    // Valid by construction; fall back to an empty map rather than panic.
    World::new(spec.clone()).unwrap_or_else(|_| {
        World::new(WorldSpec { obstacles: vec![], ..spec }).unwrap_or_else(|_| unreachable_world())
    })
}

/// `n` random axis-aligned squares (sides 0.5 to 2 m, overlapping freely) scattered
/// uniformly over a square field of side `5 √n` m (about 4 % covered), with one robot
/// `"r0"` (radius 0.3 m, 1 m/s) in the free lower-left corner. A stress map for the
/// limits: 20,000 squares give a graph of about 80,000 vertices per robot radius.
///
/// ```
/// let w = geo_planner::generate::random_squares(1, 50);
/// assert_eq!(w.obstacles().len(), 50);
/// ```
pub fn random_squares(seed: u64, n: usize) -> World {
    let mut rng = SplitMix64::new(seed ^ 0x5_0A2E);
    let side = 5.0 * (n.max(1) as f64).sqrt() + 10.0;
    let mut obstacles = Vec::with_capacity(n);
    while obstacles.len() < n {
        let s = rng.range(0.5, 2.0);
        let (x, y) = (rng.range(0.0, side - s), rng.range(0.0, side - s));
        if x < 5.0 && y < 5.0 {
            continue; // the robot's corner stays free
        }
        let (lo, hi) = (Point2::new(x, y), Point2::new(x + s, y + s));
        let vertices = vec![lo, Point2::new(hi.x, lo.y), hi, Point2::new(lo.x, hi.y)];
        obstacles.push(Obstacle { name: Some(format!("sq{}", obstacles.len())), vertices });
    }
    let spec = WorldSpec {
        bounds: Bounds::new(Point2::new(0.0, 0.0), Point2::new(side, side)),
        obstacles,
        robots: vec![Robot::new("r0", 0.3, 1.0, Pose::new(Point2::new(1.0, 1.0), 0.0))],
        places: vec![],
    };
    World::new(spec).unwrap_or_else(|_| unreachable_world())
}

fn unreachable_world() -> World {
    // An empty 1x1 map with no robot is always valid.
    World::builder(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0))
        .build()
        .unwrap_or_else(|_| unreachable!("an empty unit map is valid"))
}

/// `count` random points where a disk of radius `clearance` is collision-free (inside the
/// bounds, outside every obstacle). Gives up after `100 * count` draws, so it may return
/// fewer points on a crowded map.
pub fn random_free_points(world: &World, seed: u64, count: usize, clearance: f64) -> Vec<Point2<f64>> {
    let mut rng = SplitMix64::new(seed.wrapping_mul(31).wrapping_add(17));
    let Ok(cs) = CSpace::build(world, clearance.max(0.0), crate::DEFAULT_ARC_SEGMENTS) else {
        return vec![];
    };
    let b = world.bounds();
    let mut out = Vec::with_capacity(count);
    for _ in 0..count.saturating_mul(100) {
        if out.len() == count {
            break;
        }
        let p = Point2::new(rng.range(b.min.x, b.max.x), rng.range(b.min.y, b.max.y));
        if cs.point_free(to_vec(&p)) {
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_determinism() {
        for n in [3, 10, 57, 1000] {
            let w = random_map(1, n);
            let total: usize = w.obstacles().iter().map(|o| o.vertices.len()).sum();
            assert!(total <= n.max(3) && total + 5 >= n, "{n}: {total}");
            assert_eq!(w, random_map(1, n));
        }
        let w = random_map(3, 200);
        assert_eq!(random_free_points(&w, 1, 20, 0.3).len(), 20);
    }
}

//! The worst-case-bounded builders (rotational sweep, and casts with a per-vertex budget
//! falling back to the sweep) give exactly the graph of the reference all-pairs builder:
//! same vertices in the same order, same edge set, on random maps with overlapping
//! obstacles, touching axis-aligned boxes, radius 0 and > 0.

use geo_planner::generate::random_map;
use geo_planner::{BuildStrategy, VisibilityGraph, World};
use nalgebra::Point2;
use proptest::prelude::*;

fn key(p: Point2<f64>) -> (u64, u64) {
    (p.x.to_bits(), p.y.to_bits())
}

/// Edge set as sorted pairs of vertex bit patterns.
fn edge_set(g: &VisibilityGraph) -> Vec<((u64, u64), (u64, u64))> {
    let mut e: Vec<_> = g
        .edges()
        .into_iter()
        .map(|(a, b)| {
            let (ka, kb) = (key(a), key(b));
            if ka <= kb { (ka, kb) } else { (kb, ka) }
        })
        .collect();
    e.sort_unstable();
    e
}

fn assert_same(world: &World, radius: f64, arc_segments: usize) -> Result<(), TestCaseError> {
    let reference =
        VisibilityGraph::build_with_strategy(world, radius, arc_segments, BuildStrategy::AllPairs)
            .expect("valid world");
    let want = edge_set(&reference);
    for strategy in [BuildStrategy::Sweep, BuildStrategy::Bounded] {
        let g = VisibilityGraph::build_with_strategy(world, radius, arc_segments, strategy).unwrap();
        prop_assert_eq!(g.nodes(), reference.nodes(), "{:?} nodes, r = {}", strategy, radius);
        prop_assert_eq!(g.edge_count(), reference.edge_count(), "{:?} edge count, r = {}", strategy, radius);
        let got = edge_set(&g);
        if got != want {
            let missing: Vec<_> = want.iter().filter(|e| got.binary_search(e).is_err()).take(5).collect();
            let extra: Vec<_> = got.iter().filter(|e| want.binary_search(e).is_err()).take(5).collect();
            return Err(TestCaseError::fail(format!(
                "{strategy:?}, r = {radius}: {} vs {} edges; missing {missing:?}, extra {extra:?}",
                got.len(),
                want.len()
            )));
        }
    }
    // The default builder is the bounded one.
    let g = VisibilityGraph::build_with(world, radius, arc_segments).unwrap();
    prop_assert_eq!(edge_set(&g), want);
    Ok(())
}

/// A star-shaped (often non-convex) polygon around `c`.
fn star(c: (f64, f64), size: f64, angles: &[f64], radii: &[f64]) -> Vec<Point2<f64>> {
    let mut a: Vec<f64> = angles.to_vec();
    a.sort_by(f64::total_cmp);
    a.dedup_by(|x, y| (*x - *y).abs() < 0.05);
    a.iter()
        .zip(radii)
        .map(|(t, r)| Point2::new(c.0 + size * r * t.cos(), c.1 + size * r * t.sin()))
        .collect()
}

#[derive(Debug, Clone)]
enum Shape {
    Star {
        c: (f64, f64),
        size: f64,
        angles: Vec<f64>,
        radii: Vec<f64>,
    },
    /// Integer-aligned box: shared coordinates, collinear and touching edges.
    Grid {
        x: i32,
        y: i32,
        w: i32,
        h: i32,
    },
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (
            (2.0..18.0f64, 2.0..18.0f64),
            0.5..4.0f64,
            prop::collection::vec(0.0..std::f64::consts::TAU, 3..9),
            prop::collection::vec(0.3..1.0f64, 9)
        )
            .prop_map(|(c, size, angles, radii)| Shape::Star { c, size, angles, radii }),
        (1..17i32, 1..17i32, 1..4i32, 1..4i32).prop_map(|(x, y, w, h)| Shape::Grid { x, y, w, h }),
    ]
}

fn world_of(shapes: &[Shape]) -> Option<World> {
    let mut b = World::builder(Point2::new(0.0, 0.0), Point2::new(20.0, 20.0));
    let mut k = 0;
    for s in shapes {
        let pts = match s {
            Shape::Star { c, size, angles, radii } => star(*c, *size, angles, radii),
            Shape::Grid { x, y, w, h } => {
                let (x0, y0, x1, y1) = (*x as f64, *y as f64, (x + w) as f64, (y + h) as f64);
                vec![Point2::new(x0, y0), Point2::new(x1, y0), Point2::new(x1, y1), Point2::new(x0, y1)]
            }
        };
        if pts.len() < 3 {
            continue;
        }
        b = b.obstacle(format!("o{k}"), pts);
        k += 1;
    }
    // Invalid shapes (self-intersecting or degenerate after rounding) are skipped.
    b.build().ok()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Overlapping stars and touching grid boxes, point robot and disks.
    #[test]
    fn sweep_matches_all_pairs(
        shapes in prop::collection::vec(shape(), 1..12),
        radius in prop_oneof![Just(0.0), 0.05..1.5f64, Just(0.5), Just(1.0)],
        arc in prop_oneof![Just(16usize), Just(8usize), Just(5usize)],
    ) {
        let Some(world) = world_of(&shapes) else { return Ok(()); };
        assert_same(&world, radius, arc)?;
    }

    /// The generated benchmark maps.
    #[test]
    fn sweep_matches_all_pairs_on_generated_maps(seed in 0u64..1000, n in 10usize..200, disk in any::<bool>()) {
        let world = random_map(seed, n);
        assert_same(&world, if disk { 0.3 } else { 0.0 }, 16)?;
    }
}

#[test]
fn touching_grid_of_boxes() {
    // Unit boxes sharing edges and corners: every segment along a row grazes many boxes.
    let mut b = World::builder(Point2::new(0.0, 0.0), Point2::new(12.0, 12.0));
    for i in 0..5 {
        for j in 0..5 {
            if (i + j) % 2 == 0 {
                let (x, y) = (1.0 + 2.0 * i as f64, 1.0 + 2.0 * j as f64);
                b = b.rectangle(format!("b{i}{j}"), Point2::new(x, y), Point2::new(x + 2.0, y + 2.0));
            }
        }
    }
    let w = b.build().unwrap();
    for r in [0.0, 0.25, 1.0] {
        assert_same(&w, r, 16).unwrap();
    }
}

#[test]
fn adversarial_comb_is_identical() {
    // Long thin slats overlapping one another: segments overlap many boxes, the case the
    // budget sends to the sweep.
    let mut b = World::builder(Point2::new(-1.0, -1.0), Point2::new(41.0, 41.0));
    for i in 0..30 {
        let x = 1.0 + i as f64 * 1.2;
        b = b.obstacle(
            format!("s{i}"),
            vec![
                Point2::new(x, 1.0),
                Point2::new(x + 0.3, 1.0),
                Point2::new(x + 8.0, 39.0),
                Point2::new(x + 7.7, 39.0),
            ],
        );
    }
    let w = b.build().unwrap();
    for r in [0.0, 0.2, 0.9] {
        assert_same(&w, r, 16).unwrap();
    }
}

//! Shortest distances between many points at once: what a fleet's allocation needs (every
//! robot's start and every task's place to every other). Asking [`VisibilityGraph::tree_distance`]
//! pair by pair joins the target to the graph again for every pair (a scan of every
//! vertex); here each point is joined once, and each pair costs a look at the target's
//! own links plus, when the straight segment could be shorter, one segment cast.

use nalgebra::Point2;

use super::VisibilityGraph;
use crate::geom::to_vec;
use crate::shortest_path::ShortestPathTree;

impl VisibilityGraph {
    /// `d[i][j]`: the length of the shortest collision-free path from `points[i]` to
    /// `points[j]` (`f64::INFINITY` where none: a point in collision, or no way
    /// through), the same length as [`VisibilityGraph::tree_distance`] from a tree of
    /// `points[i]` (up to the rounding of sums taken in another order). One Dijkstra per
    /// point; rows are shared among up to `threads` threads (at least one).
    pub fn distances(&self, points: &[Point2<f64>], threads: usize) -> Vec<Vec<f64>> {
        let free: Vec<bool> = points.iter().map(|p| self.is_free(p)).collect();
        let at: Vec<_> = points.iter().map(to_vec).collect();
        let links: Vec<Vec<(u32, f64)>> =
            at.iter().zip(&free).map(|(&p, &ok)| if ok { self.connect(p) } else { Vec::new() }).collect();
        let row = |i: usize| -> Vec<f64> {
            if !free[i] {
                return vec![f64::INFINITY; points.len()];
            }
            let dist = ShortestPathTree::build(points[i], &links[i], &self.adj).dist;
            (0..points.len())
                .map(|j| {
                    if !free[j] {
                        return f64::INFINITY;
                    }
                    if i == j {
                        return 0.0;
                    }
                    let via =
                        links[j].iter().map(|&(v, d)| dist[v as usize] + d).fold(f64::INFINITY, f64::min);
                    let straight = at[i].distance(at[j]);
                    // A path through a vertex is never shorter than the straight line: cast
                    // only when the line could win.
                    if straight < via && self.cs.segment_clear(at[i], at[j]) { straight } else { via }
                })
                .collect()
        };
        let threads = threads.clamp(1, points.len().max(1));
        if threads == 1 {
            return (0..points.len()).map(row).collect();
        }
        let mut rows: Vec<Vec<f64>> = vec![Vec::new(); points.len()];
        std::thread::scope(|scope| {
            let row = &row;
            let chunks: Vec<_> = rows
                .chunks_mut(points.len().div_ceil(threads))
                .enumerate()
                .map(|(c, chunk)| {
                    let first = c * points.len().div_ceil(threads);
                    scope.spawn(move || {
                        for (k, out) in chunk.iter_mut().enumerate() {
                            *out = row(first + k);
                        }
                    })
                })
                .collect();
            for handle in chunks {
                // A row computation has no panic path on checked points; a panic is a bug.
                handle.join().expect("a distance row");
            }
        });
        rows
    }
}

#[cfg(test)]
mod tests {
    use crate::VisibilityGraph;
    use crate::world::World;
    use nalgebra::Point2;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    /// A box from (4, 2) to (6, 8): (2, 5) to (8, 5) goes round a corner pair,
    /// 2 sqrt(2² + 3²) + 2; (2, 5) to (2, 9) is straight, 4; (5, 5) is inside the box.
    #[test]
    fn distances_agree_with_the_trees_and_by_hand() {
        let w =
            World::builder(p(0., 0.), p(10., 10.)).rectangle("box", p(4., 2.), p(6., 8.)).build().unwrap();
        let g = VisibilityGraph::build(&w, 0.0).unwrap();
        let points = [p(2., 5.), p(8., 5.), p(2., 9.), p(5., 5.), p(9., 1.)];
        let d = g.distances(&points, 2);
        let round = 2.0 * (2f64.powi(2) + 3f64.powi(2)).sqrt() + 2.0;
        assert!((d[0][1] - round).abs() < 1e-9, "{}", d[0][1]);
        assert_eq!((d[0][2], d[2][0], d[0][0]), (4.0, 4.0, 0.0));
        assert_eq!((d[0][3], d[3][0], d[3][3]), (f64::INFINITY, f64::INFINITY, f64::INFINITY));
        for (i, from) in points.iter().enumerate() {
            let tree = g.tree_from(from);
            for (j, to) in points.iter().enumerate() {
                let by_tree = tree.as_ref().and_then(|t| g.tree_distance(t, to)).unwrap_or(f64::INFINITY);
                let expected = if i == j && by_tree.is_finite() { 0.0 } else { by_tree };
                assert!(
                    (d[i][j] - expected).abs() < 1e-9 || d[i][j] == expected,
                    "{i} -> {j}: {} against {expected}",
                    d[i][j]
                );
            }
        }
        assert_eq!(g.distances(&points, 1), d, "threads change nothing");
    }
}

//! A visibility graph carried over to its world with obstacles added: adding obstacles
//! never makes two corners see each other, so the old edges that no new piece cuts
//! stay, and only the new corners are cast against the others. A rock seen by a robot
//! costs the casts of its own corners, not a whole build.

use std::collections::HashMap;

use super::VisibilityGraph;
use crate::cspace::{CSpace, Extremity};

/// A corner told apart from the others: its point and its polygon's neighbours.
fn key(e: &Extremity) -> [u64; 6] {
    [e.p.x, e.p.y, e.prev.x, e.prev.y, e.next.x, e.next.y].map(f64::to_bits)
}

impl VisibilityGraph {
    /// This graph on `cs`: the configuration space of this graph's world with obstacles
    /// appended (same bounds, radius and arcs). The same graph as a build on `cs`
    /// (the same nodes in the same order, the same sorted adjacency), without casting
    /// the pairs of old corners again. `None` when `cs` does not extend this graph's
    /// space (another radius or tolerance, fewer or other pieces first, or a point
    /// robot's diagonals): then only a build will do.
    pub(crate) fn extended(&self, cs: CSpace) -> Option<Self> {
        let old = &self.cs;
        let np = old.pieces.len();
        let same_prefix = cs.pieces.len() >= np
            && old.pieces.iter().zip(&cs.pieces).all(|(a, b)| a.pts == b.pts)
            && cs.piece_obstacle[..np] == old.piece_obstacle[..];
        if cs.radius != old.radius
            || cs.eps != old.eps
            || !same_prefix
            || !old.diagonals.is_empty()
            || !cs.diagonals.is_empty()
        {
            return None;
        }
        let index: HashMap<[u64; 6], u32> =
            cs.extremities.iter().enumerate().map(|(i, e)| (key(e), i as u32)).collect();
        let to_new: Vec<Option<u32>> = old.extremities.iter().map(|e| index.get(&key(e)).copied()).collect();
        let n = cs.extremities.len();
        let mut carried = vec![false; n];
        for &k in to_new.iter().flatten() {
            carried[k as usize] = true;
        }
        let added = &cs.pieces[np..];
        let mut adj: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        let mut edge_count = 0;
        for (i, list) in self.adj.iter().enumerate() {
            let Some(a) = to_new[i] else { continue };
            for &(j, d) in list.iter().filter(|(j, _)| *j as usize > i) {
                let Some(b) = to_new[j as usize] else { continue };
                let (pa, pb) = (cs.extremities[a as usize].p, cs.extremities[b as usize].p);
                if added.iter().any(|piece| piece.segment_enters(pa, pb, cs.eps)) {
                    continue;
                }
                adj[a as usize].push((b, d));
                adj[b as usize].push((a, d));
                edge_count += 1;
            }
        }
        for u in (0..n).filter(|&u| !carried[u]) {
            let eu = cs.extremities[u];
            // A pair of two new corners once, from its smaller end.
            for v in (0..n).filter(|&v| v != u && (carried[v] || v > u)) {
                let ev = cs.extremities[v];
                if !eu.bitangent(&ev) {
                    continue;
                }
                if cs.segment_clear(eu.p, ev.p) {
                    let d = eu.p.distance(ev.p);
                    adj[u].push((v as u32, d));
                    adj[v].push((u as u32, d));
                    edge_count += 1;
                }
            }
        }
        // A build lists each node's neighbours by index.
        for list in &mut adj {
            list.sort_unstable_by_key(|&(j, _)| j);
        }
        Some(Self { cs, adj, edge_count, swept: 0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Obstacle, World};
    use nalgebra::Point2;
    use proptest::prelude::*;

    fn corners(x: f64, y: f64, side: f64) -> Vec<Point2<f64>> {
        let p = Point2::new;
        vec![p(x, y), p(x + side, y), p(x + side, y + side), p(x, y + side)]
    }

    fn square(name: &str, x: f64, y: f64, side: f64) -> Obstacle {
        Obstacle { name: Some(name.to_owned()), vertices: corners(x, y, side) }
    }

    fn graph_of(world: &World, radius: f64) -> VisibilityGraph {
        VisibilityGraph::build_with(world, radius, 4).expect("a graph")
    }

    fn same(a: &VisibilityGraph, b: &VisibilityGraph) -> Result<(), TestCaseError> {
        prop_assert_eq!(a.nodes(), b.nodes());
        prop_assert_eq!(&a.adj, &b.adj);
        prop_assert_eq!(a.edge_count, b.edge_count);
        Ok(())
    }

    proptest! {
        /// Squares on a 60 m field, then more squares (some over old corners, some
        /// over old edges): the extended graph is the graph built on the new world.
        #[test]
        fn an_extended_graph_is_the_graph_built_on_the_world_with_the_new_obstacles(
            first in prop::collection::vec((1.0f64..55.0, 1.0f64..55.0, 0.5f64..6.0), 0..8),
            more in prop::collection::vec((1.0f64..55.0, 1.0f64..55.0, 0.2f64..6.0), 1..4),
            radius in 0.1f64..1.5,
        ) {
            let p = Point2::new;
            let mut world = World::builder(p(0.0, 0.0), p(60.0, 60.0));
            for (i, &(x, y, s)) in first.iter().enumerate() {
                world = world.obstacle(format!("o{i}"), corners(x, y, s));
            }
            let Ok(before) = world.build() else { return Ok(()) };
            let mut spec = before.spec().clone();
            for (i, &(x, y, s)) in more.iter().enumerate() {
                spec.obstacles.push(square(&format!("n{i}"), x, y, s));
            }
            let Ok(after) = World::new(spec) else { return Ok(()) };
            let old = graph_of(&before, radius);
            let cs = CSpace::build(&after, radius, 4).expect("a space");
            let extended = old.extended(cs).expect("it extends");
            same(&extended, &graph_of(&after, radius))?;
        }
    }

    #[test]
    fn another_radius_or_other_first_obstacles_are_not_an_extension() {
        let p = Point2::new;
        let world = World::builder(p(0.0, 0.0), p(30.0, 30.0))
            .obstacle("a", corners(10.0, 10.0, 4.0))
            .build()
            .unwrap();
        let old = graph_of(&world, 0.5);
        assert!(old.extended(CSpace::build(&world, 0.6, 4).unwrap()).is_none());
        let other = World::builder(p(0.0, 0.0), p(30.0, 30.0))
            .obstacle("b", corners(11.0, 10.0, 4.0))
            .build()
            .unwrap();
        assert!(old.extended(CSpace::build(&other, 0.5, 4).unwrap()).is_none());
        // The same world: every edge carried over, none cast.
        let same = old.extended(CSpace::build(&world, 0.5, 4).unwrap()).unwrap();
        assert_eq!((same.node_count(), same.edge_count()), (old.node_count(), old.edge_count()));
    }
}

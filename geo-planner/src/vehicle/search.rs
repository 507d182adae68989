//! The vehicle search: A* over poses at the corners of the inflated obstacles, joined by
//! Dubins or Reeds-Shepp curves, towards a set of goal poses.
//!
//! Nodes are the start, the goal poses, and at every convex corner of the configuration
//! space a few poses tangent to the obstacle there (both directions, and +-15 degrees),
//! because a shortest path of bounded curvature that bends around an obstacle touches it
//! at a corner with its heading along the boundary. A node's successors are the corners
//! the visibility graph links to it and every goal (an analytic expansion). Edges are
//! lazy, in three stages, each popped in cost order: an estimate by the straight-line
//! distance (a lower bound), then the curve's length, then its collision check (the
//! shortest collision-free word of the family). The answer is the shortest path of this
//! roadmap; its gap to the true optimum is measured against OMPL (see the README).

use super::VehicleModel;
use super::word::{Pose3, Steer, Word, advance};
use crate::cspace::CSpace;
use crate::geom::dir;
use crate::limits::Checkpoint;
use crate::shortest_path::Cost;
use crate::visibility::VisibilityGraph;
use parry2d_f64::math::Vector;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Extra inflation (m) of the obstacles the vehicle search plans against: arcs are checked
/// as chords whose sagitta stays below half of it, so the true arcs keep the robot's
/// radius of clearance.
pub(crate) const MARGIN: f64 = 0.01;

/// Heading offsets (rad) around the boundary tangent at a corner.
const CORNER_OFFSETS: [f64; 3] = [0.0, -0.26, 0.26];

/// A path found: each curve with its start pose, the total length, the goal reached.
#[derive(Debug, Clone)]
pub(crate) struct Found {
    pub(crate) curves: Vec<(Pose3, Word)>,
    pub(crate) length: f64,
    pub(crate) goal: usize,
}

/// Why no path was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum NotFound {
    /// The roadmap holds no collision-free path.
    Exhausted,
    /// The work cap ran out first.
    WorkCap,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    Estimated,
    Measured,
    Verified(Word),
}

/// Is the curve free for the robot's centre in `cs` (inflated by radius + [`MARGIN`])?
pub(crate) fn curve_free(cs: &CSpace, from: Pose3, w: &Word, r: f64) -> bool {
    // Chord angle whose sagitta r (1 - cos(d / 2)) is MARGIN / 2.
    let da = 2.0 * (1.0 - 0.5 * MARGIN / r).clamp(-1.0, 1.0).acos();
    let da = if da > 0.0 { da.min(0.5) } else { 0.5 };
    let mut q = from;
    let v = |q: Pose3| Vector::new(q.0, q.1);
    if !cs.point_free(v(q)) {
        return false;
    }
    for p in w.pieces() {
        match p.steer {
            Steer::Straight => {
                let n = advance(q, p.steer, p.length, r);
                if !cs.segment_free(v(q), v(n)) {
                    return false;
                }
                q = n;
            }
            Steer::Left | Steer::Right => {
                let k = ((p.length.abs() / da).ceil() as usize).max(1);
                let step = p.length / k as f64;
                for _ in 0..k {
                    let n = advance(q, p.steer, step, r);
                    if !cs.segment_free(v(q), v(n)) {
                        return false;
                    }
                    q = n;
                }
            }
        }
    }
    true
}

/// Shortest roadmap path from `start` to any of `goals`, at most `max_work` heap pops,
/// the checkpoint consulted every 64 pops.
pub(crate) fn search<C: Checkpoint>(
    c: &C,
    g: &VisibilityGraph,
    model: VehicleModel,
    start: Pose3,
    goals: &[Pose3],
    max_work: usize,
    during: &dyn Fn(usize) -> String,
) -> Result<Result<Found, NotFound>, C::Stop> {
    let Some(r) = model.turn_radius() else { return Ok(Err(NotFound::Exhausted)) };
    let cs = &g.cs;
    // Node layout: 0 start, 1..=goals, then corner poses.
    let mut nodes: Vec<Pose3> = Vec::with_capacity(1 + goals.len() + 6 * cs.extremities.len());
    nodes.push(start);
    nodes.extend_from_slice(goals);
    let first_corner = nodes.len();
    let per = 2 * CORNER_OFFSETS.len();
    for e in &cs.extremities {
        let out = ((e.p - e.prev).normalize() + (e.p - e.next).normalize()).normalize();
        let out = if out.is_finite() { out } else { Vector::new(1.0, 0.0) };
        let p = e.p + out * (1e-6 * (1.0 + r));
        let t = out.y.atan2(out.x);
        for side in [1.0, -1.0] {
            for off in CORNER_OFFSETS {
                nodes.push((p.x, p.y, t + side * std::f64::consts::FRAC_PI_2 + off));
            }
        }
    }
    let mut s = State {
        goal_pts: goals.iter().map(|q| Vector::new(q.0, q.1)).collect(),
        h: vec![f64::NAN; nodes.len()],
        closed: vec![false; nodes.len()],
        cost: vec![f64::INFINITY; nodes.len()],
        parent: vec![None; nodes.len()],
        entries: Vec::new(),
        heap: BinaryHeap::new(),
        nodes,
        first_corner,
        per,
    };
    let start_links: Vec<u32> =
        g.connect(Vector::new(start.0, start.1)).into_iter().map(|(v, _)| v).collect();
    s.cost[0] = 0.0;
    s.closed[0] = true;
    s.expand(0, &start_links);
    let mut work = 0usize;
    while let Some(Reverse((_, Cost(gw), i))) = s.heap.pop() {
        work += 1;
        if work > max_work {
            return Ok(Err(NotFound::WorkCap));
        }
        if work.is_multiple_of(64) {
            c.check(|| during(work))?;
        }
        let (u, w, stage) = s.entries[i];
        if s.closed[w] {
            continue;
        }
        let (pu, pw) = (s.nodes[u], s.nodes[w]);
        let accepted = match stage {
            Stage::Estimated => {
                let l = s.cost[u] + model.shortest_length(pu, pw);
                if l.is_finite() {
                    s.push(u, w, Stage::Measured, l);
                }
                None
            }
            Stage::Measured => match model.words(pu, pw).into_iter().find(|wd| curve_free(cs, pu, wd, r)) {
                Some(wd) => {
                    let l = s.cost[u] + wd.length() * r;
                    if l <= gw + 1e-9 * (1.0 + gw) {
                        Some(wd)
                    } else {
                        s.push(u, w, Stage::Verified(wd), l);
                        None
                    }
                }
                None => None,
            },
            Stage::Verified(wd) => Some(wd),
        };
        let Some(wd) = accepted else { continue };
        s.closed[w] = true;
        s.cost[w] = s.cost[u] + wd.length() * r;
        s.parent[w] = Some((u, wd));
        if (1..first_corner).contains(&w) {
            let mut curves = Vec::new();
            let mut n = w;
            while let Some((p, wd)) = s.parent[n] {
                curves.push((s.nodes[p], wd));
                n = p;
            }
            curves.reverse();
            return Ok(Ok(Found { curves, length: s.cost[w], goal: w - 1 }));
        }
        let v = ((w - first_corner) / per) as u32;
        let links: Vec<u32> = g.neighbours(v).iter().map(|&(x, _)| x).collect();
        s.expand(w, &links);
    }
    Ok(Err(NotFound::Exhausted))
}

/// The search's bookkeeping.
struct State {
    nodes: Vec<Pose3>,
    first_corner: usize,
    per: usize,
    goal_pts: Vec<Vector>,
    /// Straight-line distance to the nearest goal (lazily computed).
    h: Vec<f64>,
    closed: Vec<bool>,
    cost: Vec<f64>,
    parent: Vec<Option<(usize, Word)>>,
    entries: Vec<(usize, usize, Stage)>,
    heap: BinaryHeap<Reverse<(Cost, Cost, usize)>>,
}

impl State {
    fn heuristic(&mut self, n: usize) -> f64 {
        if self.h[n].is_nan() {
            let p = Vector::new(self.nodes[n].0, self.nodes[n].1);
            self.h[n] = self.goal_pts.iter().map(|q| q.distance(p)).fold(f64::INFINITY, f64::min);
        }
        self.h[n]
    }

    fn push(&mut self, u: usize, w: usize, stage: Stage, g: f64) {
        let f = g + self.heuristic(w);
        self.entries.push((u, w, stage));
        self.heap.push(Reverse((Cost(f), Cost(g), self.entries.len() - 1)));
    }

    /// Pushes the estimated edges from the closed node `u` to every goal and to the poses
    /// of the corners `links`.
    fn expand(&mut self, u: usize, links: &[u32]) {
        let pu = Vector::new(self.nodes[u].0, self.nodes[u].1);
        let gu = self.cost[u];
        let per = self.per;
        let fc = self.first_corner;
        let succ: Vec<usize> = (1..fc)
            .chain(links.iter().flat_map(|&v| (0..per).map(move |k| fc + v as usize * per + k)))
            .collect();
        for w in succ {
            if !self.closed[w] {
                let est = gu + pu.distance(Vector::new(self.nodes[w].0, self.nodes[w].1));
                self.push(u, w, Stage::Estimated, est);
            }
        }
    }
}

/// A pose `length` ahead of `q` along its heading (for behaviour legs).
pub(crate) fn ahead(q: Pose3, length: f64) -> Vector {
    Vector::new(q.0, q.1) + dir(q.2) * length
}

//! Attitude requests: the cheapest motion to some pose of a goal region (distance,
//! bearing, heading and speed constraints around a target), optionally followed by a
//! free behaviour leg. Candidates (projections of graph vertices onto the region, and
//! samples of it) are explored cheapest first; see the crate README for the algorithm.

use super::GeoPlanner;
use super::answers::{Answer, Manoeuvre, Motion};
use super::backend::Paths;
use super::behaviour::{leg_length, make_leg};
use super::cache::key;
use super::validation::{check_state, invalid};
use crate::attitude::{AttitudeGoal, Resolved};
use crate::behaviour::{Behaviour, Leg};
use crate::error::{Impossible, ImpossibleKind};
use crate::geom::{dir, to_point, to_vec};
use crate::kinematics::motion_duration;
use crate::limits::{Checkpoint, Refusal, Unlimited};
use crate::shortest_path::{Cost, SOURCE, ShortestPathTree};
use crate::world::{Pose, Robot, RobotState};
use parry2d_f64::math::Vector;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

/// Doublings of the mesh tree's slack before it is grown whole (the slack starts at
/// 0.2% of the world's size, so 50 doublings are far past any path).
const MAX_GROWTHS: usize = 50;

/// An attitude request once its goal is resolved: who moves, from where, to which region,
/// and the behaviour's leg (its speed and length) when one must follow the motion.
#[derive(Clone, Copy)]
pub(crate) struct Ask<'a> {
    pub(crate) robot: &'a Robot,
    pub(crate) from: &'a RobotState,
    pub(crate) res: &'a Resolved,
    pub(crate) behaviour: Option<&'a Behaviour>,
    pub(crate) leg_speed: Option<f64>,
    pub(crate) leg_len: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    /// Closest region point of an anchor: the cost is exact if the segment is free.
    Projected,
    /// A sample of the region: the cost is a lower bound.
    Sample,
    /// A sample not seen straight from the start, through the cheapest untried anchor of
    /// its queue (`Frontier::queues[k]`): the cost is exact if the segment is free, and a
    /// lower bound for the sample's later anchors otherwise.
    Via(usize),
    /// Checked: reachable with this exact cost through `anchor`.
    Ready,
}

impl GeoPlanner {
    /// Shortest motion to some pose satisfying `goal`.
    pub fn attitude(
        &self,
        robot: &str,
        from: &RobotState,
        goal: &AttitudeGoal,
    ) -> Result<Motion, Impossible> {
        self.attitude_in(&Unlimited, robot, from, goal).map_err(Refusal::into_impossible)
    }

    pub(crate) fn attitude_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &RobotState,
        goal: &AttitudeGoal,
    ) -> Result<Motion, Refusal<C::Stop>> {
        let k = key(&("attitude", robot, from, goal));
        if let Some(Answer::Motion(a)) = self.cached(&k) {
            return a.map_err(Refusal::No);
        }
        let res = self
            .robot(robot)
            .map_err(Refusal::No)
            .and_then(|r| self.solve(c, r, from, goal, None))
            .map(|(m, _)| m);
        self.remember(k, res, Answer::Motion)
    }

    /// Shortest motion to a pose satisfying `goal` from which the behaviour's straight
    /// leg is collision-free, and that leg.
    pub fn attitude_then_behaviour(
        &self,
        robot: &str,
        from: &RobotState,
        goal: &AttitudeGoal,
        behaviour: &Behaviour,
    ) -> Result<Manoeuvre, Impossible> {
        self.attitude_then_behaviour_in(&Unlimited, robot, from, goal, behaviour)
            .map_err(Refusal::into_impossible)
    }

    pub(crate) fn attitude_then_behaviour_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &RobotState,
        goal: &AttitudeGoal,
        behaviour: &Behaviour,
    ) -> Result<Manoeuvre, Refusal<C::Stop>> {
        let k = key(&("attitude+behaviour", robot, from, goal, behaviour));
        if let Some(Answer::Manoeuvre(a)) = self.cached(&k) {
            return a.map_err(Refusal::No);
        }
        let res = self.robot(robot).map_err(Refusal::No).and_then(|r| {
            let (approach, leg) = self.solve(c, r, from, goal, Some(behaviour))?;
            let leg = leg.ok_or_else(|| invalid("internal: leg missing"))?;
            Ok(Manoeuvre { approach, leg })
        });
        self.remember(k, res, Answer::Manoeuvre)
    }

    fn solve<C: Checkpoint>(
        &self,
        c: &C,
        robot: &Robot,
        from: &RobotState,
        goal: &AttitudeGoal,
        behaviour: Option<&Behaviour>,
    ) -> Result<(Motion, Option<Leg>), Refusal<C::Stop>> {
        check_state(from)?;
        let target = goal.target.as_ref().map(|t| self.target_point(t)).transpose()?;
        let res = Resolved::new(goal, target, robot.max_speed)?;
        let leg_speed = behaviour.map(|b| b.speed.unwrap_or(res.speed));
        let leg_len = match (behaviour, leg_speed) {
            (Some(b), Some(v)) => Some(leg_length(robot, b, v)?),
            _ => None,
        };
        let ask = Ask { robot, from, res: &res, behaviour, leg_speed, leg_len };
        if robot.model().turn_radius().is_some() {
            return self.solve_vehicle(c, &ask);
        }
        let g = self.paths_in(robot.radius, c)?;
        if g.mesh().is_none() {
            let tree = self.tree_in(&g, &from.pose.position, c)?;
            let mut seen = Seen::default();
            let all = f64::INFINITY;
            return self.solve_in(c, &ask, &g, &tree, all, &mut seen);
        }
        // On the mesh the exhaustive tree costs a search of the whole map: grow the tree
        // towards the region (a disc around the target holds it) out to a limit instead,
        // doubling the limit's slack until the answer lies within it. Every candidate
        // within the limit, and their order, are those of the whole tree, so an answer
        // within it is the whole tree's answer; anything else (a failure, a farther
        // answer) is only trusted once the tree is whole.
        let start = to_vec(&from.pose.position);
        let scale = self.scale();
        let (near, toward) = match res.centre {
            Some(t) if res.constrains_position() && res.dmax.is_finite() => {
                // Slack for the region's membership tolerance.
                (start.distance(res.project(start)), Some((t, res.dmax + 1e-6 * (1.0 + scale))))
            }
            _ => (0.0, None),
        };
        // Small first: the directed search's area grows fast with the slack (20,000
        // squares: 50 ms at 3 m, over 0.5 s at 14 m) and doubling costs at most as much
        // again as the last round.
        let mut slack = (0.002 * scale + 2.0 * leg_len.unwrap_or(0.0)).max(1e-3);
        // Segment tests are geometry only: every round asks most of the last one's again.
        let mut seen = Seen::default();
        for round in 0..MAX_GROWTHS {
            let limit = if round + 1 == MAX_GROWTHS { f64::INFINITY } else { near + slack };
            let (tree, whole) = self.tree_within_in(&g, &from.pose.position, limit, toward, c)?;
            // Only an answer within `trusted` settles a partial tree: the search stops
            // once its cheapest candidate is past it (a failing round would otherwise try
            // every anchor for every region sample).
            let trusted = limit - 1e-6 * (1.0 + limit);
            let cut = if whole { f64::INFINITY } else { trusted };
            let out = self.solve_in(c, &ask, &g, &tree, cut, &mut seen);
            let settled = match &out {
                _ if whole => true,
                Ok((m, _)) => m.length <= trusted,
                Err(Refusal::Stopped(_)) => true,
                Err(Refusal::No(_)) => false,
            };
            if settled {
                return out;
            }
            slack *= 2.0;
        }
        Err(invalid("internal: the corner tree never became whole").into())
    }

    /// The largest side of the world's bounds (the scale of the region samples).
    fn scale(&self) -> f64 {
        let e = self.world.bounds().extent();
        e.x.max(e.y)
    }

    /// The attitude search proper, on `tree` (whole or grown out to a limit), giving up
    /// once the cheapest candidate left costs more than `cut`.
    fn solve_in<C: Checkpoint>(
        &self,
        c: &C,
        ask: &Ask<'_>,
        g: &Paths,
        tree: &ShortestPathTree,
        cut: f64,
        seen: &mut Seen,
    ) -> Result<(Motion, Option<Leg>), Refusal<C::Stop>> {
        let Ask { robot, from, res, behaviour, leg_speed, leg_len } = *ask;
        let cs = &g.cs;
        let start = to_vec(&from.pose.position);
        let ext = &cs.extremities;
        // `blockers`: the leaves that last blocked segments towards one sample, tried
        // before the Bvh (the obstacles around a sample block most anchors).
        let mut clear = |anchor: u32, x: Vector, blockers: Option<&mut Vec<usize>>| {
            *seen.entry((anchor, x.x.to_bits(), x.y.to_bits())).or_insert_with(|| {
                let from_p = if anchor == SOURCE { start } else { g.node_pos(anchor) };
                let Some(bl) = blockers else { return cs.segment_clear(from_p, x) };
                if let Some(i) = bl.iter().position(|&l| cs.leaf_blocks(l, from_p, x)) {
                    bl[..=i].rotate_right(1);
                    return false;
                }
                let mut hit = None;
                let mut unbounded = i64::MAX;
                let free = cs.segment_clear_blocker(from_p, x, &mut unbounded, &mut hit) == Some(true);
                if let Some(l) = hit {
                    if bl.len() == BLOCKERS {
                        bl.pop();
                    }
                    bl.insert(0, l);
                }
                free
            })
        };

        // Candidate final positions, explored cheapest first.
        let mut fr = Frontier::default();
        let scale = self.scale();
        if res.constrains_position() {
            let x = res.project(start);
            fr.push(start.distance(x), x, SOURCE, Stage::Projected);
            for (v, p, d) in g.anchors(tree) {
                let x = res.project(p);
                fr.push(d + p.distance(x), x, v, Stage::Projected);
            }
            for s in res.samples(self.config.region_angles, scale) {
                fr.push(start.distance(s), s, SOURCE, Stage::Sample);
            }
        } else {
            fr.push(0.0, start, SOURCE, Stage::Ready);
            if let Some(l) = leg_len {
                // Anywhere will do: also try graph vertices and rings around the start.
                for (v, p, d) in g.anchors(tree) {
                    fr.push(d, p, v, Stage::Ready);
                }
                for k in 1..=4 {
                    let r = l.max(robot.radius) * k as f64 * 0.5;
                    for j in 0..self.config.region_angles.max(1) {
                        let s = start
                            + dir(std::f64::consts::TAU * j as f64 / self.config.region_angles.max(1) as f64)
                                * r;
                        fr.push(r, s, SOURCE, Stage::Sample);
                    }
                }
            }
        }

        let mut any_free = false;
        let mut any_reached = false;
        let mut leg_blocked = false;
        // Each sample's queue adds its length to the bound when it is made (once per
        // sample), so the loop stays bounded.
        let mut bound = 4 * fr.heap.len() + 16;
        let mut round = 0;
        while round < bound {
            round += 1;
            c.check(|| {
                format!(
                    "searching the goal region for robot {:?} ({round} of at most {bound} candidates tried)",
                    robot.name
                )
            })
            .map_err(Refusal::Stopped)?;
            let Some(Reverse((Cost(cost), i))) = fr.heap.pop() else { break };
            if cost > cut {
                // Not an answer the caller would trust: it grows the tree instead.
                return Err(
                    Impossible::new(ImpossibleKind::Unreachable, "no answer within the grown tree").into()
                );
            }
            let (x, anchor, stage) = fr.cands[i];
            match stage {
                Stage::Sample => {
                    if !res.contains(x, 1e-9 * (1.0 + scale)) || !cs.point_free(x) {
                        continue;
                    }
                    any_free = true;
                    if clear(SOURCE, x, None) {
                        fr.push(start.distance(x), x, SOURCE, Stage::Ready);
                    } else {
                        // The tree's vertices seeing `x` tangentially, cheapest total
                        // first, tried lazily: an anchor is only tested once its total is
                        // the cheapest of the whole frontier, so long blocked segments
                        // beyond the answer's cost are never cast (the eager
                        // `best_anchor` tested every anchor up to the sample's own).
                        let q: BinaryHeap<Reverse<(Cost, u32)>> = g
                            .anchors(tree)
                            .filter(|(v, _, _)| ext[*v as usize].tangent_towards(x))
                            .map(|(v, p, d)| Reverse((Cost(d + p.distance(x)), v)))
                            .collect();
                        bound += q.len();
                        fr.queues.push(q);
                        fr.blockers.push(Vec::new());
                        fr.next_via(fr.queues.len() - 1, x);
                    }
                    continue;
                }
                Stage::Via(k) => {
                    if !clear(anchor, x, Some(&mut fr.blockers[k])) {
                        fr.next_via(k, x);
                        continue;
                    }
                    // Exact and the cheapest of the frontier: as a `Ready` candidate
                    // popped at once (the point was found free as a sample).
                }
                Stage::Projected => {
                    if !cs.point_free(x) {
                        continue;
                    }
                    any_free = true;
                    if !clear(anchor, x, None) {
                        continue;
                    }
                }
                Stage::Ready => {
                    if !cs.point_free(x) {
                        continue;
                    }
                    any_free = true;
                }
            }
            any_reached = true;
            let Some(arc) = res.headings_at(x) else { continue };
            let path = g.path_via(tree, anchor, &to_point(x));
            let pref = path.final_direction().unwrap_or(from.pose.heading);
            let (heading, leg_end) = match leg_len {
                None => (arc.closest(pref), None),
                Some(l) => {
                    let found = arc
                        .samples(pref, self.config.leg_headings)
                        .into_iter()
                        .map(|h| (h, x + dir(h) * l))
                        .find(|(_, e)| cs.segment_free(x, *e));
                    match found {
                        Some((h, e)) => (h, Some(e)),
                        None => {
                            leg_blocked = true;
                            continue;
                        }
                    }
                }
            };
            let end_speed = leg_speed.unwrap_or(res.speed);
            let duration = motion_duration(robot, &path, from.pose.heading, heading);
            let turning = path.turning(from.pose.heading, heading);
            let end = RobotState { pose: Pose::new(to_point(x), heading), speed: end_speed };
            let motion = Motion { length: path.length, path, duration, turning, end, segments: vec![] };
            let leg = match (behaviour, leg_end, leg_len) {
                (Some(b), Some(e), Some(l)) => Some(make_leg(end, e, heading, b, l, end_speed)),
                _ => None,
            };
            return Ok((motion, leg));
        }
        let (kind, detail) = if !any_free {
            (
                ImpossibleKind::RegionBlocked,
                "the goal region lies inside obstacles (inflated by the robot radius) or out of bounds",
            )
        } else if leg_blocked {
            (
                ImpossibleKind::BehaviourBlocked,
                "every reachable goal pose tried has a colliding behaviour leg",
            )
        } else if !any_reached {
            (ImpossibleKind::Unreachable, "free goal poses exist but none is reachable")
        } else {
            (ImpossibleKind::EmptyRegion, "no heading satisfies the bearing and heading constraints together")
        };
        Err(Impossible::new(kind, detail).into())
    }
}

/// Answers of segment tests `(anchor or SOURCE, end point's bits) -> clear`, kept across
/// the rounds of a growing tree (anchors are the same vertices in every round).
type Seen = HashMap<(u32, u64, u64), bool>;

/// Blocking leaves remembered per sample.
const BLOCKERS: usize = 8;

/// Candidate goal positions ordered by (exact or lower-bound) cost.
#[derive(Default)]
struct Frontier {
    heap: BinaryHeap<Reverse<(Cost, usize)>>,
    cands: Vec<(Vector, u32, Stage)>,
    /// Untried anchors of the samples not seen from the start, by total.
    queues: Vec<BinaryHeap<Reverse<(Cost, u32)>>>,
    /// Per queue, the leaves that blocked its latest segments, most recent first.
    blockers: Vec<Vec<usize>>,
}

impl Frontier {
    fn push(&mut self, cost: f64, x: Vector, anchor: u32, stage: Stage) {
        if cost.is_finite() {
            self.cands.push((x, anchor, stage));
            self.heap.push(Reverse((Cost(cost), self.cands.len() - 1)));
        }
    }

    /// Candidate `x` through the cheapest untried anchor of queue `k`, if any is left.
    fn next_via(&mut self, k: usize, x: Vector) {
        if let Some(Reverse((Cost(total), v))) = self.queues[k].pop() {
            self.push(total, x, v, Stage::Via(k));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::AngleGoal;
    use crate::planner::tests::planner;

    #[test]
    fn frontier_pops_cheapest_first() {
        let mut f = Frontier::default();
        f.push(3.0, Vector::ZERO, SOURCE, Stage::Ready);
        f.push(1.0, Vector::ZERO, 7, Stage::Sample);
        f.push(f64::INFINITY, Vector::ZERO, 8, Stage::Sample);
        let Reverse((_, i)) = f.heap.pop().unwrap();
        assert_eq!(f.cands[i].1, 7);
        assert_eq!(f.heap.len(), 1, "infinite costs are dropped");
    }

    #[test]
    fn heading_prefers_arrival_direction() {
        let pl = planner();
        let s = pl.world().robot("r").unwrap().start;
        // Any heading within 90 deg of north: arriving eastwards, the closest is 0 deg + 0.
        let g = AttitudeGoal::reach("o").with_heading(AngleGoal::degrees(45.0, 45.0));
        let m = pl.attitude("r", &s, &g).unwrap();
        let arrive = m.path.final_direction().unwrap();
        assert!(arrive < 0.0, "arrives going south-east around the box: {arrive}");
        assert!(m.end.pose.heading.abs() < 1e-9, "clamped to the arc end nearest the arrival");
    }

    /// The mesh's tree grown towards the region gives the whole tree's answers.
    #[test]
    fn grown_tree_answers_as_the_whole_tree() {
        use crate::Target;
        use crate::generate::{random_free_points, random_squares};
        use crate::planner::{Backend, PlannerConfig};
        let w = random_squares(5, 400);
        let pl = GeoPlanner::with_config(
            w.clone(),
            PlannerConfig { backend: Backend::Navmesh, ..Default::default() },
        );
        let robot = pl.robot("r0").unwrap();
        let starts = random_free_points(&w, 1, 6, robot.radius + 1e-3);
        let goals = random_free_points(&w, 2, 6, 0.0);
        let mut compared = 0;
        for (s, t) in starts.iter().zip(&goals) {
            let from = RobotState { pose: Pose::new(*s, 0.3), speed: 0.0 };
            for goal in [
                AttitudeGoal::reach(Target::Point(*t)),
                AttitudeGoal::around(Target::Point(*t), 1.0, 3.0),
                AttitudeGoal::around(Target::Point(*t), 0.0, 2.0).with_bearing(AngleGoal::degrees(0.0, 30.0)),
            ] {
                let got = pl.attitude("r0", &from, &goal).map(|m| m.length);
                let g = pl.paths_in(robot.radius, &Unlimited).unwrap();
                let tree = g.tree_from(s).unwrap();
                let res = Resolved::new(&goal, Some(*t), robot.max_speed).unwrap();
                let ask =
                    Ask { robot, from: &from, res: &res, behaviour: None, leg_speed: None, leg_len: None };
                let want = pl
                    .solve_in(&Unlimited, &ask, &g, &tree, f64::INFINITY, &mut Seen::default())
                    .map(|(m, _)| m.length)
                    .map_err(Refusal::into_impossible);
                match (&got, &want) {
                    (Ok(a), Ok(b)) => {
                        assert!((a - b).abs() <= 1e-9 * b.max(1.0), "{a} vs {b}");
                        compared += 1;
                    }
                    (Err(a), Err(b)) => assert_eq!(a.kind, b.kind),
                    _ => panic!("{got:?} vs {want:?}"),
                }
            }
        }
        assert!(compared >= 10, "{compared} answers compared");
    }
}

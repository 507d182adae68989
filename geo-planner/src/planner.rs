//! [`GeoPlanner`]: owns a world and one visibility graph per robot radius, and answers
//! attitude, behaviour and information requests, with a history of queries.

use crate::attitude::{AttitudeGoal, Resolved, Target};
use crate::behaviour::{Behaviour, Leg};
use crate::error::{Impossible, ImpossibleKind};
use crate::geom::{dir, to_point, to_vec};
use crate::history::{History, HistoryStats};
use crate::kinematics::motion_duration;
use crate::shortest_path::{Cost, Path, SOURCE, ShortestPathTree};
use crate::visibility::VisibilityGraph;
use crate::world::{Pose, Robot, RobotState, World};
use nalgebra::Point2;
use parry2d_f64::math::Vector;
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::sync::{Arc, Mutex, MutexGuard};

/// Tuning knobs of a [`GeoPlanner`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlannerConfig {
    /// Segments per full turn approximating inflated corners (>= 3).
    pub arc_segments: usize,
    /// Directions sampled on each ring of a goal region (fallback when the exact
    /// closest point is blocked).
    pub region_angles: usize,
    /// Headings tried for a behaviour leg at one start position.
    pub leg_headings: usize,
    /// Maximum number of cached answers (and, separately, trees).
    pub history_capacity: usize,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            arc_segments: crate::DEFAULT_ARC_SEGMENTS,
            region_angles: 72,
            leg_headings: 16,
            history_capacity: 10_000,
        }
    }
}

/// A motion answering an attitude request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// Collision-free path from the start position to the final position.
    pub path: Path,
    /// Path length (m).
    pub length: f64,
    /// Time (s): driving at max speed plus turning in place (see [`crate::kinematics`]).
    pub duration: f64,
    /// Total turning (rad), start and final turns included.
    pub turning: f64,
    /// Final state.
    pub end: RobotState,
}

/// An attitude motion followed by a behaviour leg.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manoeuvre {
    /// The approach to the leg's start pose.
    pub approach: Motion,
    /// The straight leg.
    pub leg: Leg,
}

impl Manoeuvre {
    /// State after the leg.
    pub fn end(&self) -> RobotState {
        self.leg.end
    }

    /// Approach plus leg time.
    pub fn duration(&self) -> f64 {
        self.approach.duration + self.leg.duration
    }
}

/// The nearest of several candidates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Nearest {
    /// Index in the candidate list.
    pub index: usize,
    /// Shortest collision-free path length to it.
    pub distance: f64,
}

#[derive(Debug, Clone)]
enum Answer {
    Motion(Result<Motion, Impossible>),
    Manoeuvre(Result<Manoeuvre, Impossible>),
    Leg(Result<Leg, Impossible>),
    Distances(Result<Vec<Option<f64>>, Impossible>),
    Path(Result<Path, Impossible>),
}

impl Answer {
    fn impossible(&self) -> Option<Impossible> {
        match self {
            Answer::Motion(Err(e))
            | Answer::Manoeuvre(Err(e))
            | Answer::Leg(Err(e))
            | Answer::Distances(Err(e))
            | Answer::Path(Err(e)) => Some(e.clone()),
            _ => None,
        }
    }
}

/// The path planner: answers the geometric requests of a task planner.
///
/// Methods take `&self` (caches live behind mutexes), so a planner can be shared. The
/// robot's current state is always passed in: the planner keeps no robot state, which
/// lets a task planner backtrack freely.
#[derive(Debug)]
pub struct GeoPlanner {
    world: World,
    config: PlannerConfig,
    graphs: Mutex<HashMap<u64, Arc<VisibilityGraph>>>,
    history: Mutex<History<Answer>>,
}

fn invalid(detail: impl Into<String>) -> Impossible {
    Impossible::new(ImpossibleKind::InvalidRequest, detail)
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn key<T: Serialize>(t: &T) -> String {
    serde_json::to_string(t).unwrap_or_default()
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    /// Closest region point of an anchor: the cost is exact if the segment is free.
    Projected,
    /// A sample of the region: the cost is a lower bound.
    Sample,
    /// Checked: reachable with this exact cost through `anchor`.
    Ready,
}

impl GeoPlanner {
    /// A planner with the default configuration.
    pub fn new(world: World) -> Self {
        Self::with_config(world, PlannerConfig::default())
    }

    /// A planner with a custom configuration.
    pub fn with_config(world: World, config: PlannerConfig) -> Self {
        let cap = config.history_capacity;
        Self { world, config, graphs: Mutex::new(HashMap::new()), history: Mutex::new(History::new(cap)) }
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The configuration.
    pub fn config(&self) -> PlannerConfig {
        self.config
    }

    /// Builds the graphs of every robot now (otherwise built on first use).
    pub fn prepare(&self) -> Result<(), Impossible> {
        for r in self.world.robots() {
            self.graph(r.radius)?;
        }
        Ok(())
    }

    /// The robot named `name`.
    pub fn robot(&self, name: &str) -> Result<&Robot, Impossible> {
        self.world.robot(name).ok_or_else(|| invalid(format!("unknown robot {name:?}")))
    }

    /// The visibility graph for a disk of `radius` (built once, then shared).
    pub fn graph(&self, radius: f64) -> Result<Arc<VisibilityGraph>, Impossible> {
        let mut graphs = lock(&self.graphs);
        if let Some(g) = graphs.get(&radius.to_bits()) {
            return Ok(g.clone());
        }
        let g = VisibilityGraph::build_with(&self.world, radius, self.config.arc_segments)
            .map_err(|e| invalid(e.to_string()))?;
        let g = Arc::new(g);
        graphs.insert(radius.to_bits(), g.clone());
        lock(&self.history).stats.graph_builds += 1;
        Ok(g)
    }

    /// The visibility graph of a robot.
    pub fn graph_for(&self, robot: &str) -> Result<Arc<VisibilityGraph>, Impossible> {
        let r = self.robot(robot)?;
        self.graph(r.radius)
    }

    /// History counters.
    pub fn stats(&self) -> HistoryStats {
        lock(&self.history).stats
    }

    /// Requests answered `Impossible` so far (request key, reason).
    pub fn impossible_requests(&self) -> Vec<(String, Impossible)> {
        lock(&self.history).impossible_requests()
    }

    /// Forgets cached answers, trees and counters (graphs are kept).
    pub fn clear_history(&self) {
        lock(&self.history).clear();
    }

    /// The representative point of a target.
    pub fn target_point(&self, t: &Target) -> Result<Point2<f64>, Impossible> {
        match t {
            Target::Point(p) => {
                if p.x.is_finite() && p.y.is_finite() {
                    Ok(*p)
                } else {
                    Err(invalid("target point is not finite"))
                }
            }
            Target::Place(n) => {
                self.world.place(n).map(|p| p.point()).ok_or_else(|| invalid(format!("unknown place {n:?}")))
            }
        }
    }

    fn cached(&self, key: &str) -> Option<Answer> {
        lock(&self.history).get(key, |a| a.impossible().is_some())
    }

    fn store(&self, key: String, a: Answer) {
        let why = a.impossible();
        lock(&self.history).put(key, a, why);
    }

    /// The shortest-path tree of `graph` from `from` (cached).
    fn tree(&self, graph: &VisibilityGraph, from: &Point2<f64>) -> Result<Arc<ShortestPathTree>, Impossible> {
        let k = (graph.radius().to_bits(), from.x.to_bits(), from.y.to_bits());
        if let Some(t) = lock(&self.history).tree(&k) {
            return Ok(t);
        }
        let t = graph.tree_from(from).ok_or_else(|| {
            Impossible::new(
                ImpossibleKind::StartBlocked,
                format!("start ({}, {}) is inside an inflated obstacle or out of bounds", from.x, from.y),
            )
        })?;
        let t = Arc::new(t);
        lock(&self.history).put_tree(k, t.clone());
        Ok(t)
    }

    /// Shortest collision-free path for `robot` between two points.
    pub fn shortest_path(
        &self,
        robot: &str,
        from: &Point2<f64>,
        to: &Point2<f64>,
    ) -> Result<Path, Impossible> {
        let k = key(&("path", robot, from, to));
        if let Some(Answer::Path(a)) = self.cached(&k) {
            return a;
        }
        let res = (|| {
            let g = self.graph_for(robot)?;
            let t = self.tree(&g, from)?;
            if !g.is_free(to) {
                return Err(Impossible::new(
                    ImpossibleKind::RegionBlocked,
                    format!("goal ({}, {}) is inside an inflated obstacle or out of bounds", to.x, to.y),
                ));
            }
            g.tree_path(&t, to)
                .ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no collision-free path"))
        })();
        self.store(k, Answer::Path(res.clone()));
        res
    }

    /// Shortest collision-free path lengths from `from` to each target (`None`:
    /// unreachable or in collision). One Dijkstra answers all of them.
    pub fn distances(
        &self,
        robot: &str,
        from: &Point2<f64>,
        targets: &[Target],
    ) -> Result<Vec<Option<f64>>, Impossible> {
        let k = key(&("distances", robot, from, targets));
        if let Some(Answer::Distances(a)) = self.cached(&k) {
            return a;
        }
        let res: Result<Vec<Option<f64>>, Impossible> = (|| {
            let g = self.graph_for(robot)?;
            let t = self.tree(&g, from)?;
            targets.iter().map(|tg| Ok(g.tree_distance(&t, &self.target_point(tg)?))).collect()
        })();
        self.store(k, Answer::Distances(res.clone()));
        res
    }

    /// Shortest collision-free path length from `from` to `target`.
    pub fn distance(&self, robot: &str, from: &Point2<f64>, target: &Target) -> Result<f64, Impossible> {
        self.distances(robot, from, std::slice::from_ref(target))?
            .first()
            .copied()
            .flatten()
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "target unreachable"))
    }

    /// The nearest reachable candidate (by shortest collision-free path length).
    pub fn nearest(
        &self,
        robot: &str,
        from: &Point2<f64>,
        candidates: &[Target],
    ) -> Result<Nearest, Impossible> {
        self.distances(robot, from, candidates)?
            .into_iter()
            .enumerate()
            .filter_map(|(index, d)| d.map(|distance| Nearest { index, distance }))
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
            .ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no candidate is reachable"))
    }

    /// Shortest motion to some pose satisfying `goal`.
    pub fn attitude(
        &self,
        robot: &str,
        from: &RobotState,
        goal: &AttitudeGoal,
    ) -> Result<Motion, Impossible> {
        let k = key(&("attitude", robot, from, goal));
        if let Some(Answer::Motion(a)) = self.cached(&k) {
            return a;
        }
        let res = self.robot(robot).and_then(|r| self.solve(r, from, goal, None)).map(|(m, _)| m);
        self.store(k, Answer::Motion(res.clone()));
        res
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
        let k = key(&("attitude+behaviour", robot, from, goal, behaviour));
        if let Some(Answer::Manoeuvre(a)) = self.cached(&k) {
            return a;
        }
        let res = self.robot(robot).and_then(|r| {
            let (approach, leg) = self.solve(r, from, goal, Some(behaviour))?;
            let leg = leg.ok_or_else(|| invalid("internal: leg missing"))?;
            Ok(Manoeuvre { approach, leg })
        });
        self.store(k, Answer::Manoeuvre(res.clone()));
        res
    }

    /// Checks the behaviour's straight leg from the current pose.
    pub fn behaviour(
        &self,
        robot: &str,
        from: &RobotState,
        behaviour: &Behaviour,
    ) -> Result<Leg, Impossible> {
        let k = key(&("behaviour", robot, from, behaviour));
        if let Some(Answer::Leg(a)) = self.cached(&k) {
            return a;
        }
        let res = (|| {
            let r = self.robot(robot)?;
            check_state(from)?;
            let speed = behaviour.speed.unwrap_or(from.speed);
            let length = leg_length(r, behaviour, speed)?;
            let g = self.graph(r.radius)?;
            let a = to_vec(&from.pose.position);
            if !g.cs.point_free(a) {
                return Err(Impossible::new(ImpossibleKind::StartBlocked, "start pose in collision"));
            }
            let h = from.pose.heading;
            let b = a + dir(h) * length;
            if !g.cs.segment_free(a, b) {
                return Err(Impossible::new(
                    ImpossibleKind::LegBlocked,
                    format!("the {length} m leg at heading {h} rad collides"),
                ));
            }
            Ok(make_leg(*from, b, h, behaviour, length, speed))
        })();
        self.store(k, Answer::Leg(res.clone()));
        res
    }

    fn solve(
        &self,
        robot: &Robot,
        from: &RobotState,
        goal: &AttitudeGoal,
        behaviour: Option<&Behaviour>,
    ) -> Result<(Motion, Option<Leg>), Impossible> {
        check_state(from)?;
        let target = goal.target.as_ref().map(|t| self.target_point(t)).transpose()?;
        let res = Resolved::new(goal, target, robot.max_speed)?;
        let leg_speed = behaviour.map(|b| b.speed.unwrap_or(res.speed));
        let leg_len = match (behaviour, leg_speed) {
            (Some(b), Some(v)) => Some(leg_length(robot, b, v)?),
            _ => None,
        };
        let g = self.graph(robot.radius)?;
        let cs = &g.cs;
        let start = to_vec(&from.pose.position);
        let tree = self.tree(&g, &from.pose.position)?;

        // Candidate final positions, explored cheapest first.
        let mut fr = Frontier::default();
        let scale = {
            let e = self.world.bounds().extent();
            e.x.max(e.y)
        };
        if res.constrains_position() {
            let x = res.project(start);
            fr.push(start.distance(x), x, SOURCE, Stage::Projected);
            for (v, p, d) in g.anchors(&tree) {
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
                for (v, p, d) in g.anchors(&tree) {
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
        let bound = 4 * fr.heap.len() + 16;
        for _ in 0..bound {
            let Some(Reverse((_, i))) = fr.heap.pop() else { break };
            let (x, anchor, stage) = fr.cands[i];
            match stage {
                Stage::Sample => {
                    if !res.contains(x, 1e-9 * (1.0 + scale)) || !cs.point_free(x) {
                        continue;
                    }
                    any_free = true;
                    if cs.segment_clear(start, x) {
                        fr.push(start.distance(x), x, SOURCE, Stage::Ready);
                    } else if let Some((v, total)) = g.best_anchor(&tree, x, f64::INFINITY) {
                        fr.push(total, x, v, Stage::Ready);
                    }
                    continue;
                }
                Stage::Projected => {
                    if !cs.point_free(x) {
                        continue;
                    }
                    any_free = true;
                    let from_p = if anchor == SOURCE { start } else { g.node_pos(anchor) };
                    if !cs.segment_clear(from_p, x) {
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
            let path = g.path_via(&tree, anchor, &to_point(x));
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
            let motion = Motion { length: path.length, path, duration, turning, end };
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
            (ImpossibleKind::LegBlocked, "every reachable goal pose tried has a colliding behaviour leg")
        } else if !any_reached {
            (ImpossibleKind::Unreachable, "free goal poses exist but none is reachable")
        } else {
            (ImpossibleKind::RegionEmpty, "no heading satisfies the bearing and heading constraints together")
        };
        Err(Impossible::new(kind, detail))
    }
}

fn check_state(s: &RobotState) -> Result<(), Impossible> {
    let p = s.pose.position;
    if p.x.is_finite() && p.y.is_finite() && s.pose.heading.is_finite() && s.speed.is_finite() {
        Ok(())
    } else {
        Err(invalid("robot state has non-finite values"))
    }
}

fn leg_length(robot: &Robot, b: &Behaviour, speed: f64) -> Result<f64, Impossible> {
    if !b.duration.is_finite() || b.duration < 0.0 {
        return Err(invalid(format!("behaviour duration {} must be finite and >= 0", b.duration)));
    }
    if !speed.is_finite() || speed < 0.0 || speed > robot.max_speed {
        return Err(Impossible::new(
            ImpossibleKind::RegionEmpty,
            format!("leg speed {speed} outside [0, max_speed {}]", robot.max_speed),
        ));
    }
    Ok(speed * b.duration)
}

fn make_leg(start: RobotState, end: Vector, heading: f64, b: &Behaviour, length: f64, speed: f64) -> Leg {
    let start = RobotState { speed, ..start };
    Leg {
        start,
        end: RobotState { pose: Pose::new(to_point(end), heading), speed },
        length,
        duration: b.duration,
    }
}

/// Candidate goal positions ordered by (exact or lower-bound) cost.
#[derive(Default)]
struct Frontier {
    heap: BinaryHeap<Reverse<(Cost, usize)>>,
    cands: Vec<(Vector, u32, Stage)>,
}

impl Frontier {
    fn push(&mut self, cost: f64, x: Vector, anchor: u32, stage: Stage) {
        if cost.is_finite() {
            self.cands.push((x, anchor, stage));
            self.heap.push(Reverse((Cost(cost), self.cands.len() - 1)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::AngleGoal;

    fn planner() -> GeoPlanner {
        let w = World::builder(Point2::new(0.0, 0.0), Point2::new(20.0, 20.0))
            .rectangle("box", Point2::new(8.0, 8.0), Point2::new(12.0, 12.0))
            .robot(Robot::new("r", 0.5, 1.0, Pose::new(Point2::new(2.0, 10.0), 0.0)))
            .objective("o", Point2::new(18.0, 10.0))
            .build()
            .unwrap();
        GeoPlanner::new(w)
    }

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

    #[test]
    fn leg_length_checks() {
        let pl = planner();
        let r = pl.robot("r").unwrap();
        assert_eq!(leg_length(r, &Behaviour::straight(4.0), 0.5).unwrap(), 2.0);
        assert!(leg_length(r, &Behaviour::straight(f64::NAN), 0.5).is_err());
        assert!(leg_length(r, &Behaviour::straight(1.0), 1.5).is_err());
    }
}

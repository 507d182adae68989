//! Attitude and information requests for robots with a minimum turning radius (Dubins
//! and Reeds-Shepp vehicles): goal poses sampled over the region *with* their admissible
//! headings (and, for a behaviour, a free leg ahead), reached by the roadmap search of
//! [`crate::vehicle`], so position and heading are solved together.

use super::GeoPlanner;
use super::answers::{Motion, Nearest};
use super::attitude::Ask;
use super::behaviour::make_leg;
use crate::attitude::{AttitudeGoal, Target};
use crate::behaviour::Leg;
use crate::error::{Impossible, ImpossibleKind};
use crate::geom::{angle_of, dir, to_point, wrap_angle};
use crate::kinematics::curve_duration;
use crate::limits::{Checkpoint, Refusal, Unlimited};
use crate::shortest_path::Path;
use crate::vehicle::search::{MARGIN, NotFound, ahead, search};
use crate::vehicle::{Pose3, Segment, samples};
use crate::world::{Pose, Robot, RobotState};
use parry2d_f64::math::Vector;

/// Goal positions tried per request (closest to the start first).
const GOAL_POSITIONS: usize = 48;
/// Headings tried per goal position (besides the one closest to the straight approach).
const GOAL_HEADINGS: usize = 8;
/// Heap pops one vehicle search may make before it gives up.
pub(crate) const MAX_WORK: usize = 400_000;

impl GeoPlanner {
    /// Lengths of the shortest paths the robot can drive from its state `from` (position
    /// *and* heading) to each target, arriving with any heading (`None`: unreachable).
    /// For a holonomic robot this is [`GeoPlanner::distances`] from the position; for a
    /// vehicle with a turning radius the heading matters, which the point-based
    /// `distances` cannot know (it stays the holonomic lower bound).
    pub fn distances_from(
        &self,
        robot: &str,
        from: &RobotState,
        targets: &[Target],
    ) -> Result<Vec<Option<f64>>, Impossible> {
        self.distances_from_in(&Unlimited, robot, from, targets).map_err(Refusal::into_impossible)
    }

    /// Length of the shortest path the robot can drive from its state `from` to `target`
    /// (see [`GeoPlanner::distances_from`]); `Unreachable` if there is none.
    /// A target inside an obstacle is refused as `RegionBlocked`, not `Unreachable`: a
    /// request near it (a photo from a few metres) may still be answered, so a search
    /// must not prune it as unreachable for good.
    pub fn distance_from(&self, robot: &str, from: &RobotState, target: &Target) -> Result<f64, Impossible> {
        let d = self.distances_from(robot, from, std::slice::from_ref(target))?.first().copied().flatten();
        d.ok_or_else(|| {
            let blocked = self.target_point(target).ok().zip(self.paths_for_in(robot, &Unlimited).ok());
            match blocked {
                Some((p, g)) if !g.is_free(&p) => {
                    Impossible::new(ImpossibleKind::RegionBlocked, "the target lies inside an obstacle")
                }
                _ => Impossible::new(ImpossibleKind::Unreachable, "target unreachable"),
            }
        })
    }

    /// The nearest reachable candidate by the length the robot really drives from `from`
    /// (see [`GeoPlanner::distances_from`]).
    pub fn nearest_from(
        &self,
        robot: &str,
        from: &RobotState,
        candidates: &[Target],
    ) -> Result<Nearest, Impossible> {
        let best = self
            .distances_from(robot, from, candidates)?
            .into_iter()
            .enumerate()
            .filter_map(|(index, d)| d.map(|distance| Nearest { index, distance }))
            .min_by(|a, b| a.distance.total_cmp(&b.distance));
        best.ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no candidate is reachable"))
    }

    pub(crate) fn distances_from_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &RobotState,
        targets: &[Target],
    ) -> Result<Vec<Option<f64>>, Refusal<C::Stop>> {
        let r = self.robot(robot).map_err(Refusal::No)?;
        if r.model().turn_radius().is_none() {
            return self.distances_in(c, robot, &from.pose.position, targets);
        }
        let mut out = Vec::with_capacity(targets.len());
        for t in targets {
            match self.attitude_in(c, robot, from, &AttitudeGoal::reach(t.clone())) {
                Ok(m) => out.push(Some(m.length)),
                Err(Refusal::No(e)) if e.kind != ImpossibleKind::Unsupported => out.push(None),
                Err(e) => return Err(e),
            }
        }
        Ok(out)
    }

    /// The attitude request for a vehicle with turning radius `turn_radius`: called by
    /// the attitude solver once the goal is resolved.
    pub(crate) fn solve_vehicle<C: Checkpoint>(
        &self,
        c: &C,
        ask: &Ask<'_>,
    ) -> Result<(Motion, Option<Leg>), Refusal<C::Stop>> {
        let Ask { robot, from, res, behaviour, leg_speed, leg_len } = *ask;
        let model = robot.model();
        let Some(turn) = model.turn_radius() else {
            return Err(Impossible::new(ImpossibleKind::Unsupported, "internal: holonomic robot").into());
        };
        let g = self.graph_in(robot.radius + MARGIN, c)?;
        let cs = &g.cs;
        let p0 = from.pose.position;
        let start = Vector::new(p0.x, p0.y);
        if !cs.point_free(start) {
            return Err(Impossible::new(
                ImpossibleKind::StartBlocked,
                format!(
                    "start ({}, {}) is within {MARGIN} m of the clearance robot {:?} needs",
                    p0.x, p0.y, robot.name
                ),
            )
            .into());
        }
        let scale = {
            let e = self.world.bounds().extent();
            e.x.max(e.y)
        };
        // Candidate positions: the region's closest point and samples, or (no position
        // constraint) the start and rings around it, where a turn can be completed.
        let mut pos: Vec<Vector> = if res.constrains_position() {
            let mut v = vec![res.project(start)];
            v.extend(res.samples(24, scale));
            v.retain(|x| res.contains(*x, 1e-9 * (1.0 + scale)));
            v
        } else {
            let mut v = vec![start];
            for k in 1..=3 {
                for j in 0..12 {
                    v.push(start + dir(std::f64::consts::TAU * j as f64 / 12.0) * (turn * k as f64));
                }
            }
            v
        };
        pos.sort_by(|a, b| a.distance(start).total_cmp(&b.distance(start)));
        pos.dedup_by(|a, b| a.distance(*b) < 1e-9);
        let (mut any_free, mut any_heading) = (false, false);
        let mut goals: Vec<Pose3> = Vec::new();
        for x in pos {
            if goals.len() >= GOAL_POSITIONS * (GOAL_HEADINGS + 1) || !cs.point_free(x) {
                continue;
            }
            any_free = true;
            let Some(arc) = res.headings_at(x) else { continue };
            any_heading = true;
            let pref = if x.distance(start) > 1e-9 { angle_of(x - start) } else { from.pose.heading };
            let mut hs = arc.samples(pref, GOAL_HEADINGS);
            hs.push(arc.closest(from.pose.heading));
            hs.sort_by(f64::total_cmp);
            hs.dedup_by(|a, b| wrap_angle(*a - *b).abs() < 1e-9);
            for h in hs {
                if let Some(l) = leg_len
                    && !cs.segment_free(x, ahead((x.x, x.y, h), l))
                {
                    continue;
                }
                goals.push((x.x, x.y, h));
            }
        }
        if goals.is_empty() {
            let (kind, detail) = if !any_free {
                (
                    ImpossibleKind::RegionBlocked,
                    "the goal region lies inside obstacles (inflated by the robot radius) or out of bounds",
                )
            } else if !any_heading {
                (
                    ImpossibleKind::EmptyRegion,
                    "no heading satisfies the bearing and heading constraints together",
                )
            } else {
                (ImpossibleKind::BehaviourBlocked, "every free goal pose tried has a colliding behaviour leg")
            };
            return Err(Impossible::new(kind, detail).into());
        }
        let s0 = (p0.x, p0.y, from.pose.heading);
        let during = |n: usize| {
            format!(
                "searching curvature-bounded paths for robot {:?} ({n} of at most {MAX_WORK} steps)",
                robot.name
            )
        };
        let found = search(c, &g, model, s0, &goals, MAX_WORK, &during).map_err(Refusal::Stopped)?;
        let found = found.map_err(|why| {
            Impossible::new(
                ImpossibleKind::Unreachable,
                match why {
                    NotFound::Exhausted => {
                        "no collision-free path of bounded curvature reaches a goal pose".to_string()
                    }
                    NotFound::WorkCap => {
                        format!("no path of bounded curvature found within {MAX_WORK} search steps")
                    }
                },
            )
        })?;
        let segments: Vec<Segment> = found.curves.iter().flat_map(|(q, w)| w.segments(*q, turn)).collect();
        let goal = goals[found.goal];
        let end_speed = leg_speed.unwrap_or(res.speed);
        let end =
            RobotState { pose: Pose::new(to_point(Vector::new(goal.0, goal.1)), goal.2), speed: end_speed };
        let motion = curved_motion(robot, segments, found.length, end);
        let leg = match (behaviour, leg_len) {
            (Some(b), Some(l)) => Some(make_leg(end, ahead(goal, l), goal.2, b, l, end_speed)),
            _ => None,
        };
        Ok((motion, leg))
    }
}

/// The [`Motion`] of a curved path: the polyline samples the segments every quarter of a
/// turning radius at most (for code that reads `path`), length and duration the curve's.
fn curved_motion(robot: &Robot, segments: Vec<Segment>, length: f64, end: RobotState) -> Motion {
    let step = robot.min_turn_radius.unwrap_or(1.0) * 0.25;
    let mut waypoints: Vec<nalgebra::Point2<f64>> =
        samples(&segments, step).into_iter().map(|s| nalgebra::Point2::new(s[0], s[1])).collect();
    if waypoints.is_empty() {
        waypoints.push(end.pose.position);
    }
    let turning = segments
        .iter()
        .map(|s| match s {
            Segment::Arc { sweep_deg, .. } => sweep_deg.to_radians().abs(),
            Segment::Line { .. } => 0.0,
        })
        .sum::<f64>()
        + 0.0;
    let length = length + 0.0;
    Motion {
        path: Path { waypoints, length },
        length,
        duration: curve_duration(robot, length),
        turning,
        end,
        segments,
    }
}

#[cfg(test)]
mod tests {
    use crate::attitude::Target;
    use crate::error::ImpossibleKind;
    use crate::planner::tests::planner;
    use crate::world::RobotState;
    use nalgebra::Point2;

    #[test]
    fn a_target_inside_an_obstacle_is_blocked_not_unreachable() {
        // Searches prune `Unreachable` for good; a target inside the box may still be
        // photographed from beside it, so it must not be refused that way.
        let p = planner();
        let from = RobotState::at(Point2::new(2.0, 10.0), 0.0);
        let inside = p.distance_from("r", &from, &Target::Point(Point2::new(10.0, 10.0))).unwrap_err();
        assert_eq!(inside.kind, ImpossibleKind::RegionBlocked);
        assert!(p.distance_from("r", &from, &Target::Point(Point2::new(18.0, 10.0))).is_ok());
    }
}

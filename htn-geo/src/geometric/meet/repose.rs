//! Another pose for a goal: a step's attitude asked again with another robot's disk
//! standing in the world, when neither a wait nor a detour to the same pose keeps two
//! robots apart. Two robots face to face in an aisle one robot wide, each bound for where
//! the other stands, are the case: the one re-posed leaves the aisle and comes to its
//! goal's region from the other end.

use geo_planner::{GeoPlanner, Obstacle, World};
use htn_core::replay::replay;
use htn_core::symbol::Objects;
use htn_core::{State, Step, Sym};
use nalgebra::{Point2, Vector2};

use super::super::{GeometricPlanner, Poses, Trajectory};

/// A step whose goal was given another pose, round another robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Repose {
    /// The step re-posed (index into the plan's steps).
    pub step: usize,
    /// The robot that takes another pose.
    pub robot: Sym,
    /// The robot whose disk it avoids.
    pub other: Sym,
    /// How far the new pose is from the old one, m.
    pub moved: f64,
}

/// The world of `geo` for robot `name` standing at `from`, with a disk at each of
/// `blockers` (centre, radius) as one more obstacle: an octagon holding it (its sides
/// `radius` from the centre). The other robots are left out: their starts may lie under
/// a disk (a blocker is where one of them stands), which the world would refuse.
pub(super) fn blocked_world(
    geo: &GeometricPlanner,
    (name, from): (&str, Point2<f64>),
    blockers: &[(Point2<f64>, f64)],
) -> Option<World> {
    let mut spec = geo.geo.world().spec().clone();
    spec.robots.retain(|r| r.name == name);
    spec.robots.first_mut()?.start.pose.position = from;
    for (k, &(c, r)) in blockers.iter().enumerate() {
        let out = r / (std::f64::consts::PI / 8.0).cos();
        let vertices = (0..8)
            .map(|i| {
                let a = std::f64::consts::PI / 8.0 + i as f64 * std::f64::consts::FRAC_PI_4;
                c + Vector2::new(a.cos(), a.sin()) * out
            })
            .collect();
        // Each its own name: a world refuses two obstacles of one name.
        spec.obstacles.push(Obstacle { name: Some(format!("a robot standing ({})", k + 1)), vertices });
    }
    World::new(spec).ok()
}

/// `geo`'s bindings of robots and places on another world.
fn on_world(geo: &GeometricPlanner, world: World) -> GeometricPlanner {
    GeometricPlanner {
        geo: GeoPlanner::with_config(world, geo.geo.config()),
        robots: geo.robots.clone(),
        places: geo.places.clone(),
        names: geo.names.clone(),
    }
}

/// `poses` after `step`'s motions.
fn after(geo: &GeometricPlanner, step: &Step<Trajectory>, poses: &Poses) -> Poses {
    let mut next = poses.clone();
    for m in step.approach.iter().chain(&step.behaviour) {
        if let Some(i) = geo.robot_index(m.path.robot) {
            next[i] = m.path.end;
        }
    }
    next
}

/// Asks `target`'s requests again on the world with disks at `blockers`, from the state
/// and poses the plan reaches before it (`state`: the plan's initial state), and the
/// requests of its robot's later steps again on the world as it is (they start from the
/// new pose). Other steps keep their motions. Returns how far the new pose is from the
/// old; `None` (the steps unchanged) when the step has no approach or a request is
/// refused. The steps' times are left for the caller to schedule.
pub(super) fn repose(
    geo: &GeometricPlanner,
    steps: &mut [Step<Trajectory>],
    state: &State,
    target: usize,
    blockers: &[(Point2<f64>, f64)],
) -> Option<f64> {
    let old = steps.get(target)?.approach.as_ref()?;
    let robot = old.path.robot;
    let old_end = old.path.end.pose.position;
    let (_, name) = geo.robots.get(&robot)?;
    let from = *old.path.points.first()?;
    let mut blocked = on_world(geo, blocked_world(geo, (name, from), blockers)?);
    let mut state = state.clone();
    let mut poses = geo.initial();
    let objects = Objects::default();
    let moves = |s: &Step<Trajectory>| s.approach.iter().chain(&s.behaviour).any(|m| m.path.robot == robot);
    let keep = |i: usize, s: &Step<Trajectory>, p: &Poses| (i != target).then(|| after(geo, s, p));
    let head = replay(&mut blocked, &objects, &mut state, &mut poses, &steps[..=target], keep).ok()?;
    let mut plain = on_world(geo, geo.geo.world().clone());
    let keep = |_: usize, s: &Step<Trajectory>, p: &Poses| (!moves(s)).then(|| after(geo, s, p));
    let tail = replay(&mut plain, &objects, &mut state, &mut poses, &steps[target + 1..], keep).ok()?;
    let new_end = head.steps[target].approach.as_ref()?.path.end.pose.position;
    for (step, new) in steps.iter_mut().zip(head.steps.into_iter().chain(tail.steps)) {
        let (start, end) = (step.start, step.end);
        *step = Step { start, end, ..new };
    }
    Some((new_end - old_end).norm())
}

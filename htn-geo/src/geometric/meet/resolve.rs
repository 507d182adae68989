//! Resolving the meetings [`Tracks`] finds: waits, detours, and when neither helps,
//! the error that says which two robots are in each other's way.

use geo_planner::GeoPlanner;
use geo_planner::vehicle::VehicleModel;
use htn_core::schedule::schedule_after;
use htn_core::{State, Step, Sym};
use nalgebra::Point2;
use thiserror::Error;

use super::super::{GeometricPlanner, Trajectory};
use super::repose::{Repose, blocked_world, repose};
use super::{Probe, Tracks};

/// A robot told to wait for another.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wait {
    /// The step held back (index into the plan's steps).
    pub step: usize,
    /// The robot that waits.
    pub robot: Sym,
    /// The robot it lets pass.
    pub other: Sym,
    /// How long, s (added to the step's start at the time).
    pub seconds: f64,
    /// When the two would have met, s.
    pub time: f64,
}

/// A robot's approach replanned around another robot that stands in its way for good.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detour {
    /// The step whose approach was replanned (index into the plan's steps).
    pub step: usize,
    /// The robot that goes round.
    pub robot: Sym,
    /// The robot it goes round.
    pub other: Sym,
    /// How much longer the approach is, m.
    pub longer: f64,
}

/// How the robots of a plan were kept apart.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Resolution {
    /// The waits, in the order they were made.
    pub waits: Vec<Wait>,
    /// The detours, in the order they were made.
    pub detours: Vec<Detour>,
    /// The goals given another pose, in the order they were made.
    pub reposed: Vec<Repose>,
}

/// Two robots' disks cannot be kept apart by waiting or a detour.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum MeetError {
    /// Neither may wait for the other, no detour goes round, and no other pose for
    /// either's goal avoids the other: one stands in the other's way for good where no
    /// path avoids it (starts that already overlap, a goal region the other covers).
    #[error(
        "robots {a:?} and {b:?} meet at {time:.1} s: neither can wait the other out, go round or take another pose"
    )]
    Blocked {
        /// One robot.
        a: Sym,
        /// The other.
        b: Sym,
        /// When they meet, s.
        time: f64,
    },
    /// The waits, detours and other poses went on past the limit (each may make
    /// another meeting).
    #[error("still meeting after {waits} waits, detours and other poses")]
    TooManyWaits {
        /// The waits, detours and other poses made.
        waits: usize,
    },
}

/// How [`resolve`] looks and waits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeetConfig {
    /// The clearance asked between disks at the samples, as a fraction of the smallest
    /// radius; sampling is made fine enough for it to hold at every instant.
    pub margin: f64,
    /// Waits are multiples of this, s.
    pub quantum: f64,
    /// The most waits, detours and other poses before giving up, per step of the plan.
    pub waits_per_step: usize,
    /// What separates a step from one it waits for (as the search's).
    pub separation: f64,
}

impl Default for MeetConfig {
    fn default() -> Self {
        Self { margin: 0.05, quantum: 0.1, waits_per_step: 8, separation: 0.0 }
    }
}

/// Keeps the robots of a scheduled plan apart: finds the first meeting, makes one of the
/// two wait (the one whose wait is shorter: the robot moving then, or the one standing
/// in the way, held back before it got there), or, when no wait helps, replans the
/// moving robot's approach around the one standing for good in its way, and when no path
/// to the same pose goes round, gives the moving robot's goal another pose (its attitude
/// asked again with the other's disk in the world: [`Repose`]); reschedules the
/// plan from `state` (the plan's initial state) and goes on until no two disks meet.
/// `geo` is the planner the plan's motions came from (its robots and world). Returns
/// what was done; `steps` keep their new motions, starts and ends. On an error the steps
/// keep what was done so far ([`resolve_into`] says what that was).
pub fn resolve(
    steps: &mut [Step<Trajectory>],
    geo: &GeometricPlanner,
    state: &mut State,
    config: &MeetConfig,
) -> Result<Resolution, MeetError> {
    let mut done = Resolution::default();
    resolve_into(steps, geo, state, config, &mut done)?;
    Ok(done)
}

/// [`resolve`], what was done added to `done` (start it empty) as it is done, so that on an error it
/// says what the steps hold (the waits, detours and other poses made before).
pub fn resolve_into(
    steps: &mut [Step<Trajectory>],
    geo: &GeometricPlanner,
    state: &mut State,
    config: &MeetConfig,
    done: &mut Resolution,
) -> Result<(), MeetError> {
    let disks = geo.disks();
    let smallest = disks.iter().map(|d| d.radius).fold(f64::INFINITY, f64::min);
    let margin = if smallest.is_finite() { config.margin.max(1e-6) * smallest } else { 0.0 };
    let quantum = if config.quantum > 0.0 { config.quantum } else { 0.1 };
    let mut tracks = Tracks::new(steps, &disks);
    // Another pose replays the plan from its initial state.
    let initial = state.clone();
    let mut not_before: Vec<f64> = steps.iter().map(|s| s.start).collect();
    // Per step, the robots (and where) its approach was replanned around: a detour
    // avoids them all.
    let mut around: Vec<Vec<(usize, Point2<f64>)>> = vec![Vec::new(); steps.len()];
    let limit = config.waits_per_step.max(1) * steps.len().max(1);
    let mut from = 0.0;
    while let Some(c) = tracks.first_conflict(from, tracks.sampling(margin), margin) {
        let made = done.waits.len() + done.detours.len() + done.reposed.len();
        if made >= limit {
            return Err(MeetError::TooManyWaits { waits: made });
        }
        let probe = Probe { dt: tracks.sampling(margin), margin, quantum };
        let (a, b) = c.disks;
        // Past the horizon plus the longest step, the other robot stands still for good
        // and no longer wait helps.
        let longest = steps.iter().map(|s| s.end - s.start).fold(0.0, f64::max);
        // The shortest wait that keeps every wait made so far good, and the shortest
        // that may undo one. A wait that only holds for its pair can chase the others
        // for ever: one robot waits for a second, whose wait delays a third (through a
        // step that reads what the second makes true), whom the first was waiting for.
        let mut best: Option<(f64, usize, usize, usize)> = None;
        let mut undoing: Option<(f64, usize, usize, usize)> = None;
        for (d, other) in [(a, b), (b, a)] {
            // The robot moving now, or the one standing in the way, held back before it
            // came there.
            let moving = tracks.moving_at(d, c.time);
            let arrived = tracks.arrived_by(d, c.time).filter(|k| Some(*k) != moving);
            for k in moving.into_iter().chain(arrived) {
                let start = tracks.steps[tracks.moves[d][k].step].0;
                let most = (tracks.horizon() - start).max(0.0) + longest + quantum;
                let Some((w, _)) = tracks.least_wait(d, k, other, &probe, most) else { continue };
                if best.is_some_and(|(bw, ..)| bw <= w) {
                    continue;
                }
                // The wait was found with the other robot's track as it is; what the
                // other does may depend on the step held back, and move with it: the
                // wait holds if, rescheduled, the two keep apart until `d`'s next step
                // (for good after its last).
                let step = tracks.moves[d][k].step;
                let mut held = not_before.clone();
                held[step] = steps[step].start + w;
                let trial = tracks.rescheduled(steps, state, config.separation, &held);
                if !trial.apart_until_next((d, other, step), &probe, from) {
                    continue;
                }
                let moved = trial.moved_in(&tracks);
                let disk = |r: Sym| disks.iter().position(|d| d.robot == r);
                let keeps = done
                    .waits
                    .iter()
                    .filter_map(|w| Some((disk(w.robot)?, disk(w.other)?, w.step)))
                    .filter(|(wd, wo, _)| moved[*wd] || moved[*wo])
                    .all(|(wd, wo, ws)| trial.apart_until_next((wd, wo, ws), &probe, trial.steps[ws].0));
                if keeps {
                    best = Some((w, d, other, k));
                } else if undoing.is_none_or(|(uw, ..)| w < uw) {
                    undoing = Some((w, d, other, k));
                }
            }
        }
        let before: Vec<f64> = steps.iter().map(|s| s.start).collect();
        // With no wait that keeps the others good, the moving robot goes round the one
        // in its way; with no way round either, a wait that may undo an earlier one is
        // still better than none.
        let detour = if best.is_some() {
            None
        } else {
            [(a, b), (b, a)].into_iter().find_map(|(d, other)| {
                let k = tracks.moving_at(d, c.time)?;
                let step = tracks.moves[d][k].step;
                // Round where the other stands now, or, moving, where it stops next, or
                // where it ends up and stays: what made every wait fail.
                let stops = [tracks.stop_after(other, c.time), tracks.position(other, tracks.horizon())];
                let at = stops
                    .into_iter()
                    .find(|&at| !around[step].iter().any(|&(o, p)| o == other && (p - at).norm() < 1e-6))?;
                let blockers: Vec<(Point2<f64>, f64)> = around[step]
                    .iter()
                    .chain([&(other, at)])
                    .map(|&(o, p)| (p, disks[o].radius + 2.0 * margin))
                    .collect();
                let longer = go_round(geo, &mut steps[step], &blockers)?;
                around[step].push((other, at));
                Some(Detour { step, robot: disks[d].robot, other: disks[other].robot, longer })
            })
        };
        let wait = best.or(undoing.filter(|_| detour.is_none()));
        // With no wait and no detour, another pose for one of the two goals, round where
        // the other stands: two robots face to face in an aisle, each bound for where
        // the other is, are kept apart only so.
        let reposed = if wait.is_none() && detour.is_none() {
            [(a, b), (b, a)].into_iter().find_map(|(d, other)| {
                let k = tracks.moving_at(d, c.time)?;
                let step = tracks.moves[d][k].step;
                let stands = [
                    tracks.stood_before(other, c.time),
                    tracks.stop_after(other, c.time),
                    tracks.position(other, tracks.horizon()),
                ];
                // Round a place already avoided, the same pose comes back: a circle.
                let fresh: Vec<Point2<f64>> = stands
                    .into_iter()
                    .filter(|&at| !around[step].iter().any(|&(o, p)| o == other && (p - at).norm() < 1e-6))
                    .collect();
                fresh.into_iter().find_map(|at| {
                    let blockers: Vec<(Point2<f64>, f64)> = around[step]
                        .iter()
                        .chain([&(other, at)])
                        .map(|&(o, p)| (p, disks[o].radius + 2.0 * margin))
                        .collect();
                    let moved = repose(geo, steps, &initial, step, &blockers)?;
                    around[step].push((other, at));
                    Some(Repose { step, robot: disks[d].robot, other: disks[other].robot, moved })
                })
            })
        } else {
            None
        };
        if let Some((seconds, d, other, k)) = wait {
            let step = tracks.moves[d][k].step;
            not_before[step] = steps[step].start + seconds;
            done.waits.push(Wait {
                step,
                robot: disks[d].robot,
                other: disks[other].robot,
                seconds,
                time: c.time,
            });
        } else if let Some(detour) = detour {
            done.detours.push(detour);
        } else if let Some(r) = reposed {
            done.reposed.push(r);
        } else {
            return Err(MeetError::Blocked { a: disks[a].robot, b: disks[b].robot, time: c.time });
        }
        schedule_after(steps, state, config.separation, &not_before);
        // Later steps only start later: nothing before the earliest change moved (a
        // detour or another pose changes its step's motion, from its start).
        let replanned = detour.map(|d| before[d.step]).or(reposed.map(|r| before[r.step]));
        from = before
            .iter()
            .zip(steps.iter())
            .filter(|(old, s)| **old != s.start)
            .map(|(old, _)| *old)
            .chain(replanned)
            .fold(c.time, f64::min);
        if wait.is_some() {
            tracks.retime(steps);
        } else {
            tracks = Tracks::new(steps, &disks);
        }
    }
    Ok(())
}

/// Replans `step`'s approach around disks standing at `blockers` (centre, radius): the
/// world's shortest path with each disk as one more obstacle, to the same pose. Returns
/// how much longer it is; `None` (the step unchanged) when the robot is not holonomic,
/// the step has no approach, or no path goes round.
fn go_round(
    geo: &GeometricPlanner,
    step: &mut Step<Trajectory>,
    blockers: &[(Point2<f64>, f64)],
) -> Option<f64> {
    let motion = step.approach.as_mut()?;
    let (_, name) = geo.robots.get(&motion.path.robot)?;
    let world = geo.geo.world();
    let robot = world.robot(name)?;
    if robot.model() != VehicleModel::Holonomic || motion.length <= 0.0 {
        return None;
    }
    let from = *motion.path.points.first()?;
    let to = motion.path.end.pose.position;
    let planner = GeoPlanner::with_config(blocked_world(geo, (name, from), blockers)?, geo.geo.config());
    let path = planner.shortest_path(name, &from, &to).ok()?;
    let longer = path.length - motion.length;
    // Driven at the speed the motion had (its turns spread along it).
    let speed = motion.length / motion.duration.max(1e-9);
    motion.duration = path.length / speed;
    motion.length = path.length;
    step.cost += longer;
    motion.cost += longer;
    motion.path.segments = super::super::lines(&path.waypoints);
    motion.path.points = path.waypoints;
    Some(longer)
}

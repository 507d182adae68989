//! Robots meet: two robots' disks must never overlap at the same time.
//!
//! The timelines ([`htn_core::schedule`](mod@htn_core::schedule)) let steps of different robots overlap in time
//! without looking at where the robots are; the path planner plans each robot's motion
//! among the obstacles, not among the other robots. This module puts the two together:
//! it follows every robot along its scheduled trajectory ([`Tracks`]), finds the first
//! time two disks come closer than the sum of their radii ([`Tracks::first_conflict`]),
//! and resolves it by making one robot wait ([`resolve`]): the step of one of the two is
//! held back until the other's disk has passed, then the whole plan is rescheduled
//! ([`htn_core::schedule::schedule_after`]) so that whatever depends on the held step
//! (the robot's later steps, another robot reading what it makes true) moves with it.
//! When no wait can help (the other robot stands on the path for good: its last pose,
//! which it never leaves), the moving robot's approach takes a detour around it instead:
//! the path planner's shortest path on the world with that disk as one more obstacle,
//! to the same pose (holonomic robots; a vehicle with a turning radius is not replanned).
//!
//! Where a robot is at time `t`: before its first motion, at its start; during a motion
//! (a step's approach, from the step's start, then its behaviour), along the motion's
//! segments at constant speed (length over duration); otherwise where its last motion
//! ended, for ever after its last one. A step's own duration (beyond its motions) is
//! spent standing at the end of its motions.
//!
//! Detection samples time. Between two samples `dt` apart, two robots' distance changes
//! by at most `2 v dt`, `v` the fastest robot's speed, so every instant lies within
//! `v dt` of what a sample saw: asking a sampled clearance of `margin = v dt` proves the
//! disks apart at every instant, not only at the samples.

use geo_planner::vehicle::{Segment, VehicleModel};
use geo_planner::{GeoPlanner, Obstacle, World};
use htn_core::schedule::schedule_after;
use htn_core::{State, Step, Sym};
use nalgebra::Point2;
use thiserror::Error;

use super::{GeometricPlanner, Trajectory};

/// A robot as the meeting check sees it: a disk that starts somewhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// The robot.
    pub robot: Sym,
    /// Its radius, m.
    pub radius: f64,
    /// Where it stands before it first moves.
    pub start: Point2<f64>,
}

impl GeometricPlanner {
    /// The disks of the problem's robots, in the order of [`super::Poses`].
    pub fn disks(&self) -> Vec<Disk> {
        let mut disks: Vec<(usize, Disk)> = self
            .robots
            .iter()
            .filter_map(|(&robot, (index, name))| {
                let r = self.geo.world().robot(name)?;
                Some((*index, Disk { robot, radius: r.radius, start: r.start.pose.position }))
            })
            .collect();
        disks.sort_by_key(|d| d.0);
        disks.into_iter().map(|d| d.1).collect()
    }
}

/// One motion of a robot, timed from its step's start.
#[derive(Clone, Debug)]
struct Move {
    step: usize,
    /// Seconds from the step's start to the motion's.
    offset: f64,
    duration: f64,
    length: f64,
    segments: Vec<Segment>,
    end: Point2<f64>,
}

impl Move {
    fn at(&self, s: f64) -> Point2<f64> {
        let mut s = s.clamp(0.0, self.length);
        for seg in &self.segments {
            let l = seg.length();
            if s <= l {
                return seg.at(s).0;
            }
            s -= l;
        }
        self.end
    }
}

/// Every robot's whereabouts along the schedule of a plan.
#[derive(Clone, Debug)]
pub struct Tracks {
    disks: Vec<Disk>,
    /// Per disk, its motions in plan order (which is time order: a robot does one thing
    /// at a time).
    moves: Vec<Vec<Move>>,
    /// Per step: start, end, and the disk that moves in it (`None`: nothing moves).
    steps: Vec<(f64, f64, Option<usize>)>,
    speed: f64,
}

/// Two disks overlapping (or closer than the margin asked) at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conflict {
    /// When, s.
    pub time: f64,
    /// The two robots, as indices into the disks.
    pub disks: (usize, usize),
    /// Their centres' distance then, m.
    pub distance: f64,
}

impl Tracks {
    /// The tracks of `steps` (their motions and their start times) for `disks`; a motion
    /// of a robot not among the disks is left out.
    pub fn new(steps: &[Step<Trajectory>], disks: &[Disk]) -> Self {
        let mut moves = vec![Vec::new(); disks.len()];
        let mut speed = 0.0_f64;
        let mut timed = Vec::with_capacity(steps.len());
        for (i, step) in steps.iter().enumerate() {
            let mut offset = 0.0;
            let mut mover = None;
            for m in step.approach.iter().chain(&step.behaviour) {
                let Some(d) = disks.iter().position(|d| d.robot == m.path.robot) else { continue };
                let length: f64 = m.path.segments.iter().map(Segment::length).sum();
                if m.duration > 0.0 {
                    speed = speed.max(length / m.duration);
                }
                moves[d].push(Move {
                    step: i,
                    offset,
                    duration: m.duration.max(0.0),
                    length,
                    segments: m.path.segments.clone(),
                    end: m.path.end.pose.position,
                });
                offset += m.duration.max(0.0);
                mover = Some(d);
            }
            timed.push((step.start, step.end, mover));
        }
        Self { disks: disks.to_vec(), moves, steps: timed, speed }
    }

    /// Takes the new start and end times of `steps` (the same plan, rescheduled).
    fn retime(&mut self, steps: &[Step<Trajectory>]) {
        for (t, s) in self.steps.iter_mut().zip(steps) {
            t.0 = s.start;
            t.1 = s.end;
        }
    }

    /// The disks followed.
    pub fn disks(&self) -> &[Disk] {
        &self.disks
    }

    /// The fastest speed of any motion, m/s.
    pub fn top_speed(&self) -> f64 {
        self.speed
    }

    /// When the last motion ends: every robot stands still from then on.
    pub fn horizon(&self) -> f64 {
        self.moves.iter().flatten().map(|m| self.steps[m.step].0 + m.offset + m.duration).fold(0.0, f64::max)
    }

    /// Where disk `d` is at time `t`, the step of `d`'s motion shifted by `shift` seconds
    /// from `from` on (`from`: the index of that motion in `d`'s list) — its wait.
    fn shifted(&self, d: usize, t: f64, from: usize, shift: f64) -> Point2<f64> {
        let moves = &self.moves[d];
        let begin = |k: usize| {
            let m = &moves[k];
            self.steps[m.step].0 + m.offset + if k >= from { shift } else { 0.0 }
        };
        // The last motion begun by `t` (motions of one robot are in time order, and a
        // shift holds back all of them from `from` on).
        let mut lo = 0;
        let mut hi = moves.len();
        while lo < hi {
            let mid = (lo + hi) / 2;
            if begin(mid) <= t { lo = mid + 1 } else { hi = mid }
        }
        if lo == 0 {
            return self.disks[d].start;
        }
        let m = &moves[lo - 1];
        let elapsed = t - begin(lo - 1);
        if elapsed >= m.duration || m.duration <= 0.0 { m.end } else { m.at(m.length * elapsed / m.duration) }
    }

    /// Where disk `d` is at time `t`.
    pub fn position(&self, d: usize, t: f64) -> Point2<f64> {
        self.shifted(d, t, usize::MAX, 0.0)
    }

    /// The sampling step that makes a sampled clearance of `margin` hold at every
    /// instant (see the module's comment).
    pub fn sampling(&self, margin: f64) -> f64 {
        if self.speed > 0.0 { margin / self.speed } else { f64::INFINITY }
    }

    /// The first time from `from` on at which two disks are closer than their radii plus
    /// `margin`, looking every `dt` seconds up to the horizon (included).
    pub fn first_conflict(&self, from: f64, dt: f64, margin: f64) -> Option<Conflict> {
        let horizon = self.horizon();
        let dt = if dt.is_finite() && dt > 0.0 { dt } else { horizon.max(1.0) };
        let from = from.clamp(0.0, horizon);
        let mut at = vec![Point2::origin(); self.disks.len()];
        let samples = ((horizon - from) / dt).ceil() as usize;
        for k in 0..=samples {
            let time = (from + k as f64 * dt).min(horizon);
            for (d, p) in at.iter_mut().enumerate() {
                *p = self.position(d, time);
            }
            for a in 0..at.len() {
                for b in a + 1..at.len() {
                    let distance = (at[a] - at[b]).norm();
                    if distance < self.disks[a].radius + self.disks[b].radius + margin {
                        return Some(Conflict { time, disks: (a, b), distance });
                    }
                }
            }
        }
        None
    }

    /// Where disk `d` stands next from `t` on: where it is, or the end of the motion it
    /// is in.
    fn stop_after(&self, d: usize, t: f64) -> Point2<f64> {
        let moving = self.moves[d].iter().find(|m| {
            let begin = self.steps[m.step].0 + m.offset;
            begin <= t && t < begin + m.duration
        });
        moving.map_or_else(|| self.position(d, t), |m| m.end)
    }

    /// The moving step of disk `d` whose time span holds `t`, as the index of its first
    /// motion in `d`'s list.
    fn moving_at(&self, d: usize, t: f64) -> Option<usize> {
        self.moves[d].iter().position(|m| {
            let (start, end, _) = self.steps[m.step];
            start <= t && t < end.max(start + m.offset + m.duration)
        })
    }

    /// The motion of `d` that brought it where it stands at `t` (its last begun), if any.
    fn arrived_by(&self, d: usize, t: f64) -> Option<usize> {
        let k = self.moves[d].iter().rposition(|m| self.steps[m.step].0 + m.offset <= t)?;
        // Its step's first motion.
        let step = self.moves[d][k].step;
        self.moves[d].iter().position(|m| m.step == step)
    }

    /// The least wait (a multiple of `quantum`, at most `limit`) for the step of `d`'s
    /// motion `k` such that `d`, waiting where it is and then moving as planned, keeps
    /// `margin` from `other` while `d` goes on to its next step (for ever after its last);
    /// with the time up to which that was looked at.
    fn least_wait(&self, d: usize, k: usize, other: usize, probe: &Probe, limit: f64) -> Option<(f64, f64)> {
        let step = self.moves[d][k].step;
        let (start, end, _) = self.steps[step];
        let next = self.moves[d][k..].iter().find(|m| m.step != step).map(|m| self.steps[m.step].0);
        let Probe { dt, margin, quantum } = *probe;
        let reach = self.disks[d].radius + self.disks[other].radius + margin;
        let other_end = self.horizon();
        let waits = (limit / quantum).ceil() as usize;
        // Where the last wait tried still met: the next one most likely meets there too,
        // so it is looked at first (a failing wait then costs one sample, not a scan).
        let mut hint = 0;
        'wait: for w in 1..=waits {
            let shift = w as f64 * quantum;
            let stop = match next {
                Some(n) => n + shift,
                None => (end + shift).max(other_end),
            };
            let samples = ((stop - start) / dt).ceil().max(0.0) as usize;
            hint = hint.min(samples);
            for i in (hint..=samples).chain(0..hint) {
                let t = (start + i as f64 * dt).min(stop);
                if (self.shifted(d, t, k, shift) - self.position(other, t)).norm() < reach {
                    hint = i;
                    continue 'wait;
                }
            }
            return Some((shift, stop));
        }
        None
    }
}

/// How finely [`Tracks::least_wait`] looks: time step, clearance, wait unit.
#[derive(Clone, Copy, Debug)]
struct Probe {
    dt: f64,
    margin: f64,
    quantum: f64,
}

impl Tracks {
    /// These tracks with the times `steps` get when scheduled with `not_before`;
    /// `steps` keep their times.
    fn rescheduled(
        &self,
        steps: &mut [Step<Trajectory>],
        state: &mut State,
        separation: f64,
        not_before: &[f64],
    ) -> Self {
        let before: Vec<(f64, f64)> = steps.iter().map(|s| (s.start, s.end)).collect();
        schedule_after(steps, state, separation, not_before);
        let mut trial = self.clone();
        trial.retime(steps);
        for (s, (start, end)) in steps.iter_mut().zip(before) {
            s.start = start;
            s.end = end;
        }
        trial
    }

    /// Whether disks `d` and `other` keep `probe.margin` apart from `from` until the
    /// next step of `d` after `step` starts (its last: for good).
    fn apart_until_next(&self, (d, other, step): (usize, usize, usize), probe: &Probe, from: f64) -> bool {
        let next = self.moves[d].iter().find(|m| m.step > step).map(|m| self.steps[m.step].0);
        let stop = next.unwrap_or_else(|| self.horizon());
        let reach = self.disks[d].radius + self.disks[other].radius + probe.margin;
        let samples = ((stop - from).max(0.0) / probe.dt).ceil() as usize;
        (0..=samples).all(|i| {
            let t = (from + i as f64 * probe.dt).min(stop);
            (self.position(d, t) - self.position(other, t)).norm() >= reach
        })
    }

    /// The disks some step of which starts at another time in `other` than here.
    fn moved_in(&self, other: &Self) -> Vec<bool> {
        let mut moved = vec![false; self.disks.len()];
        for (d, list) in self.moves.iter().enumerate() {
            moved[d] = list.iter().any(|m| self.steps[m.step].0 != other.steps[m.step].0);
        }
        moved
    }
}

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
}

/// Two robots' disks cannot be kept apart by waiting or a detour.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum MeetError {
    /// Neither may wait for the other, and no detour goes round: one stands in the
    /// other's way for good where no path avoids it (a pose the other must reach, starts
    /// that already overlap, a vehicle that cannot be replanned).
    #[error("robots {a:?} and {b:?} meet at {time:.1} s: neither can wait the other out, nor go round")]
    Blocked {
        /// One robot.
        a: Sym,
        /// The other.
        b: Sym,
        /// When they meet, s.
        time: f64,
    },
    /// The waits and detours went on past the limit (each may make another meeting).
    #[error("still meeting after {waits} waits and detours")]
    TooManyWaits {
        /// The waits and detours made.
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
    /// The most waits and detours before giving up, per step of the plan.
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
/// moving robot's approach around the one standing for good in its way; reschedules the
/// plan from `state` (the plan's initial state) and goes on until no two disks meet.
/// `geo` is the planner the plan's motions came from (its robots and world). Returns
/// what was done; `steps` keep their new motions, starts and ends. On an error the steps
/// keep what was done so far.
pub fn resolve(
    steps: &mut [Step<Trajectory>],
    geo: &GeometricPlanner,
    state: &mut State,
    config: &MeetConfig,
) -> Result<Resolution, MeetError> {
    let disks = geo.disks();
    let smallest = disks.iter().map(|d| d.radius).fold(f64::INFINITY, f64::min);
    let margin = if smallest.is_finite() { config.margin.max(1e-6) * smallest } else { 0.0 };
    let quantum = if config.quantum > 0.0 { config.quantum } else { 0.1 };
    let mut tracks = Tracks::new(steps, &disks);
    let mut not_before: Vec<f64> = steps.iter().map(|s| s.start).collect();
    let mut done = Resolution::default();
    // Per step, the robots (and where) its approach was replanned around: a detour
    // avoids them all.
    let mut around: Vec<Vec<(usize, Point2<f64>)>> = vec![Vec::new(); steps.len()];
    let limit = config.waits_per_step.max(1) * steps.len().max(1);
    let mut from = 0.0;
    while let Some(c) = tracks.first_conflict(from, tracks.sampling(margin), margin) {
        if done.waits.len() + done.detours.len() >= limit {
            return Err(MeetError::TooManyWaits { waits: done.waits.len() + done.detours.len() });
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
        } else {
            return Err(MeetError::Blocked { a: disks[a].robot, b: disks[b].robot, time: c.time });
        }
        schedule_after(steps, state, config.separation, &not_before);
        // Later steps only start later: nothing before the earliest change moved (a
        // detour changes its step's motion, from its start).
        let replanned = detour.map(|d| before[d.step]);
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
    Ok(done)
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
    let mut spec = world.spec().clone();
    for &(c, r) in blockers {
        // An octagon holding the disk: its sides are r from the centre.
        let out = r / (std::f64::consts::PI / 8.0).cos();
        let vertices = (0..8)
            .map(|i| {
                let a = std::f64::consts::PI / 8.0 + i as f64 * std::f64::consts::FRAC_PI_4;
                c + nalgebra::Vector2::new(a.cos(), a.sin()) * out
            })
            .collect();
        spec.obstacles.push(Obstacle { name: Some("a robot standing".to_owned()), vertices });
    }
    let planner = GeoPlanner::with_config(World::new(spec).ok()?, geo.geo.config());
    let path = planner.shortest_path(name, &from, &to).ok()?;
    let longer = path.length - motion.length;
    // Driven at the speed the motion had (its turns spread along it).
    let speed = motion.length / motion.duration.max(1e-9);
    motion.duration = path.length / speed;
    motion.length = path.length;
    step.cost += longer;
    motion.cost += longer;
    motion.path.segments = super::lines(&path.waypoints);
    motion.path.points = path.waypoints;
    Some(longer)
}

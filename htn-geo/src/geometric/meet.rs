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

mod check;
mod repose;
mod resolve;

use geo_planner::vehicle::Segment;
use htn_core::schedule::schedule_after;
use htn_core::{State, Step, Sym};
use nalgebra::Point2;

use super::{GeometricPlanner, Trajectory};
pub use check::{Overlap, OverlapCheck, OverlapError, overlaps};
pub use repose::Repose;
pub use resolve::{Detour, MeetConfig, MeetError, Resolution, Wait, resolve, resolve_into};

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

    /// Where disk `d` stood before the motion it is in at `t` began (where it is, when
    /// it stands).
    fn stood_before(&self, d: usize, t: f64) -> Point2<f64> {
        let moving = self.moves[d].iter().find(|m| {
            let begin = self.steps[m.step].0 + m.offset;
            begin <= t && t < begin + m.duration
        });
        moving.and_then(|m| m.segments.first()).map_or_else(|| self.position(d, t), |s| s.at(0.0).0)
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

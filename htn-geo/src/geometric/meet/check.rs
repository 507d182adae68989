//! An independent meeting check: every pair of robots sampled along time over a
//! scheduled plan, and every overlap of their disks reported with its robots and times.
//!
//! It shares nothing with the resolver's search for conflicts ([`super::Tracks`]): it
//! reads the steps afresh, follows each motion by its own arc length, and samples on its
//! own, finer grid, so that a plan the resolver claims apart is checked by other code.
//! The whereabouts are those of the module's comment ([`super`]): a motion at constant
//! speed from its step's start (approach, then behaviour), a robot standing between its
//! motions, at its start before the first and where its last ended for good.

use std::collections::BTreeMap;

use geo_planner::vehicle::Segment;
use htn_core::{Step, Sym};
use nalgebra::Point2;
use thiserror::Error;

use super::super::Trajectory;
use super::Disk;

/// Two robots' disks overlapping over a window of time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overlap {
    /// The two robots, in the order of the disks given.
    pub robots: (Sym, Sym),
    /// The first sample at which they overlap, s.
    pub from: f64,
    /// The last sample at which they overlap, s (`from` when seen once).
    pub to: f64,
    /// The deepest overlap seen: the sum of the radii less the centres' distance, m.
    pub depth: f64,
    /// When the deepest was seen, s.
    pub deepest_at: f64,
}

/// A check the limit refuses.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum OverlapError {
    /// The plan is so long, or its robots so fast, that the samples would pass the limit.
    #[error(
        "the overlap check would take {samples} samples ({horizon:.1} s every {step:.6} s), over its limit of {limit}; raise OverlapCheck::max_samples or OverlapCheck::depth"
    )]
    TooManySamples {
        /// The samples it would take.
        samples: f64,
        /// The plan's last motion's end, s.
        horizon: f64,
        /// The sampling step, s.
        step: f64,
        /// The limit.
        limit: usize,
    },
}

/// How finely [`overlaps`] looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OverlapCheck {
    /// The shallowest overlap sure to be found, as a fraction of the smallest radius.
    pub depth: f64,
    /// The most sampling instants.
    pub max_samples: usize,
}

impl Default for OverlapCheck {
    /// Overlaps of 1% of the smallest radius (3 mm for a robot of 0.3 m), at most
    /// 20,000,000 instants.
    fn default() -> Self {
        Self { depth: 0.01, max_samples: 20_000_000 }
    }
}

/// One motion of a robot, in absolute time.
#[derive(Clone, Debug)]
struct Leg {
    begin: f64,
    duration: f64,
    length: f64,
    segments: Vec<Segment>,
    end: Point2<f64>,
}

impl Leg {
    /// Where the robot is `elapsed` seconds into the leg: `length * elapsed / duration`
    /// along its segments.
    fn at(&self, elapsed: f64) -> Point2<f64> {
        if self.duration <= 0.0 || elapsed >= self.duration || self.length <= 0.0 {
            return self.end;
        }
        let mut along = self.length * elapsed.max(0.0) / self.duration;
        for seg in &self.segments {
            let l = seg.length();
            if along <= l {
                return seg.at(along).0;
            }
            along -= l;
        }
        self.end
    }
}

/// A robot followed along time: its start and its legs in time order, with the leg it
/// was last seen in (samples come in time order).
struct Follower {
    start: Point2<f64>,
    legs: Vec<Leg>,
    next: usize,
}

impl Follower {
    /// Where the robot is at `t`, `t` never less than at the call before.
    fn at(&mut self, t: f64) -> Point2<f64> {
        while self.next < self.legs.len() && self.legs[self.next].begin <= t {
            self.next += 1;
        }
        match self.next.checked_sub(1) {
            None => self.start,
            Some(k) => self.legs[k].at(t - self.legs[k].begin),
        }
    }
}

/// Every overlap of two robots' disks along the scheduled `steps`: the plan's motions
/// followed from their steps' starts, sampled every `dt` from 0 to the end of the last
/// motion (after which nobody moves), with a sweep along x finding the pairs closer than
/// their radii at each instant. Overlaps of a pair at consecutive instants make one
/// window. A motion of a robot not among `disks` is left out. Sorted by `from`, then by
/// robots.
///
/// The step: two centres move apart or together at most `2 v` (`v` the fastest motion's
/// speed, its length over its duration), so between two samples `dt` apart an overlap
/// can grow by at most `v dt` beyond what the nearer sample saw; with `dt = depth / v`
/// every overlap deeper than `depth` (`check.depth` times the smallest radius) shows at
/// some sample. For robots of 0.3 m at 0.5 m/s that is a sample every 6 ms.
pub fn overlaps(
    steps: &[Step<Trajectory>],
    disks: &[Disk],
    check: &OverlapCheck,
) -> Result<Vec<Overlap>, OverlapError> {
    if disks.len() < 2 {
        return Ok(Vec::new());
    }
    let mut followers: Vec<Follower> =
        disks.iter().map(|d| Follower { start: d.start, legs: Vec::new(), next: 0 }).collect();
    let mut speed = 0.0_f64;
    let mut horizon = 0.0_f64;
    for step in steps {
        let mut begin = step.start;
        for m in step.approach.iter().chain(&step.behaviour) {
            let duration = m.duration.max(0.0);
            if let Some(f) = disks.iter().position(|d| d.robot == m.path.robot) {
                let length: f64 = m.path.segments.iter().map(Segment::length).sum();
                if duration > 0.0 {
                    speed = speed.max(length / duration);
                }
                horizon = horizon.max(begin + duration);
                followers[f].legs.push(Leg {
                    begin,
                    duration,
                    length,
                    segments: m.path.segments.clone(),
                    end: m.path.end.pose.position,
                });
            }
            begin += duration;
        }
    }
    for f in &mut followers {
        f.legs.sort_by(|a, b| a.begin.total_cmp(&b.begin));
    }
    let smallest = disks.iter().map(|d| d.radius).fold(f64::INFINITY, f64::min);
    let largest = disks.iter().map(|d| d.radius).fold(0.0, f64::max);
    let dt = if speed > 0.0 && smallest.is_finite() {
        (check.depth.max(1e-9) * smallest / speed).max(1e-9)
    } else {
        f64::INFINITY
    };
    let samples = if dt.is_finite() { (horizon / dt).ceil() } else { 0.0 };
    if samples + 1.0 > check.max_samples as f64 {
        return Err(OverlapError::TooManySamples {
            samples: samples + 1.0,
            horizon,
            step: dt,
            limit: check.max_samples,
        });
    }
    let mut open: BTreeMap<(usize, usize), Overlap> = BTreeMap::new();
    let mut found = Vec::new();
    let mut at = vec![Point2::origin(); disks.len()];
    let mut order: Vec<usize> = (0..disks.len()).collect();
    let mut seen = Vec::new();
    for k in 0..=samples as usize {
        let t = if dt.is_finite() { (k as f64 * dt).min(horizon) } else { 0.0 };
        for (p, f) in at.iter_mut().zip(&mut followers) {
            *p = f.at(t);
        }
        order.sort_by(|&a, &b| at[a].x.total_cmp(&at[b].x));
        seen.clear();
        for (i, &a) in order.iter().enumerate() {
            for &b in &order[i + 1..] {
                if at[b].x - at[a].x >= disks[a].radius + largest {
                    break;
                }
                let depth = disks[a].radius + disks[b].radius - (at[a] - at[b]).norm();
                // A billionth of a metre: the same point reached along other segments.
                if depth > 1e-9 {
                    seen.push(((a.min(b), a.max(b)), depth));
                }
            }
        }
        for &(pair, depth) in &seen {
            let o = open.entry(pair).or_insert(Overlap {
                robots: (disks[pair.0].robot, disks[pair.1].robot),
                from: t,
                to: t,
                depth,
                deepest_at: t,
            });
            o.to = t;
            if depth > o.depth {
                o.depth = depth;
                o.deepest_at = t;
            }
        }
        // Windows whose pair this instant saw apart are closed.
        let closed: Vec<(usize, usize)> =
            open.keys().filter(|p| !seen.iter().any(|(q, _)| q == *p)).copied().collect();
        for pair in closed {
            found.extend(open.remove(&pair));
        }
    }
    found.extend(open.into_values());
    found.sort_by(|a, b| {
        a.from.total_cmp(&b.from).then(a.robots.0.cmp(&b.robots.0)).then(a.robots.1.cmp(&b.robots.1))
    });
    Ok(found)
}

#[cfg(test)]
mod tests {
    use geo_planner::RobotState;
    use htn_core::Motion;
    use htn_core::task::{MethodDef, TaskBody, TaskDef};

    use super::*;

    static DRIVE: TaskDef =
        TaskDef { name: "drive", params: &[], body: TaskBody::Method(MethodDef { decompositions: &[] }) };

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    /// A step in which `robot` drives straight from `a` to `b` in `duration` s from `start`.
    fn drive(robot: u32, a: Point2<f64>, b: Point2<f64>, start: f64, duration: f64) -> Step<Trajectory> {
        let path = Trajectory {
            robot: Sym(robot),
            points: vec![a, b],
            segments: super::super::super::lines(&[a, b]),
            end: RobotState::at(b, 0.0),
        };
        let length = (b - a).norm();
        Step {
            def: &DRIVE,
            name: "drive",
            args: [Sym(robot)].into_iter().collect(),
            binding: [Sym(robot)].into_iter().collect(),
            cost: length,
            approach: Some(Motion { path, length, duration, cost: length }),
            behaviour: None,
            action_duration: 0.0,
            start,
            end: start + duration,
        }
    }

    fn disk(robot: u32, start: Point2<f64>) -> Disk {
        Disk { robot: Sym(robot), radius: 0.5, start }
    }

    /// Disks of 0.5 m at 1 m/s: a sample every 1% of 0.5 m / 1 m/s = 5 ms.
    const DT: f64 = 0.005;

    /// Asserts `o` is `robots` overlapping from just after `from` to just before `to`
    /// (the samples inside), deepest at `deepest_at` by `depth`.
    fn assert_window(
        o: &Overlap,
        robots: (u32, u32),
        (from, to): (f64, f64),
        (deepest_at, depth): (f64, f64),
    ) {
        assert_eq!(o.robots, (Sym(robots.0), Sym(robots.1)), "{o:?}");
        assert!(o.from >= from && o.from <= from + DT + 1e-9, "{o:?}");
        assert!(o.to <= to && o.to >= to - DT - 1e-9, "{o:?}");
        assert!((o.deepest_at - deepest_at).abs() <= DT / 2.0 + 1e-9, "{o:?}");
        assert!((o.depth - depth).abs() <= DT + 1e-9, "{o:?}");
    }

    /// Two robots cross in one aisle, y = 0: r0 from x 0 to 10 in 0-10 s, r1 from x 10
    /// to 0 in 2-12 s; their distance |12 - 2t| is under the 1 m of their radii from
    /// 5.5 s to 6.5 s, 0 at 6 s. r2 stands at (0, 0.8) for good: r0 leaves it
    /// (t^2 + 0.64 < 1 until 0.6 s) and r1 comes to stand by it ((12 - t)^2 + 0.64 < 1
    /// from 11.4 s to the end, 12 s, depth 1 - 0.8).
    #[test]
    fn a_crossing_in_an_aisle_and_a_robot_standing_in_the_way_are_found_with_their_times() {
        let steps =
            [drive(0, p(0.0, 0.0), p(10.0, 0.0), 0.0, 10.0), drive(1, p(10.0, 0.0), p(0.0, 0.0), 2.0, 10.0)];
        let disks = [disk(0, p(0.0, 0.0)), disk(1, p(10.0, 0.0)), disk(2, p(0.0, 0.8))];
        let found = overlaps(&steps, &disks, &OverlapCheck::default()).unwrap();
        assert_eq!(found.len(), 3, "{found:?}");
        // r0 and r2 overlap at the first sample already.
        assert_eq!((found[0].from, found[0].deepest_at), (0.0, 0.0));
        assert_window(&found[0], (0, 2), (0.0, 0.6), (0.0, 0.2));
        assert_window(&found[1], (0, 1), (5.5, 6.5), (6.0, 1.0));
        assert_eq!(found[2].to, 12.0, "seen at the last sample: {:?}", found[2]);
        assert_window(&found[2], (1, 2), (11.4, 12.0), (12.0, 0.2));
    }

    /// Two robots passing on lines 1 m apart, the sum of their radii: they touch at 5 s
    /// and never overlap.
    #[test]
    fn robots_that_only_touch_give_no_overlap() {
        let steps =
            [drive(0, p(0.0, 0.0), p(10.0, 0.0), 0.0, 10.0), drive(1, p(10.0, 1.0), p(0.0, 1.0), 0.0, 10.0)];
        let disks = [disk(0, p(0.0, 0.0)), disk(1, p(10.0, 1.0))];
        assert_eq!(overlaps(&steps, &disks, &OverlapCheck::default()), Ok(Vec::new()));
    }

    /// A plan too long for the limit is refused, saying how many samples it needed.
    #[test]
    fn a_check_over_its_sample_limit_is_refused() {
        let steps = [drive(0, p(0.0, 0.0), p(10.0, 0.0), 0.0, 10.0)];
        let disks = [disk(0, p(0.0, 0.0)), disk(1, p(0.0, 5.0))];
        let check = OverlapCheck { max_samples: 1000, ..OverlapCheck::default() };
        match overlaps(&steps, &disks, &check) {
            Err(OverlapError::TooManySamples { samples, limit: 1000, .. }) => assert_eq!(samples, 2001.0),
            other => panic!("{other:?}"),
        }
    }
}

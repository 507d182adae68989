//! The figures of the fleet example's table: what a plan's robots gain by acting in
//! parallel (the steps' durations one after the other against the makespan) and what
//! keeping them apart costs (waits, detours); and the count of robots that still
//! overlap ([`overlaps`]), checked on the plan as it would be driven.

use std::collections::BTreeSet;
use std::time::Duration;

use htn::geometric::meet::Tracks;
use htn::geometric::{GeometricPlanner, Trajectory};

use super::report::PlanReport;
use crate::cli;

/// The clearance, as a fraction of the smallest robot's radius, that the sampling of
/// [`overlaps`] is fine enough for: an overlap deeper than it at any instant shows at a
/// sample.
const SAMPLED_DEPTH: f64 = 0.05;

/// How many pairs of robots overlap (their disks closer than the sum of their radii) at
/// some time of the scheduled `steps`, each robot followed along its motions as it
/// would drive them (`geo`: the planner the motions came from, for the robots' disks
/// and starts). Time is sampled from 0 to the last motion's end finely enough that an
/// overlap deeper than [`SAMPLED_DEPTH`] of the smallest radius at any instant is seen;
/// at each sample the robots are swept in order of x, so a sample costs O(n log n)
/// for n robots spread apart, not n².
pub fn overlaps(steps: &[htn::Step<Trajectory>], geo: &GeometricPlanner) -> usize {
    let disks = geo.disks();
    let smallest = disks.iter().map(|d| d.radius).fold(f64::INFINITY, f64::min);
    if disks.len() < 2 || !smallest.is_finite() {
        return 0;
    }
    let widest = disks.iter().map(|d| d.radius).fold(0.0, f64::max);
    let tracks = Tracks::new(steps, &disks);
    let horizon = tracks.horizon();
    let dt = tracks.sampling(SAMPLED_DEPTH * smallest);
    let samples = if dt.is_finite() && dt > 0.0 { (horizon / dt).ceil() as usize } else { 0 };
    let mut met = BTreeSet::new();
    let mut at: Vec<nalgebra::Point2<f64>> = disks.iter().map(|d| d.start).collect();
    let mut order: Vec<usize> = (0..disks.len()).collect();
    for k in 0..=samples {
        let t = (k as f64 * dt).min(horizon);
        for (d, p) in at.iter_mut().enumerate() {
            *p = tracks.position(d, t);
        }
        order.sort_by(|&a, &b| at[a].x.total_cmp(&at[b].x));
        for (i, &a) in order.iter().enumerate() {
            for &b in &order[i + 1..] {
                if at[b].x - at[a].x >= 2.0 * widest {
                    break;
                }
                if (at[a] - at[b]).norm() < disks[a].radius + disks[b].radius - 1e-9 {
                    met.insert((a.min(b), a.max(b)));
                }
            }
        }
    }
    met.len()
}

/// One mission's figures, from its plan report.
#[derive(Clone, Debug, PartialEq)]
pub struct FleetFigures {
    /// Actions in the plan.
    pub steps: usize,
    /// When the last step ends, s.
    pub makespan: f64,
    /// The steps' durations (end minus start, waits excluded) added up, s: the makespan
    /// of the same steps done one after the other.
    pub sequential: f64,
    /// Seconds waited, every wait added up.
    pub waited: f64,
    /// How many waits.
    pub waits: usize,
    /// How many detours.
    pub detours: usize,
}

impl FleetFigures {
    /// The figures of `report`.
    pub fn of(report: &PlanReport) -> FleetFigures {
        FleetFigures {
            steps: report.steps.len(),
            makespan: report.totals.makespan,
            sequential: report.steps.iter().map(|s| s.time.end - s.time.start).sum(),
            waited: report.waits.iter().map(|w| w.seconds).sum(),
            waits: report.waits.len(),
            detours: report.detours.len(),
        }
    }

    /// The speed-up of acting in parallel: the sequential sum over the makespan (an empty
    /// plan's makespan counts as 1e-9 s, not a division by zero).
    pub fn speed_up(&self) -> f64 {
        self.sequential / self.makespan.max(1e-9)
    }

    /// The table row of a mission of `robots` robots and `tasks` tasks planned in
    /// `planning`: `| robots | tasks | steps | planning (ms) | makespan (s) | sequential
    /// sum (s) | sum / makespan | waits (s) | detours |`, one decimal each.
    pub fn row(&self, robots: usize, tasks: usize, planning: Duration) -> String {
        format!(
            "| {robots} | {tasks} | {} | {} | {} | {} | {} | {} in {} | {} |",
            self.steps,
            cli::fixed(planning.as_secs_f64() * 1e3, 1),
            cli::fixed(self.makespan, 1),
            cli::fixed(self.sequential, 1),
            cli::fixed(self.speed_up(), 1),
            cli::fixed(self.waited, 1),
            self.waits,
            self.detours
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::file;
    use crate::mission::report::{self, PlanReport, StepReport, StepTime, Totals, WaitReport};
    use htn::{Planner, SearchConfig};

    /// r0 at (2, 10) visits A at (16, 10) while r1 at (18, 10) visits B at (4, 10) (so
    /// allocated: each place's nearest robot is the other): head on along y = 10, both
    /// at 1 m/s, radius 0.5. Scheduled as planned (no wait), they meet (one pair
    /// overlapping); the resolved plan (waits, detours) has them apart (0).
    #[test]
    fn two_robots_head_on_overlap_until_resolved() {
        let text = r#"
name = "head on"
planner = "visibility"
[world]
bounds = { min = [0.0, 0.0], max = [20.0, 20.0] }
robots = [
  { name = "r0", radius = 0.5, max_speed = 1.0, start = { pose = { position = [2.0, 10.0], heading = 0.0 } } },
  { name = "r1", radius = 0.5, max_speed = 1.0, start = { pose = { position = [18.0, 10.0], heading = 3.14 } } },
]
places = [{ name = "A", shape = { point = [16.0, 10.0] } }, { name = "B", shape = { point = [4.0, 10.0] } }]
[mission]
facts = [["on_duty", "r0"], ["on_duty", "r1"]]
tasks = [["visit_at", "A"], ["visit_at", "B"]]
"#;
        let mission = file::parse_from(text, "<head on>").unwrap();
        let objects = &mission.problem.objects;
        let mut allocation = htn::Allocation::new();
        for (task, robot) in mission.problem.tasks.tasks().into_iter().zip(["r0", "r1"]) {
            allocation.assign(task, objects.get(robot).unwrap());
        }
        let config = SearchConfig::first_plan().with_allocation(allocation);
        let geo = GeometricPlanner::new(mission.geo_planner(), &mission.problem).unwrap();
        let start = geo.initial();
        let mut planner =
            Planner::for_domain(geo, &crate::mission::domain::DOMAIN).unwrap().with_config(config.clone());
        let solution = planner.plan(&mission.problem, start).unwrap();
        let robots: Vec<&str> =
            solution.plan.steps.iter().map(|s| mission.problem.objects.name(s.args[0])).collect();
        assert_eq!(robots, ["r0", "r1"], "each robot to the place ahead of it");
        assert_eq!(overlaps(&solution.plan.steps, &planner.path_planner), 1);
        let resolved = report::plan_with(
            &mission,
            GeometricPlanner::new(mission.geo_planner(), &mission.problem).unwrap(),
            config,
        )
        .unwrap()
        .unwrap();
        assert!(resolved.meeting.is_none());
        let r = &resolved.report;
        assert!(!r.waits.is_empty() || !r.detours.is_empty(), "kept apart by a wait or a detour");
        assert_eq!(overlaps(&resolved.plan.steps, &resolved.geo), 0);
    }

    fn step(step: usize, robot: &str, start: f64, end: f64) -> StepReport {
        StepReport {
            step,
            action: "photo".into(),
            args: vec![robot.into()],
            robot: Some(robot.into()),
            start: None,
            approach: None,
            attitude: None,
            behaviour: None,
            end: None,
            cost: 1.0,
            time: StepTime { start, end },
            segments: Vec::new(),
            samples: Vec::new(),
        }
    }

    /// Two robots: r0 works 0-10 s and 10-16 s; r1 waits 2 s for r0, then works 2-12 s.
    /// One after the other the steps take 10 + 6 + 10 = 26 s; in parallel the last ends at
    /// 16 s: 26 / 16 = 1.625, printed 1.6.
    fn two_robots_one_wait() -> PlanReport {
        PlanReport {
            mission: "two".into(),
            steps: vec![step(1, "r0", 0.0, 10.0), step(2, "r1", 2.0, 12.0), step(3, "r0", 10.0, 16.0)],
            totals: Totals { actions: 3, length: 0.0, duration: 26.0, cost: 3.0, makespan: 16.0 },
            waits: vec![WaitReport { step: 2, robot: "r1".into(), other: "r0".into(), seconds: 2.0 }],
            detours: Vec::new(),
        }
    }

    #[test]
    fn two_robots_with_one_wait_give_their_sum_speed_up_and_wait() {
        let f = FleetFigures::of(&two_robots_one_wait());
        assert_eq!(
            f,
            FleetFigures { steps: 3, makespan: 16.0, sequential: 26.0, waited: 2.0, waits: 1, detours: 0 }
        );
        assert_eq!(f.speed_up(), 1.625);
        assert_eq!(
            f.row(2, 3, Duration::from_micros(12_340)),
            "| 2 | 3 | 3 | 12.3 | 16.0 | 26.0 | 1.6 | 2.0 in 1 | 0 |"
        );
    }

    #[test]
    fn an_empty_plan_has_no_speed_up_and_no_division_by_zero() {
        let mut r = two_robots_one_wait();
        r.steps.clear();
        r.waits.clear();
        r.totals.makespan = 0.0;
        let f = FleetFigures::of(&r);
        assert_eq!(f.speed_up(), 0.0);
        assert_eq!(f.row(1, 0, Duration::ZERO), "| 1 | 0 | 0 | 0.0 | 0.0 | 0.0 | 0.0 | 0.0 in 0 | 0 |");
    }
}

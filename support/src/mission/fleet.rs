//! The figures of the fleet example's table: what a plan's robots gain by acting in
//! parallel (the steps' durations one after the other against the makespan) and what
//! keeping them apart costs (waits, detours).

use std::time::Duration;

use super::report::PlanReport;
use crate::cli;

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
    use crate::mission::report::{PlanReport, StepReport, StepTime, Totals, WaitReport};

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

//! The scenario simulator: a client of the [`Executive`] that plays every robot on the
//! schedule, all at once, and plays a scenario's events as observations and reports.

use crate::executive::{Executive, Observation, Report, Reported, Revised, Status, StepId};
use crate::{Event, ExecuteError, Executor, Run, Scenario, Stopped};

/// A step the simulated robots are driving.
struct Flight {
    step: StepId,
    robot: String,
    end: f64,
}

impl Executor<'_> {
    /// Runs the plan to its end on the [`Executive`], every robot driving its steps as
    /// the schedule says (several at once), `scenario`'s timed events observed when they
    /// come and its failures reported when their actions run; each is watched and
    /// repaired. Bounded: a number of moments linear in the steps and events.
    pub fn run(self, scenario: &Scenario) -> Result<Run, ExecuteError> {
        let compare = self.compare;
        let steps = self.plan.steps.len();
        let mut exec = Executive::from_executor(self);
        exec.compare(compare);
        let mut timed: Vec<&Event> = scenario.events.iter().filter(|e| e.time().is_some()).collect();
        timed.sort_by(|a, b| a.time().unwrap_or(0.0).total_cmp(&b.time().unwrap_or(0.0)));
        let mut timed = timed.into_iter().peekable();
        let mut fails: Vec<&Event> = scenario.events.iter().filter(|e| e.time().is_none()).collect();
        let mut flights: Vec<Flight> = Vec::new();
        let mut now = 0.0_f64;
        let mut stopped = None;
        let budget = (scenario.events.len() + 1) * (steps + 8) * 8;
        'moments: for _ in 0..budget {
            // At a moment: the steps ending then are done (below, when the moment was
            // chosen), then its events happen, then what may start starts.
            while let Some(event) = timed.next_if(|e| e.time().is_some_and(|t| t <= now)) {
                let Some(observation) = Observation::from_event(event) else { continue };
                let revised = exec.observe(now, &observation).map_err(|e| refused(&event.describe(), e))?;
                if let Revised::Failed { .. } = revised {
                    stopped = Some(event.describe());
                    break 'moments;
                }
            }
            for d in exec.dispatch(now).map_err(|e| refused(&format!("dispatch at {now} s"), e))? {
                let started = Report {
                    robot: d.robot.clone(),
                    step: d.step,
                    status: Reported::Started,
                    effects: false,
                    time: now,
                    pose: None,
                };
                exec.report(&started).map_err(|e| refused(&d.action, e))?;
                let fail =
                    fails.iter().position(|f| matches!(f, Event::Fail { action, .. } if *action == d.action));
                let in_place = fail.is_some_and(|i| matches!(fails[i], Event::Fail { effects: true, .. }));
                if in_place {
                    // The result was obtained, the robot never moved: it fails at once.
                    let event = fails.remove(fail.unwrap_or(0));
                    let report = Report { status: Reported::Failed, effects: true, ..started };
                    let revised = exec.report(&report).map_err(|e| refused(&d.action, e))?;
                    if let Some(Revised::Failed { .. }) = revised {
                        stopped = Some(event.describe());
                        break 'moments;
                    }
                    continue;
                }
                flights.push(Flight { step: d.step, robot: d.robot, end: d.end });
            }
            // A step an observation stopped is no longer driven; one a delay slowed ends later.
            flights.retain_mut(|f| match exec.step(f.step) {
                Some(v) if v.status.in_flight() => {
                    f.end = v.end;
                    true
                }
                _ => false,
            });
            let landing = flights.iter().enumerate().min_by(|a, b| a.1.end.total_cmp(&b.1.end));
            let event_t = timed.peek().and_then(|e| e.time());
            let revised = match (landing, event_t) {
                (Some((i, f)), t) if t.is_none_or(|t| f.end <= t) => {
                    now = now.max(f.end);
                    let f = flights.swap_remove(i);
                    let action = exec.step(f.step).map(|v| v.action).unwrap_or_default();
                    let fail =
                        fails.iter().position(|e| matches!(e, Event::Fail { action: a, .. } if *a == action));
                    let event = fail.map(|i| fails.remove(i));
                    let status = if event.is_some() { Reported::Failed } else { Reported::Done };
                    let report = Report {
                        robot: f.robot,
                        step: f.step,
                        status,
                        effects: false,
                        time: now,
                        pose: None,
                    };
                    let revised = exec.report(&report).map_err(|e| refused(&action, e))?;
                    revised.map(|r| (r, event.map(Event::describe).unwrap_or(action)))
                }
                (_, Some(t)) => {
                    // Its events happen at the top of the next moment.
                    now = now.max(t);
                    None
                }
                _ => {
                    // Nothing in flight and no event: the next scheduled start, if any.
                    let next = exec
                        .steps()
                        .iter()
                        .filter(|v| v.status == Status::Pending && v.start > now)
                        .map(|v| v.start)
                        .min_by(f64::total_cmp);
                    match next {
                        Some(t) => now = t,
                        None => break,
                    }
                    None
                }
            };
            if let Some((Revised::Failed { .. }, event)) = revised {
                stopped = Some(event);
                break;
            }
        }
        // Robots finish the steps they are driving when the mission stops.
        flights.sort_by(|a, b| a.end.total_cmp(&b.end));
        for f in flights {
            now = now.max(f.end);
            let done = Report {
                robot: f.robot,
                step: f.step,
                status: Reported::Done,
                effects: false,
                time: now,
                pose: None,
            };
            exec.report(&done).map_err(|e| refused("a step in flight", e))?;
        }
        let (ex, repairs) = exec.into_parts();
        let stopped = stopped.map(|event| Stopped {
            event,
            reason: repairs.last().map(|r| r.explanation.clone()).unwrap_or_default(),
        });
        Ok(ex.finish(repairs, stopped))
    }
}

/// The executive refused what the simulator played (an event naming an unknown robot...).
fn refused(what: &str, e: crate::executive::ExecutiveError) -> ExecuteError {
    ExecuteError::Unknown { event: what.to_owned(), message: e.to_string() }
}

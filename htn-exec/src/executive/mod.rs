//! The live executive: the plan inside a robot stack's control loop.
//!
//! One [`Executive`] per mission holds the domain, the world as observed, the plan with
//! its decomposition tree and schedule, and a clock the caller moves (never the wall
//! clock, so a run is testable and replayable). The caller asks what to start at time
//! `t` ([`Executive::dispatch`]): the steps whose scheduled start has come and whose
//! predecessors are done, any number of robots at once, one step per robot. It reports
//! what its robots did ([`Executive::report`]) and what they saw
//! ([`Executive::observe`]); after each change the monitor checks the rest of the plan,
//! the repair mends the smallest broken subtree (replanning the rest as the fallback)
//! and a numbered [`Revision`] says which steps were kept, removed and added.
//!
//! A revision never changes what ran: steps done, and steps in flight, form the plan's
//! committed prefix, and the repair starts from the state and poses they reach (a step in
//! flight is taken to succeed until its robot says otherwise). A step in flight goes on
//! unless an observation blocks the rest of its motion, in which case its robot is taken
//! to stop where it is and the step is planned again from there.
//!
//! ```
//! # extern crate htn_core as htn; // the macros name the runtime `::htn::__private`
//! use geo_planner::{Pose, Robot, World};
//! use htn_core::prelude::*;
//! use htn_exec::Mission;
//! use htn_exec::executive::{Executive, Report, Reported};
//! use nalgebra::Point2;
//!
//! htn_macros::domain! {
//!     name: "rounds",
//!     types: { Rover: robot, Spot: place },
//!     predicates: { seen(Spot) },
//!     tasks: [look],
//! }
//! htn_macros::operator! {
//!     pub look(r: Rover, s: Spot) { attitude: [reach(r, s)], add: [seen(s)] }
//! }
//!
//! let mut b = ProblemBuilder::new(&SCHEMA)?;
//! let r1 = b.add_object::<Rover>("r1")?;
//! let a = b.add_object::<Spot>("A")?;
//! b.add_task(look(r1, a))?;
//! let p = Point2::new;
//! let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
//!     .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
//!     .objective("A", p(30.0, 50.0))
//!     .build()?;
//! let mission = Mission { domain: &DOMAIN, problem: b.build(), world, config: SearchConfig::default() };
//!
//! let mut exec = Executive::new(&mission)?;
//! let go = exec.dispatch(0.0)?;
//! assert_eq!(go.len(), 1);
//! assert_eq!(go[0].action, "(look r1 A)");
//! let report = |status, time| Report { robot: "r1".into(), step: go[0].step, status, effects: false, time, pose: None };
//! exec.report(&report(Reported::Started, 0.0))?;
//! exec.report(&report(Reported::Done, go[0].end))?;
//! assert!(exec.finished().is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod commit;
mod depend;
mod dispatch;
mod error;
mod feedback;
mod observe;
mod revise;
mod step;
mod view;

use std::time::Duration;

use htn_core::{Step, Sym, TaskBody};
use htn_geo::geometric::Trajectory;

use super::{ExecuteError, Executor, Mission, Repair};

pub use dispatch::Dispatch;
pub use error::ExecutiveError;
pub use feedback::{Report, Reported};
pub use observe::Observation;
pub use revise::{Finished, Revised, Revision};
pub use step::{RobotView, Status, StepId, StepView};
pub use view::PlannedStep;

/// Slack on scheduled times (s): a step due at 10 is dispatched at 10 - 1e-6.
const EPS: f64 = 1e-6;

/// The id of a pending step until the revision that follows names it.
const UNNAMED: StepId = StepId(u64::MAX);

/// Where one step of the plan is in its life (parallel to the plan's steps).
#[derive(Clone, Copy, Debug)]
struct Slot {
    id: StepId,
    status: Status,
    /// When it was dispatched.
    start: Option<f64>,
    /// When it was reported done (or failed).
    end: Option<f64>,
    /// While in flight: when it is expected to end.
    due: Option<f64>,
    /// Its robot's pose before it was dispatched.
    before: Option<geo_planner::RobotState>,
}

/// The live executive of one mission (see the [module](self)).
pub struct Executive<'a> {
    ex: Executor<'a>,
    /// Parallel to `ex.plan.steps`; `ex.plan.steps[..ex.done]` is the committed prefix
    /// (done, in flight, or failed after their effects), the rest is pending.
    slots: Vec<Slot>,
    /// Steps that failed (or were stopped) without their effects and left the plan.
    dropped: Vec<StepView>,
    next_id: u64,
    time: f64,
    revision: u64,
    /// How far (m) a reported pose may be from the planned one before the rest of the
    /// plan is checked from it.
    tolerance: f64,
    stopped: Option<String>,
    repairs: Vec<Repair>,
    /// How many of the latest repairs `repairs` keeps.
    repairs_kept: usize,
    /// The steps each step waits for ([`Executive::depend`]).
    preds: std::collections::HashMap<StepId, Vec<StepId>>,
}

impl<'a> Executive<'a> {
    /// Plans `mission` and stands at its start, revision 0, time 0.
    pub fn new(mission: &'a Mission<'a>) -> Result<Self, ExecuteError> {
        Ok(Self::from_executor(Executor::new(mission)?))
    }

    /// The executive of `ex`'s plan, from `ex`'s state (nothing of it executed yet).
    pub fn from_executor(ex: Executor<'a>) -> Self {
        let n = ex.plan.steps.len();
        let slots = (0..n)
            .map(|i| Slot {
                id: StepId(i as u64),
                status: Status::Pending,
                start: None,
                end: None,
                due: None,
                before: None,
            })
            .collect();
        let mut exec = Self {
            ex,
            slots,
            dropped: Vec::new(),
            next_id: n as u64,
            time: 0.0,
            revision: 0,
            tolerance: 0.5,
            stopped: None,
            repairs: Vec::new(),
            repairs_kept: usize::MAX,
            preds: std::collections::HashMap::new(),
        };
        exec.depend();
        exec
    }

    /// The same with a pose tolerance of `metres` (default 0.5).
    pub fn with_tolerance(mut self, metres: f64) -> Self {
        self.tolerance = metres;
        self
    }

    /// The same with each repair's searches bounded by `budget` (default: the mission's
    /// own search limits).
    pub fn with_budget(mut self, budget: Duration) -> Self {
        self.ex.budget = Some(budget);
        self
    }

    /// The same keeping only the latest `n` repair records ([`Executive::repairs`]; at
    /// least one): what a long-running server needs, whose revisions are journaled and
    /// pushed, not read back. By default every one is kept, as a simulation's
    /// [`Run`](crate::Run) reports them all.
    pub fn with_repairs_kept(mut self, n: usize) -> Self {
        self.repairs_kept = n.max(1);
        self.keep_latest_repairs();
        self
    }

    /// Drops the oldest repair records beyond [`Executive::with_repairs_kept`]'s count.
    pub(super) fn keep_latest_repairs(&mut self) {
        let over = self.repairs.len().saturating_sub(self.repairs_kept);
        self.repairs.drain(..over);
    }

    /// Also replans from scratch at each revision, timed, for comparison
    /// ([`Repair::replan`]).
    pub fn compare(&mut self, on: bool) {
        self.ex.compare = on;
    }

    /// The clock: the latest time given (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The latest revision's number (0: the plan as first made).
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The model underneath: world, state, poses, plan (committed prefix first).
    pub fn executor(&self) -> &Executor<'a> {
        &self.ex
    }

    /// The repairs so far, one per revision, oldest first (the latest ones only, past
    /// [`Executive::with_repairs_kept`]'s count).
    pub fn repairs(&self) -> &[Repair] {
        &self.repairs
    }

    /// The model and every repair, for the simulator's [`Run`](crate::Run).
    pub(crate) fn into_parts(self) -> (Executor<'a>, Vec<Repair>) {
        let mut ex = self.ex;
        ex.clock = self.time;
        (ex, self.repairs)
    }

    /// Why the mission stopped, if it did (no plan mends it).
    pub fn stopped(&self) -> Option<&str> {
        self.stopped.as_deref()
    }

    /// Every step: the plan's, in plan order (committed first), then those that failed
    /// and left it.
    pub fn steps(&self) -> Vec<StepView> {
        let mut out: Vec<StepView> =
            self.ex.plan.steps.iter().zip(&self.slots).map(|(s, slot)| self.view(s, slot)).collect();
        out.extend(self.dropped.iter().cloned());
        out
    }

    /// The step with id `id`, if the plan has it.
    pub fn step(&self, id: StepId) -> Option<StepView> {
        self.steps().into_iter().find(|v| v.step == id)
    }

    /// The robots and their poses (once their steps in flight are done).
    pub fn robots(&self) -> Vec<RobotView> {
        let objects = &self.ex.mission().problem.objects;
        self.ex
            .world
            .robots()
            .iter()
            .filter_map(|r| {
                let i = self.ex.geo.robot_index(objects.get(&r.name)?)?;
                let p = self.ex.poses.get(i)?.pose;
                Some(RobotView { name: r.name.clone(), pose: [p.position.x, p.position.y, p.heading] })
            })
            .collect()
    }

    fn view(&self, s: &Step<Trajectory>, slot: &Slot) -> StepView {
        let start = slot.start.unwrap_or(s.start);
        let end = slot.end.or(slot.due).unwrap_or(start + (s.end - s.start));
        StepView {
            step: slot.id,
            robot: self.robot_of(s).map(|r| self.ex.mission().problem.objects.name(r).to_owned()),
            action: self.ex.name(s),
            status: slot.status,
            start,
            end,
        }
    }

    /// The robot that acts in `step`: its operator's agent, else its first argument that
    /// is a robot (a calibration names its robot without moving it).
    fn robot_of(&self, step: &Step<Trajectory>) -> Option<Sym> {
        let agent = match &step.def.body {
            TaskBody::Operator(op) => op.agent.and_then(|a| step.binding.get(a).copied()),
            TaskBody::Method(_) => None,
        };
        agent.or_else(|| step.args.iter().copied().find(|&a| self.ex.geo.robot_index(a).is_some()))
    }

    /// Refuses a time before the clock (or not a time), else moves the clock to it.
    fn advance(&mut self, time: f64) -> Result<(), ExecutiveError> {
        self.check_time(time)?;
        self.time = time;
        Ok(())
    }

    /// Refuses a time before the clock, or not a time.
    fn check_time(&self, time: f64) -> Result<(), ExecutiveError> {
        if !(time.is_finite() && time >= 0.0) {
            return Err(ExecutiveError::BadTime(time));
        }
        if time < self.time {
            return Err(ExecutiveError::TimeBack { got: time, now: self.time });
        }
        Ok(())
    }

    /// `robot`'s index in the poses, or an error listing the robots.
    fn robot_index(&self, robot: &str) -> Result<usize, ExecutiveError> {
        let objects = &self.ex.mission().problem.objects;
        objects.get(robot).and_then(|s| self.ex.geo.robot_index(s)).ok_or_else(|| {
            let names: Vec<&str> = self.ex.world.robots().iter().map(|r| r.name.as_str()).collect();
            let hint = htn_lang::did_you_mean::closest(robot, names.iter().copied())
                .map(|h| format!("; did you mean `{h}`?"))
                .unwrap_or_default();
            let known = names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
            ExecutiveError::UnknownRobot { name: robot.to_owned(), known, hint }
        })
    }
}

#[cfg(test)]
mod tests;

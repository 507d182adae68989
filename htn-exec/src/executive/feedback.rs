//! Feedback: a robot says its step started, is done, or failed; with its pose.

use geo_planner::RobotState;
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use super::commit::end_pose;
use super::{Executive, ExecutiveError, Revised, Status, StepId};
use crate::{Executed, Ran};

/// What a robot says of its step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reported {
    /// It started.
    Started,
    /// It is done: its motions driven, its effects obtained.
    Done,
    /// It failed: with its effects (`effects`: the result was obtained, the robot did not
    /// move), or without (the result is missing: the step is planned again).
    Failed,
}

impl Reported {
    fn name(self) -> &'static str {
        match self {
            Reported::Started => "started",
            Reported::Done => "done",
            Reported::Failed => "failed",
        }
    }
}

/// One report from a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The robot.
    pub robot: String,
    /// Its step.
    pub step: StepId,
    /// What happened.
    pub status: Reported,
    /// For a failure: whether its effects happened.
    pub effects: bool,
    /// When (s).
    pub time: f64,
    /// Where the robot is, `[x, y, heading]`, if it says.
    pub pose: Option<[f64; 3]>,
}

impl Executive<'_> {
    /// Applies `report`. A start or an on-plan end changes no plan (`None`); a failure,
    /// or an end further than the tolerance from where the plan leaves the robot, is
    /// followed by the monitor and the repair, and a new revision. Once the mission has
    /// stopped, the steps still in flight are reported as ever (what ran is kept), with
    /// no revision.
    pub fn report(&mut self, report: &Report) -> Result<Option<Revised>, ExecutiveError> {
        // A step no robot acts in is reported by robot "".
        let robot = if report.robot.is_empty() { None } else { Some(self.robot_index(&report.robot)?) };
        if let Some(pose) = report.pose
            && pose.iter().any(|v| !v.is_finite())
        {
            return Err(ExecutiveError::Observation(format!("pose {pose:?} must be three finite numbers")));
        }
        let Some(k) = self.slots.iter().position(|s| s.id == report.step) else {
            return Err(match self.dropped.iter().find(|v| v.step == report.step) {
                Some(_) => self.out_of_order(report, Status::Failed),
                None => ExecutiveError::UnknownStep(report.step),
            });
        };
        let step = self.ex.plan.steps[k].clone();
        let owner = self.robot_of(&step).map(|r| self.ex.mission().problem.objects.name(r).to_owned());
        if owner.as_deref().unwrap_or("") != report.robot {
            return Err(ExecutiveError::NotItsStep {
                step: report.step,
                owner: owner.unwrap_or_else(|| "no robot".to_owned()),
                robot: report.robot.clone(),
            });
        }
        let was = self.slots[k].status;
        let allowed = match report.status {
            Reported::Started => was == Status::Dispatched,
            Reported::Done => was == Status::Started,
            Reported::Failed => was.in_flight(),
        };
        if !allowed {
            return Err(self.out_of_order(report, was));
        }
        // Checked last: a refused report leaves the clock where it was.
        self.advance(report.time)?;
        let pose = report.pose.map(|[x, y, h]| RobotState::at(Point2::new(x, y), h));
        let action = self.ex.name(&step);
        let start = self.slots[k].start.unwrap_or(self.time);
        match (report.status, report.effects) {
            (Reported::Started, _) => {
                self.slots[k].status = Status::Started;
                Ok(None)
            }
            (Reported::Done, _) => {
                self.slots[k].status = Status::Done;
                self.slots[k].end = Some(self.time);
                self.ex.executed.push(Executed {
                    action: action.clone(),
                    start,
                    end: self.time,
                    ran: Ran::Done,
                });
                let planned = robot.and_then(|i| end_pose(&step).or(self.ex.poses.get(i).copied()));
                match (robot, pose, planned) {
                    (Some(i), Some(p), Some(planned))
                        if (p.pose.position - planned.pose.position).norm() > self.tolerance =>
                    {
                        self.ex.poses[i] = p;
                        let d = (p.pose.position - planned.pose.position).norm();
                        Ok(Some(self.revise(
                            &format!("{} ended {action} {d:.2} m off the plan", report.robot),
                            vec![],
                        )))
                    }
                    _ => Ok(None),
                }
            }
            (Reported::Failed, false) => {
                // Its motions were driven (or stopped where the robot says): no effects.
                let now = robot.and_then(|i| self.ex.poses.get(i).copied());
                let at = pose.or_else(|| end_pose(&step)).or(now);
                let gone = self.uncommit(k, at, Ran::Failed);
                Ok(Some(self.revise(&format!("{action} failed"), vec![gone])))
            }
            (Reported::Failed, true) => {
                self.slots[k].status = Status::Failed;
                self.slots[k].end = Some(self.time);
                if let Some(i) = robot
                    && let Some(at) = pose.or(self.slots[k].before)
                {
                    self.ex.poses[i] = at;
                }
                self.ex.executed.push(Executed {
                    action: action.clone(),
                    start,
                    end: self.time,
                    ran: Ran::FailedInPlace,
                });
                Ok(Some(self.revise(&format!("{action} failed after its effects"), vec![])))
            }
        }
    }

    fn out_of_order(&self, report: &Report, was: Status) -> ExecutiveError {
        let expected = match was {
            Status::Pending => "nothing: it was never dispatched",
            Status::Dispatched => "started, or failed",
            Status::Started => "done, or failed",
            Status::Done | Status::Failed => "nothing: it is over",
        };
        ExecutiveError::OutOfOrder { step: report.step, was, got: report.status.name(), expected }
    }
}

//! Observations: what the robots see (an obstacle, a closed zone, a slower robot) and
//! what the operators say (a new goal, a goal cancelled).

use htn_core::{Step, Sym, Task, TreeChild};
use htn_geo::geometric::Trajectory;
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use super::{Executive, ExecutiveError, Revised, StepId};
use crate::{Event, Ran};

/// One observation, written as a scenario's `[[event]]` is, without its time (the
/// observation's own) and with `cancel` beside the scenario's kinds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Observation {
    /// A polygonal obstacle is seen (a rock not on the map).
    Obstacle {
        /// Its name, for explanations.
        name: String,
        /// Its boundary, not closed.
        vertices: Vec<[f64; 2]>,
    },
    /// A zone is closed: no robot may enter the polygon.
    Forbid {
        /// The zone's name.
        name: String,
        /// Its boundary.
        vertices: Vec<[f64; 2]>,
    },
    /// `robot` is `factor` times slower from now (2: half its speed).
    Delay {
        /// The robot.
        robot: String,
        /// How many times slower, at least 1.
        factor: f64,
    },
    /// A new task: `["photo_at", "D"]`.
    Goal {
        /// The task's name, then its arguments.
        task: Vec<String>,
        /// What it is worth beside the other new tasks (default 1): when not all of them
        /// fit, the least worth is dropped first.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        utility: Option<f64>,
    },
    /// A task of the mission is no longer wanted: its steps not yet dispatched go.
    Cancel {
        /// The task's name, then its arguments, as in the mission.
        task: Vec<String>,
    },
}

impl Observation {
    /// The scenario event it is at time `t` (`None` for a cancellation).
    pub fn event(&self, t: f64) -> Option<Event> {
        Some(match self.clone() {
            Observation::Obstacle { name, vertices } => Event::Obstacle { t, name, vertices },
            Observation::Forbid { name, vertices } => Event::Forbid { t, name, vertices },
            Observation::Delay { robot, factor } => Event::Delay { t, robot, factor },
            Observation::Goal { task, utility } => Event::Goal { t, task, utility },
            Observation::Cancel { .. } => return None,
        })
    }

    /// The observation a scenario's timed event is (`None` for a failure: a report).
    pub fn from_event(event: &Event) -> Option<Self> {
        Some(match event.clone() {
            Event::Obstacle { name, vertices, .. } => Observation::Obstacle { name, vertices },
            Event::Forbid { name, vertices, .. } => Observation::Forbid { name, vertices },
            Event::Delay { robot, factor, .. } => Observation::Delay { robot, factor },
            Event::Goal { task, utility, .. } => Observation::Goal { task, utility },
            Event::Fail { .. } => return None,
        })
    }

    /// Checks the values (as a scenario file's are checked).
    fn check(&self) -> Result<(), ExecutiveError> {
        let bad = |m: &str| Err(ExecutiveError::Observation(m.to_owned()));
        match self {
            Observation::Obstacle { vertices, .. } | Observation::Forbid { vertices, .. }
                if vertices.len() < 3 || vertices.iter().flatten().any(|v| !v.is_finite()) =>
            {
                bad("`vertices` needs at least 3 finite points: [[x, y], [x, y], [x, y]]")
            }
            Observation::Delay { factor, .. } if !(factor.is_finite() && *factor >= 1.0) => {
                bad("`factor` must be 1 or more (2: half speed)")
            }
            Observation::Goal { task, .. } | Observation::Cancel { task } if task.is_empty() => {
                bad("`task` needs a name: [\"photo_at\", \"D\"]")
            }
            Observation::Goal { utility: Some(u), .. } if !(u.is_finite() && *u >= 0.0) => {
                bad("`utility` must be a number, 0 or more (default 1)")
            }
            _ => Ok(()),
        }
    }
}

impl Executive<'_> {
    /// Applies `observation` at `time`, then monitors and mends the plan: the new
    /// revision, or the reason nothing mends it. A refused observation changes nothing.
    pub fn observe(&mut self, time: f64, observation: &Observation) -> Result<Revised, ExecutiveError> {
        if let Some(why) = &self.stopped {
            return Err(ExecutiveError::Stopped(why.clone()));
        }
        observation.check()?;
        if let Observation::Delay { robot, .. } = observation {
            self.robot_index(robot)?;
        }
        self.check_time(time)?;
        let Some(event) = observation.event(time) else {
            let Observation::Cancel { task } = observation else { return Err(ExecutiveError::BadTime(time)) };
            let goal = Event::Goal { t: time, task: task.clone(), utility: None };
            let task = self.ex.goal_task(&goal, task).map_err(observation_error)?;
            let gone = self.cancel(&task)?;
            self.time = time;
            let name = task.display(&self.ex.mission().problem.objects).to_string();
            return Ok(self.revise(&format!("{name} cancelled at {time} s"), gone));
        };
        if let Event::Goal { task, .. } = &event {
            self.ex.goal_task(&event, task).map_err(observation_error)?;
        }
        self.ex.apply(&event).map_err(observation_error)?;
        self.time = time;
        let stopped = match &event {
            Event::Obstacle { .. } | Event::Forbid { .. } => self.interrupt(),
            Event::Delay { robot, factor, .. } => {
                self.slow_down(robot, *factor);
                Vec::new()
            }
            _ => Vec::new(),
        };
        Ok(self.revise(&event.describe(), stopped))
    }

    /// Stops the steps in flight whose rest of motion the world now blocks: each robot
    /// stays where it is at the clock, and its step is planned again from there.
    fn interrupt(&mut self) -> Vec<(StepId, Option<Sym>)> {
        let mut stopped = Vec::new();
        for k in (0..self.ex.done).rev() {
            if !self.slots[k].status.in_flight() {
                continue;
            }
            let step = &self.ex.plan.steps[k];
            let dt = self.time - self.slots[k].start.unwrap_or(self.time);
            let Some((robot, at, rest)) = where_at(step, dt) else { continue };
            let name = self.ex.mission().problem.objects.name(robot).to_owned();
            let Ok(graph) = self.ex.geo.geo.graph_for(&name) else { continue };
            let mut pts = vec![at.pose.position];
            pts.extend(rest);

            if pts.windows(2).any(|w| !graph.segment_free(&w[0], &w[1])) {
                stopped.push(self.uncommit(k, Some(at), Ran::Interrupted));
            }
        }
        stopped
    }

    /// `robot`'s step in flight drives what is left of it `factor` times slower: it is
    /// expected to end that much later; its pending steps' motions, where the repair
    /// keeps them, take `factor` times longer (those it asks again are planned at the
    /// new speed).
    fn slow_down(&mut self, robot: &str, factor: f64) {
        let sym = self.ex.mission().problem.objects.get(robot);
        for k in self.ex.done..self.ex.plan.steps.len() {
            if sym.is_some() && self.robot_of(&self.ex.plan.steps[k]) == sym {
                let step = &mut self.ex.plan.steps[k];
                for m in step.approach.iter_mut().chain(step.behaviour.iter_mut()) {
                    m.duration *= factor;
                }
            }
        }
        for k in 0..self.ex.done {
            let slot = self.slots[k];
            if slot.status.in_flight()
                && sym.is_some()
                && self.robot_of(&self.ex.plan.steps[k]) == sym
                && let Some(due) = slot.due
            {
                self.slots[k].due = Some(self.time + (due - self.time).max(0.0) * factor);
            }
        }
    }

    /// Drops `task` from the goals and its steps not yet dispatched from the plan (their
    /// ids and robots returned).
    fn cancel(&mut self, task: &Task) -> Result<Vec<(StepId, Option<Sym>)>, ExecutiveError> {
        let Some(g) = self.ex.goals.iter().position(|t| t == task) else {
            let objects = &self.ex.mission().problem.objects;
            let known: Vec<String> =
                self.ex.goals.iter().map(|t| format!("{}", t.display(objects))).collect();
            return Err(ExecutiveError::Observation(format!(
                "task {} is not a goal of the mission: the goals are {}",
                task.display(objects),
                known.join(", ")
            )));
        };
        self.ex.goals.remove(g);
        let plan = &self.ex.plan;
        let root = plan.tree.iter().position(|c| match c {
            TreeChild::Node(n) => n.task == *task,
            TreeChild::Step(i) => {
                let s = &plan.steps[*i];
                std::ptr::eq(s.def, task.def) && s.args == task.args
            }
        });
        let Some(root) = root else { return Ok(Vec::new()) };
        let done = self.ex.done;
        let mut drop: Vec<usize> =
            crate::repair::steps(&plan.tree[root]).into_iter().filter(|&i| i >= done).collect();
        drop.sort_unstable();
        let gone = drop.iter().map(|&i| (self.slots[i].id, self.robot_of(&self.ex.plan.steps[i]))).collect();
        let keep: Vec<usize> = (0..plan.steps.len()).filter(|i| drop.binary_search(i).is_err()).collect();
        let map = |i: usize| keep.binary_search(&i).ok();
        self.ex.plan.tree = crate::repair::rebuild(&self.ex.plan.tree, &map, None, &[]);
        let kept = |k: &mut usize| {
            *k += 1;
            drop.binary_search(&(*k - 1)).is_err()
        };
        let mut k = 0;
        self.ex.plan.steps.retain(|_| kept(&mut k));
        let mut k = 0;
        self.slots.retain(|_| kept(&mut k));
        Ok(gone)
    }
}

fn observation_error(e: crate::ExecuteError) -> ExecutiveError {
    ExecutiveError::Observation(e.to_string())
}

/// Where `step`'s robot is `dt` seconds into the step, and the points it still has to
/// drive through (uniform speed along each motion).
pub(super) fn where_at(
    step: &Step<Trajectory>,
    dt: f64,
) -> Option<(htn_core::Sym, geo_planner::RobotState, Vec<Point2<f64>>)> {
    let mut left = dt;
    let motions: Vec<_> = step.approach.iter().chain(&step.behaviour).collect();
    for (k, m) in motions.iter().enumerate() {
        if left <= m.duration || k + 1 == motions.len() {
            let f = if m.duration > 0.0 { (left / m.duration).clamp(0.0, 1.0) } else { 1.0 };
            let pts = &m.path.points;
            let lengths: Vec<f64> = pts.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
            let total: f64 = lengths.iter().sum();
            let mut target = f * total;
            for (i, l) in lengths.iter().enumerate() {
                if target <= *l && *l > 0.0 {
                    let dir = pts[i + 1] - pts[i];
                    let p = pts[i] + dir * (target / l);
                    let state = geo_planner::RobotState::at(p, dir.y.atan2(dir.x));
                    let mut rest: Vec<Point2<f64>> = pts[i + 1..].to_vec();
                    for later in &motions[k + 1..] {
                        rest.extend(later.path.points.iter().copied());
                    }
                    return Some((m.path.robot, state, rest));
                }
                target -= l;
            }
            return Some((m.path.robot, m.path.end, Vec::new()));
        }
        left -= m.duration;
    }
    None
}

//! Why each goal was dropped, and what would make room for it: every explanation is
//! measured on a plan (the goal alone, or the goal with the chosen ones), never guessed.

use std::fmt;

use htn_core::PathPlanner;

use super::model::{Model, Solo};
use super::{Breach, Context};

/// How many goals the explanations try dropping to make room for each dropped goal
/// (one plan each): bounds their cost.
const DROP_TRIES: usize = 6;

/// A budget a goal would break.
#[derive(Clone, Debug, PartialEq)]
pub enum Why {
    /// No plan does the goal, even alone: the planner's reason.
    Unreachable {
        /// Why, in the planner's words.
        reason: String,
    },
    /// The total distance budget would be exceeded by `by` metres.
    Distance {
        /// Metres over.
        by: f64,
        /// Whether the goal alone exceeds it.
        alone: bool,
    },
    /// The mission deadline would be missed by `by` seconds.
    MissionDeadline {
        /// Seconds late.
        by: f64,
        /// Whether the goal alone misses it.
        alone: bool,
    },
    /// A robot's energy would be exceeded by `by`.
    Energy {
        /// The robot.
        robot: String,
        /// Energy over.
        by: f64,
        /// Whether the goal alone exceeds it.
        alone: bool,
    },
    /// A goal's deadline (this one's, or a chosen one's pushed later) would be missed.
    Deadline {
        /// The goal whose deadline is missed, with object names.
        goal: String,
        /// Seconds late.
        by: f64,
        /// Whether this goal alone misses its own deadline.
        alone: bool,
    },
    /// With the chosen goals, the planner finds no plan.
    Conflict {
        /// Why, in the planner's words.
        reason: String,
    },
    /// It fits with the chosen goals: the search stopped at a limit before adding it,
    /// or the cost model priced it beyond a budget.
    Fits,
}

/// What would make room for a dropped goal.
#[derive(Clone, Debug, PartialEq)]
pub enum Remedy {
    /// Dropping these chosen goals (names, total utility) makes a plan with it that keeps
    /// every budget.
    Drop {
        /// The goals to drop, with object names.
        goals: Vec<String>,
        /// Their utility.
        utility: f64,
    },
    /// Only a larger budget makes room (by at least the amount in [`Why`]): the goal
    /// alone breaks it, or dropping any one of the `tried` chosen goals (least utility
    /// first) does not make room.
    RaiseBudget {
        /// How many chosen goals were tried dropping (0 when the goal alone breaks it).
        tried: usize,
    },
    /// Nothing helps: the goal is impossible, or no change is needed.
    Nothing,
}

/// A goal not chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct Dropped {
    /// Its index among the goals given.
    pub goal: usize,
    /// Its task, with object names: `(photo r1 B)`.
    pub task: String,
    /// Its utility.
    pub utility: f64,
    /// Why it was dropped.
    pub why: Why,
    /// What would make room for it.
    pub remedy: Remedy,
}

fn alone(yes: bool) -> &'static str {
    if yes { " even alone" } else { " with the chosen goals" }
}

impl fmt::Display for Dropped {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "dropped {} (utility {}): ", self.task, self.utility)?;
        match &self.why {
            Why::Unreachable { reason } => write!(f, "unreachable: {reason}")?,
            Why::Distance { by, alone: a } => {
                write!(f, "distance budget exceeded by {by:.1} m{}", alone(*a))?
            }
            Why::MissionDeadline { by, alone: a } => {
                write!(f, "mission deadline missed by {by:.1} s{}", alone(*a))?
            }
            Why::Energy { robot, by, alone: a } => {
                write!(f, "energy of {robot} exceeded by {by:.1}{}", alone(*a))?
            }
            Why::Deadline { by, alone: true, .. } => {
                write!(f, "its deadline missed by {by:.1} s even alone")?
            }
            Why::Deadline { goal, by, alone: false } => {
                write!(f, "deadline of {goal} missed by {by:.1} s with the chosen goals")?
            }
            Why::Conflict { reason } => write!(f, "no plan with the chosen goals: {reason}")?,
            Why::Fits => write!(f, "it fits with the chosen goals, but the search stopped before adding it")?,
        }
        match &self.remedy {
            Remedy::Drop { goals, utility } => {
                write!(f, "; drop {} (utility {utility}) to afford it", goals.join(" and "))
            }
            Remedy::RaiseBudget { tried: 0 } => write!(f, "; only a larger budget makes room"),
            Remedy::RaiseBudget { tried } => write!(
                f,
                "; dropping any one of the {tried} chosen goals tried does not make room: only a larger budget does"
            ),
            Remedy::Nothing => Ok(()),
        }
    }
}

/// The first breach as a [`Why`] (the order of [`Context::breaches`]: distance, mission
/// deadline, energy, deadlines).
fn why_of<P: PathPlanner>(cx: &Context<'_, P>, breaches: &[Breach], solo: bool) -> Option<Why> {
    let objects = &cx.problem.objects;
    breaches.first().map(|b| match b {
        Breach::Distance(by) => Why::Distance { by: *by, alone: solo },
        Breach::Makespan(by) => Why::MissionDeadline { by: *by, alone: solo },
        Breach::Energy(robot, by) => {
            Why::Energy { robot: objects.name(*robot).to_owned(), by: *by, alone: solo }
        }
        Breach::Deadline(g, by) => {
            Why::Deadline { goal: cx.goals[*g].task.display(objects).to_string(), by: *by, alone: solo }
        }
    })
}

/// Explains every goal not in `chosen`.
pub(crate) fn dropped<P: PathPlanner>(
    cx: &mut Context<'_, P>,
    model: &Model,
    chosen: &[usize],
) -> Vec<Dropped> {
    let mut out = Vec::new();
    for g in (0..cx.goals.len()).filter(|g| !chosen.contains(g)) {
        let task = cx.goals[g].task.display(&cx.problem.objects).to_string();
        let utility = cx.goals[g].utility;
        let (why, remedy) = match model.solo(g) {
            Solo::Unreachable(reason) => (Why::Unreachable { reason: reason.clone() }, Remedy::Nothing),
            Solo::Breaks(breaches) => {
                let why = why_of(cx, breaches, true).unwrap_or(Why::Fits);
                (why, Remedy::RaiseBudget { tried: 0 })
            }
            Solo::Fine => with_chosen(cx, model, chosen, g),
        };
        out.push(Dropped { goal: g, task, utility, why, remedy });
    }
    out
}

/// Why `g` does not join `chosen`, and which chosen goal to drop for it.
fn with_chosen<P: PathPlanner>(
    cx: &mut Context<'_, P>,
    model: &Model,
    chosen: &[usize],
    g: usize,
) -> (Why, Remedy) {
    let mut with: Vec<usize> = chosen.to_vec();
    with.push(g);
    let why = match cx.verdict(&model.routes_of(&with)) {
        Err(reason) => Why::Conflict { reason },
        Ok(breaches) => match why_of(cx, &breaches, false) {
            Some(why) => why,
            None => return (Why::Fits, Remedy::Nothing),
        },
    };
    // Cheapest first: the least utility given up.
    let mut candidates = chosen.to_vec();
    candidates.sort_by(|&a, &b| cx.goals[a].utility.total_cmp(&cx.goals[b].utility).then(a.cmp(&b)));
    let tried = candidates.len().min(DROP_TRIES);
    for c in candidates.into_iter().take(DROP_TRIES) {
        let swapped: Vec<usize> = with.iter().copied().filter(|&x| x != c).collect();
        if cx.verdict(&model.routes_of(&swapped)).is_ok_and(|b| b.is_empty()) {
            let name = cx.goals[c].task.display(&cx.problem.objects).to_string();
            return (why, Remedy::Drop { goals: vec![name], utility: cx.goals[c].utility });
        }
    }
    (why, Remedy::RaiseBudget { tried })
}

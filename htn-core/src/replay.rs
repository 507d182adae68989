//! Replaying a plan's steps from a state: every symbolic precondition re-checked on the
//! state reached, every geometric request re-sent (or an old motion kept when the caller
//! vouches for it), and, at the first step that no longer holds, why, in the author's
//! words. Plan repair and execution monitoring re-check plans this way; optimisation
//! advice ([`optimise`](crate::optimise)) replays candidate orders with it.

use std::fmt;

use crate::path_planner::{Impossible, ImpossibleKind, PathPlanner};
use crate::plan::{Stats, Step};
use crate::request::RequestKind;
use crate::search::apply::{Channel, Refused, StepRequests, apply_effects, operator_step};
use crate::search::{Blocker, FailureKind};
use crate::state::State;
use crate::symbol::Objects;
use crate::task::{Args, Bindings, Diagnosis, DisplayTask, Effects, TaskBody};

/// Why a step no longer holds.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Broken {
    /// Its symbolic precondition has no binding with the step's arguments.
    Symbolic {
        /// The literal no binding satisfies, as the author wrote it, when known.
        literal: Option<&'static str>,
    },
    /// The path planner refused one of its requests.
    Geometric {
        /// Which request.
        request: RequestKind,
        /// The request's constraints, with object names (`distance(r1.pos, B.pos) ...`).
        constraints: Vec<String>,
        /// The path planner's reason.
        reason: Impossible,
    },
    /// The step is not an operator's (a plan built by hand).
    NotAnOperator,
}

/// The first step of a replay that no longer holds.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ReplayError {
    /// Its index among the steps replayed.
    pub index: usize,
    /// The action, with object names: `(photo r1 B)`.
    pub action: String,
    /// Why.
    pub why: Broken,
}

impl fmt::Display for ReplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.why {
            Broken::Symbolic { literal: Some(l) } => {
                write!(f, "{}: precondition `{l}` no longer holds", self.action)
            }
            Broken::Symbolic { literal: None } => {
                write!(f, "{}: its precondition no longer holds", self.action)
            }
            Broken::Geometric { request, constraints, reason } => {
                write!(f, "{}: the {request} request", self.action)?;
                if !constraints.is_empty() {
                    write!(f, " (`{}`)", constraints.join("`, `"))?;
                }
                write!(f, " is refused: {}", reason.reason)
            }
            Broken::NotAnOperator => write!(f, "{}: not an operator", self.action),
        }
    }
}

impl std::error::Error for ReplayError {}

/// What a replay reached: the steps with their (new or kept) motions and costs.
#[derive(Clone, Debug)]
pub struct Replayed<Path> {
    /// The steps, in order.
    pub steps: Vec<Step<Path>>,
    /// Their total cost.
    pub cost: f64,
}

/// Replays `steps` from `state` and `geometry`, which it leaves where the last step
/// replayed left them (the broken step's, on failure). Each step keeps its binding if
/// the operator's preconditions still bind it, else takes the first binding with the
/// same arguments (another camera, say). `keep(index, step, geometry)` may vouch for a
/// step's old motions from `geometry` (the world changed nowhere near them) by returning
/// the geometry after them; otherwise the step's requests are sent again.
pub fn replay<P: PathPlanner>(
    planner: &mut P,
    objects: &Objects,
    state: &mut State,
    geometry: &mut P::Geometry,
    steps: &[Step<P::Path>],
    mut keep: impl FnMut(usize, &Step<P::Path>, &P::Geometry) -> Option<P::Geometry>,
) -> Result<Replayed<P::Path>, ReplayError>
where
    P::Path: Clone,
{
    let mut bindings = Bindings::default();
    let mut effects = Effects::default();
    // Replays are not searches: their requests are not counted.
    let mut stats = Stats::default();
    let mut out = Vec::with_capacity(steps.len());
    let mut total = 0.0;
    for (index, step) in steps.iter().enumerate() {
        let broken = |why| ReplayError {
            index,
            action: DisplayTask { name: step.name, args: &step.args, objects }.to_string(),
            why,
        };
        let TaskBody::Operator(op) = &step.def.body else { return Err(broken(Broken::NotAnOperator)) };
        bindings.reset(op.variables);
        (op.bindings)(&step.args, state, &mut bindings);
        let binding: Args = if (0..bindings.len()).any(|i| bindings.get(i) == &step.binding[..]) {
            step.binding.clone()
        } else if !bindings.is_empty() {
            Args::from_slice(bindings.get(0))
        } else {
            let literal = Diagnosis::of(op.literals, op.diagnose, &step.args, state).literal;
            return Err(broken(Broken::Symbolic { literal }));
        };
        let applied = match (binding == step.binding).then(|| keep(index, step, geometry)).flatten() {
            Some(next) => {
                *geometry = next;
                step.clone()
            }
            None => {
                let mut channel = Channel { planner: &mut *planner, stats: &mut stats, refusals: None };
                let requests = StepRequests::of(op, step.name, &step.args, &binding);
                let send = Some((&mut channel, &*geometry));
                match operator_step(step.def, op, &step.args, &binding, &requests, send, objects) {
                    Ok(applied) => {
                        if let Some(next) = applied.geometry {
                            *geometry = next;
                        }
                        applied.step
                    }
                    Err(Refused::Blocked(Blocker::Geometry { request, reason })) => {
                        let constraints = match request {
                            RequestKind::Attitude => requests.attitude.as_ref().map(|r| &r.constraints),
                            RequestKind::Behaviour => requests.behaviour.as_ref().map(|r| &r.constraints),
                            _ => None,
                        };
                        let constraints = constraints.map_or_else(Vec::new, |cs| {
                            cs.iter().map(|c| c.display(objects).to_string()).collect()
                        });
                        return Err(broken(Broken::Geometric { request, constraints, reason }));
                    }
                    Err(Refused::Blocked(_)) => return Err(broken(Broken::Symbolic { literal: None })),
                    Err(Refused::Unsupported(FailureKind::Unsupported(u))) => {
                        let reason = Impossible::new(ImpossibleKind::Unsupported, u.reason.clone());
                        let (request, constraints) = (u.request, u.constraints.clone());
                        return Err(broken(Broken::Geometric { request, constraints, reason }));
                    }
                    Err(Refused::Unsupported(_)) => return Err(broken(Broken::Symbolic { literal: None })),
                }
            }
        };
        apply_effects(op, &binding, &mut effects, state);
        total += applied.cost;
        out.push(applied);
    }
    Ok(Replayed { steps: out, cost: total })
}

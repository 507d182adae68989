//! One operator step under one binding: its geometric requests, the motions that
//! satisfy them, its cost and its effects. The search (interleaved and hierarchical),
//! the hierarchical refinement and [`optimise`](crate::optimise)'s replay all apply
//! steps through these functions, so a step means the same thing everywhere.

use super::dead_end::Blocker;
use super::outcome::{FailureKind, UnsupportedRequest};
use super::refusals::Refusals;
use crate::path_planner::{ImpossibleKind, Motion, PathPlanner};
use crate::plan::{Stats, Step};
use crate::request::{ActionRef, AttitudeRequest, BehaviourRequest, Constraints, RequestKind};
use crate::state::State;
use crate::symbol::{Objects, Sym};
use crate::task::{Args, DisplayTask, Effects, OperatorDef, TaskDef};

/// The geometric requests of one step, kept for refinement. Boxed: the search keeps one
/// per step of the partial plan, and most steps (every step of a domain without
/// geometry) have none, so the empty value is two null pointers instead of the
/// requests' own size (over 800 bytes).
#[derive(Clone, Debug, Default)]
pub(crate) struct StepRequests {
    pub(crate) attitude: Option<Box<AttitudeRequest>>,
    pub(crate) behaviour: Option<Box<BehaviourRequest>>,
}

impl StepRequests {
    /// The requests of operator `op` (named `name`, called with `args`) under `binding`:
    /// the attitude request carries the behaviour constraints that will follow.
    pub(crate) fn of(op: &OperatorDef, name: &'static str, args: &Args, binding: &[Sym]) -> Self {
        let action = ActionRef { name, args: Args::from_slice(args) };
        let agent = op.agent.and_then(|i| binding.get(i).copied()).unwrap_or(Sym::NONE);
        let attitude = op.attitude.map(|write| {
            let mut constraints = Constraints::new();
            write(binding, &mut constraints);
            let mut then = Constraints::new();
            if let Some(behaviour) = op.behaviour {
                behaviour(binding, &mut then);
            }
            Box::new(AttitudeRequest {
                agent,
                action: ActionRef { name, args: Args::from_slice(args) },
                constraints,
                then,
            })
        });
        let behaviour = op.behaviour.map(|write| {
            let mut constraints = Constraints::new();
            write(binding, &mut constraints);
            Box::new(BehaviourRequest { agent, action, constraints })
        });
        Self { attitude, behaviour }
    }

    /// When `blocker` is a refusal of one of these requests as unsupported: the failure
    /// that stops the search, naming the action and the refused constraints.
    pub(crate) fn unsupported(&self, blocker: &Blocker, objects: &Objects) -> Option<FailureKind> {
        let Blocker::Geometry { request, reason } = blocker else { return None };
        if reason.kind != ImpossibleKind::Unsupported {
            return None;
        }
        let (action, constraints) = match request {
            RequestKind::Attitude => self.attitude.as_ref().map(|r| (&r.action, &r.constraints))?,
            RequestKind::Behaviour => self.behaviour.as_ref().map(|r| (&r.action, &r.constraints))?,
            RequestKind::Information | RequestKind::System => return None,
        };
        Some(FailureKind::Unsupported(Box::new(UnsupportedRequest {
            operator: DisplayTask { name: action.name, args: &action.args, objects }.to_string(),
            request: *request,
            constraints: constraints.iter().map(|c| c.display(objects).to_string()).collect(),
            reason: reason.reason.clone(),
        })))
    }
}

/// The motions that satisfied a step's requests, and the geometric state after them
/// (`None` if the step has no geometry).
pub(crate) struct Moved<G, Path> {
    pub(crate) approach: Option<Motion<Path>>,
    pub(crate) during: Option<Motion<Path>>,
    pub(crate) geometry: Option<G>,
}

/// Where a step's requests go: the path planner, the counts, and the refusal memory
/// (the interleaved search's; refinement and replay ask afresh).
pub(crate) struct Channel<'a, P: PathPlanner> {
    pub(crate) planner: &'a mut P,
    pub(crate) stats: &'a mut Stats,
    pub(crate) refusals: Option<&'a mut Refusals<P::Geometry>>,
}

impl<P: PathPlanner> Channel<'_, P> {
    /// Sends `requests` from `geometry`: the attitude request, then the behaviour request
    /// from the pose it reached. A refusal is counted and returned as the blocker.
    pub(crate) fn send(
        &mut self,
        geometry: &P::Geometry,
        requests: &StepRequests,
    ) -> Result<Moved<P::Geometry, P::Path>, Blocker> {
        let mut moved = Moved { approach: None, during: None, geometry: None };
        if let Some(request) = &requests.attitude {
            let answer = match self.refusals.as_deref_mut() {
                Some(refusals) => refusals.send(self.planner, self.stats, geometry, request),
                None => {
                    self.stats.attitude_requests += 1;
                    self.planner.attitude(geometry, request)
                }
            };
            match answer {
                Ok(done) => {
                    moved.approach = Some(done.motion);
                    moved.geometry = Some(done.geometry);
                }
                Err(reason) => return Err(self.refused(RequestKind::Attitude, reason)),
            }
        }
        if let Some(request) = &requests.behaviour {
            self.stats.behaviour_requests += 1;
            match self.planner.behaviour(moved.geometry.as_ref().unwrap_or(geometry), request) {
                Ok(done) => {
                    moved.during = Some(done.motion);
                    moved.geometry = Some(done.geometry);
                }
                Err(reason) => return Err(self.refused(RequestKind::Behaviour, reason)),
            }
        }
        Ok(moved)
    }

    fn refused(&mut self, request: RequestKind, reason: crate::path_planner::Impossible) -> Blocker {
        self.stats.impossible += 1;
        Blocker::Geometry { request, reason }
    }
}

/// A step that was applied: the step with its cost (and motions, if its requests were
/// sent), and the geometric state after it (`None`: unchanged).
pub(crate) struct Applied<G, Path> {
    pub(crate) step: Step<Path>,
    pub(crate) geometry: Option<G>,
}

/// A refused step.
pub(crate) enum Refused {
    /// Why: a geometric dead end.
    Blocked(Blocker),
    /// The path planner cannot serve one of the requests: the failure that stops the
    /// search (see [`StepRequests::unsupported`]).
    Unsupported(FailureKind),
}

/// Operator `def` (whose body is `op`) called with `args`, under `binding`, whose
/// requests ([`StepRequests::of`], built by the caller, which may keep them) are, with
/// `send`, sent through the channel from the geometric state given (interleaved search,
/// replay), an unsupported one named with `objects`; without, left for refinement
/// (hierarchical couplings).
///
/// The step's cost is the operator's plus its motions'. Effects are applied separately
/// ([`apply_effects`]), once the caller has decided to keep the step.
pub(crate) fn operator_step<P: PathPlanner>(
    def: &'static TaskDef,
    op: &OperatorDef,
    args: &Args,
    binding: &[Sym],
    requests: &StepRequests,
    send: Option<(&mut Channel<'_, P>, &P::Geometry)>,
    objects: &Objects,
) -> Result<Applied<P::Geometry, P::Path>, Refused> {
    let moved = match send {
        Some((channel, geometry)) => match channel.send(geometry, requests) {
            Ok(moved) => Some(moved),
            Err(blocker) => {
                return Err(match requests.unsupported(&blocker, objects) {
                    Some(stop) => Refused::Unsupported(stop),
                    None => Refused::Blocked(blocker),
                });
            }
        },
        None => None,
    };
    let mut step = Step::unmoved(def, Args::from_slice(args), binding, (op.cost)(binding));
    let geometry = moved.and_then(|m| {
        step.add_motions(m.approach, m.during);
        m.geometry
    });
    Ok(Applied { step, geometry })
}

/// Applies the effects of `op` under `binding` to `state` (deletions first, numeric
/// effects resolved against the state before them), through the reusable buffer
/// `effects`, which holds them afterwards.
pub(crate) fn apply_effects(op: &OperatorDef, binding: &[Sym], effects: &mut Effects, state: &mut State) {
    op.effects_of(binding, state, effects);
    effects.apply(state);
}

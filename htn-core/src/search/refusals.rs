//! The refusal memory: an attitude request the path planner refused is not sent again
//! from the same geometric state, nor, with advice, from any state when the refusal does
//! not depend on where the robot is.

use std::hash::{Hash, Hasher};

use rustc_hash::{FxHashMap, FxHasher};

use crate::path_planner::{Answer, Impossible, ImpossibleKind, PathPlanner};
use crate::plan::Stats;
use crate::request::{AttitudeRequest, Constraints};
use crate::symbol::Sym;
use crate::vocabulary::hash_constraints;

/// Whether a refusal holds wherever the robot starts from (the goal region itself is
/// empty or blocked, or the request is one the path planner cannot serve at all), so that
/// the same request from another pose needs no asking. A blocked start pose, an
/// unreachable region or a blocked behaviour depend on the pose, and are asked again.
pub(super) fn pose_independent(reason: &Impossible) -> bool {
    matches!(
        reason.kind,
        ImpossibleKind::EmptyRegion | ImpossibleKind::RegionBlocked | ImpossibleKind::Unsupported
    )
}

/// A geometric question already refused: same agent, constraints and start geometry.
struct Refusal<G> {
    agent: Sym,
    constraints: Constraints,
    then: Constraints,
    geometry: G,
    reason: Impossible,
}

/// Every attitude request refused in one search, by a hash of its question.
pub(crate) struct Refusals<G> {
    by_question: FxHashMap<u64, Vec<Refusal<G>>>,
    /// Whether pose-independent refusals are answered from memory from every pose (the
    /// repair half of [`SearchOrder::advice`](super::SearchOrder::advice)).
    across_poses: bool,
}

impl<G: Clone + PartialEq> Refusals<G> {
    /// An empty memory; `across_poses`: see [`Refusals::across_poses`].
    pub(crate) fn new(across_poses: bool) -> Self {
        Self { by_question: FxHashMap::default(), across_poses }
    }

    /// Sends `request` from `geometry` to `planner`, unless the same question was refused
    /// before (counted in `stats` only when sent), and remembers a refusal.
    pub(crate) fn send<P: PathPlanner<Geometry = G>>(
        &mut self,
        planner: &mut P,
        stats: &mut Stats,
        geometry: &G,
        request: &AttitudeRequest,
    ) -> Answer<P> {
        let key = {
            let mut h = FxHasher::default();
            request.agent.hash(&mut h);
            hash_constraints(&request.constraints, &mut h);
            hash_constraints(&request.then, &mut h);
            h.finish()
        };
        if let Some(reason) = self.recall(key, request, geometry) {
            return Err(reason);
        }
        stats.attitude_requests += 1;
        tracing::trace!(target: "htn", agent = request.agent.0, action = request.action.name, constraints = ?request.constraints, "attitude request");
        planner.attitude(geometry, request).inspect_err(|reason| {
            self.by_question.entry(key).or_default().push(Refusal {
                agent: request.agent,
                constraints: request.constraints.clone(),
                then: request.then.clone(),
                geometry: geometry.clone(),
                reason: reason.clone(),
            });
        })
    }

    /// The earlier refusal of the same question that holds from `geometry`, if any.
    fn recall(&self, key: u64, request: &AttitudeRequest, geometry: &G) -> Option<Impossible> {
        self.by_question
            .get(&key)?
            .iter()
            .find(|r| {
                r.agent == request.agent
                    && r.constraints == request.constraints
                    && r.then == request.then
                    && (&r.geometry == geometry || (self.across_poses && pose_independent(&r.reason)))
            })
            .map(|r| r.reason.clone())
    }
}

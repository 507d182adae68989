//! The contract between the task planner and any path planner.

use std::fmt;

use crate::contract::{ConstraintRefusal, OperatorForm};
use crate::request::{AttitudeRequest, BehaviourRequest, InformationRequest, SystemRequest};

/// A motion the path planner found: its path, length, duration and cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion<Path> {
    /// The planner's own description of the path (waypoints, graph edges, ...).
    pub path: Path,
    /// Length, metres (or the planner's unit of distance).
    pub length: f64,
    /// Duration, seconds.
    pub duration: f64,
    /// What the motion adds to the plan's cost (e.g. its length, or its number of steps).
    pub cost: f64,
}

/// A satisfied request: the motion, and the geometric state after it.
#[derive(Clone, Debug)]
pub struct Satisfied<Geometry, Path> {
    /// How the robot gets there.
    pub motion: Motion<Path>,
    /// The geometric state (robot poses) once the motion is done.
    pub geometry: Geometry,
}

/// Why a geometric request cannot be satisfied. geo-planner's `ImpossibleKind` has the
/// same kinds by the same names (the bridge maps them one to one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpossibleKind {
    /// The constraints contradict each other: no pose satisfies them all.
    EmptyRegion,
    /// Every pose satisfying the constraints is inside an obstacle or out of bounds.
    RegionBlocked,
    /// The robot's own pose is in collision or out of bounds, so it cannot move from there
    /// (another pose may do: this refusal depends on where the robot is).
    StartBlocked,
    /// The region is free but no collision-free path reaches it.
    Unreachable,
    /// The behaviour (e.g. a straight leg) collides or leaves the map.
    BehaviourBlocked,
    /// The request names an object the path planner does not know, or a property it
    /// cannot measure, or is malformed (a NaN, a negative duration).
    Unsupported,
}

/// A refusal, with a reason a domain author can act on.
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct Impossible {
    /// The kind of refusal.
    pub kind: ImpossibleKind,
    /// What exactly failed, in the path planner's words.
    pub reason: String,
}

impl Impossible {
    /// A refusal of `kind` because of `reason`.
    pub fn new(kind: ImpossibleKind, reason: impl Into<String>) -> Self {
        Self { kind, reason: reason.into() }
    }
}

impl fmt::Display for Impossible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.kind {
            ImpossibleKind::EmptyRegion => "no pose satisfies the constraints",
            ImpossibleKind::RegionBlocked => "the goal region is blocked",
            ImpossibleKind::StartBlocked => "the robot's start pose is blocked",
            ImpossibleKind::Unreachable => "unreachable",
            ImpossibleKind::BehaviourBlocked => "the behaviour is blocked",
            ImpossibleKind::Unsupported => "unsupported request",
        };
        write!(f, "{kind}: {}", self.reason)
    }
}

impl std::error::Error for Impossible {}

/// The answer to a planning request.
pub type Answer<P> = Result<Satisfied<<P as PathPlanner>::Geometry, <P as PathPlanner>::Path>, Impossible>;

/// A path planner, as the task planner sees it.
///
/// The search is generic over its path planner (`Planner<P: PathPlanner>`): every call
/// below is statically dispatched. The geometric state is the planner's own type; the
/// search keeps one per search node, so backtracking restores the robots' poses with
/// the symbolic state. Implementations must be deterministic for a given geometry and
/// request (they may cache).
pub trait PathPlanner {
    /// The geometric state threaded through the search: typically every robot's pose.
    type Geometry: Clone + PartialEq;
    /// The description of a motion (waypoints, edges, ...), kept in the plan.
    type Path: Clone + fmt::Debug;

    /// The planner's name in messages ("the geometric planner").
    const NAME: &'static str = "this path planner";

    /// The constraints of `form` this planner cannot plan for, each with why and what to
    /// write instead. Called once per operator by [`contract::check`](crate::contract::check)
    /// before any search, so that a domain asking for what the planner cannot do is refused
    /// at initialisation, never in the middle of a search. Accepts everything by default.
    fn check_operator(&self, _form: &OperatorForm<'_>) -> Vec<ConstraintRefusal> {
        Vec::new()
    }

    /// Brings the request's agent to a pose satisfying its attitude constraints.
    fn attitude(&mut self, geometry: &Self::Geometry, request: &AttitudeRequest) -> Answer<Self>;

    /// Runs the action under its behaviour constraints, from the current pose.
    fn behaviour(&mut self, geometry: &Self::Geometry, request: &BehaviourRequest) -> Answer<Self>;

    /// Measures a quantity in the current geometric state (for ordering choices).
    fn information(
        &mut self,
        geometry: &Self::Geometry,
        request: &InformationRequest,
    ) -> Result<f64, Impossible>;

    /// Takes note of a system request (search start, plan steps, end). Ignored by default.
    fn system(&mut self, _request: &SystemRequest) {}
}

/// A path planner that satisfies every request with an empty motion: lets purely
/// symbolic domains run, and serves as the "geometry unchecked" planner.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoGeometry;

impl PathPlanner for NoGeometry {
    type Geometry = ();
    type Path = ();

    fn attitude(&mut self, _: &(), _: &AttitudeRequest) -> Answer<Self> {
        Ok(Satisfied { motion: Motion { path: (), length: 0.0, duration: 0.0, cost: 0.0 }, geometry: () })
    }

    fn behaviour(&mut self, _: &(), _: &BehaviourRequest) -> Answer<Self> {
        Ok(Satisfied { motion: Motion { path: (), length: 0.0, duration: 0.0, cost: 0.0 }, geometry: () })
    }

    fn information(&mut self, _: &(), _: &InformationRequest) -> Result<f64, Impossible> {
        Ok(0.0)
    }
}

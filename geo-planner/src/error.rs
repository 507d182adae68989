//! Typed errors: [`WorldError`] for bad maps, [`Impossible`] for requests that cannot be
//! satisfied (an answer, not a failure of the planner).

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A map that cannot be used, naming the offending item.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum WorldError {
    /// The text could not be parsed (JSON or TOML syntax, missing fields, wrong types).
    #[error("cannot parse world: {0}")]
    Parse(String),
    /// A coordinate or parameter is NaN or infinite.
    #[error("{item}: non-finite value in {field}")]
    NonFinite {
        /// The offending item, e.g. `obstacle "rock"`.
        item: String,
        /// Which value.
        field: String,
    },
    /// The bounds are empty or inverted.
    #[error("bounds: min {min:?} must be strictly below max {max:?}")]
    EmptyBounds {
        /// Lower corner.
        min: [f64; 2],
        /// Upper corner.
        max: [f64; 2],
    },
    /// A polygon with fewer than three (distinct, non-collinear) vertices.
    #[error("{item}: a polygon needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// The offending item.
        item: String,
        /// Number of distinct vertices given.
        count: usize,
    },
    /// A polygon of zero area (all vertices collinear).
    #[error("{item}: polygon has zero area")]
    ZeroArea {
        /// The offending item.
        item: String,
    },
    /// Two edges of a polygon cross or touch (other than consecutive edges at their vertex).
    #[error("{item}: polygon is self-intersecting (edges {edge_a} and {edge_b})")]
    SelfIntersecting {
        /// The offending item.
        item: String,
        /// Index of the first edge (from vertex `edge_a` to `edge_a + 1`).
        edge_a: usize,
        /// Index of the second edge.
        edge_b: usize,
    },
    /// A robot radius, speed or turn rate that is zero or negative.
    #[error("{item}: {field} must be positive, got {value}")]
    NonPositive {
        /// The offending item.
        item: String,
        /// Which parameter.
        field: String,
        /// Its value.
        value: f64,
    },
    /// Two items of the same kind share a name.
    #[error("duplicate name {name:?} ({kind})")]
    DuplicateName {
        /// `robot`, `place` or `obstacle`.
        kind: String,
        /// The repeated name.
        name: String,
    },
    /// A robot's start position collides with an obstacle inflated by its radius.
    #[error("robot {robot:?} starts inside obstacle {obstacle:?} (inflated by the robot radius)")]
    RobotInObstacle {
        /// The robot.
        robot: String,
        /// The obstacle.
        obstacle: String,
    },
    /// A robot's start disk is not inside the bounds.
    #[error("robot {robot:?} starts outside the bounds (its disk must fit)")]
    RobotOutOfBounds {
        /// The robot.
        robot: String,
    },
    /// A place (or a vertex of a zone) lies outside the bounds.
    #[error("place {place:?} lies outside the bounds")]
    PlaceOutOfBounds {
        /// The place.
        place: String,
    },
    /// A robot's initial speed exceeds its maximum speed or is negative.
    #[error("robot {robot:?}: initial speed {speed} is not within [0, max_speed {max_speed}]")]
    BadInitialSpeed {
        /// The robot.
        robot: String,
        /// Initial speed.
        speed: f64,
        /// Maximum speed.
        max_speed: f64,
    },
    /// An obstacle could not be decomposed into convex pieces (numerically degenerate).
    #[error("{item}: polygon is numerically degenerate and cannot be triangulated")]
    Degenerate {
        /// The offending item.
        item: String,
    },
}

/// Why a request cannot be satisfied. Exhaustive on purpose: the HTN interface maps each
/// kind to its own `htn_core::ImpossibleKind`, one to one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpossibleKind {
    /// The request is malformed: unknown robot or place, NaN, negative duration...
    InvalidRequest,
    /// The constraints contradict each other (e.g. `min > max`, speed above max speed).
    RegionEmpty,
    /// The goal region exists but lies entirely inside obstacles or outside the bounds.
    RegionBlocked,
    /// Free goal poses exist but no collision-free path reaches them.
    Unreachable,
    /// The robot's current position is in collision (inside an inflated obstacle or
    /// out of the bounds).
    StartBlocked,
    /// The straight behaviour leg collides from every admissible start pose tried.
    LegBlocked,
}

/// A request that cannot be satisfied, with the reason kind and a human-readable detail.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Error, Serialize, Deserialize)]
#[error("impossible ({kind:?}): {detail}")]
pub struct Impossible {
    /// The reason kind, for programs.
    pub kind: ImpossibleKind,
    /// The reason, for people.
    pub detail: String,
}

impl Impossible {
    /// Builds an `Impossible` answer.
    pub fn new(kind: ImpossibleKind, detail: impl Into<String>) -> Self {
        Self { kind, detail: detail.into() }
    }
}

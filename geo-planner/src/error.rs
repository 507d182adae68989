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
    #[error(
        "{item}: {field} is not a finite number (NaN or infinite); give every coordinate and parameter a finite value"
    )]
    NonFinite {
        /// The offending item, e.g. `obstacle "rock"`.
        item: String,
        /// Which value.
        field: String,
    },
    /// The bounds are empty or inverted.
    #[error(
        "bounds: min {min:?} must be strictly below max {max:?} in both x and y; swap the corners or widen the bounds"
    )]
    EmptyBounds {
        /// Lower corner.
        min: [f64; 2],
        /// Upper corner.
        max: [f64; 2],
    },
    /// A polygon with fewer than three (distinct, non-collinear) vertices.
    #[error(
        "{item}: a polygon needs at least 3 distinct vertices, got {count}; add vertices or remove the item"
    )]
    TooFewVertices {
        /// The offending item.
        item: String,
        /// Number of distinct vertices given.
        count: usize,
    },
    /// A polygon of zero area (all vertices collinear).
    #[error("{item}: polygon has zero area (all its vertices lie on one line); give it some width")]
    ZeroArea {
        /// The offending item.
        item: String,
    },
    /// Two edges of a polygon cross or touch (other than consecutive edges at their vertex).
    #[error(
        "{item}: polygon is self-intersecting: the edge from vertex {edge_a} crosses or touches the edge from vertex {edge_b} (vertices counted from 0 in the order given); list the vertices in order along the boundary, and split a figure eight into two obstacles"
    )]
    SelfIntersecting {
        /// The offending item.
        item: String,
        /// The first edge, by the index of its first vertex in the vertices given.
        edge_a: usize,
        /// The second edge, likewise.
        edge_b: usize,
    },
    /// A robot radius, speed or turn rate that is zero or negative.
    #[error("{item}: {field} must be positive, got {value}; give it a value above 0")]
    NonPositive {
        /// The offending item.
        item: String,
        /// Which parameter.
        field: String,
        /// Its value.
        value: f64,
    },
    /// Two items of the same kind share a name.
    #[error("two items of kind {kind} are named {name:?}; give each {kind} its own name")]
    DuplicateName {
        /// `robot`, `place` or `obstacle`.
        kind: String,
        /// The repeated name.
        name: String,
    },
    /// A robot's start position collides with an obstacle inflated by its radius.
    #[error(
        "robot {robot:?} starts inside {obstacle} (grown by the robot's radius); move its start further from the obstacle"
    )]
    RobotInObstacle {
        /// The robot.
        robot: String,
        /// The obstacle, as an item label (`obstacle "rock"`, `obstacles[3] (unnamed)`).
        obstacle: String,
    },
    /// A robot's start disk is not inside the bounds.
    #[error(
        "robot {robot:?} starts outside the bounds (its whole disk must fit); move its start at least its radius inside, or widen the bounds"
    )]
    RobotOutOfBounds {
        /// The robot.
        robot: String,
    },
    /// A place (or a vertex of a zone) lies outside the bounds.
    #[error(
        "place {place:?} lies outside the bounds (a zone: one of its vertices); move it inside or widen the bounds"
    )]
    PlaceOutOfBounds {
        /// The place.
        place: String,
    },
    /// A robot's initial speed exceeds its maximum speed or is negative.
    #[error(
        "robot {robot:?}: initial speed {speed} is not within [0, max_speed {max_speed}]; lower start.speed or raise max_speed"
    )]
    BadInitialSpeed {
        /// The robot.
        robot: String,
        /// Initial speed.
        speed: f64,
        /// Maximum speed.
        max_speed: f64,
    },
    /// The vehicle fields of a robot contradict each other.
    #[error("robot {robot:?}: {detail}")]
    BadVehicle {
        /// The robot.
        robot: String,
        /// What is wrong and how to mend it.
        detail: String,
    },
    /// An obstacle could not be decomposed into convex pieces (numerically degenerate).
    #[error(
        "{item}: polygon is numerically degenerate and cannot be split into convex pieces; remove near-duplicate or nearly collinear vertices"
    )]
    Degenerate {
        /// The offending item.
        item: String,
    },
}

/// Why a request cannot be satisfied: the same kinds, with the same names, as the task
/// planner's `htn_core::ImpossibleKind` (the HTN bridge maps them one to one). Exhaustive
/// on purpose: a new kind must be added on both sides, and the bridge's match says so.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpossibleKind {
    /// The constraints contradict each other (e.g. `min > max`, speed above max speed).
    #[serde(alias = "region_empty")]
    EmptyRegion,
    /// The goal region exists but lies entirely inside obstacles or outside the bounds.
    RegionBlocked,
    /// The robot's current position is in collision (inside an inflated obstacle or
    /// out of the bounds).
    StartBlocked,
    /// Free goal poses exist but no collision-free path reaches them.
    Unreachable,
    /// The behaviour (its straight leg) collides from every admissible start pose tried.
    #[serde(alias = "leg_blocked")]
    BehaviourBlocked,
    /// The request is malformed or names what the planner does not know: unknown robot
    /// or place, NaN, negative duration...
    #[serde(alias = "invalid_request")]
    Unsupported,
}

impl ImpossibleKind {
    /// The kind as [`Impossible`]'s message spells it: the names these kinds had before
    /// they took the task planner's, so that printed refusals stay as they were.
    fn label(self) -> &'static str {
        match self {
            Self::EmptyRegion => "RegionEmpty",
            Self::RegionBlocked => "RegionBlocked",
            Self::StartBlocked => "StartBlocked",
            Self::Unreachable => "Unreachable",
            Self::BehaviourBlocked => "LegBlocked",
            Self::Unsupported => "InvalidRequest",
        }
    }
}

/// A request that cannot be satisfied, with the reason kind and a human-readable reason.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Error, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[error("impossible ({}): {reason}", kind.label())]
pub struct Impossible {
    /// The reason kind, for programs.
    pub kind: ImpossibleKind,
    /// The reason, for people.
    #[serde(alias = "detail")]
    pub reason: String,
}

impl Impossible {
    /// Builds an `Impossible` answer.
    pub fn new(kind: ImpossibleKind, reason: impl Into<String>) -> Self {
        Self { kind, reason: reason.into() }
    }
}

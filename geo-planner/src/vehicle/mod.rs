//! Vehicle models: holonomic (turns on the spot, the default), **Dubins** (forward only,
//! minimum turning radius) and **Reeds-Shepp** (forward and reverse, minimum turning
//! radius); the curves that join two poses under each model ([`dubins`], [`reeds_shepp`],
//! as [`Word`]s of left/straight/right pieces), and the [`Segment`]s a trajectory is made
//! of, with headings sampled along them.
//!
//! A robot's model comes from its `vehicle`, `min_turn_radius` and `reverse` fields
//! ([`Robot::model`](crate::Robot::model)). For curved models the planner searches a
//! roadmap of poses at the obstacle corners joined by these curves (see `search.rs` and
//! the README): paths are lines and arcs of radius `min_turn_radius`, collision-free for
//! the robot's disk, from the start heading to a heading the request admits.

pub mod dubins;
pub mod reeds_shepp;
pub(crate) mod search;
pub mod segment;
pub mod word;

pub use segment::{Segment, length as segments_length, samples};
pub use word::{Pose3, Steer, Word};

use serde::{Deserialize, Serialize};

/// The model named in a world file (`vehicle = "dubins"`); usually left out and implied
/// by `min_turn_radius` and `reverse`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleKind {
    /// Turns on the spot.
    Holonomic,
    /// Forward only, bounded curvature.
    Dubins,
    /// Forward and reverse, bounded curvature.
    ReedsShepp,
}

/// How a robot may move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VehicleModel {
    /// Drives straight segments and turns on the spot.
    Holonomic,
    /// Forward only, turns of radius at least `min_turn_radius` (m).
    Dubins {
        /// Minimum turning radius (m), > 0.
        min_turn_radius: f64,
    },
    /// Forward and reverse, turns of radius at least `min_turn_radius` (m).
    ReedsShepp {
        /// Minimum turning radius (m), > 0.
        min_turn_radius: f64,
    },
}

impl VehicleModel {
    /// The minimum turning radius, `None` for a holonomic robot.
    pub fn turn_radius(&self) -> Option<f64> {
        match *self {
            VehicleModel::Holonomic => None,
            VehicleModel::Dubins { min_turn_radius } | VehicleModel::ReedsShepp { min_turn_radius } => {
                Some(min_turn_radius)
            }
        }
    }

    /// Every curve of the model from `from` to `to`, shortest first (empty for a
    /// holonomic robot, whose paths are polylines).
    pub fn words(&self, from: Pose3, to: Pose3) -> Vec<Word> {
        match *self {
            VehicleModel::Holonomic => vec![],
            VehicleModel::Dubins { min_turn_radius: r } => dubins::words(from, to, r),
            VehicleModel::ReedsShepp { min_turn_radius: r } => reeds_shepp::words(from, to, r),
        }
    }

    /// Length (m) of the shortest curve from `from` to `to` in free space (infinite for a
    /// holonomic robot).
    pub fn shortest_length(&self, from: Pose3, to: Pose3) -> f64 {
        match *self {
            VehicleModel::Holonomic => f64::INFINITY,
            VehicleModel::Dubins { min_turn_radius: r } => dubins::shortest_length(from, to, r),
            VehicleModel::ReedsShepp { min_turn_radius: r } => reeds_shepp::shortest_length(from, to, r),
        }
    }
}

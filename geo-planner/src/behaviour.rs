//! Behaviour requests: for a duration, keep the heading and the speed constant. The robot
//! drives a straight leg of length `speed * duration` that must be collision-free for
//! its whole disk (checked as a segment against the obstacles inflated by the radius).

use crate::world::RobotState;
use serde::{Deserialize, Serialize};

/// Constant heading and constant speed for `duration` seconds.
///
/// ```
/// use geo_planner::behaviour::Behaviour;
/// let sweep = Behaviour::straight(10.0);
/// assert_eq!(sweep.duration, 10.0);
/// assert!(sweep.speed.is_none()); // keep the speed the attitude left the robot with
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Behaviour {
    /// Duration (s), >= 0.
    pub duration: f64,
    /// Speed held during the leg; `None`: the robot's current speed.
    #[serde(default)]
    pub speed: Option<f64>,
}

impl Behaviour {
    /// Keep the current heading and speed for `duration` seconds.
    pub fn straight(duration: f64) -> Self {
        Self { duration, speed: None }
    }

    /// Keep the current heading and drive at `speed` for `duration` seconds.
    pub fn straight_at(duration: f64, speed: f64) -> Self {
        Self { duration, speed: Some(speed) }
    }
}

/// A straight constant-heading, constant-speed leg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Leg {
    /// State when the leg starts.
    pub start: RobotState,
    /// State when it ends (same heading and speed).
    pub end: RobotState,
    /// Length (m).
    pub length: f64,
    /// Duration (s).
    pub duration: f64,
}

//! [`PlannerConfig`]: the tuning knobs of a [`GeoPlanner`](super::GeoPlanner).

use serde::{Deserialize, Serialize};

/// Tuning knobs of a [`GeoPlanner`](super::GeoPlanner).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerConfig {
    /// Segments per full turn approximating inflated corners (>= 3).
    pub arc_segments: usize,
    /// Directions sampled on each ring of a goal region (fallback when the exact
    /// closest point is blocked).
    pub region_angles: usize,
    /// Headings tried for a behaviour leg at one start position.
    pub leg_headings: usize,
    /// Maximum number of cached answers (and, separately, trees).
    pub history_capacity: usize,
    /// The path planner (`"auto"`, `"visibility"` or `"navmesh"`; see [`Backend`](crate::Backend)).
    #[serde(default, alias = "planner")]
    pub backend: super::Backend,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            arc_segments: crate::DEFAULT_ARC_SEGMENTS,
            region_angles: 72,
            leg_headings: 16,
            history_capacity: 10_000,
            backend: super::Backend::Auto,
        }
    }
}

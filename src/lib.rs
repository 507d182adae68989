//! `htn`: hybrid task-and-path planning for mobile robots (facade over `htn-core`,
//! `htn-macros` and `geo-planner`).

pub use geo_planner as geo;
pub use htn_core as core;
pub use htn_core::pddl;
pub use htn_core::*;
pub use htn_macros::{domain, method, operator};

pub mod geometric;
pub mod waypoints;

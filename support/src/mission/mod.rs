//! The seed's mission domain, its TOML mission files, and the reports of a plan (table,
//! JSON, SVG, Gantt chart, the holonomic comparison, the fleet and goal selection tables'
//! figures), shared by the mission, fleet, repair and oversubscribed examples and their
//! tests; and small obstacle-free missions for the tests.

pub mod allocate;
pub mod compare;
pub mod domain;
pub mod file;
pub mod fleet;
pub mod fleet_export;
pub mod fleet_mission;
pub mod gantt;
pub mod map;
pub mod oversubscribed;
pub mod report;
pub mod selection_table;
pub mod small;

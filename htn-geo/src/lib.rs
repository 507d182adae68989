//! `htn-geo`: the bridge between the HTN search (`htn-core`) and the 2-D path planner
//! (`geo-planner`). It holds no search logic: it answers the search's requests
//! ([`htn_core::PathPlanner`]) with geometry.
//!
//! - [`geometric::GeometricPlanner`]: attitude, behaviour and information requests
//!   answered on a `geo-planner` world (visibility graph, attitude regions, behaviour legs);
//!   [`geometric::meet`] plans meetings of several robots;
//! - [`waypoints::WaypointPlanner`]: the same requests answered on named waypoint graphs
//!   (the IPC Rovers `can_traverse` facts).
//!
//! A robot that must sweep a zone behind a wall, planned on a world built in code:
//!
//! ```
//! # extern crate htn_core as htn; // the macros name the runtime `::htn::__private`
//! use geo_planner::{GeoPlanner, Pose, Robot, World};
//! use htn_core::prelude::*;
//! use htn_geo::GeometricPlanner;
//! use nalgebra::Point2;
//!
//! htn_macros::domain! {
//!     name: "survey",
//!     types: { Rover: robot, Zone: zone },
//!     predicates: { swept(Rover, Zone) },
//!     tasks: [sweep],
//! }
//!
//! htn_macros::operator! {
//!     /// 10 to 20 m from the zone, the zone on the left, then 10 s straight.
//!     pub sweep(r: Rover, o: Zone) {
//!         attitude: [distance(r.pos, o.pos) in 10.0..=20.0, angle(r.pos, o.pos, r.heading) == 90 deg],
//!         behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
//!         add: [swept(r, o)],
//!     }
//! }
//!
//! let mut b = ProblemBuilder::new(&SCHEMA)?;
//! let r1 = b.add_object::<Rover>("r1")?;
//! let field = b.add_object::<Zone>("field")?;
//! b.add_task(sweep(r1, field))?;
//! let problem = b.build();
//!
//! let p = Point2::new;
//! let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
//!     .rectangle("wall", p(40.0, 10.0), p(45.0, 90.0))
//!     .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
//!     .zone("field", vec![p(75.0, 20.0), p(90.0, 20.0), p(90.0, 35.0), p(75.0, 35.0)])
//!     .build()?;
//!
//! // Every robot and zone of the problem is bound to the world's before any search.
//! let geometry = GeometricPlanner::new(GeoPlanner::new(world), &problem)?;
//! let start = geometry.initial();
//! let solution = Planner::for_domain(geometry, &DOMAIN)?.plan(&problem, start)?;
//! assert_eq!(solution.to_string(), "(sweep r1 field)\n");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod geometric;
pub mod waypoints;

pub use geometric::{GeometricPlanner, InterfaceError, Poses, Trajectory};
pub use waypoints::WaypointPlanner;

//! `htn`: hybrid task-and-path planning for mobile robots. An HTN planner (SHOP2 style)
//! whose operators carry *geometric preconditions* answered by a path planner, with
//! domains written in Rust and checked by the compiler.
//!
//! A domain, a world built in code, a plan on the geometric planner, the plan printed:
//!
//! ```
//! use htn::geo::{GeoPlanner, Pose, Robot, World};
//! use htn::geometric::GeometricPlanner;
//! use htn::prelude::*;
//! use htn::Point2;
//!
//! htn::domain! {
//!     name: "survey",
//!     types: { Rover: robot, Zone: zone, Sensor },
//!     predicates: { has(Rover, Sensor), calibrated(Sensor), swept(Rover, Zone) },
//!     tasks: [sweep],
//! }
//!
//! htn::operator! {
//!     /// The seed's `!Balayer`: 10 to 20 m from the zone, the zone on the left, at full
//!     /// speed, then 10 s straight.
//!     pub sweep(r: Rover, o: Zone) {
//!         pre: [has(r, c), calibrated(c)],
//!         attitude: [
//!             distance(r.pos, o.pos) in 10.0..=20.0,
//!             angle(r.pos, o.pos, r.heading) == 90 deg,
//!             r.speed == r.max_speed,
//!         ],
//!         behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
//!         add: [swept(r, o)],
//!     }
//! }
//!
//! // The problem: objects, facts, tasks, all typed.
//! let mut b = ProblemBuilder::new(&SCHEMA)?;
//! let r1 = b.add_object::<Rover>("r1")?;
//! let c = b.add_object::<Sensor>("camera")?;
//! let field = b.add_object::<Zone>("field")?;
//! b.add_fact(has(r1, c))?;
//! b.add_fact(calibrated(c))?;
//! b.add_task(sweep(r1, field))?;
//! let problem = b.build();
//!
//! // The world: a wall between the rover and the field.
//! let p = Point2::new;
//! let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
//!     .rectangle("wall", p(40.0, 10.0), p(45.0, 90.0))
//!     .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
//!     .zone("field", vec![p(75.0, 20.0), p(90.0, 20.0), p(90.0, 35.0), p(75.0, 35.0)])
//!     .build()?;
//!
//! // The geometric planner, checked against the domain before any search.
//! let geometry = GeometricPlanner::new(GeoPlanner::new(world), &problem)?;
//! let start = geometry.initial();
//! let solution = Planner::for_domain(geometry, &DOMAIN)?.plan(&problem, start)?;
//! print!("{solution}"); // the plan, with the objects' names
//! assert_eq!(solution.to_string(), "(sweep r1 field)\n");
//! let leg = solution.plan.steps[0].behaviour.as_ref().expect("the sweep's leg");
//! assert_eq!(leg.length, 20.0); // 10 s at 2 m/s
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The parts: the domain language (`domain!`, `operator!`, `method!`; reference in
//! `docs/dsl.md`), the search and its vocabulary ([`htn_core`], re-exported here), the
//! path planners ([`geometric::GeometricPlanner`] over [`geo`], the visibility-graph
//! planner; [`waypoints::WaypointPlanner`] over waypoint graphs), and the constraint
//! contract between them ([`contract`]: which constraint each planner plans).
//!
//! This crate holds no code of its own: [`htn_core`] is the search, [`geo`]
//! (`geo-planner`) the 2-D path planner, `htn-geo` the bridge between them
//! ([`geometric`], [`waypoints`]), `htn-exec` the online execution and repair
//! ([`execute`], with its live executive, [`execute::executive`]), `htn-serve` the
//! executive behind a protocol ([`serve`]: stdio and WebSocket servers, the journal),
//! `htn-select` the goal selection ([`selection`]).
#![warn(missing_docs)]

pub use geo_planner as geo;
pub use htn_core as core;
pub use htn_core::pddl;
pub use htn_core::*;
pub use htn_macros::{domain, hddl_domain, method, operator};
/// The linear algebra crate of the worlds' points and poses (the version `geo` uses).
pub use nalgebra;
pub use nalgebra::{Point2, Vector2};

pub use htn_exec as execute;
pub use htn_fleet as fleet;
pub use htn_geo::{geometric, waypoints};
pub use htn_select as selection;
pub use htn_serve as serve;

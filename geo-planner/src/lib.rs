//! 2-D path planning for mobile robots: visibility graphs, shortest paths, and the
//! geometric side of task planning — *attitude* requests (reach a pose region defined
//! relative to a target), *behaviour* requests (a straight constant-heading,
//! constant-speed leg), information requests (distances, nearest of candidates) and a
//! history of queries.
//!
//! ```
//! use geo_planner::{AngleGoal, AttitudeGoal, Behaviour, GeoPlanner, Pose, Robot, SpeedGoal, World};
//! use nalgebra::Point2;
//!
//! let world = World::builder(Point2::new(0.0, 0.0), Point2::new(100.0, 100.0))
//!     .rectangle("wall", Point2::new(40.0, 10.0), Point2::new(45.0, 90.0))
//!     .obstacle("rock", vec![Point2::new(60.0, 60.0), Point2::new(70.0, 62.0), Point2::new(64.0, 70.0)])
//!     .robot(Robot::new("r1", 1.0, 2.0, Pose::new(Point2::new(10.0, 50.0), 0.0)))
//!     .zone("field", vec![Point2::new(75.0, 20.0), Point2::new(90.0, 20.0), Point2::new(90.0, 35.0), Point2::new(75.0, 35.0)])
//!     .build()?;
//! let planner = GeoPlanner::new(world);
//! let start = planner.world().robot("r1").unwrap().start;
//!
//! // The seed's sweep: 10 to 20 m from the zone, zone on the robot's left, at full
//! // speed, then 5 s straight with constant heading and speed.
//! let goal = AttitudeGoal::around("field", 10.0, 20.0)
//!     .with_bearing(AngleGoal::degrees(90.0, 0.0))
//!     .with_speed(SpeedGoal::Max);
//! let m = planner.attitude_then_behaviour("r1", &start, &goal, &Behaviour::straight(5.0))?;
//! let d = (m.approach.end.pose.position - Point2::new(82.5, 27.5)).norm();
//! assert!((10.0 - 1e-6..=20.0 + 1e-6).contains(&d));
//! assert_eq!(m.leg.length, 10.0); // 2 m/s for 5 s
//! assert!(m.approach.length >= (m.approach.end.pose.position - start.pose.position).norm());
//!
//! // Asking again is answered from the history.
//! planner.attitude_then_behaviour("r1", &start, &goal, &Behaviour::straight(5.0))?;
//! assert_eq!(planner.stats().hits, 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Model
//!
//! * [`World`]: axis-aligned bounds, solid polygonal obstacles (convex or not), disk
//!   robots, named places (objectives as points, zones as polygons). Built with
//!   [`World::builder`] or loaded with [`World::from_json`] / [`World::from_toml`];
//!   validation returns a [`WorldError`] naming the offending item.
//! * Configuration space ([`inflate`]): obstacles split exactly into convex pieces and
//!   inflated by the robot radius, round corners approximated from outside
//!   (conservative).
//! * [`VisibilityGraph`]: convex vertices of the inflated obstacles, bitangent edges
//!   only, collision tests through parry's `Bvh`; start and goal are joined per query.
//!   Shortest paths by A* / Dijkstra from the `pathfinding` crate.
//! * [`GeoPlanner`]: attitude, behaviour and information requests with a history.
//! * Kinematics ([`kinematics`], [`vehicle`]): holonomic robots with a turn-in-place
//!   cost (the default), Dubins (forward only) and Reeds-Shepp (forward and reverse)
//!   vehicles with a minimum turning radius, whose paths are [`Segment`]s (lines and arcs).
//! * [`svg`]: pictures; [`generate`]: seeded random maps.
//!
//! Public types use nalgebra (`Point2<f64>`, `Isometry2<f64>` via [`Pose`]); parry's glam
//! types stay inside ([`geom::to_vec`] / [`geom::to_point`] convert).
#![warn(missing_docs)]

pub mod attitude;
pub mod behaviour;
mod buckets;
mod cspace;
pub mod error;
pub mod generate;
pub mod geom;
pub mod hint;
pub mod history;
pub mod inflate;
pub mod kinematics;
pub mod limits;
pub mod navmesh;
pub mod occupancy;
pub mod planner;
pub mod polygon;
pub mod shortest_path;
pub mod svg;
mod sweep;
pub mod vehicle;
pub mod visibility;
pub mod world;

pub use attitude::{AngleGoal, AttitudeGoal, DistanceRange, SpeedGoal, Target};
pub use behaviour::{Behaviour, Leg};
pub use error::{Impossible, ImpossibleKind, WorldError};
pub use history::HistoryStats;
pub use limits::{Budget, BuildError, Limit, Progress, QueryError, Stopped};
pub use planner::{Backend, GeoPlanner, Manoeuvre, Motion, Nearest, PlannerConfig, Within};
pub use shortest_path::{Path, ShortestPathTree};
pub use svg::{SvgOptions, to_svg};
pub use vehicle::{Segment, VehicleKind, VehicleModel};
pub use visibility::{BuildStrategy, VisibilityGraph};
pub use world::{
    Bounds, Obstacle, Place, PlaceShape, Pose, Robot, RobotState, World, WorldBuilder, WorldSpec,
};

/// Default number of segments per full turn approximating inflated round corners.
pub const DEFAULT_ARC_SEGMENTS: usize = 16;

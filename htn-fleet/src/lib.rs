//! `htn-fleet`: fleet allocation. Given the travel times between places (measured by the
//! path planner), each task's place and service time and each robot's depot, which robot
//! visits which tasks in which order so that the last robot is done as early as possible
//! (min-max makespan, then the least total time). Routes are open: a robot ends at its
//! last task.
//!
//! A first allocation by regret insertion (the task whose best robot is furthest ahead of
//! its second best goes first, where it finishes earliest), then local search on the
//! routes (a task moved to another place, two tasks exchanged, two routes' tails swapped:
//! 2-opt*, a route's stretch reversed: 2-opt) until no move helps or a limit is reached.
//! Every move is judged on the exact route times, so the result is a set of routes whose
//! makespan anyone can recompute from the matrix.
//!
//! ```
//! use htn_fleet::{Instance, Limits, allocate};
//!
//! // Places 0 and 1 are the robots' depots; tasks at places 2, 3, 4 on a line:
//! // 0 --10-- 2 --10-- 3 --10-- 4 --10-- 1 (times add up along the line).
//! let at = [0.0, 40.0, 10.0, 20.0, 30.0];
//! let time = at.iter().map(|a| at.iter().map(|b: &f64| (a - b).abs()).collect()).collect();
//! let instance = Instance::new(time, vec![0.0; 5], vec![0, 1], vec![2, 3, 4])?;
//! let routes = allocate(&instance, &Limits::default());
//! // Robot 0 takes 2 and 3 (done at 20 s), robot 1 takes 4 (done at 10 s).
//! assert_eq!(routes.routes, [vec![2, 3], vec![4]]);
//! assert_eq!(routes.makespan(&instance), 20.0);
//! # Ok::<(), htn_fleet::InstanceError>(())
//! ```
#![warn(missing_docs)]

mod instance;
mod moves;
mod routes;

pub use instance::{Instance, InstanceError};
pub use routes::{Limits, Routes, allocate, improve, regret_insertion};

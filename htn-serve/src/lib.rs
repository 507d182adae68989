//! `htn-serve`: the live executive ([`htn_exec::executive`]) behind a protocol, so that a
//! robot stack in any language drives it: typed JSON messages ([`protocol`]), a journal
//! that loses nothing across a crash ([`journal`]), and two transports: one JSON object
//! per line on stdin/stdout ([`serve_stdio`]) and one per WebSocket text frame
//! ([`serve_listen`]). The `htn serve` command serves a mission file this way; these
//! functions do the same for a user's own compiled domain.
//!
//! ```
//! # extern crate htn_core as htn; // the macros name the runtime `::htn::__private`
//! use geo_planner::{Pose, Robot, World};
//! use htn_core::prelude::*;
//! use htn_exec::{Mission, executive::Executive};
//! use htn_serve::{Session, serve_stdio};
//! use nalgebra::Point2;
//!
//! htn_macros::domain! {
//!     name: "rounds",
//!     types: { Rover: robot, Spot: place },
//!     predicates: { seen(Spot) },
//!     tasks: [look],
//! }
//! htn_macros::operator! {
//!     pub look(r: Rover, s: Spot) { attitude: [reach(r, s)], add: [seen(s)] }
//! }
//! let mut b = ProblemBuilder::new(&SCHEMA)?;
//! let r1 = b.add_object::<Rover>("r1")?;
//! let a = b.add_object::<Spot>("A")?;
//! b.add_task(look(r1, a))?;
//! let p = Point2::new;
//! let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
//!     .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
//!     .objective("A", p(30.0, 50.0))
//!     .build()?;
//! let mission = Mission { domain: &DOMAIN, problem: b.build(), world, config: SearchConfig::default() };
//! let mut session = Session::new(Executive::new(&mission)?, "rounds");
//!
//! let input = r#"{"type":"subscribe","id":1}
//! {"type":"tick","id":2,"time":0}
//! {"type":"report","id":3,"robot":"r1","step":0,"status":"started","time":0}
//! {"type":"report","id":4,"robot":"r1","step":0,"status":"done","time":10}
//! "#;
//! let mut output = Vec::new();
//! serve_stdio(&mut session, input.as_bytes(), &mut output)?;
//! let lines: Vec<serde_json::Value> =
//!     String::from_utf8(output)?.lines().map(serde_json::from_str).collect::<Result<_, _>>()?;
//! let types: Vec<&str> = lines.iter().map(|l| l["type"].as_str().unwrap()).collect();
//! // Pushes come before the ack of the message that caused them.
//! assert_eq!(types, ["ack", "dispatch", "ack", "ack", "finished", "ack"]);
//! assert_eq!(lines[1]["action"], "(look r1 A)");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod journal;
pub mod page;
pub mod protocol;
pub mod scene;
mod session;
pub mod simulate;
mod stdio;
mod ws;

pub use journal::{Journal, JournalError};
pub use session::{Conn, REPAIRS_KEPT, Session};
pub use stdio::serve_stdio;
pub use ws::{MAX_CONNECTIONS, Options, serve_listen, serve_listen_with};

//! The protocol: one JSON object per line (`--stdio`) or per text frame (`--listen`).
//!
//! Every client message has a `"type"` and a client-chosen `"id"`; the server answers
//! each, in order, with `{"type":"ack","re":ID,...}` or
//! `{"type":"error","re":ID,"code":...,"message":...}` (`re` null when the line could
//! not be read as a message). Types: `hello`, `subscribe`, `tick`, `report`,
//! `observe`, and for pictures of the mission `scene`, `plan`, `timeline`; pushed to subscribers: `dispatch`, `revision`, `finished`, `failed`.
//! docs/executive.md describes each; docs/protocol/ has a JSON Schema per message.

mod error;
mod parse;
mod push;

pub use error::ProtocolError;
pub use parse::{KINDS, Message, Refused, Request, TYPES, parse};
pub use push::{ack, error, pushes};

/// The protocol's version, in `hello`'s ack.
pub const PROTOCOL: u32 = 1;

/// The largest message read, in bytes.
pub const MAX_MESSAGE: usize = 64 * 1024;

//! What the protocol refuses, each with a code a program can match and a message that
//! says what, where, and how to fix it.

use htn_exec::executive::ExecutiveError;
use thiserror::Error;

/// A message refused: the session goes on, nothing of the message applied.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum ProtocolError {
    /// Longer than the limit.
    #[error("the message is {size} bytes, over the limit of {limit}: split it, or send fewer vertices")]
    TooLarge {
        /// Its size.
        size: usize,
        /// The limit ([`MAX_MESSAGE`](super::MAX_MESSAGE)).
        limit: usize,
    },
    /// Not JSON.
    #[error("not JSON at line {line}, column {column}: {message}")]
    NotJson {
        /// Where, from 1.
        line: usize,
        /// Where, from 1.
        column: usize,
        /// What the JSON reader says.
        message: String,
    },
    /// JSON, but not an object.
    #[error("a message is a JSON object with \"type\" and \"id\", not {found}")]
    NotAnObject {
        /// What it is: `an array`, `a number`...
        found: &'static str,
    },
    /// A field the message needs.
    #[error("{ty}: missing field `{field}`{}", if *field == "id" { " (any string or number of the client's choosing)" } else { "" })]
    MissingField {
        /// The message's type (`?` when it has none).
        ty: String,
        /// The field.
        field: &'static str,
    },
    /// A type the protocol does not have.
    #[error("unknown message type `{got}`: known are {known}{hint}")]
    UnknownType {
        /// The type given.
        got: String,
        /// The known types.
        known: String,
        /// `; did you mean `tick`?`, or nothing.
        hint: String,
    },
    /// A field the message does not have.
    #[error("{ty}: unknown field `{field}`: known are {known}{hint}")]
    UnknownField {
        /// The message's type (with the event's kind for an event's field).
        ty: String,
        /// The field.
        field: String,
        /// The known fields.
        known: String,
        /// `; did you mean `time`?`, or nothing.
        hint: String,
    },
    /// A value of the wrong type, or out of its set.
    #[error("{ty}: `{field}` must be {expected}: {message}")]
    WrongValue {
        /// The message's type.
        ty: String,
        /// The field.
        field: String,
        /// What it must be.
        expected: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A protocol version this server does not speak.
    #[error("protocol {got} is not spoken here: this server speaks protocol {supported}")]
    Version {
        /// The version asked.
        got: u64,
        /// The version spoken.
        supported: u32,
    },
    /// A revision that was never published.
    #[error("unknown revision {got}: the latest is {latest}")]
    UnknownRevision {
        /// The revision given.
        got: u64,
        /// The latest one.
        latest: u64,
    },
    /// `timeline` asked of a server that runs the mission live.
    #[error(
        "timeline: this server runs the mission live; a journal is replayed by `htn serve MISSION.toml --listen ADDR --replay DIR`"
    )]
    NotAReplay,
    /// The executive refused it.
    #[error(transparent)]
    Executive(#[from] ExecutiveError),
}

impl ProtocolError {
    /// The error's code in `{"type":"error","code":...}`.
    pub fn code(&self) -> &'static str {
        match self {
            ProtocolError::TooLarge { .. } => "too_large",
            ProtocolError::NotJson { .. } => "not_json",
            ProtocolError::NotAnObject { .. } => "not_an_object",
            ProtocolError::MissingField { .. } => "missing_field",
            ProtocolError::UnknownType { .. } => "unknown_type",
            ProtocolError::UnknownField { .. } => "unknown_field",
            ProtocolError::WrongValue { .. } => "wrong_value",
            ProtocolError::Version { .. } => "unsupported_protocol",
            ProtocolError::UnknownRevision { .. } => "unknown_revision",
            ProtocolError::NotAReplay => "not_a_replay",
            ProtocolError::Executive(e) => match e {
                ExecutiveError::TimeBack { .. } => "time_back",
                ExecutiveError::BadTime(_) => "bad_time",
                ExecutiveError::UnknownRobot { .. } => "unknown_robot",
                ExecutiveError::UnknownStep(_) => "unknown_step",
                ExecutiveError::NotItsStep { .. } => "not_its_step",
                ExecutiveError::OutOfOrder { .. } => "out_of_order",
                ExecutiveError::Observation(_) => "bad_observation",
                ExecutiveError::Stopped(_) => "stopped",
                _ => "refused",
            },
        }
    }
}

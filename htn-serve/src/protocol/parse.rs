//! Reading a client's line: the JSON, its type, its fields, their values; each wrong one
//! refused with what and where (and a did-you-mean for names).

use htn_exec::executive::{Observation, Reported, StepId};
use htn_lang::did_you_mean::{Typos, closest_by};
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

use super::{MAX_MESSAGE, PROTOCOL, ProtocolError};

/// One client message, its values checked.
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// Who is there: the ack carries the mission's state.
    Hello {
        /// The protocol version the client speaks, if it says.
        protocol: Option<u64>,
    },
    /// This connection receives the pushes from now on.
    Subscribe {
        /// Also every accepted report and observation, as `echo` pushes (a picture of
        /// the mission shows them; a robot stack needs not).
        echo: bool,
    },
    /// The clock moves to `time`.
    Tick {
        /// Seconds from the mission's start.
        time: f64,
    },
    /// A robot's report on its step.
    Report {
        /// The robot.
        robot: String,
        /// Its step.
        step: StepId,
        /// Started, done or failed.
        status: Reported,
        /// For a failure: whether its effects happened.
        effects: bool,
        /// When.
        time: f64,
        /// Where the robot is, `[x, y, heading]`.
        pose: Option<[f64; 3]>,
        /// The revision the robot acts on, if it says (checked to exist).
        revision: Option<u64>,
    },
    /// The world as it is now: bounds, obstacles, closed zones, places, robots, the
    /// roadmap (what a picture of the mission draws under the robots).
    Scene {
        /// Whether to send the roadmap too (it does not change: a page asks once).
        roadmap: bool,
    },
    /// The plan in time and space: every step with its motion, its waits and the
    /// things it shares.
    Plan,
    /// A replay's timeline: the journal's messages, each with the plan after it (only
    /// on a server started with `--replay`).
    Timeline,
    /// Something seen or decided.
    Observe {
        /// When.
        time: f64,
        /// What.
        event: Observation,
    },
}

impl Request {
    /// Whether applying it changes the mission (so it is journaled, and a repeated id
    /// is answered from the first ack).
    pub fn changes(&self) -> bool {
        matches!(self, Request::Tick { .. } | Request::Report { .. } | Request::Observe { .. })
    }
}

/// A client message: its id and what it asks.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// The client's id, a string or a number: the answer's `re`.
    pub id: Value,
    /// What it asks.
    pub request: Request,
}

/// The message types, their required fields (beside `type` and `id`) and optional ones.
pub const TYPES: [(&str, &[&str], &[&str]); 8] = [
    ("hello", &[], &["protocol", "client"]),
    ("subscribe", &[], &["echo"]),
    ("scene", &[], &["roadmap"]),
    ("plan", &[], &[]),
    ("timeline", &[], &[]),
    ("tick", &["time"], &[]),
    ("report", &["robot", "step", "status", "time"], &["effects", "pose", "revision"]),
    ("observe", &["time", "event"], &[]),
];

/// The event kinds, their required fields (beside `kind`) and optional ones.
pub const KINDS: [(&str, &[&str], &[&str]); 5] = [
    ("obstacle", &["name", "vertices"], &[]),
    ("forbid", &["name", "vertices"], &[]),
    ("delay", &["robot", "factor"], &[]),
    ("goal", &["task"], &["utility"]),
    ("cancel", &["task"], &[]),
];

fn listed<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    names.into_iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

fn hint(got: &str, names: &[&str], typos: Typos) -> String {
    closest_by(got, names.iter().copied(), typos)
        .map(|h| format!("; did you mean `{h}`?"))
        .unwrap_or_default()
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// A line refused: the id to answer (`None` when there is none to read) and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Refused {
    /// The message's id, when it has a valid one.
    pub re: Option<Value>,
    /// Why.
    pub error: ProtocolError,
}

/// Reads one message.
pub fn parse(line: &str) -> Result<Message, Box<Refused>> {
    let refused = |re: Option<Value>, error| Box::new(Refused { re, error });
    if line.len() > MAX_MESSAGE {
        return Err(refused(None, ProtocolError::TooLarge { size: line.len(), limit: MAX_MESSAGE }));
    }
    let value: Value = serde_json::from_str(line).map_err(|e| {
        refused(None, ProtocolError::NotJson { line: e.line(), column: e.column(), message: e.to_string() })
    })?;
    let Value::Object(object) = value else {
        return Err(refused(None, ProtocolError::NotAnObject { found: kind_of(&value) }));
    };
    let id = object.get("id").cloned();
    let ty = object.get("type").and_then(Value::as_str).map(str::to_owned);
    let request = request(&object).map_err(|e| refused(id.clone().filter(valid_id), e))?;
    let Some(id) = id else {
        return Err(refused(
            None,
            ProtocolError::MissingField { ty: ty.unwrap_or_else(|| "?".into()), field: "id" },
        ));
    };
    if !valid_id(&id) {
        let message = format!("{} given", kind_of(&id));
        let ty = ty.unwrap_or_default();
        return Err(refused(
            None,
            ProtocolError::WrongValue { ty, field: "id".into(), expected: "a string or a number", message },
        ));
    }
    Ok(Message { id, request })
}

fn valid_id(id: &Value) -> bool {
    matches!(id, Value::String(_) | Value::Number(_))
}

fn request(object: &Map<String, Value>) -> Result<Request, ProtocolError> {
    let names: Vec<&str> = TYPES.iter().map(|t| t.0).collect();
    let ty = match object.get("type") {
        None => return Err(ProtocolError::MissingField { ty: "?".into(), field: "type" }),
        Some(Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(ProtocolError::WrongValue {
                ty: "?".into(),
                field: "type".into(),
                expected: "a string",
                message: format!("{} given; the types are {}", kind_of(other), listed(names.iter().copied())),
            });
        }
    };
    let Some(&(_, required, optional)) = TYPES.iter().find(|t| t.0 == ty) else {
        let hint = hint(ty, &names, Typos::Keys);
        return Err(ProtocolError::UnknownType {
            got: ty.to_owned(),
            known: listed(names.iter().copied()),
            hint,
        });
    };
    fields(ty, object, &[&["type", "id"], required, optional])?;
    for field in required {
        if !object.contains_key(*field) {
            return Err(ProtocolError::MissingField { ty: ty.to_owned(), field });
        }
    }
    let get = |f: &str| object.get(f).cloned().unwrap_or(Value::Null);
    Ok(match ty {
        "hello" => {
            let protocol: Option<u64> = value(ty, "protocol", get("protocol"), "a protocol version, 1")?;
            if let Some(p) = protocol
                && p != u64::from(PROTOCOL)
            {
                return Err(ProtocolError::Version { got: p, supported: PROTOCOL });
            }
            Request::Hello { protocol }
        }
        "subscribe" => Request::Subscribe {
            echo: value::<Option<bool>>(ty, "echo", get("echo"), "true or false")?.unwrap_or(false),
        },
        "scene" => Request::Scene {
            roadmap: value::<Option<bool>>(ty, "roadmap", get("roadmap"), "true or false")?.unwrap_or(true),
        },
        "plan" => Request::Plan,
        "timeline" => Request::Timeline,
        "tick" => Request::Tick { time: value(ty, "time", get("time"), "a number of seconds")? },
        "report" => {
            let status = get("status");
            let status = match status.as_str() {
                Some(s) if !["started", "done", "failed"].contains(&s) => {
                    return Err(ProtocolError::WrongValue {
                        ty: ty.into(),
                        field: "status".into(),
                        expected: "`started`, `done` or `failed`",
                        message: format!(
                            "`{s}` given{}",
                            hint(s, &["started", "done", "failed"], Typos::Keys)
                        ),
                    });
                }
                _ => value(ty, "status", status, "`started`, `done` or `failed`")?,
            };
            Request::Report {
                robot: value(ty, "robot", get("robot"), "a robot's name")?,
                step: StepId(value(ty, "step", get("step"), "a step id (a whole number)")?),
                status,
                effects: value::<Option<bool>>(ty, "effects", get("effects"), "true or false")?
                    .unwrap_or(false),
                time: value(ty, "time", get("time"), "a number of seconds")?,
                pose: value(ty, "pose", get("pose"), "[x, y, heading]")?,
                revision: value(ty, "revision", get("revision"), "a revision number")?,
            }
        }
        _ => Request::Observe {
            time: value(ty, "time", get("time"), "a number of seconds")?,
            event: event(&get("event"))?,
        },
    })
}

/// Refuses a field of `object` none of `known` names.
fn fields(ty: &str, object: &Map<String, Value>, known: &[&[&str]]) -> Result<(), ProtocolError> {
    let all: Vec<&str> = known.iter().flat_map(|k| k.iter().copied()).collect();
    match object.keys().find(|k| !all.contains(&k.as_str())) {
        Some(field) => Err(ProtocolError::UnknownField {
            ty: ty.to_owned(),
            field: field.clone(),
            known: listed(all.iter().copied()),
            hint: hint(field, &all, Typos::Keys),
        }),
        None => Ok(()),
    }
}

fn value<T: DeserializeOwned>(
    ty: &str,
    field: &str,
    v: Value,
    expected: &'static str,
) -> Result<T, ProtocolError> {
    let given = kind_of(&v);
    serde_json::from_value(v).map_err(|e| ProtocolError::WrongValue {
        ty: ty.to_owned(),
        field: field.to_owned(),
        expected,
        message: format!("{given} given ({e})"),
    })
}

fn event(v: &Value) -> Result<Observation, ProtocolError> {
    let ty = "observe";
    let Value::Object(object) = v else {
        return Err(ProtocolError::WrongValue {
            ty: ty.into(),
            field: "event".into(),
            expected: "an object with a `kind`",
            message: format!("{} given", kind_of(v)),
        });
    };
    let kinds: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
    let kind = match object.get("kind") {
        Some(Value::String(k)) => k.as_str(),
        Some(other) => {
            return Err(ProtocolError::WrongValue {
                ty: ty.into(),
                field: "event.kind".into(),
                expected: "a string",
                message: format!("{} given", kind_of(other)),
            });
        }
        None => return Err(ProtocolError::MissingField { ty: "observe event".into(), field: "kind" }),
    };
    let Some(&(_, needs, optional)) = KINDS.iter().find(|k| k.0 == kind) else {
        let message = if kind == "fail" {
            "a failure is a report: {\"type\":\"report\",\"status\":\"failed\",...}".to_owned()
        } else {
            format!(
                "`{kind}` given; the kinds are {}{}",
                listed(kinds.iter().copied()),
                hint(kind, &kinds, Typos::Keys)
            )
        };
        return Err(ProtocolError::WrongValue {
            ty: ty.into(),
            field: "event.kind".into(),
            expected: "an event kind",
            message,
        });
    };
    let at = format!("observe event {kind}");
    fields(&at, object, &[&["kind"], needs, optional])?;
    for field in needs {
        if !object.contains_key(*field) {
            return Err(ProtocolError::MissingField { ty: at, field });
        }
    }
    value(&at, "event", v.clone(), "an event as a scenario writes it")
}

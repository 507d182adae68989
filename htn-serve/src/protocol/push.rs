//! What the server sends: answers (`ack`, `error`) and pushes (`dispatch`, `revision`,
//! `finished`, `failed`), as JSON objects.

use htn_exec::executive::{Dispatch, Finished, Revised, Revision};
use serde_json::{Map, Value, json};

use super::ProtocolError;

/// `{"type":"ack","re":id, ...fields}`.
pub fn ack(id: &Value, fields: Map<String, Value>) -> Value {
    let mut out = Map::new();
    out.insert("type".into(), "ack".into());
    out.insert("re".into(), id.clone());
    out.extend(fields);
    Value::Object(out)
}

/// `{"type":"error","re":id,"code":...,"message":...}`.
pub fn error(re: Option<&Value>, e: &ProtocolError) -> Value {
    json!({"type": "error", "re": re.cloned().unwrap_or(Value::Null), "code": e.code(), "message": e.to_string()})
}

/// The pushes of a change: its revision (or the mission's failure), then the steps it
/// dispatched, then the end when it came.
pub fn pushes(revised: Option<&Revised>, dispatched: &[Dispatch], finished: Option<&Finished>) -> Vec<Value> {
    let mut out = Vec::new();
    match revised {
        Some(Revised::Revision(r)) => out.push(revision(r)),
        Some(Revised::Failed { reason }) => out.push(json!({"type": "failed", "reason": reason})),
        None => {}
    }
    out.extend(dispatched.iter().map(dispatch));
    if let Some(f) = finished {
        out.push(json!({"type": "finished", "revision": f.revision, "time": f.time, "makespan": f.makespan}));
    }
    out
}

fn tagged(ty: &str, value: impl serde::Serialize) -> Value {
    let mut v = serde_json::to_value(value).unwrap_or(Value::Null);
    if let Value::Object(o) = &mut v {
        let mut out = Map::new();
        out.insert("type".into(), ty.into());
        out.extend(std::mem::take(o));
        return Value::Object(out);
    }
    v
}

fn revision(r: &Revision) -> Value {
    tagged("revision", r)
}

fn dispatch(d: &Dispatch) -> Value {
    tagged("dispatch", d)
}

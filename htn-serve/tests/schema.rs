//! The JSON Schema files of docs/protocol/ say what the parser reads: each client
//! message's fields, which are required, and each event kind's fields.

use std::collections::BTreeSet;

use htn_serve::protocol::{KINDS, TYPES};
use serde_json::Value;

fn schema(name: &str) -> Value {
    let path = format!("{}/../docs/protocol/{name}.schema.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn keys(v: &Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

fn strings(v: &Value) -> BTreeSet<String> {
    v.as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_owned()).collect()
}

#[test]
fn each_client_message_schema_has_the_fields_the_parser_reads() {
    for (ty, required, optional) in TYPES {
        let s = schema(ty);
        let mut all: BTreeSet<String> =
            ["type", "id"].iter().chain(required).chain(optional).map(|f| f.to_string()).collect();
        assert_eq!(keys(&s["properties"]), all, "{ty}");
        all.retain(|f| !optional.contains(&f.as_str()));
        assert_eq!(strings(&s["required"]), all, "{ty}");
        assert_eq!(s["properties"]["type"]["const"], *ty);
        assert_eq!(s["additionalProperties"], false, "{ty}");
    }
}

#[test]
fn each_event_kind_schema_has_the_fields_the_parser_reads() {
    let events = schema("observe");
    let kinds = events["properties"]["event"]["oneOf"].as_array().unwrap();
    assert_eq!(kinds.len(), KINDS.len());
    for ((kind, fields, optional), s) in KINDS.iter().zip(kinds) {
        assert_eq!(s["properties"]["kind"]["const"], *kind);
        let required: BTreeSet<String> =
            std::iter::once(&"kind").chain(fields.iter()).map(|f| f.to_string()).collect();
        let all: BTreeSet<String> =
            required.iter().cloned().chain(optional.iter().map(|f| f.to_string())).collect();
        assert_eq!(keys(&s["properties"]), all, "{kind}");
        assert_eq!(strings(&s["required"]), required, "{kind}");
    }
}

#[test]
fn every_pushed_and_answer_message_has_its_schema() {
    for name in ["ack", "error", "dispatch", "revision", "finished", "failed", "echo"] {
        assert_eq!(schema(name)["properties"]["type"]["const"], name);
    }
}

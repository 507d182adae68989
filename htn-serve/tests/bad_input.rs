//! Bad input, line by line: each gets a typed error naming what and where, and the
//! session and the mission go on unchanged.

// The macros of the tests' domain name the runtime `::htn::__private`.
extern crate htn_core as htn;

mod common;

use htn_exec::executive::Executive;
use htn_serve::Session;
use serde_json::{Value, json};

/// The state a `hello` shows, but the ack's `re`.
fn state(session: &mut Session<'_>) -> Value {
    let mut v = common::values(&session.handle(1, r#"{"type":"hello","id":"state"}"#)).remove(0);
    v.as_object_mut().unwrap().remove("re");
    v
}

/// Each case: the line, the expected code, `re`, and words the message must hold.
fn cases() -> Vec<(String, &'static str, Value, &'static str)> {
    let big = format!(r#"{{"type":"tick","id":1,"time":1,"pad":"{}"}}"#, "x".repeat(70_000));
    let report = |fields: &str| format!(r#"{{"type":"report","id":"r",{fields}}}"#);
    let observe = |event: &str| format!(r#"{{"type":"observe","id":"o","time":2,"event":{event}}}"#);
    let null = Value::Null;
    let (r, o, one) = (json!("r"), json!("o"), json!(1));
    vec![
        ("not json".into(), "not_json", null.clone(), "not JSON at line 1, column 2"),
        (r#"{"type":"tick","id":1,"time":"#.into(), "not_json", null.clone(), "not JSON"),
        ("[1, 2]".into(), "not_an_object", null.clone(), "not an array"),
        (r#""hello""#.into(), "not_an_object", null.clone(), "not a string"),
        (r#"{"id":1}"#.into(), "missing_field", one.clone(), "missing field `type`"),
        (r#"{"type":"tick","time":3}"#.into(), "missing_field", null.clone(), "tick: missing field `id`"),
        (r#"{"type":"tikc","id":1,"time":3}"#.into(), "unknown_type", one.clone(), "did you mean `tick`?"),
        (r#"{"type":"helo","id":1}"#.into(), "unknown_type", one.clone(), "did you mean `hello`?"),
        (
            r#"{"type":"tick","id":1,"tme":3}"#.into(),
            "unknown_field",
            one.clone(),
            "tick: unknown field `tme`",
        ),
        (r#"{"type":"tick","id":1,"tme":3}"#.into(), "unknown_field", one.clone(), "did you mean `time`?"),
        (
            report(r#""robot":"r1","step":0,"status":"done","time":2,"efects":true"#),
            "unknown_field",
            r.clone(),
            "did you mean `effects`?",
        ),
        (r#"{"type":"tick","id":1}"#.into(), "missing_field", one.clone(), "tick: missing field `time`"),
        (
            r#"{"type":"tick","id":1,"time":"soon"}"#.into(),
            "wrong_value",
            one.clone(),
            "`time` must be a number of seconds: a string given",
        ),
        (
            r#"{"type":"tick","id":[1],"time":3}"#.into(),
            "wrong_value",
            null.clone(),
            "`id` must be a string or a number",
        ),
        (r#"{"type":5,"id":1}"#.into(), "wrong_value", one.clone(), "`type` must be a string"),
        (
            report(r#""robot":"r1","step":"zero","status":"started","time":2"#),
            "wrong_value",
            r.clone(),
            "`step` must be a step id",
        ),
        (
            report(r#""robot":"r1","step":0,"status":"strated","time":2"#),
            "wrong_value",
            r.clone(),
            "did you mean `started`?",
        ),
        (
            report(r#""robot":"r1","step":0,"status":"started","time":2,"pose":[1,2]"#),
            "wrong_value",
            r.clone(),
            "`pose` must be [x, y, heading]",
        ),
        (
            report(r#""robot":"r3","step":0,"status":"started","time":2"#),
            "unknown_robot",
            r.clone(),
            "unknown robot `r3`: known are `r1`, `r2`; did you mean `r1`?",
        ),
        (
            report(r#""robot":"r1","step":99,"status":"started","time":2"#),
            "unknown_step",
            r.clone(),
            "unknown step 99",
        ),
        (
            report(r#""robot":"r1","step":0,"status":"done","time":2"#),
            "out_of_order",
            r.clone(),
            "step 0 is dispatched: it cannot be reported done",
        ),
        (
            report(r#""robot":"r1","step":1,"status":"started","time":2"#),
            "out_of_order",
            r.clone(),
            "never dispatched",
        ),
        (
            report(r#""robot":"r2","step":0,"status":"started","time":2"#),
            "not_its_step",
            r.clone(),
            "step 0 is r1's, not r2's",
        ),
        (
            report(r#""robot":"r1","step":0,"status":"started","time":2,"revision":7"#),
            "unknown_revision",
            r.clone(),
            "unknown revision 7: the latest is 0",
        ),
        (
            r#"{"type":"tick","id":1,"time":0.5}"#.into(),
            "time_back",
            one.clone(),
            "time 0.5 s is before the executive's clock, 1 s",
        ),
        (
            report(r#""robot":"r1","step":0,"status":"started","time":0"#),
            "time_back",
            r.clone(),
            "time never goes back",
        ),
        (
            r#"{"type":"tick","id":1,"time":-1}"#.into(),
            "bad_time",
            one.clone(),
            "not a finite number of seconds",
        ),
        (big, "too_large", null.clone(), "over the limit of 65536"),
        (
            observe(r#"{"kind":"obstacel","name":"rock","vertices":[[1,1],[2,1],[2,2]]}"#),
            "wrong_value",
            o.clone(),
            "did you mean `obstacle`?",
        ),
        (
            observe(r#"{"kind":"obstacle","name":"rock"}"#),
            "missing_field",
            o.clone(),
            "observe event obstacle: missing field `vertices`",
        ),
        (
            observe(r#"{"kind":"obstacle","name":"rock","verticez":[]}"#),
            "unknown_field",
            o.clone(),
            "did you mean `vertices`?",
        ),
        (
            observe(r#"{"kind":"obstacle","name":"rock","vertices":[[1,1],[2,1]]}"#),
            "bad_observation",
            o.clone(),
            "at least 3 finite points",
        ),
        (
            observe(r#"{"kind":"obstacle","name":"rock","vertices":[[1,1],[2,1],"x"]}"#),
            "wrong_value",
            o.clone(),
            "an event as a scenario writes it",
        ),
        (
            observe(r#"{"kind":"delay","robot":"r1","factor":0.5}"#),
            "bad_observation",
            o.clone(),
            "`factor` must be 1 or more",
        ),
        (
            observe(r#"{"kind":"delay","robot":"r9","factor":2}"#),
            "unknown_robot",
            o.clone(),
            "unknown robot `r9`",
        ),
        (
            observe(r#"{"kind":"goal","task":["lok","r1","A"]}"#),
            "bad_observation",
            o.clone(),
            "unknown task `lok`",
        ),
        (
            observe(r#"{"kind":"goal","task":["look","r1","Q"]}"#),
            "bad_observation",
            o.clone(),
            "unknown object `Q`",
        ),
        (
            observe(r#"{"kind":"goal","task":["look","r1","A"],"utility":-1}"#),
            "bad_observation",
            o.clone(),
            "`utility` must be a number, 0 or more",
        ),
        (
            observe(r#"{"kind":"cancel","task":["look","r2","A"]}"#),
            "bad_observation",
            o.clone(),
            "(look r2 A) is not a goal of the mission",
        ),
        (
            observe(r#"{"kind":"fail","action":"(look r1 A)"}"#),
            "wrong_value",
            o.clone(),
            "a failure is a report",
        ),
        (observe("[1]"), "wrong_value", o.clone(), "`event` must be an object with a `kind`: an array given"),
        (
            r#"{"type":"hello","id":1,"protocol":2}"#.into(),
            "unsupported_protocol",
            one.clone(),
            "this server speaks protocol 1",
        ),
    ]
}

#[test]
fn every_bad_line_gets_a_typed_error_and_changes_nothing() {
    let mission = common::mission();
    let mut session = Session::new(Executive::new(&mission).unwrap(), "rounds");
    // r1 and r2 each have their first step in flight at 1 s.
    session.handle(1, r#"{"type":"tick","id":"t1","time":1}"#);
    let before = state(&mut session);
    let cases = cases();
    assert!(cases.len() >= 40, "{}", cases.len());
    for (line, code, re, words) in cases {
        let out = common::values(&session.handle(1, &line));
        let shown: String = line.chars().take(80).collect();
        assert_eq!(out.len(), 1, "{shown}: {out:?}");
        let e = &out[0];
        assert_eq!(e["type"], "error", "{shown}: {e}");
        assert_eq!(e["code"], code, "{shown}: {e}");
        assert_eq!(e["re"], re, "{shown}: {e}");
        let message = e["message"].as_str().unwrap();
        assert!(message.contains(words), "{shown}: {message}");
        assert_eq!(state(&mut session), before, "{shown} changed the mission");
    }
    // The session goes on: a good report after all of them is taken.
    let out = common::values(
        &session
            .handle(1, r#"{"type":"report","id":"ok","robot":"r1","step":0,"status":"started","time":2}"#),
    );
    assert_eq!(out[0]["type"], "ack", "{:?}", out);
}

#[test]
fn a_line_over_the_limit_or_not_utf8_on_stdio_is_refused_and_the_next_line_read() {
    let mission = common::mission();
    let mut session = Session::new(Executive::new(&mission).unwrap(), "rounds");
    let mut input = format!(r#"{{"type":"hello","id":"{}"}}"#, "x".repeat(70_000)).into_bytes();
    input.extend_from_slice(b"\n\xff\xfe\n{\"type\":\"tick\",\"id\":2,\"time\":0}\n");
    let mut output = Vec::new();
    htn_serve::serve_stdio(&mut session, input.as_slice(), &mut output).unwrap();
    let lines: Vec<Value> =
        String::from_utf8(output).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let codes: Vec<&str> = lines.iter().map(|l| l["code"].as_str().unwrap_or("")).collect();
    assert_eq!(codes, ["too_large", "not_json", ""]);
    assert_eq!(lines[2]["type"], "ack");
    assert_eq!(lines[2]["dispatched"], json!([0, 2]));
}

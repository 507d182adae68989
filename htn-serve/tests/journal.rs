//! The journal: a server started again on it is where it was; a repeated id is answered
//! again and not applied again; a corrupt, cut or foreign journal is refused, untouched.

// The macros of the tests' domain name the runtime `::htn::__private`.
extern crate htn_core as htn;

mod common;

use std::path::PathBuf;

use htn_exec::executive::Executive;
use htn_serve::{JournalError, Session};
use serde_json::Value;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("htn-journal-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A mission's worth of messages: r2 done with C, a rock on r1's way to B, r1 done with A.
const SCRIPT: [&str; 7] = [
    r#"{"type":"tick","id":1,"time":0}"#,
    r#"{"type":"report","id":2,"robot":"r2","step":2,"status":"started","time":0}"#,
    r#"{"type":"report","id":3,"robot":"r2","step":2,"status":"done","time":10}"#,
    r#"{"type":"observe","id":4,"time":12,"event":{"kind":"obstacle","name":"rock","vertices":[[60,45],[66,45],[66,55],[60,55]]}}"#,
    r#"{"type":"report","id":5,"robot":"r1","step":0,"status":"started","time":12}"#,
    r#"{"type":"report","id":6,"robot":"r1","step":0,"status":"done","time":15}"#,
    r#"{"type":"tick","id":7,"time":16}"#,
];

fn hello(session: &mut Session<'_>) -> Value {
    let mut v = common::values(&session.handle(9, r#"{"type":"hello","id":"h"}"#)).remove(0);
    v.as_object_mut().unwrap().remove("re");
    v
}

#[test]
fn a_session_started_again_on_its_journal_is_where_it_was_and_answers_old_ids_the_same() {
    let mission = common::mission();
    let d = dir("replay");
    let (state, acks) = {
        let mut s = Session::with_journal(Executive::new(&mission).unwrap(), "rounds", "d1", &d).unwrap();
        let acks: Vec<String> = SCRIPT.iter().map(|l| s.handle(1, l)[0].1.clone()).collect();
        (hello(&mut s), acks)
    };
    assert_eq!(state["revision"], 1, "the rock gave revision 1: {state}");
    let mut s = Session::with_journal(Executive::new(&mission).unwrap(), "rounds", "d1", &d).unwrap();
    assert_eq!(hello(&mut s), state);
    // Sent again after the restart (as a client does with what it has no ack for): the
    // same answers, nothing applied twice.
    for (line, ack) in SCRIPT.iter().zip(&acks) {
        assert_eq!(&s.handle(1, line)[0].1, ack);
    }
    assert_eq!(hello(&mut s), state);
    let lines = std::fs::read_to_string(d.join("journal.jsonl")).unwrap().lines().count();
    assert_eq!(lines, 1 + SCRIPT.len() + 1, "a header, the messages, and revision 1");
}

#[test]
fn a_repeated_id_is_answered_again_and_not_applied_again() {
    let mission = common::mission();
    let mut s = Session::new(Executive::new(&mission).unwrap(), "rounds");
    s.handle(1, SCRIPT[0]);
    let goal = r#"{"type":"observe","id":"g","time":1,"event":{"kind":"goal","task":["look","r2","B"]}}"#;
    let first = s.handle(1, goal);
    let again = s.handle(1, goal);
    assert_eq!(again, vec![first[0].clone()]);
    assert_eq!(hello(&mut s)["revision"], 1);
    let steps = hello(&mut s)["steps"].as_array().unwrap().len();
    assert_eq!(steps, 5, "the new look is planned once");
}

/// Opens a session on a journal holding `text`; the error, and whether the file is as it was.
fn refused(name: &str, text: &[u8], mission_name: &str) -> (JournalError, bool) {
    let mission = common::mission();
    let d = dir(name);
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("journal.jsonl");
    std::fs::write(&file, text).unwrap();
    let e = Session::with_journal(Executive::new(&mission).unwrap(), mission_name, "d1", &d).err().unwrap();
    (e, std::fs::read(&file).unwrap() == text)
}

const HEADER: &str = "{\"journal\":1,\"mission\":\"rounds\",\"digest\":\"d1\"}\n";

#[test]
fn a_journal_cut_in_the_middle_of_a_line_is_refused_and_left_alone() {
    let text = format!("{HEADER}{{\"message\":{}}}\n{{\"message\":{{\"type\":\"tick\",\"id\":", SCRIPT[0]);
    let (e, untouched) = refused("cut", text.as_bytes(), "rounds");
    assert!(matches!(&e, JournalError::Truncated { line: 3, .. }), "{e}");
    assert!(e.to_string().contains("journal.jsonl:3: the journal ends in the middle of a line"), "{e}");
    assert!(untouched);
}

#[test]
fn a_corrupt_journal_is_refused_with_its_line_and_left_alone() {
    let text = format!("{HEADER}{{\"message\":{}}}\nnot json\n", SCRIPT[0]);
    let (e, untouched) = refused("corrupt", text.as_bytes(), "rounds");
    assert!(matches!(&e, JournalError::Corrupt { line: 3, .. }), "{e}");
    assert!(untouched);
    let text = format!("{HEADER}{{\"mesage\":{}}}\n", SCRIPT[0]);
    let (e, untouched) = refused("entry", text.as_bytes(), "rounds");
    assert!(matches!(&e, JournalError::Corrupt { line: 2, .. }), "{e}");
    assert!(untouched);
    let (e, untouched) = refused("no-header", b"{\"message\":{}}\n", "rounds");
    assert!(e.to_string().contains("names no mission"), "{e}");
    assert!(untouched);
    // A journaled message the executive refuses now: the journal is not this mission's run.
    let text = format!("{HEADER}{{\"message\":{}}}\n", r#"{"type":"tick","id":1,"time":-5}"#);
    let (e, untouched) = refused("refused", text.as_bytes(), "rounds");
    assert!(matches!(&e, JournalError::Diverged { line: 2, .. }), "{e}");
    assert!(untouched);
}

#[test]
fn the_journal_of_another_mission_is_refused_and_left_alone() {
    let (e, untouched) = refused("other", HEADER.as_bytes(), "warehouse");
    assert_eq!(
        e.to_string().split_once(": ").unwrap().1,
        "the journal is of mission `rounds` (d1), not of `warehouse` (d1): give another --journal folder"
    );
    assert!(untouched);
}

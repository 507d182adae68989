//! What a picture of the mission asks of the session: the scene, the plan with its
//! trajectories and waits, the echo of what others sent, a replay's timeline, and the
//! simulated robot stack driving the mission to its end through the protocol.

// The macros of the tests' domain name the runtime `::htn::__private`.
extern crate htn_core as htn;

mod common;

use std::path::PathBuf;
use std::sync::Mutex;

use htn_exec::executive::Executive;
use htn_serve::Session;
use htn_serve::simulate::Simulator;
use serde_json::{Value, json};

fn ask(session: &mut Session<'_>, line: &str) -> Value {
    let out = session.handle(1, line);
    serde_json::from_str(&out.last().unwrap().1).unwrap()
}

#[test]
fn the_scene_is_the_world_as_it_is_with_the_roadmap_when_asked() {
    let mission = common::mission();
    let mut session = Session::new(Executive::new(&mission).unwrap(), "rounds");
    let scene = ask(&mut session, r#"{"type":"scene","id":1}"#);
    assert_eq!(scene["bounds"], json!({"min": [0.0, 0.0], "max": [100.0, 100.0]}));
    assert_eq!(scene["obstacles"], json!([]));
    let names: Vec<&str> =
        scene["places"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["A", "B", "C", "D"]);
    assert_eq!(scene["places"][0], json!({"name": "A", "point": [40.0, 50.0], "zone": null}));
    assert_eq!(
        scene["robots"][0],
        json!({"name": "r1", "radius": 1.0, "max_speed": 2.0, "pose": [10.0, 50.0, 0.0]})
    );
    assert!(scene["roadmap"].is_array(), "{scene}");
    assert_eq!(scene["roadmap_cut"], false);
    let bare = ask(&mut session, r#"{"type":"scene","id":2,"roadmap":false}"#);
    assert_eq!((bare.get("roadmap"), bare.get("roadmap_cut")), (None, None));
    // A rock and a closed zone: both obstacles, the zone told apart.
    let rock = r#"{"type":"observe","id":3,"time":1,"event":{"kind":"obstacle","name":"rock","vertices":[[60,30],[61,30],[61,31]]}}"#;
    let zone = r#"{"type":"observe","id":4,"time":1,"event":{"kind":"forbid","name":"pen","vertices":[[60,70],[61,70],[61,71]]}}"#;
    assert_eq!(ask(&mut session, rock)["type"], "ack");
    assert_eq!(ask(&mut session, zone)["type"], "ack");
    let scene = ask(&mut session, r#"{"type":"scene","id":5,"roadmap":false}"#);
    let obstacles: Vec<(&str, bool)> = scene["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| (o["name"].as_str().unwrap(), o["closed"].as_bool().unwrap()))
        .collect();
    assert_eq!(obstacles, [("rock", false), ("pen", true)]);
}

#[test]
fn the_plan_has_each_steps_trajectory_and_the_steps_it_waits_for() {
    let mission = common::mission();
    let mut session = Session::new(Executive::new(&mission).unwrap(), "rounds");
    let plan = ask(&mut session, r#"{"type":"plan","id":1}"#);
    assert_eq!((plan["revision"].as_u64(), plan["time"].as_f64()), (Some(0), Some(0.0)));
    let steps = plan["steps"].as_array().unwrap();
    let ids: Vec<u64> = steps.iter().map(|s| s["step"].as_u64().unwrap()).collect();
    assert_eq!(ids, [0, 1, 2, 3]);
    let ends = |s: &Value| {
        let t = s["trajectory"].as_array().unwrap();
        let (a, b) = (&t[0], &t[t.len() - 1]);
        [a[0].as_f64(), a[1].as_f64(), a[2].as_f64(), b[0].as_f64(), b[1].as_f64(), b[2].as_f64()]
            .map(Option::unwrap)
    };
    // r1: (10, 50) to A (40, 50) at 2 m/s, 0..15 s; then to B (90, 50), 15..40 s.
    assert_eq!(ends(&steps[0]), [0.0, 10.0, 50.0, 15.0, 40.0, 50.0]);
    assert_eq!(ends(&steps[1]), [15.0, 40.0, 50.0, 40.0, 90.0, 50.0]);
    assert_eq!(steps[1]["waits"], json!([0]));
    assert_eq!(steps[1]["shared"], json!([]));
    assert_eq!(steps[0]["waits"], json!([]));
    assert_eq!((steps[1]["status"].as_str(), steps[1]["robot"].as_str()), (Some("pending"), Some("r1")));
}

#[test]
fn a_subscriber_with_echo_hears_what_another_connection_reported_before_what_it_caused() {
    let mission = common::mission();
    let mut session = Session::new(Executive::new(&mission).unwrap(), "rounds");
    let watcher = session.handle(7, r#"{"type":"subscribe","id":"w","echo":true}"#);
    assert_eq!(common::values(&watcher)[0]["type"], "ack");
    session.handle(1, r#"{"type":"tick","id":1,"time":0}"#);
    session.handle(1, r#"{"type":"report","id":2,"robot":"r2","step":2,"status":"started","time":0}"#);
    let report = r#"{"type":"report","id":3,"robot":"r2","step":2,"status":"done","time":10}"#;
    let out = session.handle(1, report);
    let to_watcher: Vec<Value> =
        common::values(&out).into_iter().zip(&out).filter(|(_, o)| o.0 == 7).map(|(v, _)| v).collect();
    let types: Vec<&str> = to_watcher.iter().map(|v| v["type"].as_str().unwrap()).collect();
    assert_eq!(types, ["echo", "dispatch"]);
    assert_eq!(
        to_watcher[0],
        json!({"type": "echo", "message": serde_json::from_str::<Value>(report).unwrap(), "revision": 0})
    );
    assert_eq!(to_watcher[1]["step"], 3);
    // A tick is not echoed; a subscriber without echo hears none.
    session.handle(8, r#"{"type":"subscribe","id":"s"}"#);
    let out = session.handle(1, r#"{"type":"tick","id":4,"time":11}"#);
    assert!(out.iter().all(|(c, _)| *c == 1), "{out:?}");
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("htn-picture-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn a_replay_answers_its_timeline_and_refuses_every_change() {
    let mission = common::mission();
    let d = dir("replay");
    {
        let exec = Executive::new(&mission).unwrap();
        let mut live = Session::with_journal(exec, "rounds", "digest", &d).unwrap();
        for line in [
            r#"{"type":"tick","id":1,"time":0}"#,
            r#"{"type":"report","id":2,"robot":"r2","step":2,"status":"started","time":0}"#,
            r#"{"type":"observe","id":3,"time":5,"event":{"kind":"obstacle","name":"rock","vertices":[[24,8],[26,8],[26,12],[24,12]]}}"#,
        ] {
            assert_eq!(ask(&mut live, line)["type"], "ack", "{line}");
        }
        let e = ask(&mut live, r#"{"type":"timeline","id":4}"#);
        assert_eq!(e["code"], "not_a_replay", "{e}");
    }
    let journal = std::fs::read_to_string(d.join("journal.jsonl")).unwrap();
    let mut replay = Session::replaying(Executive::new(&mission).unwrap(), "rounds", "digest", &d).unwrap();
    let hello = ask(&mut replay, r#"{"type":"hello","id":1}"#);
    assert_eq!(hello["revision"], 1);
    assert!(hello["replay"].as_str().unwrap().ends_with("journal.jsonl"), "{hello}");
    let timeline = ask(&mut replay, r#"{"type":"timeline","id":2}"#);
    let entries = timeline["entries"].as_array().unwrap();
    let at: Vec<(u64, f64, u64, usize)> = entries
        .iter()
        .map(|e| {
            let (entry, time, revision) = (e["entry"].as_u64(), e["time"].as_f64(), e["revision"].as_u64());
            (entry.unwrap(), time.unwrap(), revision.unwrap(), e["revisions"].as_array().unwrap().len())
        })
        .collect();
    assert_eq!(at, [(0, 0.0, 0, 0), (1, 0.0, 0, 0), (2, 0.0, 0, 0), (3, 5.0, 1, 1)]);
    assert_eq!(entries[0]["message"], Value::Null);
    assert_eq!(entries[3]["message"]["event"]["name"], "rock");
    assert_eq!(entries[3]["revisions"][0]["type"], "revision");
    let statuses: Vec<&str> =
        entries[2]["steps"].as_array().unwrap().iter().map(|s| s["status"].as_str().unwrap()).collect();
    assert_eq!(statuses, ["dispatched", "started", "pending", "pending"]);
    let e = ask(&mut replay, r#"{"type":"tick","id":5,"time":6}"#);
    assert_eq!(e["code"], "stopped", "{e}");
    // The journal was read, never written.
    assert_eq!(std::fs::read_to_string(d.join("journal.jsonl")).unwrap(), journal);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_simulated_stack_drives_the_mission_to_its_end_on_the_schedule() {
    let mission = common::mission();
    let session = Mutex::new(Session::new(Executive::new(&mission).unwrap(), "rounds"));
    let heard = Mutex::new(Vec::new());
    session.lock().unwrap().handle(9, r#"{"type":"subscribe","id":"w"}"#);
    let deliver = |out: Vec<(u64, String)>| heard.lock().unwrap().extend(out);
    let mut sim = Simulator::new(&session, 2, 4.0);
    let statuses = || {
        let out = session.lock().unwrap().handle(1, r#"{"type":"hello","id":"h"}"#);
        let ack: Value = serde_json::from_str(&out[0].1).unwrap();
        ack["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["status"].as_str().unwrap().to_owned())
            .collect::<Vec<_>>()
    };
    sim.frame(0.0, &deliver);
    assert_eq!(statuses(), ["started", "started", "pending", "pending"]);
    // r2's first step ends at 10 s: done then, and its next one starts then.
    sim.frame(12.0, &deliver);
    assert_eq!(statuses(), ["started", "done", "started", "pending"]);
    sim.frame(100.0, &deliver);
    assert_eq!(statuses(), ["done", "done", "done", "done"]);
    assert!(sim.over());
    let pushed: Vec<Value> = common::values(&heard.lock().unwrap());
    let dispatched: Vec<(u64, f64)> = pushed
        .iter()
        .filter(|p| p["type"] == "dispatch")
        .map(|p| (p["step"].as_u64().unwrap(), p["start"].as_f64().unwrap()))
        .collect();
    assert_eq!(dispatched, [(0, 0.0), (2, 0.0), (3, 10.0), (1, 15.0)]);
    let finished: Vec<&Value> = pushed.iter().filter(|p| p["type"] == "finished").collect();
    assert_eq!(finished.len(), 1);
    assert_eq!(finished[0]["makespan"], 40.0);
}

/// r1 opens the gate (at 30 m, 15 s), r2 looks through it (from 10 m, 0 s): r2's look
/// waits for r1's opening, and they share the gate.
mod gate {
    use geo_planner::{Pose, Robot, World};
    use htn_core::prelude::*;
    use htn_exec::Mission;
    use nalgebra::Point2;

    htn_macros::domain! {
        name: "gate",
        types: { Rover: robot, Gate: place },
        predicates: { open(Gate), seen(Gate) },
        tasks: [open_it, look],
    }
    htn_macros::operator! {
        pub open_it(r: Rover, g: Gate) { attitude: [reach(r, g)], add: [open(g)] }
    }
    htn_macros::operator! {
        pub look(r: Rover, g: Gate) { pre: [open(g)], attitude: [reach(r, g)], add: [seen(g)] }
    }

    pub fn mission() -> Mission<'static> {
        let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
        let r1 = b.add_object::<Rover>("r1").unwrap();
        let r2 = b.add_object::<Rover>("r2").unwrap();
        let g = b.add_object::<Gate>("gate").unwrap();
        b.add_task(open_it(r1, g)).unwrap();
        b.add_task(look(r2, g)).unwrap();
        let p = Point2::new;
        let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
            .robot(Robot::new("r1", 1.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
            .robot(Robot::new("r2", 1.0, 2.0, Pose::new(p(40.0, 70.0), 0.0)))
            .objective("gate", p(40.0, 50.0))
            .build()
            .unwrap();
        Mission { domain: &DOMAIN, problem: b.build(), world, config: SearchConfig::default() }
    }
}

#[test]
fn a_step_waiting_for_another_robots_step_names_it_and_what_they_share() {
    let mission = gate::mission();
    let mut session = Session::new(Executive::new(&mission).unwrap(), "gate");
    let plan = ask(&mut session, r#"{"type":"plan","id":1}"#);
    let steps: Vec<(&str, f64, &Value, &Value)> = plan["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s["action"].as_str().unwrap(), s["start"].as_f64().unwrap(), &s["waits"], &s["shared"]))
        .collect();
    let (empty, zero) = (json!([]), json!([0]));
    let gate = json!(["gate"]);
    assert_eq!(steps, [("(open_it r1 gate)", 0.0, &empty, &empty), ("(look r2 gate)", 15.0, &zero, &gate)]);
}

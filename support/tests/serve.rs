//! `htn serve` as a robot stack sees it: over --stdio, over --listen on 127.0.0.1, and
//! killed (SIGKILL) at random points of a scripted mission, started again on its journal,
//! and finishing the mission as an uninterrupted run does.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::Duration;

use serde_json::{Value, json};

const WAREHOUSE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/mission/warehouse.toml");
const WAIT: Duration = Duration::from_secs(60);

/// A rock on the sampler's way to the corner at 5 s, the top aisle closed at 10 s (as
/// examples/executive/client.py).
fn events() -> Vec<(f64, Value)> {
    vec![
        (
            5.0,
            json!({"kind": "obstacle", "name": "rock", "vertices": [[2.6, 9.6], [3.2, 9.6], [3.2, 10.2], [2.6, 10.2]]}),
        ),
        (
            10.0,
            json!({"kind": "forbid", "name": "top aisle", "vertices": [[16.0, 14.2], [17.0, 14.2], [17.0, 15.2], [16.0, 15.2]]}),
        ),
    ]
}

/// A server on --stdio, its output read line by line on a thread.
struct Server {
    child: Child,
    stdin: ChildStdin,
    lines: Receiver<String>,
}

impl Server {
    fn start(journal: Option<&Path>) -> Self {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_htn"));
        cmd.args(["serve", WAREHOUSE, "--stdio"]);
        if let Some(dir) = journal {
            cmd.arg("--journal").arg(dir);
        }
        let mut child = cmd
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("htn serve starts");
        let stdin = child.stdin.take().unwrap();
        let stdout = child.stdout.take().unwrap();
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Self { child, stdin, lines }
    }

    fn send(&mut self, line: &str) {
        writeln!(self.stdin, "{line}").unwrap();
        self.stdin.flush().unwrap();
    }

    /// Sends `line` and reads up to its answer: the pushes before it, then the answer.
    fn exchange(&mut self, line: &str) -> (Vec<Value>, Value) {
        let id: Value = serde_json::from_str::<Value>(line).unwrap()["id"].clone();
        self.send(line);
        let mut pushes = Vec::new();
        loop {
            let text = self.lines.recv_timeout(WAIT).expect("an answer within a minute");
            let v: Value = serde_json::from_str(&text).expect("one JSON object per line");
            if matches!(v["type"].as_str(), Some("ack" | "error")) && v["re"] == id {
                return (pushes, v);
            }
            pushes.push(v);
        }
    }

    fn kill(mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }
}

/// The mission's state as `hello` shows it (without `re`).
fn state(server: &mut Server) -> Value {
    let (_, mut ack) = server.exchange(r#"{"type":"hello","id":"state"}"#);
    ack.as_object_mut().unwrap().remove("re");
    ack
}

/// The robots of the stack: what each drives, what it sent and was answered.
#[derive(Default)]
struct Robots {
    script: Vec<String>,
    answers: Vec<Value>,
    flying: Vec<(u64, String, f64)>,
    to_start: Vec<u64>,
    finished: bool,
}

impl Robots {
    /// Sends `message` with the next id; acts on the pushes it causes.
    fn send(&mut self, server: &mut Server, mut message: Value) {
        message["id"] = json!(self.script.len() + 1);
        let line = message.to_string();
        let (pushes, ack) = server.exchange(&line);
        assert_eq!(ack["type"], "ack", "{line}: {ack}");
        for p in &pushes {
            match p["type"].as_str() {
                Some("dispatch") => {
                    let step = p["step"].as_u64().unwrap();
                    self.flying.push((
                        step,
                        p["robot"].as_str().unwrap().to_owned(),
                        p["end"].as_f64().unwrap(),
                    ));
                    self.to_start.push(step);
                }
                Some("revision") => {
                    assert_eq!(p["valid"], true, "{p}");
                    let removed: Vec<u64> =
                        p["removed"].as_array().unwrap().iter().filter_map(Value::as_u64).collect();
                    self.flying.retain(|f| !removed.contains(&f.0));
                }
                Some("finished") => self.finished = true,
                other => panic!("unexpected push {other:?}: {p}"),
            }
        }
        self.script.push(line);
        self.answers.push(ack);
    }
}

/// Plays the robots to the end of the mission, as examples/executive/client.py does:
/// every message sent, and every answer.
fn drive(server: &mut Server) -> (Vec<String>, Vec<Value>) {
    let mut robots = Robots::default();
    robots.send(server, json!({"type": "subscribe"}));
    let (mut now, mut events) = (0.0_f64, events());
    robots.send(server, json!({"type": "tick", "time": now}));
    for _ in 0..1000 {
        if robots.finished {
            break;
        }
        for step in std::mem::take(&mut robots.to_start) {
            if let Some((_, robot, _)) = robots.flying.iter().find(|f| f.0 == step).cloned() {
                robots.send(
                    server,
                    json!({"type": "report", "robot": robot, "step": step, "status": "started", "time": now}),
                );
            }
        }
        let ends = robots.flying.iter().map(|f| f.2);
        let next = ends.chain(events.iter().map(|e| e.0)).fold(f64::INFINITY, f64::min);
        now = if next.is_finite() { now.max(next) } else { now + 1.0 };
        robots.flying.sort_by(|a, b| a.2.total_cmp(&b.2));
        for (step, robot, end) in robots.flying.clone() {
            if end <= now && robots.flying.iter().any(|f| f.0 == step) {
                robots.flying.retain(|f| f.0 != step);
                robots.send(
                    server,
                    json!({"type": "report", "robot": robot, "step": step, "status": "done", "time": now}),
                );
            }
        }
        while events.first().is_some_and(|e| e.0 <= now) {
            let (_, event) = events.remove(0);
            robots.send(server, json!({"type": "observe", "time": now, "event": event}));
        }
        robots.send(server, json!({"type": "tick", "time": now}));
    }
    assert!(robots.finished, "the mission ends");
    (robots.script, robots.answers)
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("htn-serve-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The ids of the messages in a journal, in order.
fn journaled(dir: &Path) -> Vec<u64> {
    // Killed before it had planned and opened its journal: nothing journaled.
    let text = std::fs::read_to_string(dir.join("journal.jsonl")).unwrap_or_default();
    text.lines()
        .skip(1)
        .filter_map(|l| serde_json::from_str::<Value>(l).unwrap()["message"]["id"].as_u64())
        .collect()
}

#[test]
fn the_warehouse_mission_runs_to_its_end_over_stdio_with_a_rock_and_a_closed_aisle() {
    let mut server = Server::start(None);
    let hello = state(&mut server);
    assert_eq!(hello["protocol"], 1);
    assert_eq!(hello["mission"], "warehouse");
    assert_eq!(hello["robots"][0]["name"], "picker");
    assert_eq!(hello["steps"].as_array().unwrap().len(), 5);
    let (_, answers) = drive(&mut server);
    let end = state(&mut server);
    assert_eq!(end["revision"], 2, "the rock and the closed aisle: {end}");
    assert!(
        end["steps"]
            .as_array()
            .unwrap()
            .iter()
            .all(|s| matches!(s["status"].as_str(), Some("done" | "failed")))
    );
    assert!(answers.iter().all(|a| a["type"] == "ack"));
    server.kill();
}

/// A small deterministic generator (the test's randomness is replayable).
struct Lcg(u64);

impl Lcg {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) % n
    }
}

#[test]
fn killed_at_random_points_and_started_again_on_its_journal_it_loses_nothing_and_applies_nothing_twice() {
    let runs: u64 = std::env::var("HTN_KILL_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(100);
    // The uninterrupted run: the script, its answers, the end.
    let dir = fresh("reference");
    let mut server = Server::start(Some(&dir));
    let (script, answers) = drive(&mut server);
    let end = state(&mut server);
    server.kill();
    let all: Vec<u64> = (2..=script.len() as u64).collect();
    assert_eq!(journaled(&dir), all, "every message but the subscription, once");
    let mut rng = Lcg(28);
    for run in 0..runs {
        let dir = fresh(&format!("run{run}"));
        let k = rng.below(script.len() as u64) as usize;
        let mut server = Server::start(Some(&dir));
        for (line, answer) in script.iter().zip(&answers).take(k) {
            assert_eq!(&server.exchange(line).1, answer, "run {run}: {line}");
        }
        // Message k is sent and the server killed at once, or a little later: before,
        // during or after it is applied and journaled.
        server.send(&script[k]);
        std::thread::sleep(Duration::from_micros(rng.below(3000)));
        server.kill();
        let acked: Vec<u64> = (2..=k as u64).collect();
        let kept = journaled(&dir);
        assert!(kept.starts_with(&acked), "run {run}: acked {acked:?}, journaled {kept:?}");
        // Started again: it resubscribes, and sends again what it has no answer for,
        // and the last message it had one for (answered again, not applied again).
        let mut server = Server::start(Some(&dir));
        server.exchange(&script[0]);
        for (line, answer) in script.iter().zip(&answers).skip(k.max(2) - 1) {
            assert_eq!(&server.exchange(line).1, answer, "run {run}, killed at {k}: {line}");
        }
        assert_eq!(state(&mut server), end, "run {run}, killed at {k}");
        server.kill();
        assert_eq!(journaled(&dir), all, "run {run}, killed at {k}: each message once");
        let _ = std::fs::remove_dir_all(&dir);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn over_a_websocket_a_subscriber_sees_what_another_connection_causes() {
    use tungstenite::Message as Frame;
    let mut child = Command::new(env!("CARGO_BIN_EXE_htn"))
        .args(["serve", WAREHOUSE, "--listen", "127.0.0.1:0"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = BufReader::new(child.stderr.take().unwrap());
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in stderr.lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    let addr = loop {
        let line = rx.recv_timeout(WAIT).expect("the server says where it listens");
        if let Some(a) = line.split("listening on ws://").nth(1) {
            break a.trim().to_owned();
        }
    };
    let connect = || {
        let stream = std::net::TcpStream::connect(&addr).unwrap();
        stream.set_read_timeout(Some(WAIT)).unwrap();
        tungstenite::client::client(format!("ws://{addr}/"), stream).unwrap().0
    };
    let read = |ws: &mut tungstenite::WebSocket<std::net::TcpStream>| -> Value {
        match ws.read().unwrap() {
            Frame::Text(t) => serde_json::from_str(t.as_str()).unwrap(),
            other => panic!("{other:?}"),
        }
    };
    let (mut watcher, mut robot) = (connect(), connect());
    watcher.send(Frame::text(r#"{"type":"subscribe","id":"w"}"#)).unwrap();
    assert_eq!(read(&mut watcher)["re"], "w");
    robot.send(Frame::text(r#"{"type":"tick","id":"t","time":0}"#)).unwrap();
    let ack = read(&mut robot);
    assert_eq!((ack["type"].as_str(), ack["re"].as_str()), (Some("ack"), Some("t")), "{ack}");
    assert_eq!(ack["dispatched"], json!([0, 3]));
    let pushed: Vec<Value> = (0..2).map(|_| read(&mut watcher)).collect();
    let actions: Vec<&str> = pushed.iter().map(|p| p["action"].as_str().unwrap()).collect();
    assert_eq!(actions, ["(photo picker shelf_end)", "(sample sampler corner)"]);
    robot.send(Frame::text("not json")).unwrap();
    let e = read(&mut robot);
    assert_eq!((e["code"].as_str(), &e["re"]), (Some("not_json"), &Value::Null));
    // The same listener answers a plain GET.
    let mut http = std::net::TcpStream::connect(&addr).unwrap();
    http.set_read_timeout(Some(WAIT)).unwrap();
    http.write_all(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n").unwrap();
    let mut reply = String::new();
    let _ = std::io::Read::read_to_string(&mut http, &mut reply);
    assert!(reply.starts_with("HTTP/1.1 200 OK"), "{reply}");
    child.kill().unwrap();
    child.wait().unwrap();
}

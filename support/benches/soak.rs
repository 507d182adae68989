//! The executive's soak bench over loopback: `htn serve`'s WebSocket server in this
//! process, the 8-robot warehouse (examples/executive/warehouse8.toml), 50 subscribers,
//! and one robot stack sending 10,000 observations and reports at up to 200 per second
//! (with the ticks that move its clock). It prints the latency from an observation's
//! send to its revision's arrival at the subscribers (p50, p99), the messages lost (acks
//! not received, revisions a subscriber missed: must be 0), and the process's memory at
//! the start, at each quarter, and at the end. Bounded: it stops after its messages or
//! ten minutes, whichever comes first.
//!
//! ```text
//! cargo bench -p htn-support --bench soak
//! HTN_SOAK_MESSAGES=2000 HTN_SOAK_RATE=400 HTN_SOAK_SUBSCRIBERS=10 cargo bench -p htn-support --bench soak
//! HTN_SOAK_ROCKS=0 cargo bench -p htn-support --bench soak   # no rocks: the world stays as it is
//! ```
//!
//! The observations: a robot slower by a factor of 1 (a change that changes nothing, so
//! that every one costs a whole watch and repair without the world filling up), and one
//! in 50 (`HTN_SOAK_ROCKS`; 0: none) a small rock at a random place of the map (some
//! block a step to come, some are refused as they cover a robot). Each rock makes the
//! world, and so its graphs, larger for good: the memory that grows with the rocks is
//! the world's, the rest the server's. Never run by CI: it takes a minute.

use std::net::{TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use tungstenite::{Message as Frame, WebSocket};

use htn::SearchConfig;
use htn::execute::Mission;
use htn::execute::executive::Executive;
use htn_serve::Session;
use htn_support::mission::{domain, file};

const DEADLINE: Duration = Duration::from_secs(600);

fn setting(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// The resident memory of this process (kB), from /proc.
fn rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn connect(addr: &str) -> WebSocket<TcpStream> {
    let stream = TcpStream::connect(addr).expect("connects");
    stream.set_nodelay(true).unwrap();
    stream.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    tungstenite::client::client(format!("ws://{addr}/"), stream).expect("handshake").0
}

fn read(ws: &mut WebSocket<TcpStream>) -> Option<Value> {
    match ws.read() {
        Ok(Frame::Text(t)) => serde_json::from_str(t.as_str()).ok(),
        _ => None,
    }
}

/// A small deterministic generator.
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

/// What the robot stack did.
#[derive(Default)]
struct Sent {
    /// When the observation that made each revision was sent.
    revision_sent: Vec<(u64, Instant)>,
    /// Send-to-ack time of each observation (s).
    acked: Vec<f64>,
    lost_acks: u64,
    refused: u64,
    observations: u64,
    reports: u64,
    ticks: u64,
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!("soak: a bench; run it with `cargo bench -p htn-support --bench soak`");
        return;
    }
    let messages = setting("HTN_SOAK_MESSAGES", 10_000);
    let rate = setting("HTN_SOAK_RATE", 200).max(1);
    let subscribers = setting("HTN_SOAK_SUBSCRIBERS", 50) as usize;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/executive/warehouse8.toml");
    let loaded = file::load(std::path::Path::new(path)).expect("the 8-robot mission loads");
    let mission = Mission {
        domain: &domain::DOMAIN,
        problem: loaded.problem,
        world: loaded.world,
        config: SearchConfig::first_plan(),
    };
    let exec = Executive::new(&mission).expect("plans").with_budget(Duration::from_secs(2));
    let robots: Vec<String> = exec.robots().into_iter().map(|r| r.name).collect();
    let session = Mutex::new(Session::new(exec, &loaded.name));
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let stop = AtomicBool::new(false);
    let last_revision = AtomicU64::new(u64::MAX);
    let received: Mutex<Vec<Vec<(u64, Instant)>>> = Mutex::new(Vec::new());
    let mut memory = vec![("start", 0u64)];
    println!(
        "soak: {} robots, {subscribers} subscribers, {messages} observations and reports at up to {rate}/s over ws://{addr}",
        robots.len()
    );
    std::thread::scope(|scope| {
        scope.spawn(|| htn_serve::serve_listen(&session, &listener, &stop, &|_| ()));
        for _ in 0..subscribers {
            scope.spawn(|| {
                let mut ws = connect(&addr);
                ws.get_ref().set_read_timeout(Some(Duration::from_millis(200))).unwrap();
                ws.send(Frame::text(r#"{"type":"subscribe","id":"s"}"#)).unwrap();
                // Room for every revision, written once (resident from the start): the
                // memory measured grows with the server, not with this record.
                let mut got = vec![(0, Instant::now()); messages as usize];
                got.clear();
                let started = Instant::now();
                loop {
                    if let Some(v) = read(&mut ws)
                        && v["type"] == "revision"
                        && let Some(n) = v["revision"].as_u64()
                    {
                        got.push((n, Instant::now()));
                    }
                    let last = last_revision.load(Ordering::Relaxed);
                    if got.last().is_some_and(|g| g.0 >= last)
                        || started.elapsed() > DEADLINE + Duration::from_secs(30)
                    {
                        break;
                    }
                    if stop.load(Ordering::Relaxed) && last == u64::MAX {
                        break;
                    }
                }
                let _ = ws.close(None);
                lock(&received).push(got);
            });
        }
        // Let the subscribers subscribe.
        std::thread::sleep(Duration::from_millis(500));
        let sent = drive(&addr, &robots, messages, rate, &mut memory);
        let last = sent.revision_sent.last().map_or(0, |r| r.0);
        last_revision.store(last, Ordering::Relaxed);
        // The subscribers read to the last revision, then the server stops.
        while lock(&received).len() < subscribers {
            std::thread::sleep(Duration::from_millis(50));
        }
        stop.store(true, Ordering::Relaxed);
        memory.push(("end", rss_kb()));
        report(&sent, &lock(&received), last, &memory);
    });
}

fn drive(
    addr: &str,
    robots: &[String],
    messages: u64,
    rate: u64,
    memory: &mut Vec<(&'static str, u64)>,
) -> Sent {
    let mut ws = connect(addr);
    // Written once, as the subscribers' records are.
    let mut sent = Sent {
        revision_sent: vec![(0, Instant::now()); messages as usize],
        acked: vec![0.0; messages as usize],
        ..Sent::default()
    };
    sent.revision_sent.clear();
    sent.acked.clear();
    memory[0].1 = rss_kb();
    let mut next_id = 0u64;
    let mut flying: Vec<(u64, String, f64)> = Vec::new();
    let mut to_start: Vec<u64> = Vec::new();
    let mut rng = Lcg(29);
    let (mut now, mut finished) = (0.0_f64, false);
    let started = Instant::now();
    let mut exchange =
        |ws: &mut WebSocket<TcpStream>, mut m: Value, sent: &mut Sent| -> Option<(Vec<Value>, Value)> {
            next_id += 1;
            m["id"] = json!(next_id);
            // At most `rate` messages a second.
            let due = started + Duration::from_secs_f64(next_id as f64 / rate as f64);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
            let at = Instant::now();
            ws.send(Frame::text(m.to_string())).ok()?;
            let mut pushes = Vec::new();
            loop {
                let Some(v) = read(ws) else {
                    sent.lost_acks += 1;
                    return None;
                };
                if v["re"] == json!(next_id) {
                    if v["type"] == "error" {
                        sent.refused += 1;
                    }
                    if m["type"] == "observe" {
                        sent.acked.push(at.elapsed().as_secs_f64());
                        if let Some(r) = pushes.iter().find(|p: &&Value| p["type"] == "revision") {
                            sent.revision_sent.push((r["revision"].as_u64().unwrap_or(0), at));
                        }
                    }
                    return Some((pushes, v));
                }
                pushes.push(v);
            }
        };
    let on = |pushes: &[Value],
              flying: &mut Vec<(u64, String, f64)>,
              to_start: &mut Vec<u64>,
              finished: &mut bool| {
        for p in pushes {
            match p["type"].as_str() {
                Some("dispatch") => {
                    let step = p["step"].as_u64().unwrap_or(0);
                    flying.push((
                        step,
                        p["robot"].as_str().unwrap_or("").to_owned(),
                        p["end"].as_f64().unwrap_or(0.0),
                    ));
                    to_start.push(step);
                }
                Some("revision") => {
                    let removed: Vec<u64> = p["removed"]
                        .as_array()
                        .map(|a| a.iter().filter_map(Value::as_u64).collect())
                        .unwrap_or_default();
                    flying.retain(|f| !removed.contains(&f.0));
                }
                Some("finished") => *finished = true,
                _ => {}
            }
        }
    };
    if let Some((p, _)) = exchange(&mut ws, json!({"type": "subscribe"}), &mut sent) {
        on(&p, &mut flying, &mut to_start, &mut finished);
    }
    let rocks = setting("HTN_SOAK_ROCKS", 50);
    let mut quarter = 1;
    while sent.observations + sent.reports < messages && started.elapsed() < DEADLINE {
        let done = sent.observations + sent.reports;
        if done >= quarter * messages / 4 && quarter < 4 {
            memory.push((["", "25%", "50%", "75%"][quarter as usize], rss_kb()));
            quarter += 1;
        }
        let message = if let Some(step) = to_start.pop() {
            let Some((_, robot, _)) = flying.iter().find(|f| f.0 == step).cloned() else { continue };
            sent.reports += 1;
            json!({"type": "report", "robot": robot, "step": step, "status": "started", "time": now})
        } else if let Some(i) = flying.iter().position(|f| f.2 <= now) {
            let (step, robot, _) = flying.remove(i);
            sent.reports += 1;
            json!({"type": "report", "robot": robot, "step": step, "status": "done", "time": now})
        } else if finished || done.is_multiple_of(2) {
            sent.observations += 1;
            let event = if rocks > 0 && sent.observations.is_multiple_of(rocks) {
                let (x, y) = (1.0 + rng.unit() * 20.0, 1.0 + rng.unit() * 13.0);
                json!({"kind": "obstacle", "name": format!("rock {}", sent.observations),
                       "vertices": [[x, y], [x + 0.2, y], [x + 0.2, y + 0.2], [x, y + 0.2]]})
            } else {
                let robot = &robots[(rng.unit() * robots.len() as f64) as usize % robots.len()];
                json!({"kind": "delay", "robot": robot, "factor": 1.0})
            };
            json!({"type": "observe", "time": now, "event": event})
        } else {
            let next = flying.iter().map(|f| f.2).fold(f64::INFINITY, f64::min);
            now = if next.is_finite() { now.max(next) } else { now + 1.0 };
            sent.ticks += 1;
            json!({"type": "tick", "time": now})
        };
        if let Some((p, _)) = exchange(&mut ws, message, &mut sent) {
            on(&p, &mut flying, &mut to_start, &mut finished);
        }
    }
    let _ = ws.close(None);
    sent
}

fn report(sent: &Sent, received: &[Vec<(u64, Instant)>], last: u64, memory: &[(&str, u64)]) {
    let sent_at: std::collections::HashMap<u64, Instant> = sent.revision_sent.iter().copied().collect();
    let mut latencies: Vec<f64> = Vec::new();
    let mut missed = 0u64;
    for got in received {
        let seen: std::collections::HashSet<u64> = got.iter().map(|g| g.0).collect();
        missed += sent_at.keys().filter(|r| !seen.contains(r)).count() as u64;
        for (r, at) in got {
            if let Some(s) = sent_at.get(r) {
                latencies.push(at.duration_since(*s).as_secs_f64() * 1e3);
            }
        }
    }
    latencies.sort_by(f64::total_cmp);
    let mut acked: Vec<f64> = sent.acked.iter().map(|s| s * 1e3).collect();
    acked.sort_by(f64::total_cmp);
    println!(
        "messages: {} observations, {} reports, {} ticks; refused {}; revisions {last}",
        sent.observations, sent.reports, sent.ticks, sent.refused
    );
    println!(
        "observation to revision at the subscribers: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms ({} deliveries)",
        percentile(&latencies, 0.5),
        percentile(&latencies, 0.99),
        latencies.last().copied().unwrap_or(f64::NAN),
        latencies.len()
    );
    println!(
        "observation to its ack at the sender: p50 {:.2} ms, p99 {:.2} ms",
        percentile(&acked, 0.5),
        percentile(&acked, 0.99)
    );
    println!("lost: {} acks, {missed} revisions missed by subscribers", sent.lost_acks);
    let rows: Vec<String> =
        memory.iter().map(|(when, kb)| format!("{when} {:.1} MiB", *kb as f64 / 1024.0)).collect();
    println!("memory (whole process, server and clients): {}", rows.join(", "));
}

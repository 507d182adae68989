//! `--simulate SPEED`: the robot stack played by the server itself, for a mission
//! watched with no robots connected. It is a client of the session like any other: it
//! sends `tick`s with a clock that runs SPEED times the wall clock, reports each step it
//! is dispatched `started` at once and `done` at its expected end (later when a robot
//! was slowed; never when an observation stopped it), and stops when the mission is
//! finished or failed.

use std::collections::VecDeque;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::session::{Conn, Session};

/// How often the simulated clock ticks (wall time).
pub const FRAME: Duration = Duration::from_millis(50);

/// The most messages the simulator sends in one frame (reports of steps ending then,
/// and the tick); a mission with more steps ending in one frame catches up next frame.
const PER_FRAME: usize = 1000;

/// The simulated robot stack of one session (see the [module](self)).
pub struct Simulator<'s, 'a> {
    session: &'s Mutex<Session<'a>>,
    conn: Conn,
    speed: f64,
    next_id: u64,
    over: bool,
    subscribed: bool,
    queue: VecDeque<Value>,
    /// Steps whose report was refused (a step no robot acts in, say): not tried again.
    refused: Vec<Value>,
}

fn lock<'m, 'a>(m: &'m Mutex<Session<'a>>) -> std::sync::MutexGuard<'m, Session<'a>> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl<'s, 'a> Simulator<'s, 'a> {
    /// The simulator of `session`, speaking as connection `conn`, its clock `speed` times
    /// the wall clock (1: real time).
    pub fn new(session: &'s Mutex<Session<'a>>, conn: Conn, speed: f64) -> Self {
        Self {
            session,
            conn,
            speed,
            next_id: 0,
            over: false,
            subscribed: false,
            queue: VecDeque::new(),
            refused: Vec::new(),
        }
    }

    /// Whether the mission is over (finished, failed, or every step done or failed).
    pub fn over(&self) -> bool {
        self.over
    }

    /// Runs until the mission is over or `stop` is set: waits for a first subscriber
    /// (the clock starts when someone watches), then ticks every [`FRAME`]. What its
    /// messages push to the other connections goes to `deliver`.
    pub fn run(
        &mut self,
        stop: &AtomicBool,
        deliver: &dyn Fn(Vec<(Conn, String)>),
        log: &(dyn Fn(&str) + Sync),
    ) {
        while !stop.load(Ordering::Relaxed) && lock(self.session).subscribers() == 0 {
            std::thread::sleep(FRAME);
        }
        let start = self.clock().unwrap_or(0.0);
        let wall = Instant::now();
        log(&format!("simulating the robots at {} times real time from {start} s", self.speed));
        while !stop.load(Ordering::Relaxed) && !self.over {
            let target = start + wall.elapsed().as_secs_f64() * self.speed;
            self.frame(target, deliver);
            std::thread::sleep(FRAME);
        }
        if self.over {
            log("the simulated mission is over");
        }
    }

    /// One frame: the steps ending by `target` reported done, in the order they end,
    /// then the clock ticked to `target` (or left where it is, if a client moved it
    /// further); each step dispatched reported started at once. The first frame
    /// subscribes the simulator (it hears of its dispatches as any robot stack does).
    pub fn frame(&mut self, target: f64, deliver: &dyn Fn(Vec<(Conn, String)>)) {
        if !self.subscribed {
            self.subscribed = true;
            self.queue.push_back(json!({"type": "subscribe"}));
            self.send(deliver);
        }
        for _ in 0..PER_FRAME {
            let Some((steps, now)) = self.state() else { return };
            if steps.iter().all(|s| s["status"] == "done" || s["status"] == "failed") {
                self.over = true;
                return;
            }
            let ending = steps
                .iter()
                .filter(|s| s["status"] == "started" && !self.refused.contains(&s["step"]))
                .filter_map(|s| Some((s["end"].as_f64()?, s)))
                .filter(|(end, _)| *end <= target)
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let Some((end, s)) = ending else { break };
            self.queue.push_back(json!({
                "type": "report", "robot": s["robot"], "step": s["step"], "status": "done",
                "time": end.max(now),
            }));
            self.send(deliver);
            if self.over {
                return;
            }
        }
        let now = self.clock().unwrap_or(target);
        self.queue.push_back(json!({"type": "tick", "time": target.max(now)}));
        self.send(deliver);
    }

    /// Sends what is queued, and what its answers call for (a dispatched step reported
    /// started), in order.
    fn send(&mut self, deliver: &dyn Fn(Vec<(Conn, String)>)) {
        for _ in 0..PER_FRAME {
            let Some(mut message) = self.queue.pop_front() else { return };
            self.next_id += 1;
            message["id"] = json!(format!("sim-{}", self.next_id));
            let out = lock(self.session).handle(self.conn, &message.to_string());
            let (mine, others): (Vec<_>, Vec<_>) = out.into_iter().partition(|(c, _)| *c == self.conn);
            deliver(others);
            for (_, text) in mine {
                let Ok(v) = serde_json::from_str::<Value>(&text) else { continue };
                match v["type"].as_str() {
                    Some("error") if message["type"] == "report" => {
                        self.refused.push(message["step"].clone())
                    }
                    Some("dispatch") => {
                        let now = self.clock().unwrap_or(0.0);
                        self.queue.push_back(json!({
                            "type": "report", "robot": v["robot"], "step": v["step"],
                            "status": "started", "time": v["start"].as_f64().unwrap_or(now).max(now),
                        }));
                    }
                    Some("finished" | "failed") => self.over = true,
                    _ => {}
                }
            }
        }
    }

    /// The steps and the clock, as `hello` tells them.
    fn state(&mut self) -> Option<(Vec<Value>, f64)> {
        self.next_id += 1;
        let hello = json!({"type": "hello", "id": format!("sim-{}", self.next_id)});
        let out = lock(self.session).handle(self.conn, &hello.to_string());
        let ack: Value = serde_json::from_str(&out.last()?.1).ok()?;
        Some((ack["steps"].as_array()?.clone(), ack["time"].as_f64()?))
    }

    fn clock(&mut self) -> Option<f64> {
        self.state().map(|s| s.1)
    }
}

//! A session: the executive of one mission, its journal, its subscribers, and the acks
//! of the ids it has seen. Transports feed it lines and send what it returns.

use std::collections::{BTreeSet, HashMap};
use std::path::Path;

use htn_exec::executive::{Executive, Report, Revised};
use serde_json::{Map, Value, json};

use crate::journal::{self, Entry, Journal, JournalError};
use crate::protocol::{self, Message, PROTOCOL, ProtocolError, Request};
use crate::scene;

/// How many of the executive's latest repair records a session keeps.
pub const REPAIRS_KEPT: usize = 64;

/// A connection, as the transport numbers it.
pub type Conn = u64;

/// The live executive behind the protocol.
pub struct Session<'a> {
    exec: Executive<'a>,
    mission: String,
    journal: Option<Journal>,
    /// The ack of every id whose message changed the mission (answered again, not applied
    /// again, when the id comes back), as sent: a text is a tenth of a `Value`'s memory.
    acks: HashMap<String, Box<str>>,
    subscribers: BTreeSet<Conn>,
    /// The subscribers that also hear every accepted report and observation.
    echo: BTreeSet<Conn>,
    finished_sent: bool,
    /// The zones closed by a `forbid` (drawn apart from the obstacles).
    closed: Vec<String>,
    /// A replay's journal: the session shows it and refuses every change.
    replay_of: Option<String>,
    /// A replay's timeline: the plan before the journal's first message and after each.
    timeline: Vec<Value>,
    /// The speed of the simulated robot stack, if the server plays the robots itself.
    simulate: Option<f64>,
}

/// What applying a message gave.
struct Applied {
    ack: Value,
    pushes: Vec<Value>,
}

impl<'a> Session<'a> {
    /// A session of `exec` for the mission named `mission`, without a journal. It keeps
    /// the latest [`REPAIRS_KEPT`] repair records of `exec` only: every revision is
    /// pushed and journaled, and a server runs for as long as its mission does.
    pub fn new(exec: Executive<'a>, mission: &str) -> Self {
        Self {
            exec: exec.with_repairs_kept(REPAIRS_KEPT),
            mission: mission.to_owned(),
            journal: None,
            acks: HashMap::new(),
            subscribers: BTreeSet::new(),
            echo: BTreeSet::new(),
            finished_sent: false,
            closed: Vec::new(),
            replay_of: None,
            timeline: Vec::new(),
            simulate: None,
        }
    }

    /// A replay of the journal in `dir` (of this mission, whose text has `digest`), read
    /// and never written: the session is where the journal ends, answers `timeline` with
    /// the plan after each of its messages, and refuses every change.
    pub fn replaying(
        exec: Executive<'a>,
        mission: &str,
        digest: &str,
        dir: &Path,
    ) -> Result<Self, JournalError> {
        let (path, entries) = journal::read_entries(dir, mission, digest)?;
        let mut session = Self::new(exec, mission);
        session.replay_of = Some(path.clone());
        session.snapshot(Value::Null, &[]);
        session.replay(&path, &entries)?;
        Ok(session)
    }

    /// Where a replay's timeline stands after `message` and its `revisions` (the entry
    /// numbers the journal's messages that changed what a picture shows).
    fn snapshot(&mut self, message: Value, revisions: &[Value]) {
        if self.replay_of.is_none() {
            return;
        }
        let mut entry = scene::plan(&self.exec);
        entry.insert("entry".into(), self.timeline.len().into());
        entry.insert("message".into(), message);
        entry.insert("revisions".into(), Value::Array(revisions.to_vec()));
        self.timeline.push(Value::Object(entry));
    }

    /// A session journaled in `dir`: the journal there (of this mission, whose text has
    /// `digest`) is replayed first.
    pub fn with_journal(
        exec: Executive<'a>,
        mission: &str,
        digest: &str,
        dir: &Path,
    ) -> Result<Self, JournalError> {
        let (journal, entries) = Journal::open(dir, mission, digest)?;
        let path = journal.path().display().to_string();
        let mut session = Self::new(exec, mission);
        session.replay(&path, &entries)?;
        session.journal = Some(journal);
        Ok(session)
    }

    /// The executive.
    pub fn executive(&self) -> &Executive<'a> {
        &self.exec
    }

    fn replay(&mut self, path: &str, entries: &[Entry]) -> Result<(), JournalError> {
        let diverged =
            |line: usize, message: String| JournalError::Diverged { path: path.to_owned(), line, message };
        let mut expected: Vec<Value> = Vec::new();
        for (i, entry) in entries.iter().enumerate() {
            // Line numbers from 1, after the header.
            let line = i + 2;
            match entry {
                Entry::Message(m) => {
                    if let Some(left) = expected.first() {
                        return Err(diverged(line, format!("no revision recorded for {left}")));
                    }
                    let message = protocol::parse(&m.to_string()).map_err(|r| JournalError::Corrupt {
                        path: path.to_owned(),
                        line,
                        message: r.error.to_string(),
                    })?;
                    let applied =
                        self.apply(0, &message).map_err(|e| diverged(line, format!("refused now: {e}")))?;
                    // A tick that started nothing changes nothing a timeline shows (a
                    // simulated stack ticks twenty times a second).
                    let idle = matches!(message.request, Request::Tick { .. }) && applied.pushes.is_empty();
                    self.acks.insert(message.id.to_string(), applied.ack.to_string().into());
                    expected = applied.pushes.into_iter().filter(is_revision).collect();
                    if !idle {
                        self.snapshot(m.clone(), &expected);
                    }
                    expected.reverse();
                }
                Entry::Revision(r) => match expected.pop() {
                    Some(got) if got == *r => {}
                    Some(got) => return Err(diverged(line, format!("recorded {r}, replayed {got}"))),
                    None => return Err(diverged(line, format!("recorded {r}, replayed none"))),
                },
            }
        }
        // The last message's revisions may be missing only if the crash came between
        // them, which one write of both rules out.
        match expected.last() {
            Some(left) => Err(diverged(entries.len() + 1, format!("no revision recorded for {left}"))),
            None => Ok(()),
        }
    }

    /// Handles one line from connection `conn`: the pushes it causes for the subscribers,
    /// then its answer for `conn`, each as one JSON text.
    pub fn handle(&mut self, conn: Conn, line: &str) -> Vec<(Conn, String)> {
        let message = match protocol::parse(line) {
            Ok(m) => m,
            Err(r) => return vec![(conn, protocol::error(r.re.as_ref(), &r.error).to_string())],
        };
        if message.request.changes()
            && let Some(ack) = self.acks.get(&message.id.to_string())
        {
            return vec![(conn, ack.to_string())];
        }
        if message.request.changes()
            && let Some(path) = &self.replay_of
        {
            let why = format!("a replay of {path}: it shows the mission, nothing changes it");
            let e = ProtocolError::Executive(htn_exec::executive::ExecutiveError::Stopped(why));
            return vec![(conn, protocol::error(Some(&message.id), &e).to_string())];
        }
        if let Request::Subscribe { echo } = message.request {
            self.subscribers.insert(conn);
            if echo {
                self.echo.insert(conn);
            }
        }
        let applied = match self.apply(conn, &message) {
            Ok(a) => a,
            Err(e) => return vec![(conn, protocol::error(Some(&message.id), &e).to_string())],
        };
        if message.request.changes() {
            let revisions: Vec<Value> = applied.pushes.iter().filter(|p| is_revision(p)).cloned().collect();
            if let Some(journal) = &mut self.journal
                && let Err(e) = journal.append(&original(line), &revisions)
            {
                // Applied but not on the disk: the mission can no longer promise to lose
                // nothing, so the server says so on every answer from now on.
                let e = ProtocolError::Executive(htn_exec::executive::ExecutiveError::Stopped(e.to_string()));
                return vec![(conn, protocol::error(Some(&message.id), &e).to_string())];
            }
            self.acks.insert(message.id.to_string(), applied.ack.to_string().into());
        }
        // The pushes first: a client that reads up to its ack has seen all they caused.
        let mut out = Vec::new();
        if matches!(message.request, Request::Report { .. } | Request::Observe { .. }) {
            let echo = json!({"type": "echo", "message": original(line), "revision": self.exec.revision()});
            let text = echo.to_string();
            out.extend(self.echo.iter().map(|&c| (c, text.clone())));
        }
        for push in &applied.pushes {
            let text = push.to_string();
            out.extend(self.subscribers.iter().map(|&c| (c, text.clone())));
        }
        out.push((conn, applied.ack.to_string()));
        out
    }

    /// Says in `hello`'s ack that the server plays the robots itself at `speed`.
    pub fn set_simulate(&mut self, speed: Option<f64>) {
        self.simulate = speed;
    }

    /// How many connections are subscribed.
    pub fn subscribers(&self) -> usize {
        self.subscribers.len()
    }

    /// Forgets connection `conn` (its subscription).
    pub fn close(&mut self, conn: Conn) {
        self.subscribers.remove(&conn);
        self.echo.remove(&conn);
    }

    fn apply(&mut self, _conn: Conn, message: &Message) -> Result<Applied, ProtocolError> {
        let mut fields = Map::new();
        let (revised, dispatched) = match &message.request {
            Request::Hello { .. } => {
                fields.insert("protocol".into(), PROTOCOL.into());
                fields.insert("mission".into(), self.mission.clone().into());
                fields.insert("revision".into(), self.exec.revision().into());
                fields.insert("time".into(), self.exec.time().into());
                fields.insert("robots".into(), serde_json::to_value(self.exec.robots()).unwrap_or_default());
                fields.insert("steps".into(), serde_json::to_value(self.exec.steps()).unwrap_or_default());
                if let Some(path) = &self.replay_of {
                    fields.insert("replay".into(), path.clone().into());
                }
                if let Some(speed) = self.simulate {
                    fields.insert("simulate".into(), speed.into());
                }
                return Ok(Applied { ack: protocol::ack(&message.id, fields), pushes: Vec::new() });
            }
            Request::Subscribe { .. } => {
                fields.insert("revision".into(), self.exec.revision().into());
                return Ok(Applied { ack: protocol::ack(&message.id, fields), pushes: Vec::new() });
            }
            Request::Scene { roadmap } => {
                let fields = scene::scene(&self.exec, &self.closed, *roadmap);
                return Ok(Applied { ack: protocol::ack(&message.id, fields), pushes: Vec::new() });
            }
            Request::Plan => {
                let fields = scene::plan(&self.exec);
                return Ok(Applied { ack: protocol::ack(&message.id, fields), pushes: Vec::new() });
            }
            Request::Timeline => {
                let Some(path) = &self.replay_of else { return Err(ProtocolError::NotAReplay) };
                fields.insert("journal".into(), path.clone().into());
                fields.insert("entries".into(), Value::Array(self.timeline.clone()));
                return Ok(Applied { ack: protocol::ack(&message.id, fields), pushes: Vec::new() });
            }
            Request::Tick { time } => {
                let dispatched = self.exec.dispatch(*time)?;
                (None, dispatched)
            }
            Request::Report { robot, step, status, effects, time, pose, revision } => {
                if let Some(r) = revision
                    && *r > self.exec.revision()
                {
                    return Err(ProtocolError::UnknownRevision { got: *r, latest: self.exec.revision() });
                }
                let report = Report {
                    robot: robot.clone(),
                    step: *step,
                    status: *status,
                    effects: *effects,
                    time: *time,
                    pose: *pose,
                };
                let revised = self.exec.report(&report)?;
                (revised, self.dispatch_now())
            }
            Request::Observe { time, event } => {
                let revised = self.exec.observe(*time, event)?;
                if let htn_exec::executive::Observation::Forbid { name, .. } = event {
                    self.closed.push(name.clone());
                }
                (Some(revised), self.dispatch_now())
            }
        };
        let finished = match self.exec.finished() {
            Some(f) if !self.finished_sent => {
                self.finished_sent = true;
                Some(f)
            }
            _ => None,
        };
        let pushes = protocol::pushes(revised.as_ref(), &dispatched, finished.as_ref());
        fields.insert("revision".into(), self.exec.revision().into());
        fields.insert("time".into(), self.exec.time().into());
        if let Some(Revised::Failed { reason }) = &revised {
            fields.insert("failed".into(), reason.clone().into());
        }
        fields.insert("dispatched".into(), json!(dispatched.iter().map(|d| d.step).collect::<Vec<_>>()));
        Ok(Applied { ack: protocol::ack(&message.id, fields), pushes })
    }

    /// What may start at the clock, after a change.
    fn dispatch_now(&mut self) -> Vec<htn_exec::executive::Dispatch> {
        let now = self.exec.time();
        self.exec.dispatch(now).unwrap_or_default()
    }
}

fn is_revision(push: &Value) -> bool {
    matches!(push.get("type").and_then(Value::as_str), Some("revision" | "failed"))
}

/// The message as the client sent it (already read once, so it is JSON).
fn original(line: &str) -> Value {
    serde_json::from_str(line).unwrap_or(Value::Null)
}

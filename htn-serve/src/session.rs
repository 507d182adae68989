//! A session: the executive of one mission, its journal, its subscribers, and the acks
//! of the ids it has seen. Transports feed it lines and send what it returns.

use std::collections::{BTreeSet, HashMap};
use std::path::Path;

use htn_exec::executive::{Executive, Report, Revised};
use serde_json::{Map, Value, json};

use crate::journal::{Entry, Journal, JournalError};
use crate::protocol::{self, Message, PROTOCOL, ProtocolError, Request};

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
    finished_sent: bool,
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
            finished_sent: false,
        }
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
                    self.acks.insert(message.id.to_string(), applied.ack.to_string().into());
                    expected = applied.pushes.into_iter().filter(is_revision).collect();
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
        if matches!(message.request, Request::Subscribe) {
            self.subscribers.insert(conn);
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
        for push in &applied.pushes {
            let text = push.to_string();
            out.extend(self.subscribers.iter().map(|&c| (c, text.clone())));
        }
        out.push((conn, applied.ack.to_string()));
        out
    }

    /// Forgets connection `conn` (its subscription).
    pub fn close(&mut self, conn: Conn) {
        self.subscribers.remove(&conn);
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
                return Ok(Applied { ack: protocol::ack(&message.id, fields), pushes: Vec::new() });
            }
            Request::Subscribe => {
                fields.insert("revision".into(), self.exec.revision().into());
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

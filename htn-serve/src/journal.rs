//! The journal: every accepted message and every revision, one JSON object a line,
//! written and flushed to the disk (fsync) before the message's ack is sent. A server
//! started on the journal replays it and is where it was: same revision, same plan, same
//! steps' statuses, the same acks for the ids it has seen.
//!
//! The first line names the mission (its name and a digest of its file): a journal of
//! another mission is refused. A journal whose last line is cut (no newline at its end)
//! or that holds a line that is not an entry is refused with where; a refused journal is
//! never written to.

use std::fs::{File, OpenOptions};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use serde_json::{Value, json};
use thiserror::Error;

/// The journal's format, in its first line.
pub const FORMAT: u64 = 1;

/// The journal's file name in its folder.
pub const FILE: &str = "journal.jsonl";

/// One line after the first.
#[derive(Clone, Debug, PartialEq)]
pub enum Entry {
    /// An accepted message, as the client sent it.
    Message(Value),
    /// A revision (or the mission's failure), as pushed.
    Revision(Value),
}

/// A journal that cannot be used: the server does not start on it, and leaves it as it is.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum JournalError {
    /// Reading or writing failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The system's words.
        message: String,
    },
    /// Its last line is cut short (a write that did not finish).
    #[error(
        "{path}:{line}: the journal ends in the middle of a line: it was cut short; move it away to start afresh, or remove that line (its message was never acknowledged)"
    )]
    Truncated {
        /// The file.
        path: String,
        /// The cut line, from 1.
        line: usize,
    },
    /// A line that is not a journal entry.
    #[error("{path}:{line}: not a journal entry: {message}")]
    Corrupt {
        /// The file.
        path: String,
        /// The line, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The journal of another mission (or of the same one, changed).
    #[error(
        "{path}: the journal is of mission `{found}` ({found_digest}), not of `{expected}` ({expected_digest}): give another --journal folder"
    )]
    OtherMission {
        /// The file.
        path: String,
        /// Its mission.
        found: String,
        /// Its mission's digest.
        found_digest: String,
        /// The mission served.
        expected: String,
        /// Its digest.
        expected_digest: String,
    },
    /// Replaying the journal does not give what it recorded.
    #[error("{path}:{line}: replaying the journal gives another result: {message}")]
    Diverged {
        /// The file.
        path: String,
        /// The line, from 1.
        line: usize,
        /// What differs.
        message: String,
    },
}

/// An open journal, appended to.
#[derive(Debug)]
pub struct Journal {
    file: File,
    path: PathBuf,
}

/// A digest of a mission's text (FNV-1a, 64 bits, hex): what a journal names.
pub fn digest(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl Journal {
    /// Opens (or starts) the journal in `dir` for `mission` (with its `digest`): the
    /// entries it already holds, to replay.
    pub fn open(dir: &Path, mission: &str, digest: &str) -> Result<(Self, Vec<Entry>), JournalError> {
        let path = dir.join(FILE);
        let shown = path.display().to_string();
        let io = |e: io::Error| JournalError::Io { path: shown.clone(), message: e.to_string() };
        std::fs::create_dir_all(dir).map_err(io)?;
        let mut text = String::new();
        if path.exists() {
            File::open(&path).and_then(|mut f| f.read_to_string(&mut text)).map_err(io)?;
        }
        let entries = if text.is_empty() { None } else { Some(read(&shown, &text, mission, digest)?) };
        let mut file = OpenOptions::new().create(true).append(true).open(&path).map_err(io)?;
        if entries.is_none() {
            let header = json!({"journal": FORMAT, "mission": mission, "digest": digest});
            file.write_all(format!("{header}\n").as_bytes()).and_then(|()| file.sync_all()).map_err(io)?;
            // The file's name is durable once its folder is.
            if let Ok(d) = File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok((Self { file, path }, entries.unwrap_or_default()))
    }

    /// Appends `message` and the `revisions` it led to, in one write, and waits for the
    /// disk.
    pub fn append(&mut self, message: &Value, revisions: &[Value]) -> Result<(), JournalError> {
        let mut buf = format!("{}\n", json!({ "message": message }));
        for r in revisions {
            buf.push_str(&format!("{}\n", json!({ "revision": r })));
        }
        self.file
            .write_all(buf.as_bytes())
            .and_then(|()| self.file.sync_data())
            .map_err(|e| JournalError::Io { path: self.path.display().to_string(), message: e.to_string() })
    }

    /// Its file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The entries of the journal in `dir` (of `mission`, with `digest`), read and never
/// written (a replay), with the file's path as shown.
pub fn read_entries(dir: &Path, mission: &str, digest: &str) -> Result<(String, Vec<Entry>), JournalError> {
    let path = dir.join(FILE);
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path)
        .map_err(|e| JournalError::Io { path: shown.clone(), message: e.to_string() })?;
    let entries = if text.is_empty() { Vec::new() } else { read(&shown, &text, mission, digest)? };
    Ok((shown, entries))
}

/// The entries of a journal's `text`, its header checked.
fn read(path: &str, text: &str, mission: &str, digest: &str) -> Result<Vec<Entry>, JournalError> {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    if let Some(last) = lines.last()
        && !last.ends_with('\n')
    {
        return Err(JournalError::Truncated { path: path.to_owned(), line: lines.len() });
    }
    let corrupt =
        |line: usize, message: String| JournalError::Corrupt { path: path.to_owned(), line, message };
    let mut entries = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let value: Value = serde_json::from_str(line).map_err(|e| corrupt(i + 1, e.to_string()))?;
        let Value::Object(mut o) = value else { return Err(corrupt(i + 1, "not a JSON object".into())) };
        if i == 0 {
            let (Some(found), Some(found_digest)) =
                (o.get("mission").and_then(Value::as_str), o.get("digest").and_then(Value::as_str))
            else {
                return Err(corrupt(1, "the first line names no mission: not a journal".into()));
            };
            if o.get("journal").and_then(Value::as_u64) != Some(FORMAT) {
                return Err(corrupt(1, format!("not a journal of format {FORMAT}")));
            }
            if found != mission || found_digest != digest {
                return Err(JournalError::OtherMission {
                    path: path.to_owned(),
                    found: found.to_owned(),
                    found_digest: found_digest.to_owned(),
                    expected: mission.to_owned(),
                    expected_digest: digest.to_owned(),
                });
            }
            continue;
        }
        let entry = match (o.remove("message"), o.remove("revision")) {
            (Some(m), None) if o.is_empty() && m.is_object() => Entry::Message(m),
            (None, Some(r)) if o.is_empty() && r.is_object() => Entry::Revision(r),
            _ => return Err(corrupt(i + 1, "an entry is {\"message\":{..}} or {\"revision\":{..}}".into())),
        };
        entries.push(entry);
    }
    Ok(entries)
}

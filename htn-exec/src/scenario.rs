//! Scenario files: the events that disturb an execution, in TOML.
//!
//! ```toml
//! name = "rock on the way to B"
//! [[event]]
//! kind = "obstacle"          # or forbid, delay, fail, goal
//! t = 20.0                   # seconds after the start
//! name = "new rock"
//! vertices = [[70, 8], [74, 8], [74, 14], [70, 14]]
//! ```

use serde::Deserialize;
use thiserror::Error;

/// A disruption scenario: events, applied in time order.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A name for tables.
    #[serde(default)]
    pub name: String,
    /// The events (`[[event]]` tables).
    #[serde(default, rename = "event")]
    pub events: Vec<Event>,
}

/// One thing that happens while the plan runs.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Event {
    /// A polygonal obstacle appears (a rock not on the map) at time `t`.
    Obstacle {
        /// When, in seconds from the start.
        t: f64,
        /// Its name, for explanations.
        name: String,
        /// Its boundary, not closed.
        vertices: Vec<[f64; 2]>,
    },
    /// `robot` becomes slower by `factor` (2: half its speed) from `t`.
    Delay {
        /// When.
        t: f64,
        /// The robot, by name.
        robot: String,
        /// How many times slower (at least 1).
        factor: f64,
    },
    /// A zone is closed from `t`: no robot may enter the polygon.
    Forbid {
        /// When.
        t: f64,
        /// The zone's name.
        name: String,
        /// Its boundary.
        vertices: Vec<[f64; 2]>,
    },
    /// The action `action` (`"(photo r1 B)"`) fails when it runs: without its effects
    /// (`effects = false`, the default: the robot moved, the result is missing), or with
    /// them (`effects = true`: the result was obtained, but the robot never moved).
    Fail {
        /// The action, as plans print it.
        action: String,
        /// Whether its effects happened.
        #[serde(default)]
        effects: bool,
    },
    /// A new task arrives at `t`: `["photo_at", "D"]`.
    Goal {
        /// When.
        t: f64,
        /// The task's name, then its arguments.
        task: Vec<String>,
        /// What it is worth beside the other new tasks (default 1): when not all of them
        /// fit, the least worth is dropped first.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        utility: Option<f64>,
    },
}

impl Event {
    /// When the event happens (`None`: when its action runs).
    pub fn time(&self) -> Option<f64> {
        match self {
            Event::Obstacle { t, .. }
            | Event::Delay { t, .. }
            | Event::Forbid { t, .. }
            | Event::Goal { t, .. } => Some(*t),
            Event::Fail { .. } => None,
        }
    }

    /// The event in a few words: `obstacle "new rock" at 20 s`.
    pub fn describe(&self) -> String {
        match self {
            Event::Obstacle { t, name, .. } => format!("obstacle `{name}` at {t} s"),
            Event::Forbid { t, name, .. } => format!("zone `{name}` closed at {t} s"),
            Event::Delay { t, robot, factor } => format!("{robot} {factor}x slower from {t} s"),
            Event::Fail { action, effects: false } => format!("{action} fails"),
            Event::Fail { action, effects: true } => format!("{action} fails after its effects"),
            Event::Goal { t, task, .. } => format!("new task ({}) at {t} s", task.join(" ")),
        }
    }
}

/// A scenario file that cannot be used.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Not TOML, or not a scenario (an unknown key or kind: the message lists the known
    /// ones, with a did-you-mean).
    #[error("{at}{message}")]
    Syntax {
        /// `origin:line:column: `, when known.
        at: String,
        /// What is wrong.
        message: String,
    },
    /// An event whose values make no sense.
    #[error("{origin}: event {index} ({kind}): {message}")]
    Invalid {
        /// The file.
        origin: String,
        /// The event's position, from 1.
        index: usize,
        /// Its kind.
        kind: &'static str,
        /// What is wrong, and how to fix it.
        message: String,
    },
}

impl Scenario {
    /// Parses and checks a scenario; `origin` (a path) starts the messages.
    pub fn parse(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let scenario: Scenario = toml::from_str(text).map_err(|e| {
            let at = e.span().map(|s| format!("{}: ", position(origin, text, s.start))).unwrap_or_default();
            ScenarioError::Syntax { at, message: geo_planner::hint::toml_message(&e) }
        })?;
        for (i, event) in scenario.events.iter().enumerate() {
            let invalid = |kind, message: String| ScenarioError::Invalid {
                origin: origin.to_owned(),
                index: i + 1,
                kind,
                message,
            };
            if let Some(t) = event.time()
                && !(t.is_finite() && t >= 0.0)
            {
                return Err(invalid("time", format!("`t = {t}` must be a time in seconds, 0 or more")));
            }
            match event {
                Event::Obstacle { vertices, .. } | Event::Forbid { vertices, .. }
                    if vertices.len() < 3 || vertices.iter().flatten().any(|v| !v.is_finite()) =>
                {
                    return Err(invalid("polygon", "`vertices` needs at least 3 finite points".to_owned()));
                }
                Event::Delay { factor, .. } if !(factor.is_finite() && *factor >= 1.0) => {
                    return Err(invalid(
                        "delay",
                        format!("`factor = {factor}` must be 1 or more (2: half speed)"),
                    ));
                }
                Event::Goal { task, .. } if task.is_empty() => {
                    return Err(invalid("goal", "`task` needs a name: [\"photo_at\", \"D\"]".to_owned()));
                }
                Event::Goal { utility: Some(u), .. } if !(u.is_finite() && *u >= 0.0) => {
                    return Err(invalid("goal", format!("`utility = {u}` must be a number, 0 or more")));
                }
                _ => {}
            }
        }
        Ok(scenario)
    }
}

/// `origin:line:col` of a byte offset of `text`.
fn position(origin: &str, text: &str, offset: usize) -> String {
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("{origin}:{line}:{column}")
}

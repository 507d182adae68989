//! Dead-end bookkeeping: the deepest point the search reached, and what blocked it there,
//! so that a failed search can say why in the domain author's words.

use std::fmt;

use super::Search;
use crate::path_planner::{Impossible, PathPlanner};
use crate::request::RequestKind;
use crate::symbol::{Objects, Sym};
use crate::task::{Args, Diagnosis, DisplayTask, Task, TaskBody};

/// What stopped the search at its deepest point.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Blocker {
    /// No binding satisfied the operator's symbolic preconditions, or no decomposition's
    /// precondition held for the method (`decomposition`: the last one tried).
    Preconditions {
        /// The label of the last decomposition tried, for a method.
        decomposition: Option<&'static str>,
        /// The literal of that precondition that no partial binding satisfied, as the
        /// domain author wrote it (`"has_camera(r, c)"`), when the definition can say.
        literal: Option<&'static str>,
        /// The literal before it, the last that still held.
        after: Option<&'static str>,
    },
    /// The path planner refused a request.
    Geometry {
        /// Which request.
        request: RequestKind,
        /// Its reason.
        reason: Impossible,
    },
}

/// The deepest point the search reached and what blocked it there.
#[derive(Clone, Debug, PartialEq)]
pub struct DeadEnd {
    /// Depth of the node (number of decompositions and actions above it).
    pub depth: usize,
    /// The task that could not go on, with object names: `(photo r1 a)`.
    pub task: String,
    /// Why.
    pub blocker: Blocker,
    /// How many actions the partial plan had there.
    pub actions_done: usize,
}

impl fmt::Display for DeadEnd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "deepest point: task {} at depth {} after {} action(s): ",
            self.task, self.depth, self.actions_done
        )?;
        match &self.blocker {
            Blocker::Preconditions { decomposition: Some(d), literal: Some(literal), after } => {
                write!(f, "no decomposition applies: in `{d}`, ")?;
                write_blocking(f, literal, *after)
            }
            Blocker::Preconditions { decomposition: None, literal: Some(literal), after } => {
                f.write_str("its precondition ")?;
                write_blocking(f, literal, *after)
            }
            Blocker::Preconditions { decomposition: Some(d), literal: None, .. } => {
                write!(
                    f,
                    "no decomposition applies (preconditions of `{d}` and those before it never matched)"
                )
            }
            Blocker::Preconditions { decomposition: None, literal: None, .. } => {
                write!(f, "its preconditions never matched the state")
            }
            Blocker::Geometry { request, reason } => {
                write!(f, "the path planner refused the {request} request: {reason}")
            }
        }
    }
}

/// "`literal` matched no fact (after `after`)", worded for the literal's kind.
fn write_blocking(f: &mut fmt::Formatter<'_>, literal: &str, after: Option<&str>) -> fmt::Result {
    if literal.contains("==") || literal.contains("!=") {
        write!(f, "`{literal}` is false")?;
    } else if literal.starts_with('!') {
        write!(f, "`{literal}` failed: a matching fact holds")?;
    } else {
        write!(f, "`{literal}` matched no fact")?;
    }
    match after {
        Some(after) => write!(f, " (after `{after}`)"),
        None => Ok(()),
    }
}

/// The deepest dead end so far, kept cheaply (names are written only if the search fails).
pub(super) struct Deepest {
    depth: usize,
    name: &'static str,
    args: Args,
    blocker: Blocker,
    actions: usize,
}

impl Deepest {
    /// The report, with object names.
    pub(super) fn report(self, objects: &Objects) -> DeadEnd {
        DeadEnd {
            depth: self.depth,
            task: DisplayTask { name: self.name, args: &self.args, objects }.to_string(),
            blocker: self.blocker,
            actions_done: self.actions,
        }
    }
}

impl<P: PathPlanner> Search<'_, P> {
    /// Records `task` blocked by `blocker` at `depth` after `actions` actions, if deepest.
    pub(super) fn note_dead_end(&mut self, depth: usize, task: &Task, blocker: Blocker, actions: usize) {
        self.note_dead_end_of(depth, task.def.name, &task.args, blocker, actions);
    }

    /// Likewise for the task `name(args)`.
    pub(super) fn note_dead_end_of(
        &mut self,
        depth: usize,
        name: &'static str,
        args: &[Sym],
        blocker: Blocker,
        actions: usize,
    ) {
        if self.deeper(depth) {
            self.dead_end = Some(Deepest { depth, name, args: Args::from_slice(args), blocker, actions });
        }
    }

    /// Whether a dead end at `depth` would be the deepest so far.
    pub(super) fn deeper(&self, depth: usize) -> bool {
        self.dead_end.as_ref().is_none_or(|d| depth > d.depth)
    }

    /// Records a new deepest point where `task` (at decomposition `decomp`, for a method)
    /// has no binding; only now asks which literal blocked, off the matching path.
    #[cold]
    #[inline(never)]
    pub(super) fn note_symbolic_dead_end(
        &mut self,
        depth: usize,
        task: &Task,
        decomp: usize,
        actions: usize,
    ) {
        let (decomposition, literals, diagnose) = match &task.def.body {
            TaskBody::Operator(op) => (None, op.literals, op.diagnose),
            TaskBody::Method(m) => match m.decompositions.get(decomp) {
                Some(d) => (Some(d.label), d.literals, d.diagnose),
                None => (None, &[][..], None),
            },
        };
        let Diagnosis { literal, after } = Diagnosis::of(literals, diagnose, &task.args, self.state);
        self.note_dead_end(depth, task, Blocker::Preconditions { decomposition, literal, after }, actions);
    }
}

//! What a search returns: a plan, or why there is none.

use std::fmt;
use std::time::Duration;

use thiserror::Error;

use super::dead_end::DeadEnd;
use crate::plan::{Plan, Stats};
use crate::request::RequestKind;
use crate::symbol::Objects;

/// A plan found by the search.
#[derive(Clone, Debug)]
pub struct Solution<Path> {
    /// The plan (the cheapest found, when improving).
    pub plan: Plan<Path>,
    /// What the search did.
    pub stats: Stats,
    /// When improving: whether the search space was exhausted, so no cheaper plan exists
    /// in the domain's decompositions. Always true without improvement.
    pub complete: bool,
    /// The problem's objects, so that the plan prints with their names
    /// (`println!("{solution}")`).
    pub objects: Objects,
}

/// The plan, one action a line, with object names: `(sweep r1 field)`.
impl<Path> fmt::Display for Solution<Path> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.plan.display(&self.objects))
    }
}

/// Why a search stopped without a plan.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FailureKind {
    /// Every decomposition was tried: the task network has no plan.
    NoPlan,
    /// The node limit was reached.
    NodeLimit(u64),
    /// The time limit was reached.
    TimeLimit(Duration),
    /// The cancel flag was raised.
    Cancelled,
    /// The path planner refused a planning request as
    /// [`Unsupported`](crate::path_planner::ImpossibleKind::Unsupported): the domain asks
    /// for what it cannot do (a constraint it cannot plan for, an object it does not
    /// know). That is not a geometric dead end, and no other binding, pose or order would
    /// mend it, so the search stops at the first such refusal instead of backtracking
    /// through the whole space. [`Planner::for_domain`](super::Planner::for_domain)
    /// refuses most of these before any search. (An information request refused so only
    /// loses its ordering hint.)
    Unsupported(Box<UnsupportedRequest>),
    /// The search did not start: options of its [`SearchConfig`](super::SearchConfig)
    /// contradict each other.
    Config(super::ConfigError),
}

/// A planning request the path planner cannot serve, as [`FailureKind::Unsupported`]
/// reports it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnsupportedRequest {
    /// The action whose request was refused, with object names: `(visit r1 a)`.
    pub operator: String,
    /// Which of its requests: attitude or behaviour.
    pub request: RequestKind,
    /// The request's constraints in the domain language's syntax, with object names:
    /// `distance(r1.pos, a.pos) == 0 m`.
    pub constraints: Vec<String>,
    /// The path planner's reason.
    pub reason: String,
}

impl fmt::Display for UnsupportedRequest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the path planner cannot plan for the {} request of {}", self.request, self.operator)?;
        for (i, c) in self.constraints.iter().enumerate() {
            f.write_str(if i == 0 { " (`" } else { "`, `" })?;
            f.write_str(c)?;
        }
        if !self.constraints.is_empty() {
            f.write_str("`)")?;
        }
        write!(
            f,
            ": {}; the domain asks for what this path planner cannot do \
             (`Planner::for_domain` checks a domain before any search)",
            self.reason
        )
    }
}

/// A search that ended without a plan.
#[derive(Clone, Debug, Error)]
pub struct Failure {
    /// Why it stopped.
    pub kind: FailureKind,
    /// What it did.
    pub stats: Stats,
    /// The deepest point reached, and why it went no further.
    pub dead_end: Option<Box<DeadEnd>>,
}

/// Why the search stopped, in a sentence (without the dead end: [`Failure`]'s adds it).
impl fmt::Display for FailureKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FailureKind::NoPlan => write!(f, "no plan exists for the task network"),
            FailureKind::NodeLimit(n) => write!(
                f,
                "node limit reached ({n} nodes) before a plan was found; raise `SearchConfig::limits.node_limit`"
            ),
            FailureKind::TimeLimit(t) => write!(
                f,
                "time limit reached ({t:?}) before a plan was found; raise `SearchConfig::limits.time_limit`"
            ),
            FailureKind::Cancelled => write!(f, "search cancelled"),
            FailureKind::Unsupported(request) => write!(f, "{request}"),
            FailureKind::Config(e) => write!(f, "{e}"),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.kind)?;
        if let Some(d) = &self.dead_end {
            write!(f, "; {d}")?;
        }
        Ok(())
    }
}

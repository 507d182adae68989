//! Limits on geometric work. A [`Budget`] (a deadline and/or a cancel flag) is checked
//! once per vertex while a visibility graph is built (the O(n log n) inflation before it
//! is not interrupted: 0.2 s for 20,000 squares), before each shortest-path tree, and
//! once per candidate or target while a request is answered; when it
//! runs out the work stops with a [`Stopped`] error that says which limit stopped it, what
//! was being done, and how to raise the limit. A [`Progress`] counter, readable from
//! another thread, tells how far the graph building got.
//!
//! Stopping is not an answer about the world, so it is never an
//! [`Impossible`] (whose kinds a task planner maps one to one onto its
//! own refusals and may remember): budgeted calls return [`QueryError::Stopped`] or
//! [`BuildError::Stopped`] beside the usual refusal, and nothing stopped is cached.

use crate::error::{Impossible, WorldError};
use std::convert::Infallible;
use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};
use thiserror::Error;

/// How much time a piece of geometric work may take, and a flag to cancel it.
///
/// ```
/// use geo_planner::{Budget, GeoPlanner, QueryError};
/// use std::time::Duration;
///
/// let world = geo_planner::generate::random_squares(7, 5_000);
/// // The visibility graph (by default a map this size gets the faster navigation mesh).
/// let config = geo_planner::PlannerConfig { backend: geo_planner::Backend::Visibility, ..Default::default() };
/// let planner = GeoPlanner::with_config(world, config);
/// let budget = Budget::with_time_limit(Duration::from_millis(100));
/// match planner.within(&budget).prepare() {
///     Err(QueryError::Stopped(s)) => assert!(s.to_string().contains("time limit")),
///     other => panic!("5,000 squares in 0.1 s? {other:?}"),
/// }
/// // It stopped while inflating the obstacles (no vertex counted yet) or part way
/// // through the graph's vertices: never after the whole graph was built.
/// let progress = budget.progress();
/// assert!(progress.vertices_total() == 0 || progress.vertices_done() < progress.vertices_total());
/// ```
#[derive(Debug, Clone, Default)]
pub struct Budget {
    deadline: Option<Instant>,
    time_limit: Option<Duration>,
    cancel: Option<Arc<AtomicBool>>,
    progress: Arc<Progress>,
}

impl Budget {
    /// No deadline and no cancel flag: the work always runs to its end.
    pub fn unlimited() -> Self {
        Self::default()
    }

    /// Stops `limit` from now.
    pub fn with_time_limit(limit: Duration) -> Self {
        Self { deadline: Instant::now().checked_add(limit), time_limit: Some(limit), ..Self::default() }
    }

    /// Stops at `deadline` (e.g. the deadline of the search that asks).
    pub fn with_deadline(deadline: Instant) -> Self {
        Self { deadline: Some(deadline), ..Self::default() }
    }

    /// Also stops as soon as `flag` is set (from any thread).
    pub fn cancelled_by(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// The progress counter of the work done under this budget; clone the `Arc` to read
    /// it from another thread while the work runs.
    pub fn progress(&self) -> &Arc<Progress> {
        &self.progress
    }

    /// `Err` once the budget is spent, saying what was being done (`during`, only
    /// evaluated then).
    pub fn check(&self, during: impl FnOnce() -> String) -> Result<(), Stopped> {
        let limit = if self.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
            Limit::Cancelled
        } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
            match self.time_limit {
                Some(t) => Limit::TimeLimit(t),
                None => Limit::Deadline,
            }
        } else {
            return Ok(());
        };
        Err(Stopped { limit, during: during() })
    }
}

/// How far the graph building under a [`Budget`] got: vertices done out of the total of
/// the graph being built, and graphs finished. Updated with relaxed atomics, so a reader
/// on another thread sees recent (not necessarily the latest) values.
#[derive(Debug, Default)]
pub struct Progress {
    done: AtomicUsize,
    total: AtomicUsize,
    graphs: AtomicUsize,
}

impl Progress {
    /// Vertices of the current graph whose edges are known.
    pub fn vertices_done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// Vertices of the current graph (0 before the first graph starts).
    pub fn vertices_total(&self) -> usize {
        self.total.load(Ordering::Relaxed)
    }

    /// Graphs finished under this budget.
    pub fn graphs_built(&self) -> usize {
        self.graphs.load(Ordering::Relaxed)
    }

    /// Done over total, in `[0, 1]` (`None` before the first graph starts).
    pub fn fraction(&self) -> Option<f64> {
        let total = self.vertices_total();
        (total > 0).then(|| self.vertices_done().min(total) as f64 / total as f64)
    }
}

/// Which limit stopped the work.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Limit {
    /// The time limit of [`Budget::with_time_limit`].
    TimeLimit(Duration),
    /// The deadline of [`Budget::with_deadline`].
    Deadline,
    /// The cancel flag of [`Budget::cancelled_by`] was set.
    Cancelled,
}

/// Geometric work stopped by its [`Budget`] before it finished.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub struct Stopped {
    /// The limit that stopped it.
    pub limit: Limit,
    /// What was being done, e.g. `building the visibility graph for radius 0.3 m (1,234
    /// of 80,000 vertices done)`.
    pub during: String,
}

impl fmt::Display for Stopped {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.limit {
            Limit::TimeLimit(t) => write!(
                f,
                "stopped at the time limit of {} s while {}; raise the limit (`Budget::with_time_limit`, \
                 or the program's time-limit option) or use a map with fewer obstacle vertices",
                t.as_secs_f64(),
                self.during
            ),
            Limit::Deadline => write!(
                f,
                "stopped at the deadline while {}; set a later deadline (`Budget::with_deadline`) \
                 or use a map with fewer obstacle vertices",
                self.during
            ),
            Limit::Cancelled => write!(
                f,
                "stopped: cancelled (the budget's cancel flag was set) while {}; \
                 leave the flag unset to let the work finish",
                self.during
            ),
        }
    }
}

/// A budgeted request that was refused or stopped.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum QueryError {
    /// The answer: the request cannot be satisfied (cached like any answer).
    #[error(transparent)]
    Impossible(#[from] Impossible),
    /// The budget ran out before an answer was found (not cached: asking again with
    /// more time may succeed).
    #[error(transparent)]
    Stopped(#[from] Stopped),
}

/// A budgeted graph build that failed or stopped.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BuildError {
    /// The world or the radius cannot be used.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The budget ran out.
    #[error(transparent)]
    Stopped(#[from] Stopped),
}

/// Where long loops ask whether to go on. [`Unlimited`] never stops and compiles to
/// nothing, so the unbudgeted API pays nothing for the checks.
pub(crate) trait Checkpoint {
    /// What stopping yields (`Infallible` when it cannot happen).
    type Stop;
    /// `Err` once the work must stop.
    fn check(&self, during: impl FnOnce() -> String) -> Result<(), Self::Stop>;
    /// Records the progress of a graph build.
    fn progress(&self, done: usize, total: usize);
    /// Records a finished graph.
    fn graph_built(&self);
}

/// The checkpoint of the unbudgeted API.
pub(crate) struct Unlimited;

impl Unlimited {
    /// The result of work checked by [`Unlimited`], which never stops it.
    pub(crate) fn done<T>(r: Result<T, Infallible>) -> T {
        match r {
            Ok(t) => t,
            Err(never) => match never {},
        }
    }
}

impl Checkpoint for Unlimited {
    type Stop = Infallible;

    #[inline(always)]
    fn check(&self, _: impl FnOnce() -> String) -> Result<(), Infallible> {
        Ok(())
    }

    #[inline(always)]
    fn progress(&self, _: usize, _: usize) {}

    #[inline(always)]
    fn graph_built(&self) {}
}

impl Checkpoint for Budget {
    type Stop = Stopped;

    fn check(&self, during: impl FnOnce() -> String) -> Result<(), Stopped> {
        Budget::check(self, during)
    }

    fn progress(&self, done: usize, total: usize) {
        self.progress.total.store(total, Ordering::Relaxed);
        self.progress.done.store(done, Ordering::Relaxed);
    }

    fn graph_built(&self) {
        self.progress.graphs.fetch_add(1, Ordering::Relaxed);
    }
}

/// A refusal or a stop, inside the planner (generic so that the unbudgeted path has no
/// stop case at all).
#[derive(Debug, Clone)]
pub(crate) enum Refusal<S> {
    No(Impossible),
    Stopped(S),
}

impl<S> From<Impossible> for Refusal<S> {
    fn from(e: Impossible) -> Self {
        Refusal::No(e)
    }
}

impl Refusal<Infallible> {
    /// The refusal of the unbudgeted API (it cannot have stopped).
    pub(crate) fn into_impossible(self) -> Impossible {
        match self {
            Refusal::No(e) => e,
            Refusal::Stopped(never) => match never {},
        }
    }
}

impl From<Refusal<Stopped>> for QueryError {
    fn from(r: Refusal<Stopped>) -> Self {
        match r {
            Refusal::No(e) => QueryError::Impossible(e),
            Refusal::Stopped(s) => QueryError::Stopped(s),
        }
    }
}

/// `1234567` as `1,234,567`, for progress in messages.
pub(crate) fn thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::with_capacity(s.len() + s.len() / 3);
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budgets_stop_as_told() {
        assert!(Budget::unlimited().check(String::new).is_ok());
        let late = Budget::with_time_limit(Duration::from_secs(3600));
        assert!(late.check(String::new).is_ok());
        let spent = Budget::with_time_limit(Duration::ZERO);
        let e = spent.check(|| "testing".into()).unwrap_err();
        assert_eq!(e.limit, Limit::TimeLimit(Duration::ZERO));
        assert!(e.to_string().contains("while testing; raise the limit"), "{e}");
        let past = Budget::with_deadline(Instant::now());
        assert_eq!(past.check(String::new).unwrap_err().limit, Limit::Deadline);
        let flag = Arc::new(AtomicBool::new(false));
        let b = Budget::unlimited().cancelled_by(flag.clone());
        assert!(b.check(String::new).is_ok());
        flag.store(true, Ordering::Relaxed);
        assert_eq!(b.check(String::new).unwrap_err().limit, Limit::Cancelled);
    }

    #[test]
    fn progress_and_numbers() {
        let b = Budget::unlimited();
        assert_eq!(b.progress().fraction(), None);
        Checkpoint::progress(&b, 25, 100);
        assert_eq!(b.progress().fraction(), Some(0.25));
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(1_234_567), "1,234,567");
    }
}

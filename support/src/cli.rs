//! Command-line plumbing shared by the examples: limits that cover the whole run, exit
//! codes, atomic file writes, a stdout that may close early, and progress on a terminal.
//!
//! Each example flattens [`Limits`] into its clap arguments:
//!
//! ```ignore
//! use htn_support::cli;
//! #[derive(clap::Parser)]
//! struct Args {
//!     #[command(flatten)]
//!     limits: cli::Limits,
//! }
//! fn main() -> std::process::ExitCode {
//!     let args = Args::parse(); // usage errors exit 2 (clap)
//!     let budget = args.limits.budget();
//!     let mut console = cli::Console::new();
//!     cli::finish(run(&args, &budget, &mut console), &mut console)
//! }
//! ```

use std::fmt::Display;
use std::fs::{self, OpenOptions};
use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use htn::{Failure, FailureKind, SearchConfig};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Exit code: everything asked was solved.
pub const EXIT_SOLVED: u8 = 0;
/// Exit code: a problem was not solved, or an input was bad.
pub const EXIT_FAILED: u8 = 1;
/// Exit code: the command line cannot be run as given (clap's own errors exit 2 too).
pub const EXIT_USAGE: u8 = 2;

/// The limits of a run, on the command line of every example.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct Limits {
    /// Wall-time budget of the whole run, in seconds: reading, preprocessing and every
    /// search share it, each search getting what is left. Without it, each search has
    /// its own default budget.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time_limit: Option<Duration>,
    /// Node budget of each search. Without it, each search has its own default.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub node_limit: Option<u64>,
}

/// `--time-limit`'s value: a positive, finite number of seconds.
fn parse_seconds(text: &str) -> Result<Duration, String> {
    let seconds: f64 =
        text.trim().parse().map_err(|_| format!("`{text}` is not a number of seconds (e.g. 2.5)"))?;
    if seconds.is_nan() {
        return Err(format!("`{text}` is not a number of seconds (e.g. 2.5)"));
    }
    if seconds <= 0.0 {
        return Err(format!("{text} s leaves no time: give more than 0 seconds"));
    }
    // Past ~30 years the deadline `Instant` may overflow; no run needs that long.
    if seconds > 1e9 {
        return Err(format!("{text} s is too long: give at most 1e9 seconds"));
    }
    Duration::try_from_secs_f64(seconds).map_err(|e| format!("`{text}`: {e}"))
}

impl Limits {
    /// Starts the run's clock: the deadline counts from now.
    pub fn budget(&self) -> Budget {
        let started = Instant::now();
        Budget {
            started,
            deadline: self.time_limit.and_then(|t| started.checked_add(t)),
            time_limit: self.time_limit,
            node_limit: self.node_limit,
        }
    }
}

/// The default budget of one kind of search, used when the flags do not set one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SearchDefaults {
    /// Nodes per search (`--node-limit`).
    pub nodes: u64,
    /// Wall time per search (without `--time-limit`).
    pub time: Duration,
}

/// What is left of the run's limits: a deadline for the whole job and a node limit per
/// search, turned into a [`SearchConfig`] for each search.
#[derive(Clone, Debug)]
pub struct Budget {
    started: Instant,
    deadline: Option<Instant>,
    time_limit: Option<Duration>,
    node_limit: Option<u64>,
}

/// The run's `--time-limit` ran out before some work could start.
#[derive(Debug, thiserror::Error)]
#[error("the --time-limit of {} s ran out before {doing}; raise --time-limit", secs(*.limit))]
pub struct OutOfTime {
    /// The limit given.
    pub limit: Duration,
    /// What was about to start.
    pub doing: String,
}

impl Budget {
    /// Time left before the deadline (`None`: no `--time-limit`).
    pub fn remaining(&self) -> Option<Duration> {
        self.deadline.map(|d| d.saturating_duration_since(Instant::now()))
    }

    /// Time since the run started.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// An error if the deadline has passed, before starting `doing` ("reading p03.pddl").
    pub fn check(&self, doing: impl Display) -> Result<(), OutOfTime> {
        match (self.remaining(), self.time_limit) {
            (Some(left), Some(limit)) if left.is_zero() => Err(OutOfTime { limit, doing: doing.to_string() }),
            _ => Ok(()),
        }
    }

    /// The node limit of a search: `--node-limit`, else `defaults`.
    pub fn nodes(&self, defaults: SearchDefaults) -> u64 {
        self.node_limit.unwrap_or(defaults.nodes)
    }

    /// `base` with this budget's limits: `--node-limit` (else the default) nodes, and the
    /// time left before the deadline (else the default time). An error if no time is left.
    pub fn search_config(
        &self,
        defaults: SearchDefaults,
        base: SearchConfig,
        doing: impl Display,
    ) -> Result<SearchConfig, OutOfTime> {
        self.check(&doing)?;
        Ok(base
            .with_node_limit(self.nodes(defaults))
            .with_time_limit(self.remaining().unwrap_or(defaults.time)))
    }

    /// The geometric planner's budget for work that shares the run's deadline (graph
    /// building, requests): stops at the `--time-limit` deadline, unlimited without one.
    pub fn geometry(&self) -> geo_planner::Budget {
        match self.deadline {
            Some(d) => geo_planner::Budget::with_deadline(d),
            None => geo_planner::Budget::unlimited(),
        }
    }

    /// Geometric work stopped by [`Budget::geometry`]'s deadline, in the command line's
    /// terms: which flag to raise, what was being done.
    pub fn stopped_message(&self, stopped: &geo_planner::Stopped) -> String {
        match (stopped.limit, self.time_limit) {
            (geo_planner::Limit::Deadline, Some(limit)) => format!(
                "the --time-limit of {} s ran out (after {} s) while {}; raise --time-limit, or use a map with fewer obstacle vertices",
                secs(limit),
                fixed(self.elapsed().as_secs_f64(), 2),
                stopped.during
            ),
            _ => stopped.to_string(),
        }
    }

    /// A failed search in the command line's terms: a limit names the flag that raises it.
    pub fn failure_message(&self, failure: &Failure) -> String {
        let head = match &failure.kind {
            FailureKind::NodeLimit(n) => {
                let whose =
                    if self.node_limit.is_some() { "the --node-limit" } else { "the default node limit" };
                format!("{whose} of {n} nodes was reached before a plan was found; raise --node-limit")
            }
            FailureKind::TimeLimit(t) => match self.time_limit {
                Some(limit) => format!(
                    "the --time-limit of {} s ran out during the search (after {} s of search) before a plan was found; raise --time-limit",
                    secs(limit),
                    fixed(t.as_secs_f64(), 3)
                ),
                None => format!(
                    "the default search time of {} s ran out before a plan was found; set a longer one with --time-limit SECONDS",
                    fixed(t.as_secs_f64(), 1)
                ),
            },
            FailureKind::NoPlan => "no plan exists for the task network".to_owned(),
            FailureKind::Cancelled => "search cancelled".to_owned(),
            // The domain asks what the path planner cannot plan: its own words say which.
            FailureKind::Unsupported(request) => request.to_string(),
            kind => kind.to_string(),
        };
        match &failure.dead_end {
            Some(d) => format!("{head}; {d}"),
            None => head,
        }
    }
}

/// Seconds as the user would write them: `2`, `0.5`, `0.000001`.
fn secs(t: Duration) -> String {
    t.as_secs_f64().to_string()
}

/// `x` with `decimals` decimals, never `-0.0`: a negative value that rounds to zero
/// prints as zero.
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_owned(),
        _ => s,
    }
}

/// An error in the command line itself (exit code 2), as opposed to a bad input file.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Usage(pub String);

/// Ends the program: `Ok(true)` (everything solved) is 0, `Ok(false)` 1; an error is
/// printed as `error: ...` on stderr and is 1, or 2 for a [`Usage`] error.
pub fn finish(result: Result<bool>, console: &mut Console) -> ExitCode {
    ExitCode::from(exit_status(result, console))
}

/// [`finish`]'s work, its exit status as a number.
fn exit_status(result: Result<bool>, console: &mut Console) -> u8 {
    console.finish_progress();
    if let Err(e) = console.flush() {
        // Nothing can be said on stdout any more; stderr may still be open.
        let _ = writeln!(io::stderr().lock(), "error: writing the standard output: {e}");
        return EXIT_FAILED;
    }
    match result {
        Ok(true) => EXIT_SOLVED,
        Ok(false) => EXIT_FAILED,
        Err(e) => {
            let _ = writeln!(io::stderr().lock(), "error: {e:#}");
            if e.downcast_ref::<Usage>().is_some() {
                let _ = writeln!(io::stderr().lock(), "\nFor more information, try '--help'.");
                EXIT_USAGE
            } else {
                EXIT_FAILED
            }
        }
    }
}

/// Traces the search on stderr as `RUST_LOG` asks (`RUST_LOG=htn=debug`: decompositions,
/// steps, backtracks).
pub fn trace_from_env() {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .with_writer(std::io::stderr)
        .init();
}

/// Reads a text file (UTF-8, a leading byte order mark skipped); invalid UTF-8 is
/// reported with its line, column and byte offset, as the PDDL reader reports it.
pub fn read_text(path: &Path) -> Result<String> {
    let mut bytes = fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let mark = match htn::pddl::decode(&bytes) {
        Ok(text) => bytes.len() - text.len(),
        Err(e) => return Err(e.with_file(path).into()),
    };
    // The bytes become the text in place: a copy would touch as many fresh pages again,
    // and a small problem's run is dominated by its page faults.
    bytes.drain(..mark);
    String::from_utf8(bytes).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
}

/// Writes `contents` to `path` atomically: into a temporary file in the same folder,
/// then renamed over `path`, so a reader sees the old file or the new one, never half.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_renamed(path, contents, true)
}

/// [`write_atomic`] without flushing the file to the disk before the rename: still never
/// half a file for a reader, but a power cut may lose it. For outputs that are cheap to
/// make again and timed as part of the whole process (the HDDL plans: an `fsync` costs
/// more wall time than planning a small problem).
pub fn write_atomic_unsynced(path: &Path, contents: &[u8]) -> Result<()> {
    write_renamed(path, contents, false)
}

fn write_renamed(path: &Path, contents: &[u8], sync: bool) -> Result<()> {
    let name = path.file_name().with_context(|| format!("`{}` names no file", path.display()))?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let tmp = dir.join(format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id()));
    let written = (|| {
        let mut file = OpenOptions::new().write(true).create(true).truncate(true).open(&tmp)?;
        file.write_all(contents)?;
        if sync {
            file.sync_all()?;
        }
        fs::rename(&tmp, path)
    })();
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written.with_context(|| format!("writing {}", path.display()))
}

/// Removes `path` if it exists (a stale output); whether there was one.
pub fn remove_stale(path: &Path) -> Result<bool> {
    match fs::remove_file(path) {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(e).with_context(|| format!("removing the stale {}", path.display())),
    }
}

/// Makes `dir` the output folder of `flag` (`--out`): created if missing, refused with a
/// clear message if it names a file.
pub fn output_dir(flag: &str, dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        anyhow::bail!(
            "{flag} `{}` is a file, not a folder: give a folder to write into (it is created if missing)",
            dir.display()
        );
    }
    fs::create_dir_all(dir).with_context(|| format!("creating the {flag} folder {}", dir.display()))
}

/// Refuses, before any work, two inputs that would write the same output file: each item
/// is (output path, the input it comes from).
pub fn distinct_outputs(outputs: impl IntoIterator<Item = (PathBuf, PathBuf)>) -> Result<(), Usage> {
    let mut seen: std::collections::HashMap<PathBuf, PathBuf> = std::collections::HashMap::new();
    for (output, input) in outputs {
        if let Some(first) = seen.get(&output) {
            if *first != input {
                return Err(Usage(format!(
                    "`{}` and `{}` would both write `{}`: give the problems distinct file names, or plan them in separate runs with different --out folders",
                    first.display(),
                    input.display(),
                    output.display()
                )));
            }
        } else {
            seen.insert(output, input);
        }
    }
    Ok(())
}

/// The standard output (locked) and a progress bar on a terminal's stderr.
///
/// A closed stdout (`| head -1`) is not an error: printing stops quietly and the program
/// goes on writing its files ([`Console::closed`] says so, for callers that have nothing
/// else to do).
pub struct Console {
    out: io::StdoutLock<'static>,
    closed: bool,
    progress: Option<Box<dyn Bar>>,
}

/// What the console asks of its progress bar. Behind a pointer, the bar's code is linked
/// only into a program that starts one ([`Console::start_progress`]): the `hddl` example
/// never does, and so does not load `libm` (for the bar's rate estimates), a tenth of a
/// small program's start-up.
trait Bar: Sync {
    fn suspend(&self, f: &mut dyn FnMut());
    fn inc(&self, delta: u64);
    fn set_message(&self, msg: String);
    fn finish_and_clear(&self);
}

impl Bar for ProgressBar {
    fn suspend(&self, f: &mut dyn FnMut()) {
        ProgressBar::suspend(self, f);
    }
    fn inc(&self, delta: u64) {
        ProgressBar::inc(self, delta);
    }
    fn set_message(&self, msg: String) {
        ProgressBar::set_message(self, msg);
    }
    fn finish_and_clear(&self) {
        ProgressBar::finish_and_clear(self);
    }
}

impl Default for Console {
    fn default() -> Self {
        Self::new()
    }
}

impl Console {
    /// The console over this process's stdout and stderr.
    pub fn new() -> Self {
        Console { out: io::stdout().lock(), closed: false, progress: None }
    }

    /// Prints a line; a closed stdout ends printing quietly, another error is returned.
    pub fn line(&mut self, text: impl Display) -> Result<()> {
        if self.closed {
            return Ok(());
        }
        let out = &mut self.out;
        let written = match &self.progress {
            Some(bar) => {
                let mut written = Ok(());
                bar.suspend(&mut || written = writeln!(out, "{text}").and_then(|()| out.flush()));
                written
            }
            None => writeln!(out, "{text}"),
        };
        self.settle(written)
    }

    /// Whether stdout was closed by its reader.
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// Flushes stdout (a closed one is fine).
    pub fn flush(&mut self) -> Result<()> {
        if self.closed {
            return Ok(());
        }
        let flushed = self.out.flush();
        self.settle(flushed)
    }

    fn settle(&mut self, result: io::Result<()>) -> Result<()> {
        match result {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == io::ErrorKind::BrokenPipe => {
                self.closed = true;
                Ok(())
            }
            Err(e) => Err(e).context("writing the standard output"),
        }
    }

    /// Starts a progress bar of `len` steps on stderr, shown only when stderr is a
    /// terminal (never in pipes, files or CI logs).
    pub fn start_progress(&mut self, len: u64, what: &str) {
        self.finish_progress();
        if !io::stderr().is_terminal() {
            return;
        }
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg} ({elapsed})") {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(what.to_owned());
        self.progress = Some(Box::new(bar));
    }

    /// One step done; `msg` says what comes next.
    pub fn step(&self, msg: impl Display) {
        if let Some(bar) = &self.progress {
            bar.inc(1);
            bar.set_message(msg.to_string());
        }
    }

    /// Says what is being done, without a step.
    pub fn doing(&self, msg: impl Display) {
        if let Some(bar) = &self.progress {
            bar.set_message(msg.to_string());
        }
    }

    /// Shows the progress of a visibility graph build until `work` returns: a spinner
    /// thread reads `progress` (vertices done of total) ten times a second. Without a
    /// progress bar (stderr not a terminal) `work` simply runs.
    pub fn watch_graphs<T>(&self, progress: &geo_planner::Progress, work: impl FnOnce() -> T) -> T {
        let Some(bar) = &self.progress else { return work() };
        let done = std::sync::atomic::AtomicBool::new(false);
        std::thread::scope(|scope| {
            scope.spawn(|| {
                // Ends when `work` does (the flag), so it never outlives the scope.
                while !done.load(std::sync::atomic::Ordering::Relaxed) {
                    let total = progress.vertices_total();
                    if total > 0 {
                        bar.set_message(format!(
                            "visibility graph: {} of {} vertices",
                            progress.vertices_done(),
                            total
                        ));
                    }
                    std::thread::sleep(Duration::from_millis(100));
                }
            });
            let out = work();
            done.store(true, std::sync::atomic::Ordering::Relaxed);
            out
        })
    }

    /// Removes the progress bar.
    pub fn finish_progress(&mut self) {
        if let Some(bar) = self.progress.take() {
            bar.finish_and_clear();
        }
    }
}

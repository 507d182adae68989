//! `htn`: the command line of the planner's services.
//!
//! ```text
//! htn serve MISSION.toml --stdio [--journal DIR]
//! htn serve MISSION.toml --listen 127.0.0.1:PORT [--journal DIR] [--simulate SPEED]
//! htn serve MISSION.toml --listen 127.0.0.1:PORT --replay DIR
//! ```
//!
//! `serve` plans the mission and runs its live executive behind the protocol of
//! docs/executive.md: one JSON object per line on stdin/stdout (`--stdio`, for a
//! program that spawns it), or one per WebSocket text frame (`--listen`). With
//! `--journal DIR`, every accepted message is on the disk before its ack, and a server
//! started again on DIR is where the last one was. The `--listen` port also serves the
//! mission-control page (docs/mission-control.md) at `/`; `--simulate SPEED` plays the
//! robots on the server's own clock, `--replay DIR` shows a journal to scrub through.
//! Logs go to stderr only.

use std::net::{SocketAddr, TcpListener};
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use htn::SearchConfig;
use htn::execute::Mission;
use htn::execute::executive::Executive;
use htn_serve::{Session, journal};
use htn_support::mission::{domain, file};

/// The planner's services.
#[derive(Parser, Debug)]
#[command(name = "htn", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Runs a mission's live executive behind the protocol (docs/executive.md).
    Serve(Serve),
}

#[derive(Args, Debug)]
#[command(group = clap::ArgGroup::new("transport").required(true))]
struct Serve {
    /// The mission file (examples/mission/warehouse.toml, say).
    mission: PathBuf,
    /// One JSON object per line on stdin and stdout.
    #[arg(long, group = "transport")]
    stdio: bool,
    /// A WebSocket server on this address: one JSON object per text frame.
    #[arg(long, value_name = "ADDR", group = "transport")]
    listen: Option<SocketAddr>,
    /// Journal every accepted message in DIR/journal.jsonl, and start from it.
    #[arg(long, value_name = "DIR")]
    journal: Option<PathBuf>,
    /// Plays the robots on the server's own clock, SPEED times real time (1: real time),
    /// from the first subscription until the mission is over.
    #[arg(long, value_name = "SPEED", requires = "listen", conflicts_with = "replay")]
    simulate: Option<f64>,
    /// Shows the journal in DIR/journal.jsonl to scrub through (read, never written;
    /// every change refused).
    #[arg(long, value_name = "DIR", requires = "listen", conflicts_with = "journal")]
    replay: Option<PathBuf>,
    /// How long one repair's searches may take, in seconds.
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    budget: f64,
}

fn main() -> Result<()> {
    let Command::Serve(args) = Cli::parse().command;
    serve(&args)
}

fn serve(args: &Serve) -> Result<()> {
    let text = std::fs::read_to_string(&args.mission)
        .with_context(|| format!("reading {}", args.mission.display()))?;
    let loaded = file::parse_from(&text, &args.mission.display().to_string())?;
    let name = loaded.name.clone();
    let mission = Mission {
        domain: &domain::DOMAIN,
        problem: loaded.problem,
        world: loaded.world,
        config: SearchConfig::first_plan(),
    };
    let budget = Duration::try_from_secs_f64(args.budget)
        .context("--budget must be a number of seconds, 0 or more")?;
    let exec = Executive::new(&mission)
        .with_context(|| format!("planning {}", args.mission.display()))?
        .with_budget(budget);
    let steps = exec.steps().len();
    if let Some(speed) = args.simulate
        && !(speed.is_finite() && speed > 0.0)
    {
        anyhow::bail!("--simulate must be a speed over 0 (1: real time, 4: four times faster), not {speed}");
    }
    let digest = journal::digest(&text);
    let mut session = match (&args.journal, &args.replay) {
        (Some(dir), _) => Session::with_journal(exec, &name, &digest, dir)?,
        (None, Some(dir)) => Session::replaying(exec, &name, &digest, dir)?,
        (None, None) => Session::new(exec, &name),
    };
    eprintln!(
        "htn serve: mission `{name}`: {steps} steps planned; at revision {}, time {} s{}",
        session.executive().revision(),
        session.executive().time(),
        args.journal.as_ref().map(|d| format!(", journal {}", d.display())).unwrap_or_default()
    );
    if let Some(addr) = args.listen {
        let listener = TcpListener::bind(addr).with_context(|| format!("listening on {addr}"))?;
        let at = listener.local_addr()?;
        eprintln!("htn serve: listening on ws://{at}");
        eprintln!("htn serve: mission control at http://{at}/");
        let session = Mutex::new(session);
        let stop = AtomicBool::new(false);
        let options = htn_serve::Options { simulate: args.simulate };
        htn_serve::serve_listen_with(
            &session,
            &listener,
            &stop,
            &|line| eprintln!("htn serve: {line}"),
            options,
        )?;
    } else {
        let stdin = std::io::stdin().lock();
        let stdout = std::io::stdout().lock();
        htn_serve::serve_stdio(&mut session, stdin, stdout)?;
    }
    Ok(())
}

//! Generated missions with 2 to 32 robots: how planning time and makespan grow with the
//! number of robots, beside the durations done one after the other.
//!
//! ```text
//! cargo run --release --example fleet -- [--robots 2,4,8,16,32] [--seed S] [--objective makespan|cost] [--anytime MS] [--out DIR]
//! ```
//!
//! Each mission is the mission example's domain on a generated map: a square world that
//! grows with the robots, a few square obstacles per robot, every robot with a camera and
//! a drill at a random start, three objectives per robot to photograph and one in three
//! to sample too, in any order. It is planned like a mission file (nearest tasks first),
//! allocating each task to the robot probed to finish it first (`--objective makespan`,
//! the default; `cost`: the nearest robot, as a mission file does), robots that would
//! meet wait for each other, and a Markdown table
//! prints: robots, tasks, planning time (from the loaded mission to the resolved plan),
//! makespan, the sequential sum of the steps' durations, the waits and the detours.
//! `--out DIR` also writes each mission's `mission-N.json`.

use htn_support::mission::file;
use htn_support::mission::fleet::FleetFigures;
use htn_support::mission::report;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Parser;
use geo_planner::generate::SplitMix64;
use geo_planner::{Backend, Pose, Robot, World};
use htn::geometric::GeometricPlanner;
use htn::{Improvement, Objective, SearchConfig};
use nalgebra::Point2;

/// Command line of the fleet example.
#[derive(Parser, Debug)]
struct Args {
    /// The numbers of robots, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "2,4,8,16,32")]
    robots: Vec<usize>,
    /// The generator's seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// What the search minimises: `makespan` (allocation by probed finish time, branch
    /// and bound on the latest end) or `cost` (nearest robot, shortest motions).
    #[arg(long, value_enum, default_value_t = Minimise::Makespan)]
    objective: Minimise,
    /// Anytime: keep improving each mission's plan (branch and bound on the objective,
    /// restarting with perturbed advice) until MS milliseconds of planning have passed,
    /// the first plan's included; the best plan found is reported.
    #[arg(long, value_name = "MS")]
    anytime: Option<u64>,
    /// Where to write each mission's plan as JSON.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// What the search minimises (`SearchConfig::objective`).
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum Minimise {
    /// When the last step ends.
    Makespan,
    /// The sum of the steps' costs.
    Cost,
}

/// The most robots a mission may have: the map grows with them, and so does planning.
const MAX_ROBOTS: usize = 64;

/// Nodes between restarts of an anytime search (the interval then grows by half each time).
const RESTART_NODES: u64 = 2_000;

/// Objectives per robot.
const PER_ROBOT: usize = 3;

fn main() -> Result<()> {
    let args = Args::parse();
    if let Some(&n) = args.robots.iter().find(|&&n| n == 0 || n > MAX_ROBOTS) {
        bail!("--robots {n}: give 1 to {MAX_ROBOTS} robots");
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    println!(
        "| robots | tasks | steps | planning (ms) | makespan (s) | sequential sum (s) | sum / makespan | waits (s) | detours |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for &n in &args.robots {
        let mission = file::parse_from(&generated(n, args.seed)?, &format!("<{n} generated robots>"))?;
        let tasks = mission.problem.tasks.tasks().len();
        let started = Instant::now();
        let geo = GeometricPlanner::new(mission.geo_planner(), &mission.problem)?;
        let objective = match args.objective {
            Minimise::Makespan => Objective::Makespan,
            Minimise::Cost => Objective::Cost,
        };
        let mut config = SearchConfig::first_plan().with_objective(objective);
        if let Some(ms) = args.anytime {
            config.improvement = Improvement::restarting(RESTART_NODES);
            config.limits.time_limit = Duration::from_millis(ms);
        }
        let planned = match report::plan_with(&mission, geo, config)? {
            Ok(planned) => planned,
            Err(failure) if args.anytime.is_some() => {
                bail!("{n} robots: no plan within --anytime's budget (give it more milliseconds): {failure}")
            }
            Err(failure) => bail!("{n} robots: no plan: {failure}"),
        };
        let elapsed = started.elapsed();
        if let Some(e) = &planned.meeting {
            eprintln!("warning: {n} robots: {e}");
        }
        let r = &planned.report;
        println!("{}", FleetFigures::of(r).row(n, tasks, elapsed));
        if let Some(dir) = &args.out {
            let path = dir.join(format!("mission-{n}.json"));
            std::fs::write(&path, serde_json::to_string_pretty(r)?)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(())
}

/// An axis-aligned square obstacle: centre and half side.
struct Square(Point2<f64>, f64);

impl Square {
    fn clear(&self, p: Point2<f64>, clearance: f64) -> bool {
        let d = self.1 + clearance;
        (p.x - self.0.x).abs() > d || (p.y - self.0.y).abs() > d
    }
}

/// Draws a point of the `side` x `side` world at least `clearance` from every square and
/// `apart` from every point drawn before; `None` after many tries (a crowded map).
fn free_point(
    rng: &mut SplitMix64,
    side: f64,
    squares: &[Square],
    taken: &[Point2<f64>],
    clearance: f64,
    apart: f64,
) -> Option<Point2<f64>> {
    (0..10_000).find_map(|_| {
        let p = Point2::new(rng.range(clearance, side - clearance), rng.range(clearance, side - clearance));
        let free =
            squares.iter().all(|s| s.clear(p, clearance)) && taken.iter().all(|q| (p - q).norm() >= apart);
        free.then_some(p)
    })
}

/// The mission file of `n` robots (see the module's comment), as TOML.
fn generated(n: usize, seed: u64) -> Result<String> {
    let mut rng = SplitMix64::new(seed.wrapping_mul(1_000_003).wrapping_add(n as u64));
    // About 2,500 m² per robot.
    let side = 50.0 * (n as f64).sqrt() + 30.0;
    let mut squares = Vec::new();
    for _ in 0..2 * n {
        let c = Point2::new(rng.range(8.0, side - 8.0), rng.range(8.0, side - 8.0));
        squares.push(Square(c, rng.range(2.0, 5.0)));
    }
    let mut builder = World::builder(Point2::new(0.0, 0.0), Point2::new(side, side));
    for (i, s) in squares.iter().enumerate() {
        let h = nalgebra::Vector2::new(s.1, s.1);
        builder = builder.rectangle(format!("block{i}"), s.0 - h, s.0 + h);
    }
    // Points apart by more than two robots standing side by side, so that robots parked at
    // two of them do not touch.
    let mut taken = Vec::new();
    for i in 0..n {
        let p = free_point(&mut rng, side, &squares, &taken, 3.0, 8.0).context("no room for a robot")?;
        taken.push(p);
        let (radius, speed) = if i % 2 == 0 { (0.6, 1.5) } else { (1.0, 1.0) };
        builder =
            builder.robot(Robot::new(format!("r{i}"), radius, speed, Pose::new(p, rng.range(-3.1, 3.1))));
    }
    for i in 0..PER_ROBOT * n {
        let p =
            free_point(&mut rng, side, &squares, &taken, 10.0, 8.0).context("no room for an objective")?;
        taken.push(p);
        builder = builder.objective(format!("o{i}"), p);
    }
    let world = builder.build().context("the generated world")?;
    let mut objects = Vec::new();
    let mut facts = Vec::new();
    for i in 0..n {
        for (kind, fact) in [("camera", "has_camera"), ("drill", "has_drill")] {
            objects.push(file::ObjectSpec { name: format!("{kind}{i}"), ty: kind.to_owned() });
            facts.push(vec![fact.to_owned(), format!("r{i}"), format!("{kind}{i}")]);
        }
    }
    let mut tasks = Vec::new();
    for i in 0..PER_ROBOT * n {
        tasks.push(vec!["photo_at".to_owned(), format!("o{i}")]);
        if i % 3 == 0 {
            tasks.push(vec!["sample_at".to_owned(), format!("o{i}")]);
        }
    }
    let file = file::MissionFile {
        name: format!("{n} generated robots"),
        planner: Backend::Visibility,
        world: world.spec().clone().into(),
        mission: file::MissionSpec { ordered: false, objects, facts, tasks, goals: Vec::new(), budget: None },
    };
    toml::to_string(&file).context("writing the generated mission as TOML")
}

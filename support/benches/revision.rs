//! Observation to revision, in process: the generated 32-robot fleet mission (the one
//! mission control's speed run watches), every robot's first step dispatched, then rocks
//! dropped one at a time 3 s ahead of a robot under way, each observation timed to its
//! revision (the executive's watch, repair and independent check). No sockets, no
//! browser: what stands between a rock and the page on the server's side.
//!
//! ```text
//! cargo bench -p htn-support --bench revision
//! HTN_REVISION_ROBOTS=8 HTN_REVISION_ROCKS=10 cargo bench -p htn-support --bench revision
//! ```
//!
//! Prints one line per rock and the median; never asserts a time.

use std::time::{Duration, Instant};

use htn::SearchConfig;
use htn::execute::Mission;
use htn::execute::executive::{Executive, Observation, Revised, Status};
use htn_support::mission::{domain, file, fleet_mission};

fn setting(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Where the trajectory `[t, x, y, heading]` (timed from its step's start) is at `t`.
fn at(trajectory: &[[f64; 4]], t: f64) -> Option<[f64; 2]> {
    let after = trajectory.iter().position(|p| p[0] >= t)?;
    let p = trajectory[after];
    Some([p[1], p[2]])
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!("revision: a bench; run it with `cargo bench -p htn-support --bench revision`");
        return;
    }
    let robots = setting("HTN_REVISION_ROBOTS", 32);
    let rocks = setting("HTN_REVISION_ROCKS", 12);
    let text = fleet_mission::generated(robots, 1).expect("the generated mission");
    let loaded = file::parse(&text).expect("the generated mission reads");
    let mission = Mission {
        domain: &domain::DOMAIN,
        problem: loaded.problem,
        world: loaded.world,
        config: SearchConfig::first_plan(),
    };
    let started = Instant::now();
    let mut exec = Executive::new(&mission).expect("plans").with_budget(Duration::from_secs(2));
    println!(
        "revision: {robots} robots, {} steps planned in {:.0} ms",
        exec.steps().len(),
        started.elapsed().as_secs_f64() * 1e3
    );
    let mut times = Vec::new();
    let mut t = 0.5;
    for k in 0..rocks {
        exec.dispatch(t).expect("dispatches");
        // A robot under way whose path goes on for 3 s more: the rock goes there.
        let planned = exec.planned();
        let target = planned.iter().enumerate().find_map(|(i, s)| {
            let under_way = matches!(s.view.status, Status::Dispatched | Status::Started);
            let point = at(&s.trajectory, t - s.view.start + 3.0)?;
            (under_way && i % robots.max(1) >= k % robots.max(1)).then_some((s.view.robot.clone()?, point))
        });
        let Some((robot, [x, y])) = target else {
            println!("rock {k}: no robot under way with 3 s of path ahead at t = {t:.1} s");
            t += 2.0;
            continue;
        };
        let rock = Observation::Obstacle {
            name: format!("rock {k}"),
            vertices: vec![[x - 0.4, y - 0.4], [x + 0.4, y - 0.4], [x + 0.4, y + 0.4], [x - 0.4, y + 0.4]],
        };
        let sent = Instant::now();
        let revised = exec.observe(t, &rock);
        let ms = sent.elapsed().as_secs_f64() * 1e3;
        let what = match &revised {
            Ok(Revised::Revision(r)) => format!(
                "revision {}: {} kept, {} added, valid {}",
                r.revision,
                r.kept.len(),
                r.added.len(),
                r.valid
            ),
            Ok(Revised::Failed { reason }) => format!("failed: {reason}"),
            Err(e) => format!("refused: {e}"),
        };
        println!("rock {k} at ({x:.1}, {y:.1}) ahead of {robot} at t = {t:.1} s: {ms:.1} ms, {what}");
        times.push(ms);
        t += 2.0;
    }
    times.sort_by(f64::total_cmp);
    if let Some(median) = times.get(times.len() / 2) {
        println!(
            "revision: {} rocks, median {median:.1} ms, max {:.1} ms",
            times.len(),
            times[times.len() - 1]
        );
    }
}

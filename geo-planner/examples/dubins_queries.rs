//! Pose-to-pose queries for Dubins and Reeds-Shepp vehicles on random maps, printed as
//! JSON for `benches/ompl_compare.py` (maps, start and goal poses, our lengths and times).
//!
//! `cargo run --release -p geo-planner --example dubins_queries -- [queries] > q.json`

use anyhow::{Context, Result};
use geo_planner::generate::{random_free_points, random_map};
use geo_planner::{AngleGoal, AttitudeGoal, GeoPlanner, Pose, Robot, Target, World};
use serde_json::json;
use std::time::Instant;

fn main() -> Result<()> {
    let n: usize = std::env::args().nth(1).map(|a| a.parse()).transpose()?.unwrap_or(20);
    let mut out = Vec::new();
    let mut seed = 0u64;
    while out.len() < n {
        seed += 1;
        let reverse = out.len() % 2 == 1;
        let (radius, turn) = (0.5, 2.0);
        let base = random_map(seed, 40);
        let pts = random_free_points(&base, seed, 2, radius + 0.5);
        if pts.len() < 2 || (pts[0] - pts[1]).norm() < 10.0 {
            continue;
        }
        let h0 = (seed as f64 * 1.7).sin() * 3.0;
        let h1 = (seed as f64 * 2.3).cos() * 3.0;
        let mut spec = base.spec().clone();
        let robot = Robot::new("v", radius, 1.0, Pose::new(pts[0], h0));
        spec.robots = vec![if reverse { robot.with_reeds_shepp(turn) } else { robot.with_dubins(turn) }];
        let world = World::new(spec).context("map")?;
        let pl = GeoPlanner::new(world.clone());
        let t = Instant::now();
        pl.prepare()?;
        let build = t.elapsed().as_secs_f64();
        let start = pl.world().robot("v").context("robot")?.start;
        let goal =
            AttitudeGoal::reach(Target::Point(pts[1])).with_heading(AngleGoal { angle: h1, tolerance: 0.0 });
        let t = Instant::now();
        let res = pl.attitude("v", &start, &goal);
        let time = t.elapsed().as_secs_f64();
        // A refusal stays in the table (our length null): no cherry-picking.
        let (len, end_h) = match &res {
            Ok(m) => (Some(m.length), m.end.pose.heading),
            Err(_) => (None, h1),
        };
        out.push(json!({
            "query": out.len(),
            "model": if reverse { "reeds_shepp" } else { "dubins" },
            "turn_radius": turn,
            "robot_radius": radius,
            "bounds": [world.bounds().min, world.bounds().max],
            "obstacles": world.obstacles().iter().map(|o| &o.vertices).collect::<Vec<_>>(),
            "start": [pts[0].x, pts[0].y, start.pose.heading],
            "goal": [pts[1].x, pts[1].y, end_h],
            "our_length": len,
            "our_time_s": time,
            "graph_build_s": build,
        }));
    }
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}

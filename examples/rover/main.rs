//! The main job: IPC-2002 Rovers, hybrid HTN planning.
//!
//! `cargo run --release --example rover -- [PROBLEM.pddl ...] [--out DIR]`

mod generate;
mod hybrid;
mod ipc;
mod load;
mod schema;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use htn::Planner;

fn main() -> Result<()> {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/rovers-ipc2002");
    let domain = load::domain(&shared.join("domain.pddl"))?;
    let problems: Vec<PathBuf> = (1..=20).map(|i| shared.join(format!("p{i:02}.pddl"))).collect();
    let mut total = 0;
    for path in &problems {
        let loaded = load::load(&domain, path, load::Variant::Hybrid, hybrid::goal_task)?;
        let started = Instant::now();
        let mut planner = Planner::new(loaded.planner);
        let solution = planner.plan(&loaded.problem, loaded.positions.clone());
        let secs = started.elapsed().as_secs_f64();
        match solution {
            Ok(s) => {
                let (_, len) = ipc::format(&s.plan, &loaded.problem.objects, &domain);
                total += len;
                println!(
                    "{} goals={} len={} nodes={} req={} {:.2}ms",
                    path.display(),
                    loaded.goals,
                    len,
                    s.stats.nodes,
                    s.stats.attitude_requests,
                    secs * 1e3
                );
            }
            Err(e) => println!("{}: {e}", path.display()),
        }
    }
    println!("total {total}");
    Ok(())
}

//! How the limits hold on a large map: `cargo run --release -p geo-planner --example
//! limits -- [SQUARES] [SECONDS]` (default: 20,000 random squares, 1 s) prepares the
//! robot's visibility graph under a time limit while a second thread prints the
//! progress counter, then says how long the work ran past its limit.

use geo_planner::{Budget, GeoPlanner, QueryError, generate::random_squares};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().map(|a| a.parse()).transpose()?.unwrap_or(20_000);
    let seconds: f64 = args.get(1).map(|a| a.parse()).transpose()?.unwrap_or(1.0);
    let t0 = Instant::now();
    let world = random_squares(42, n);
    println!("{n} squares: world generated and validated in {:.2} s", t0.elapsed().as_secs_f64());

    let planner = GeoPlanner::new(world);
    let budget = Budget::with_time_limit(Duration::try_from_secs_f64(seconds)?);
    let progress = budget.progress().clone();
    let finished = Arc::new(AtomicBool::new(false));
    let reporter = {
        let finished = finished.clone();
        std::thread::spawn(move || {
            while !finished.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(250));
                if let Some(f) = progress.fraction() {
                    println!(
                        "  {:>6.2} % ({} of {} vertices)",
                        100.0 * f,
                        progress.vertices_done(),
                        progress.vertices_total()
                    );
                }
            }
        })
    };
    let t1 = Instant::now();
    let result = planner.within(&budget).prepare();
    let took = t1.elapsed().as_secs_f64();
    finished.store(true, Ordering::Relaxed);
    reporter.join().map_err(|_| anyhow::anyhow!("the progress thread panicked"))?;
    match result {
        Ok(()) => {
            let g = planner.graph_for("r0")?;
            println!("prepared in {took:.3} s: {} vertices, {} edges", g.node_count(), g.edge_count());
        }
        Err(QueryError::Stopped(s)) => {
            println!("{s}");
            println!("returned {took:.3} s after the start, {:.3} s past the limit", took - seconds);
        }
        Err(e) => return Err(e.into()),
    }
    Ok(())
}

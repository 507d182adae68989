//! The hybrid Rovers domain in the DSL (`support/src/rovers/hybrid.rs`) against the same
//! domain written by hand (`support/src/rovers/hand/hybrid.rs`), in the same run, on
//! the 20 IPC-2002 problems and on generated ones 4x and 8x p20's size.
//!
//! `cargo bench -p htn --bench rovers` prints the median search time of interleaved
//! rounds for each and the ratio DSL / hand (below 1.0: the DSL version is faster).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use htn::{Planner, SearchConfig};

use htn_support::rovers::generate;
use htn_support::rovers::hand::hybrid as rovers_hybrid_hand;
use htn_support::rovers::hybrid;
use htn_support::rovers::load;
use htn_support::rovers::vocabulary;

type GoalTask = fn(&str) -> Option<&'static htn::TaskDef>;

fn search_time(loaded: &load::Loaded) -> Duration {
    let config = SearchConfig::first_plan();
    let mut planner = Planner::new(rebuild(loaded)).with_config(config);
    let started = Instant::now();
    let solution = planner.plan(&loaded.problem, loaded.positions.clone()).expect("a plan");
    let elapsed = started.elapsed();
    std::hint::black_box(solution);
    elapsed
}

/// A fresh waypoint planner (empty caches) for the loaded problem.
fn rebuild(loaded: &load::Loaded) -> htn::waypoints::WaypointPlanner {
    let mut p = htn::waypoints::WaypointPlanner::new();
    let state = &loaded.problem.state;
    for r in loaded.problem.objects.of_type(&vocabulary::SCHEMA, <vocabulary::Rover as htn::Object>::TYPE) {
        p.add_robot(r);
    }
    for f in state.facts(vocabulary::can_traverse::ID) {
        if state.holds(vocabulary::visible::ID, &[f.arg(1), f.arg(2)]) {
            p.add_edge(f.arg(0), f.arg(1), f.arg(2), 1);
        }
    }
    p
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data/rovers-ipc2002"));
    let domain = load::domain(&dir.join("domain.pddl")).expect("the Rovers domain of data/");
    let mut cases: Vec<(String, String)> = (1..=20)
        .map(|i| {
            let path = dir.join(format!("p{i:02}.pddl"));
            (format!("p{i:02}"), std::fs::read_to_string(&path).expect("problem"))
        })
        .collect();
    for scale in [4, 8] {
        cases.push((format!("generated x{scale}"), generate::generate(&generate::preset(scale))));
    }
    let variants: [(&str, GoalTask); 2] =
        [("dsl", hybrid::goal_task), ("hand", rovers_hybrid_hand::goal_task)];
    println!("| problem | DSL (µs) | hand-written (µs) | DSL / hand |");
    println!("|---|---|---|---|");
    let (mut total_dsl, mut total_hand) = (Duration::ZERO, Duration::ZERO);
    for (name, src) in &cases {
        let path = PathBuf::from(format!("{name}.pddl"));
        let loaded: Vec<load::Loaded> = variants
            .iter()
            .map(|(_, goal_task)| {
                load::load_str(&domain, src, &path, load::Variant::Hybrid, *goal_task).expect("loads")
            })
            .collect();
        let rounds = if name.starts_with("generated") { 5 } else { 31 };
        let mut times = [Vec::new(), Vec::new()];
        for _ in 0..rounds {
            for (i, l) in loaded.iter().enumerate() {
                times[i].push(search_time(l));
            }
        }
        let [dsl, hand] = times.map(median);
        total_dsl += dsl;
        total_hand += hand;
        println!(
            "| {name} | {:.0} | {:.0} | {:.3} |",
            dsl.as_secs_f64() * 1e6,
            hand.as_secs_f64() * 1e6,
            dsl.as_secs_f64() / hand.as_secs_f64()
        );
    }
    println!(
        "| **total** | {:.0} | {:.0} | {:.3} |",
        total_dsl.as_secs_f64() * 1e6,
        total_hand.as_secs_f64() * 1e6,
        total_dsl.as_secs_f64() / total_hand.as_secs_f64()
    );
}

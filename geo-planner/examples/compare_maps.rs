//! Exports generated maps as JSON for `benches/compare.py` and times this crate on them.
//!
//! ```text
//! cargo run --release -p geo-planner --example compare_maps -- export DIR 10 100 1000
//! cargo run --release -p geo-planner --example compare_maps -- time DIR/map_100.json
//! ```
//!
//! `time` prints one JSON object: build seconds, mean query seconds, node/edge counts
//! and the path lengths (for cross-checking the other planners).

use geo_planner::VisibilityGraph;
use geo_planner::generate::{random_free_points, random_map};
use nalgebra::Point2;
use serde_json::{Value, json};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("export") if args.len() >= 3 => export(&args[1], &args[2..]),
        Some("time") if args.len() == 2 => time(&args[1]),
        _ => {
            eprintln!("usage: compare_maps export DIR N...  |  compare_maps time FILE");
            std::process::exit(2);
        }
    }
}

fn export(dir: &str, sizes: &[String]) {
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("cannot create {dir}: {e}");
        std::process::exit(1);
    }
    for s in sizes {
        let Ok(n) = s.parse::<usize>() else {
            eprintln!("not a size: {s}");
            std::process::exit(2);
        };
        let world = random_map(42, n);
        let b = world.bounds();
        let boundary = vec![[b.min.x, b.min.y], [b.max.x, b.min.y], [b.max.x, b.max.y], [b.min.x, b.max.y]];
        // extremitypathfinder wants holes clockwise; the world stores them counter-clockwise.
        let holes: Vec<Vec<[f64; 2]>> =
            world.obstacles().iter().map(|o| o.vertices.iter().rev().map(|p| [p.x, p.y]).collect()).collect();
        let pts = random_free_points(&world, 7, 40, 1e-3);
        let queries: Vec<[f64; 4]> = pts.chunks_exact(2).map(|c| [c[0].x, c[0].y, c[1].x, c[1].y]).collect();
        let vertices: usize = world.obstacles().iter().map(|o| o.vertices.len()).sum();
        let doc = json!({
            "n": vertices,
            "boundary": boundary,
            "holes": holes,
            "queries": queries,
            "world": serde_json::from_str::<Value>(&world.to_json()).unwrap_or(Value::Null),
        });
        let path = format!("{dir}/map_{n}.json");
        if let Err(e) = std::fs::write(&path, doc.to_string()) {
            eprintln!("cannot write {path}: {e}");
            std::process::exit(1);
        }
        println!("{path}");
    }
}

fn time(file: &str) {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| {
        eprintln!("cannot read {file}: {e}");
        std::process::exit(1)
    });
    let doc: Value = serde_json::from_str(&text).unwrap_or_else(|e| {
        eprintln!("bad JSON in {file}: {e}");
        std::process::exit(1)
    });
    let world = geo_planner::World::from_json(&doc["world"].to_string()).unwrap_or_else(|e| {
        eprintln!("bad world in {file}: {e}");
        std::process::exit(1)
    });
    let queries: Vec<[f64; 4]> = serde_json::from_value(doc["queries"].clone()).unwrap_or_default();
    // Build: best of a few runs (at least one), bounded to about 2 s in total.
    let mut best = f64::INFINITY;
    let mut graph = None;
    let t_all = Instant::now();
    for _ in 0..20 {
        let t = Instant::now();
        let g = VisibilityGraph::build(&world, 0.0).unwrap_or_else(|e| {
            eprintln!("build failed: {e}");
            std::process::exit(1)
        });
        best = best.min(t.elapsed().as_secs_f64());
        graph = Some(g);
        if t_all.elapsed().as_secs_f64() > 2.0 {
            break;
        }
    }
    let Some(graph) = graph else { return };
    let mut lengths = Vec::new();
    let t = Instant::now();
    let mut reps = 0usize;
    while reps == 0 || (t.elapsed().as_secs_f64() < 1.0 && reps < 50) {
        lengths.clear();
        for q in &queries {
            let path = graph.shortest_path(&Point2::new(q[0], q[1]), &Point2::new(q[2], q[3]));
            lengths.push(path.map(|p| p.length));
        }
        reps += 1;
    }
    let per_query = t.elapsed().as_secs_f64() / (reps * queries.len().max(1)) as f64;
    println!(
        "{}",
        json!({
            "build_s": best,
            "query_s": per_query,
            "nodes": graph.node_count(),
            "edges": graph.edge_count(),
            "lengths": lengths,
        })
    );
}

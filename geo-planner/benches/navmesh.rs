//! Side by side in one run: build and query times of our two backends (navigation mesh
//! with Polyanya in f64, visibility graph) and of the `polyanya` crate used directly (f32),
//! on the shared maps and on generated maps up to 20,000 squares; point robot; lengths
//! compared query by query. `cargo bench -p geo-planner --bench navmesh`.

use geo_planner::generate::{random_free_points, random_squares};
use geo_planner::navmesh::NavMesh;
use geo_planner::occupancy::{OccupancyMap, OccupancyOptions};
use geo_planner::{VisibilityGraph, World};
use glam::Vec2;
use polyanya::Triangulation;
use std::time::{Duration, Instant};

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1e3)
}

fn us(d: Duration) -> String {
    format!("{:.1} us", d.as_secs_f64() * 1e6)
}

fn row(name: &str, w: &World) {
    let nv: usize = w.obstacles().iter().map(|o| o.vertices.len()).sum();
    let pts = random_free_points(w, 7, 40, 0.01);
    let pairs: Vec<_> = pts.chunks(2).filter(|c| c.len() == 2).map(|c| (c[0], c[1])).collect();

    // Builds and queries interleaved and repeated (median of the builds, best of three
    // per query): the machine is shared, so both sides see the same noise.
    let b = w.bounds();
    let outer = [
        Vec2::new(b.min.x as f32, b.min.y as f32),
        Vec2::new(b.max.x as f32, b.min.y as f32),
        Vec2::new(b.max.x as f32, b.max.y as f32),
        Vec2::new(b.min.x as f32, b.max.y as f32),
    ];
    let poly_obstacles: Vec<Vec<Vec2>> = w
        .obstacles()
        .iter()
        .map(|o| o.vertices.iter().map(|p| Vec2::new(p.x as f32, p.y as f32)).collect())
        .collect();
    let (mut mesh_builds, mut poly_builds) = (Vec::new(), Vec::new());
    let reps = if nv > 50_000 { 3 } else { 7 };
    let (mut mesh, mut pm) = (None, None);
    for _ in 0..reps {
        let t = Instant::now();
        mesh = Some(NavMesh::build(w, 0.0).expect("mesh"));
        mesh_builds.push(t.elapsed());
        let t = Instant::now();
        let mut tri = Triangulation::from_outer_edges(&outer);
        tri.add_obstacles(poly_obstacles.iter().cloned());
        let mut m = tri.as_navmesh();
        m.bake();
        poly_builds.push(t.elapsed());
        pm = Some(m);
    }
    let (Some(mesh), Some(pm)) = (mesh, pm) else { return };
    let (mesh_build, poly_build) = (median(mesh_builds), median(poly_builds));

    let graph = (nv <= 6_000).then(|| {
        let t = Instant::now();
        let g = VisibilityGraph::build(w, 0.0).expect("graph");
        (g, t.elapsed())
    });

    let (mut qm, mut qp, mut qg) = (Vec::new(), Vec::new(), Vec::new());
    let (mut d_poly, mut d_graph, mut compared) = (0.0f64, 0.0f64, 0);
    for &(a, c) in &pairs {
        let (mut m, mut p) = (None, None);
        let (mut tm, mut tp) = (Duration::MAX, Duration::MAX);
        for _ in 0..3 {
            let t = Instant::now();
            m = mesh.shortest_path(&a, &c);
            tm = tm.min(t.elapsed());
            let t = Instant::now();
            p = pm.path(Vec2::new(a.x as f32, a.y as f32), Vec2::new(c.x as f32, c.y as f32));
            tp = tp.min(t.elapsed());
        }
        qm.push(tm);
        qp.push(tp);
        if let (Some(m), Some(p)) = (&m, &p) {
            d_poly = d_poly.max((m.length - p.length as f64).abs() / m.length.max(1.0));
            compared += 1;
        }
        if let Some((g, _)) = &graph {
            let t = Instant::now();
            let gp = g.shortest_path(&a, &c);
            qg.push(t.elapsed());
            if let (Some(m), Some(gp)) = (&m, &gp) {
                d_graph = d_graph.max((m.length - gp.length).abs() / gp.length.max(1.0));
            }
        }
    }
    let (gb, gq, gd) = match &graph {
        Some((_, t)) => (ms(*t), us(median(qg)), format!("{d_graph:.1e}")),
        None => ("-".into(), "-".into(), "-".into()),
    };
    println!(
        "| {name} | {nv} | {} | {} | {} | {gb} | {} | {} | {gq} | {compared}/{} | {d_poly:.1e} | {gd} |",
        mesh.triangle_count(),
        ms(mesh_build),
        ms(poly_build),
        us(median(qm)),
        us(median(qp)),
        pairs.len()
    );
}

fn main() {
    println!(
        "| map | obstacle vertices | triangles | navmesh build | polyanya build | graph build | navmesh query | polyanya query | graph query | both found | max rel. diff vs polyanya | max rel. diff vs graph |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/maps");
    for name in ["tb3_sandbox", "depot", "warehouse"] {
        let p = dir.join(format!("{name}.yaml"));
        match OccupancyMap::load(&p) {
            Ok(m) => match m.builder(&OccupancyOptions::default()).build() {
                Ok(w) => row(name, &w),
                Err(e) => println!("| {name} | {e} |"),
            },
            Err(_) => println!("note: {} absent, skipped", p.display()),
        }
    }
    for n in [100, 1_000, 5_000, 20_000] {
        row(&format!("random_squares {n}"), &random_squares(1, n));
    }
}

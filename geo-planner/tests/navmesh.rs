//! The navigation-mesh planner against the visibility graph: same free space, same
//! shortest lengths (to 1e-6 relative), one search for many targets.

use geo_planner::generate::{random_free_points, random_map, random_squares};
use geo_planner::navmesh::NavMesh;
use geo_planner::{VisibilityGraph, World};

fn compare(world: &World, radius: f64, seed: u64, n: usize) -> usize {
    let mesh = NavMesh::build(world, radius).unwrap();
    let graph = VisibilityGraph::build(world, radius).unwrap();
    let pts = random_free_points(world, seed, 2 * n, radius + 1e-3);
    let mut compared = 0;
    for pair in pts.chunks(2) {
        let (a, b) = (pair[0], pair[1]);
        let want = graph.shortest_path(&a, &b).map(|p| p.length);
        let got = mesh.shortest_path(&a, &b);
        match (want, &got) {
            (Some(w), Some(g)) => {
                assert!(
                    (w - g.length).abs() <= 1e-6 * w.max(1.0),
                    "{a} -> {b}: graph {w}, mesh {}",
                    g.length
                );
                for s in g.waypoints.windows(2) {
                    assert!(graph.segment_free(&s[0], &s[1]), "mesh path leaves free space: {s:?}");
                }
                compared += 1;
            }
            (None, None) => {}
            _ => panic!("{a} -> {b}: graph {want:?}, mesh {:?}", got.map(|p| p.length)),
        }
    }
    compared
}

#[test]
fn point_robot_on_random_polygons() {
    for seed in 0..4 {
        let w = random_map(seed, 300);
        assert!(compare(&w, 0.0, seed, 25) > 0);
    }
}

#[test]
fn disk_robot_on_random_squares() {
    for seed in 0..3 {
        let w = random_squares(seed, 150);
        assert!(compare(&w, 0.3, seed + 10, 25) > 10);
    }
}

#[test]
fn point_robot_on_overlapping_squares() {
    let w = random_squares(7, 200);
    assert!(compare(&w, 0.0, 3, 30) > 10);
}

#[test]
fn one_search_many_targets_matches_single_queries() {
    let w = random_squares(4, 200);
    let mesh = NavMesh::build(&w, 0.3).unwrap();
    let pts = random_free_points(&w, 9, 12, 0.31);
    let many = mesh.distances(&pts[0], &pts[1..]);
    for (i, t) in pts[1..].iter().enumerate() {
        let one = mesh.shortest_path(&pts[0], t).map(|p| p.length);
        assert_eq!(many[i].is_some(), one.is_some());
        if let (Some(a), Some(b)) = (many[i], one) {
            assert!((a - b).abs() <= 1e-9 * b.max(1.0), "target {i}: {a} vs {b}");
        }
    }
}

#[test]
fn tree_distances_match_the_graph() {
    let w = random_squares(5, 120);
    let mesh = NavMesh::build(&w, 0.3).unwrap();
    let graph = VisibilityGraph::build(&w, 0.3).unwrap();
    let pts = random_free_points(&w, 2, 20, 0.31);
    let tm = mesh.tree_from(&pts[0]).unwrap();
    let tg = graph.tree_from(&pts[0]).unwrap();
    for t in &pts[1..] {
        let (a, b) = (graph.tree_distance(&tm, t), graph.tree_distance(&tg, t));
        match (a, b) {
            (Some(a), Some(b)) => {
                assert!((a - b).abs() <= 1e-6 * b.max(1.0), "{t}: mesh tree {a}, graph {b}")
            }
            _ => assert_eq!(a.is_some(), b.is_some(), "{t}"),
        }
    }
}

#[test]
fn blocked_ends_have_no_path() {
    let w = random_squares(1, 50);
    let mesh = NavMesh::build(&w, 0.3).unwrap();
    let o = &w.obstacles()[0].vertices;
    let inside = nalgebra::center(&o[0], &o[2]);
    assert!(mesh.shortest_path(&nalgebra::Point2::new(1.0, 1.0), &inside).is_none());
    assert!(mesh.shortest_path(&inside, &nalgebra::Point2::new(1.0, 1.0)).is_none());
}

/// The same requests on either backend give the same answers (lengths to 1e-6).
#[test]
fn planner_requests_agree_across_backends() {
    use geo_planner::{AttitudeGoal, Backend, Behaviour, GeoPlanner, PlannerConfig, Target};
    let w = random_squares(11, 150);
    let cfg = |backend| PlannerConfig { backend, ..PlannerConfig::default() };
    let vis = GeoPlanner::with_config(w.clone(), cfg(Backend::Visibility));
    let nav = GeoPlanner::with_config(w.clone(), cfg(Backend::Navmesh));
    assert_eq!(nav.backend(), Backend::Navmesh);
    let start = w.robot("r0").unwrap().start;
    let pts = random_free_points(&w, 5, 8, 0.31);
    let targets: Vec<Target> = pts.iter().map(|p| Target::Point(*p)).collect();
    let (dv, dn) = (
        vis.distances("r0", &start.pose.position, &targets).unwrap(),
        nav.distances("r0", &start.pose.position, &targets).unwrap(),
    );
    for (a, b) in dv.iter().zip(&dn) {
        assert_eq!(a.is_some(), b.is_some());
        if let (Some(a), Some(b)) = (a, b) {
            assert!((a - b).abs() <= 1e-6 * a.max(1.0), "distance {a} vs {b}");
        }
    }
    for p in &pts[..4] {
        let goal = AttitudeGoal::around(Target::Point(*p), 2.0, 4.0);
        let (a, b) = (vis.attitude("r0", &start, &goal), nav.attitude("r0", &start, &goal));
        match (a, b) {
            (Ok(a), Ok(b)) => assert!(
                (a.length - b.length).abs() <= 1e-6 * a.length.max(1.0),
                "{} vs {}",
                a.length,
                b.length
            ),
            (a, b) => assert_eq!(a.is_ok(), b.is_ok(), "{a:?} vs {b:?}"),
        }
        let (a, b) = (
            vis.attitude_then_behaviour("r0", &start, &goal, &Behaviour::straight(2.0))
                .map(|m| m.approach.length),
            nav.attitude_then_behaviour("r0", &start, &goal, &Behaviour::straight(2.0))
                .map(|m| m.approach.length),
        );
        if let (Ok(a), Ok(b)) = (&a, &b) {
            assert!((a - b).abs() <= 1e-6 * a.max(1.0), "manoeuvre {a} vs {b}");
        } else {
            assert_eq!(a.is_ok(), b.is_ok());
        }
    }
}

/// The real maps (nav2's depot and warehouse cut into overlapping pieces whose inflated
/// outlines cross along nearly collinear edges): the mesh of their union gives the graph's
/// lengths, for a point robot and for a disk.
#[test]
fn real_maps_match_the_graph() {
    use geo_planner::occupancy::{OccupancyMap, OccupancyOptions};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/maps");
    for name in ["tb3_sandbox", "depot", "warehouse"] {
        let yaml = dir.join(format!("{name}.yaml"));
        if !yaml.exists() {
            println!("note: {} absent, skipped", yaml.display());
            continue;
        }
        let w = OccupancyMap::load(&yaml).unwrap().builder(&OccupancyOptions::default()).build().unwrap();
        for (radius, seed) in [(0.0, 7), (0.15, 8)] {
            let n = compare(&w, radius, seed, 20);
            assert!(n >= 10, "{name} r={radius}: {n} compared");
        }
    }
}

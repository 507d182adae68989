//! Visibility-graph build and query time on generated maps from 10 to 5,000 obstacle
//! vertices (`cargo bench -p geo-planner --bench visibility`).

use divan::Bencher;
use geo_planner::generate::{random_free_points, random_map};
use geo_planner::{BuildStrategy, VisibilityGraph, World};
use nalgebra::Point2;

fn main() {
    divan::main();
}

const SIZES: [usize; 6] = [10, 100, 500, 1000, 2500, 5000];

/// Graph build for a point robot (raw obstacles, as the Python planners see them).
#[divan::bench(args = SIZES, sample_count = 3, sample_size = 1)]
fn build_point(bencher: Bencher, n: usize) {
    let world = random_map(42, n);
    bencher.bench(|| VisibilityGraph::build(divan::black_box(&world), 0.0));
}

/// Graph build for a disk robot of radius 0.3 m (inflated, 16 segments per turn).
#[divan::bench(args = SIZES, sample_count = 3, sample_size = 1)]
fn build_disk(bencher: Bencher, n: usize) {
    let world = random_map(42, n);
    bencher.bench(|| VisibilityGraph::build(divan::black_box(&world), 0.3));
}

/// An adversarial map for segment casts: `m` long thin slats leaning over one another,
/// so that almost every segment overlaps the bounding boxes of many slats.
fn comb(m: usize) -> World {
    let mut b = World::builder(Point2::new(-1.0, -1.0), Point2::new(0.5 * m as f64 + 41.0, 41.0));
    for i in 0..m {
        let x = 1.0 + i as f64 * 0.5;
        b = b.obstacle(
            format!("s{i}"),
            vec![
                Point2::new(x, 1.0),
                Point2::new(x + 0.3, 1.0),
                Point2::new(x + 30.0, 39.0),
                Point2::new(x + 29.7, 39.0),
            ],
        );
    }
    b.build().expect("valid comb")
}

const COMB: [usize; 4] = [50, 100, 200, 400];

/// Build on the adversarial comb (4 vertices per slat), point robot, default builder.
#[divan::bench(args = COMB, sample_count = 3, sample_size = 1)]
fn build_comb(bencher: Bencher, m: usize) {
    let world = comb(m);
    bencher.bench(|| VisibilityGraph::build(divan::black_box(&world), 0.0));
}

/// The same with the reference all-pairs builder (casts only).
#[divan::bench(args = COMB, sample_count = 3, sample_size = 1)]
fn build_comb_all_pairs(bencher: Bencher, m: usize) {
    let world = comb(m);
    bencher.bench(|| {
        VisibilityGraph::build_with_strategy(divan::black_box(&world), 0.0, 16, BuildStrategy::AllPairs)
    });
}

/// One shortest-path query between random free points (start and goal joined per query).
#[divan::bench(args = SIZES, sample_count = 20)]
fn query_point(bencher: Bencher, n: usize) {
    let world = random_map(42, n);
    let g = VisibilityGraph::build(&world, 0.0).expect("valid map");
    let pts = random_free_points(&world, 7, 40, 1e-3);
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 2) % pts.len().max(2);
        g.shortest_path(&pts[k % pts.len()], &pts[(k + 1) % pts.len()])
    });
}

/// One shortest-path query for the disk robot.
#[divan::bench(args = SIZES, sample_count = 20)]
fn query_disk(bencher: Bencher, n: usize) {
    let world = random_map(42, n);
    let g = VisibilityGraph::build(&world, 0.3).expect("valid map");
    let pts = random_free_points(&world, 7, 40, 0.31);
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 2) % pts.len().max(2);
        g.shortest_path(&pts[k % pts.len()], &pts[(k + 1) % pts.len()])
    });
}

/// A sweep-like attitude request (annulus, bearing, max speed) then a 10 s leg, for the
/// map's robot (radius 0.3 m), on a prepared planner with the history disabled.
#[divan::bench(args = [100, 1000, 5000], sample_count = 10)]
fn attitude_then_behaviour(bencher: Bencher, n: usize) {
    use geo_planner::{AngleGoal, AttitudeGoal, Behaviour, GeoPlanner, PlannerConfig, SpeedGoal, Target};
    let world = random_map(42, n);
    let targets = random_free_points(&world, 9, 16, 0.0);
    let planner =
        GeoPlanner::with_config(world, PlannerConfig { history_capacity: 1, ..PlannerConfig::default() });
    planner.prepare().expect("graph");
    let start = planner.world().robot("r0").expect("robot").start;
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 1) % targets.len();
        planner.clear_history();
        let goal = AttitudeGoal::around(Target::Point(targets[k]), 3.0, 6.0)
            .with_bearing(AngleGoal::degrees(90.0, 5.0))
            .with_speed(SpeedGoal::Max);
        planner.attitude_then_behaviour("r0", &start, &goal, &Behaviour::straight(5.0))
    });
}

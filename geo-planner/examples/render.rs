//! Renders a small mission to SVG: the seed's sweep (attitude then behaviour) and a
//! plain shortest path, with the inflated obstacles and the visibility graph.
//!
//! ```text
//! cargo run -p geo-planner --example render -- /tmp/mission.svg
//! cargo run -p geo-planner --example render -- random SEED VERTICES RADIUS /tmp/map.svg
//! ```

use geo_planner::{
    AngleGoal, AttitudeGoal, Behaviour, GeoPlanner, Pose, Robot, SpeedGoal, SvgOptions, World, to_svg,
};
use nalgebra::Point2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("random") && args.len() == 5 {
        return random(&args[1..]);
    }
    let out = args.first().cloned().unwrap_or_else(|| "mission.svg".into());
    let p = Point2::new;
    let world = World::builder(p(0.0, 0.0), p(100.0, 100.0))
        .rectangle("wall", p(40.0, 10.0), p(45.0, 90.0))
        .obstacle("rock", vec![p(60.0, 60.0), p(70.0, 62.0), p(64.0, 70.0)])
        .obstacle(
            "hook",
            vec![p(15.0, 70.0), p(30.0, 70.0), p(30.0, 85.0), p(25.0, 85.0), p(25.0, 75.0), p(15.0, 75.0)],
        )
        .robot(Robot::new("r1", 2.0, 2.0, Pose::new(p(10.0, 50.0), 0.0)))
        .zone("field", vec![p(75.0, 20.0), p(90.0, 20.0), p(90.0, 35.0), p(75.0, 35.0)])
        .objective("photo", p(20.0, 90.0))
        .build()?;
    let planner = GeoPlanner::new(world);
    let start = planner.world().robot("r1").map(|r| r.start).ok_or("no robot")?;
    let sweep = AttitudeGoal::around("field", 10.0, 20.0)
        .with_bearing(AngleGoal::degrees(90.0, 0.0))
        .with_speed(SpeedGoal::Max);
    let m = planner.attitude_then_behaviour("r1", &start, &sweep, &Behaviour::straight(6.0))?;
    let photo = AttitudeGoal::reach("photo");
    let m2 = planner.attitude("r1", &m.end(), &photo)?;
    let g = planner.graph_for("r1")?;
    let svg = to_svg(
        planner.world(),
        &SvgOptions {
            graph: Some(&g),
            paths: vec![m.approach.path.clone(), m2.path.clone()],
            legs: vec![m.leg],
            poses: vec![
                ("sweep start".into(), m.approach.end.pose, 2.0),
                ("sweep end".into(), m.end().pose, 2.0),
                ("photo".into(), m2.end.pose, 2.0),
            ],
            ..SvgOptions::default()
        },
    );
    std::fs::write(&out, svg)?;
    println!(
        "sweep approach {:.2} m, leg {:.2} m, photo {:.2} m -> {out}",
        m.approach.length, m.leg.length, m2.length
    );
    Ok(())
}

/// A generated map with its inflated obstacles, graph and a few shortest paths.
fn random(args: &[String]) -> Result<(), Box<dyn std::error::Error>> {
    let seed: u64 = args[0].parse()?;
    let n: usize = args[1].parse()?;
    let radius: f64 = args[2].parse()?;
    let world = geo_planner::generate::random_map(seed, n);
    let g = geo_planner::VisibilityGraph::build(&world, radius)?;
    let pts = geo_planner::generate::random_free_points(&world, seed, 6, radius + 0.05);
    let paths: Vec<_> = pts.chunks_exact(2).filter_map(|c| g.shortest_path(&c[0], &c[1])).collect();
    let svg =
        to_svg(&world, &SvgOptions { graph: Some(&g), paths, show_robots: false, ..SvgOptions::default() });
    std::fs::write(&args[3], svg)?;
    println!("{} vertices, {} edges -> {}", g.node_count(), g.edge_count(), args[3]);
    Ok(())
}

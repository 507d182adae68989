//! Property tests on random maps, checked with parry independently of the graph:
//! paths and legs never hit a raw obstacle (swept ball of the robot radius against the
//! obstacle's own triangulation), lengths are bounded below by the straight line and
//! equal to it when the segment is free, and Dijkstra beats a fine grid search.

use geo_planner::generate::{random_free_points, random_map};
use geo_planner::{
    AngleGoal, AttitudeGoal, Behaviour, GeoPlanner, ImpossibleKind, RobotState, SpeedGoal, Target,
    VisibilityGraph, World,
};
use nalgebra::Point2;
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::PointQuery;
use parry2d_f64::query::{self, ShapeCastOptions};
use parry2d_f64::shape::{Ball, Polyline, TriMesh};
use pathfinding::prelude::dijkstra;
use proptest::prelude::*;

/// Raw obstacles as parry solids.
struct Oracle {
    meshes: Vec<TriMesh>,
    outlines: Vec<Polyline>,
}

impl Oracle {
    fn new(world: &World) -> Self {
        let meshes = world
            .obstacles()
            .iter()
            .map(|o| {
                TriMesh::from_polygon(o.vertices.iter().map(|p| Vector::new(p.x, p.y)).collect())
                    .expect("valid polygons triangulate")
            })
            .collect();
        let outlines = world
            .obstacles()
            .iter()
            .map(|o| {
                let mut v: Vec<Vector> = o.vertices.iter().map(|p| Vector::new(p.x, p.y)).collect();
                v.push(v[0]);
                Polyline::new(v, None)
            })
            .collect();
        Self { meshes, outlines }
    }

    /// Is `p` strictly inside an obstacle (deeper than 1e-7)?
    fn strictly_inside(&self, p: Point2<f64>) -> bool {
        let q = Vector::new(p.x, p.y);
        self.meshes
            .iter()
            .zip(&self.outlines)
            .any(|(m, l)| m.contains_local_point(q) && l.distance_to_local_point(q, false) > 1e-7)
    }

    /// Point robot: no sample of the segment strictly inside an obstacle.
    fn segment_enters(&self, a: Point2<f64>, b: Point2<f64>) -> bool {
        let n = 2000;
        (0..=n).any(|k| self.strictly_inside(a + (b - a) * (k as f64 / n as f64)))
    }

    /// Does a disk of `radius` swept from `a` to `b` hit an obstacle?
    fn sweep_hits(&self, a: Point2<f64>, b: Point2<f64>, radius: f64) -> bool {
        let ball = Ball::new(radius.max(1e-9));
        let pos = Pose::translation(a.x, a.y);
        let vel = Vector::new(b.x - a.x, b.y - a.y);
        let opts = ShapeCastOptions {
            max_time_of_impact: 1.0,
            stop_at_penetration: true,
            ..ShapeCastOptions::default()
        };
        self.meshes.iter().any(|m| {
            query::cast_shapes(&pos, vel, &ball, &Pose::identity(), Vector::ZERO, m, opts)
                .map(|hit| hit.is_some())
                .unwrap_or(true)
        })
    }

    fn disk_hits(&self, a: Point2<f64>, radius: f64) -> bool {
        let ball = Ball::new(radius.max(1e-9));
        let pos = Pose::translation(a.x, a.y);
        self.meshes.iter().any(|m| {
            query::intersection_test(&pos, &ball, &Pose::identity(), m)
                .map(|r| r.intersecting)
                .unwrap_or(true)
        })
    }
}

/// Slightly smaller than the robot: a path may graze the inflated obstacles.
fn shrink(r: f64) -> f64 {
    r * (1.0 - 1e-6) - 1e-7
}

/// Outer radius of the conservative corner approximation (16 segments per turn).
fn outer(r: f64) -> f64 {
    r / (std::f64::consts::PI / 16.0).cos() + 1e-6
}

/// Shortest 8-connected grid path (spacing `h`) for a disk of radius `r`, joined to
/// `a` and `b` by free straight segments; an upper bound of the true shortest path.
fn grid_length(world: &World, o: &Oracle, a: Point2<f64>, b: Point2<f64>, r: f64, h: f64) -> Option<f64> {
    let bd = world.bounds();
    let nx = ((bd.max.x - bd.min.x) / h) as i64;
    let ny = ((bd.max.y - bd.min.y) / h) as i64;
    let pt = |i: i64, j: i64| Point2::new(bd.min.x + i as f64 * h, bd.min.y + j as f64 * h);
    let inside = |p: Point2<f64>| bd.contains(&p, r + 1e-9);
    let mut free = vec![false; ((nx + 1) * (ny + 1)) as usize];
    for i in 0..=nx {
        for j in 0..=ny {
            let p = pt(i, j);
            free[(i * (ny + 1) + j) as usize] = inside(p) && !o.disk_hits(p, r);
        }
    }
    let is_free =
        |i: i64, j: i64| i >= 0 && j >= 0 && i <= nx && j <= ny && free[(i * (ny + 1) + j) as usize];
    // Node ids: grid cells, plus START = -1 and GOAL = -2 encoded as (i, j).
    let start = (-1i64, -1i64);
    let goal = (-2i64, -2i64);
    let near = |p: Point2<f64>| {
        let (ci, cj) = (((p.x - bd.min.x) / h).round() as i64, ((p.y - bd.min.y) / h).round() as i64);
        let mut v = vec![];
        for di in -2..=2 {
            for dj in -2..=2 {
                let (i, j) = (ci + di, cj + dj);
                if is_free(i, j) && !o.sweep_hits(p, pt(i, j), r) {
                    v.push((i, j));
                }
            }
        }
        v
    };
    let from_start = near(a);
    let to_goal = near(b);
    let scale = 1e6;
    let cost = |p: Point2<f64>, q: Point2<f64>| ((p - q).norm() * scale).round() as u64;
    let res = dijkstra(
        &start,
        |&(i, j)| {
            let mut out: Vec<((i64, i64), u64)> = vec![];
            if (i, j) == start {
                for &c in &from_start {
                    out.push((c, cost(a, pt(c.0, c.1))));
                }
                return out;
            }
            if (i, j) == goal {
                return out;
            }
            let p = pt(i, j);
            if to_goal.contains(&(i, j)) {
                out.push((goal, cost(p, b)));
            }
            for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (u, v) = (i + di, j + dj);
                if is_free(u, v) && !o.sweep_hits(p, pt(u, v), r) {
                    out.push(((u, v), cost(p, pt(u, v))));
                }
            }
            out
        },
        |&n| n == goal,
    );
    res.map(|(_, c)| c as f64 / scale)
}

fn check_path(o: &Oracle, path: &geo_planner::Path, r: f64) -> Result<(), TestCaseError> {
    for w in path.waypoints.windows(2) {
        let hit = if r == 0.0 { o.segment_enters(w[0], w[1]) } else { o.sweep_hits(w[0], w[1], shrink(r)) };
        prop_assert!(!hit, "segment {:?} -> {:?} hits an obstacle", w[0], w[1]);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn shortest_paths_are_free_and_bounded(seed in 0u64..10_000, n in 10usize..60, r in prop_oneof![Just(0.0), 0.05f64..0.9]) {
        let world = random_map(seed, n);
        let g = VisibilityGraph::build(&world, r).unwrap();
        let o = Oracle::new(&world);
        let pts = random_free_points(&world, seed, 8, outer(r) + 1e-3);
        for pair in pts.chunks_exact(2) {
            let (a, b) = (pair[0], pair[1]);
            let straight = (b - a).norm();
            let path = g.shortest_path(&a, &b);
            prop_assert!(path.is_some(), "random maps are connected: {a:?} -> {b:?}");
            let path = path.unwrap();
            check_path(&o, &path, r)?;
            prop_assert!(path.length >= straight - 1e-9);
            prop_assert_eq!(path.waypoints.first().copied(), Some(a));
            prop_assert_eq!(path.waypoints.last().copied(), Some(b));
            if !o.sweep_hits(a, b, outer(r) + 1e-6) && world.bounds().contains(&a, outer(r)) {
                prop_assert!((path.length - straight).abs() < 1e-9, "free segment but path {} > {}", path.length, straight);
            }
            // The tree gives the same length.
            let t = g.tree_from(&a).unwrap();
            let d = g.tree_distance(&t, &b).unwrap();
            prop_assert!((d - path.length).abs() < 1e-6, "{} vs {}", d, path.length);
        }
    }

    #[test]
    fn dijkstra_beats_a_grid(seed in 0u64..10_000, r in 0.1f64..0.6) {
        let world = random_map(seed, 20);
        let g = VisibilityGraph::build(&world, r).unwrap();
        let o = Oracle::new(&world);
        let pts = random_free_points(&world, seed + 1, 2, outer(r) + 0.3);
        prop_assume!(pts.len() == 2);
        let (a, b) = (pts[0], pts[1]);
        let path = g.shortest_path(&a, &b).unwrap();
        // The grid robot is a little larger than our corner approximation, so every grid
        // path is free for the graph too: the graph's optimum can only be shorter.
        if let Some(grid) = grid_length(&world, &o, a, b, outer(r), 0.5) {
            prop_assert!(path.length <= grid + 1e-6, "graph {} > grid {}", path.length, grid);
        }
    }

    #[test]
    fn attitude_and_behaviour_are_free_or_reported(
        seed in 0u64..10_000,
        tx in 0.0f64..1.0, ty in 0.0f64..1.0,
        dmin in 0.0f64..4.0, width in 0.0f64..4.0,
        bearing in prop_oneof![Just(None), (-180.0f64..180.0).prop_map(Some)],
        heading in prop_oneof![Just(None), (-180.0f64..180.0).prop_map(Some)],
        duration in prop_oneof![Just(None), (0.0f64..8.0).prop_map(Some)],
    ) {
        let world = random_map(seed, 40);
        let planner = GeoPlanner::new(world.clone());
        let o = Oracle::new(&world);
        let robot = world.robot("r0").unwrap().clone();
        let b = world.bounds();
        let target = Point2::new(b.min.x + tx * (b.max.x - b.min.x), b.min.y + ty * (b.max.y - b.min.y));
        let mut goal = AttitudeGoal::around(Target::Point(target), dmin, dmin + width).with_speed(SpeedGoal::Max);
        if let Some(bd) = bearing {
            goal = goal.with_bearing(AngleGoal::degrees(bd, 10.0));
        }
        if let Some(h) = heading {
            goal = goal.with_heading(AngleGoal::degrees(h, 20.0));
        }
        let from: RobotState = robot.start;
        let check_end = |e: &RobotState| -> Result<(), TestCaseError> {
            let d = (e.pose.position - target).norm();
            prop_assert!(d >= dmin - 1e-6 && d <= dmin + width + 1e-6, "distance {} not in [{}, {}]", d, dmin, dmin + width);
            if let Some(h) = heading {
                let dh = (e.pose.heading - h.to_radians()).sin().abs().max(0.0);
                prop_assert!(geo_planner::geom::wrap_angle(e.pose.heading - h.to_radians()).abs() <= 20f64.to_radians() + 1e-6, "heading off by {}", dh);
            }
            if let Some(bd) = bearing && d > 1e-9 {
                let to_t = target - e.pose.position;
                let actual = geo_planner::geom::wrap_angle(to_t.y.atan2(to_t.x) - e.pose.heading);
                prop_assert!(geo_planner::geom::wrap_angle(actual - bd.to_radians()).abs() <= 10f64.to_radians() + 1e-6, "bearing {} vs {}", actual.to_degrees(), bd);
            }
            prop_assert!(!o.disk_hits(e.pose.position, shrink(robot.radius)));
            Ok(())
        };
        match duration {
            None => match planner.attitude("r0", &from, &goal) {
                Ok(m) => {
                    check_path(&o, &m.path, robot.radius)?;
                    check_end(&m.end)?;
                    prop_assert!(m.length >= (m.end.pose.position - from.pose.position).norm() - 1e-9);
                }
                Err(e) => prop_assert!(matches!(e.kind, ImpossibleKind::RegionBlocked | ImpossibleKind::Unreachable | ImpossibleKind::EmptyRegion), "{e}"),
            },
            Some(d) => match planner.attitude_then_behaviour("r0", &from, &goal, &Behaviour::straight(d)) {
                Ok(m) => {
                    check_path(&o, &m.approach.path, robot.radius)?;
                    check_end(&m.approach.end)?;
                    let (s, e) = (m.leg.start.pose.position, m.leg.end.pose.position);
                    prop_assert!(!o.sweep_hits(s, e, shrink(robot.radius)), "leg hits an obstacle");
                    prop_assert!(((e - s).norm() - d * robot.max_speed).abs() < 1e-9);
                    prop_assert!(b.contains(&e, robot.radius - 1e-9));
                }
                Err(e) => prop_assert!(matches!(e.kind, ImpossibleKind::RegionBlocked | ImpossibleKind::Unreachable | ImpossibleKind::EmptyRegion | ImpossibleKind::BehaviourBlocked), "{e}"),
            },
        }
    }
}

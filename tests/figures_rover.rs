//! The figures of the rover example, pinned on cases small enough to work out by hand: a
//! Rovers problem of one soil goal (plan length, nodes, path requests, for both
//! variants where they are known) and the seed comparison's distances on a three-point
//! roadmap.

use std::path::Path;

use geo_planner::{Pose, Robot, World};
use htn::{Planner, SearchConfig};
use htn_support::pddl_inputs::ONE_SOIL_GOAL;
use htn_support::rovers::{generate, hybrid, ipc, load, survey, table, task_only};
use nalgebra::Point2;

fn domain() -> htn::pddl::Domain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/rovers-ipc2002/domain.pddl");
    load::domain(Path::new(path)).expect("the Rovers domain")
}

/// The one-soil-goal problem (`pddl_inputs::ONE_SOIL_GOAL`) loaded for `variant`.
fn one_soil_goal(domain: &htn::pddl::Domain, variant: load::Variant) -> load::Loaded {
    let goal_task = if variant == load::Variant::Hybrid { hybrid::goal_task } else { task_only::goal_task };
    load::load_str(domain, ONE_SOIL_GOAL, Path::new("one-soil.pddl"), variant, goal_task)
        .expect("a valid problem")
}

/// The IPC plan: navigate waypoint2 waypoint0, navigate waypoint0 waypoint1,
/// sample_soil, communicate_soil_data from waypoint1 (the nearest waypoint the lander
/// sees): 4 steps. The hybrid search counts its root and one node per decomposition and
/// action: get_soil_data's `sample_and_send`, empty_store's `is_empty`, sample_soil,
/// send_soil_data's `nearest_relay`, communicate_soil_data: 6 nodes, no backtrack; the
/// two actions each send one attitude request (be at waypoint1).
#[test]
fn one_soil_goal_hybrid_has_its_length_nodes_and_requests() {
    let domain = domain();
    let loaded = one_soil_goal(&domain, load::Variant::Hybrid);
    assert_eq!(loaded.goals, 1);
    let config = SearchConfig::first_plan().with_rank_candidates(true);
    let s = Planner::new(loaded.planner)
        .with_config(config)
        .plan(&loaded.problem, loaded.positions.clone())
        .unwrap();
    let (text, length) = ipc::format(&s.plan, &loaded.problem.objects, &domain);
    assert_eq!(
        text,
        "(navigate rover0 waypoint2 waypoint0)\n(navigate rover0 waypoint0 waypoint1)\n\
         (sample_soil rover0 rover0store waypoint1)\n\
         (communicate_soil_data rover0 general waypoint1 waypoint1 waypoint0)\n"
    );
    assert_eq!(length, 4);
    assert_eq!((s.stats.nodes, s.stats.backtracks, s.stats.planning_requests()), (6, 0, 2));
    let cell = table::Cell {
        solved: true,
        length,
        time: std::time::Duration::from_millis(2),
        nodes: s.stats.nodes,
        requests: s.stats.planning_requests(),
    };
    assert_eq!(cell.text(), "yes | 4 | 2.0 | 6 | 2");
}

/// Task-only walks the same two links with `navigate` actions and sends no path request.
#[test]
fn one_soil_goal_task_only_has_the_same_plan_and_no_request() {
    let domain = domain();
    let loaded = one_soil_goal(&domain, load::Variant::TaskOnly);
    let s = Planner::new(htn::NoGeometry).plan(&loaded.problem, ()).unwrap();
    let (text, length) = ipc::format(&s.plan, &loaded.problem.objects, &domain);
    assert_eq!(length, 4, "{text}");
    assert_eq!(s.stats.planning_requests(), 0);
}

/// No obstacle; the roadmap links the start (5, 5) to w1 (5, 15) and w1 to the objective
/// o1 (15, 5), so task-only walks 10 + √200 m while the hybrid variants drive the 10 m
/// straight line: 24.1 m against 10 m, a ratio of 2.4.
#[test]
fn the_seed_comparison_on_a_three_point_roadmap() {
    let world = World::builder(Point2::new(0.0, 0.0), Point2::new(20.0, 20.0))
        .robot(Robot::new("r0", 0.5, 1.0, Pose::new(Point2::new(5.0, 5.0), 0.0)))
        .objective("o1", Point2::new(15.0, 5.0))
        .build()
        .expect("a valid world");
    let inst = survey::Instance {
        world,
        objectives: vec!["o1".into()],
        points: vec![
            ("start".into(), Point2::new(5.0, 5.0)),
            ("o1".into(), Point2::new(15.0, 5.0)),
            ("w1".into(), Point2::new(5.0, 15.0)),
        ],
        links: vec![(0, 2), (2, 1)],
    };
    let limits = SearchConfig::default();
    let t = survey::task_only(&inst, &limits);
    let h = survey::hybrid(&inst, &limits, false);
    let a = survey::hybrid(&inst, &limits, true);
    assert!(t.solved && h.solved && a.solved);
    assert!((t.distance - (10.0 + 200f64.sqrt())).abs() < 1e-9, "{}", t.distance);
    assert!((h.distance - 10.0).abs() < 1e-9, "{}", h.distance);
    assert!((a.distance - 10.0).abs() < 1e-9, "{}", a.distance);
    assert_eq!(t.trajectory, [Point2::new(5.0, 5.0), Point2::new(5.0, 15.0), Point2::new(15.0, 5.0)]);
    assert_eq!(table::distance_ratio(&t, &a), "2.4x");
}

/// The generated table's rovers, waypoints and goals: `scale` times p20's 8 rovers, 25
/// waypoints and 20 goals (6 soil, 9 rock, 5 image), the goals counted in the generated
/// text as the example counts them.
#[test]
fn the_generated_problems_are_scale_times_p20() {
    for scale in [1, 2] {
        let params = generate::preset(scale);
        let n = scale as usize;
        assert_eq!((params.rovers, params.waypoints), (8 * n, 25 * n));
        let goals = htn::pddl::parse_problem(&generate::generate(&params)).map(|p| p.goal.len());
        assert_eq!(goals.ok(), Some(20 * n), "scale {scale}");
    }
}

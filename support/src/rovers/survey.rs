//! The seed's comparison with real geometry ("Comparaison d'approches"): one rover must
//! image objectives on a map with polygonal obstacles. Task-only planning walks a
//! waypoint roadmap with a recursive method (loop marking, no notion of distance); hybrid
//! planning states "be at the objective" as an attitude precondition, answered by the
//! geometric planner (visibility graph + Dijkstra).

use std::time::{Duration, Instant};

use geo_planner::generate::{random_free_points, random_map};
use geo_planner::{GeoPlanner, Path, SvgOptions, VisibilityGraph, World, WorldSpec, to_svg};
use htn::geometric::GeometricPlanner;
use htn::prelude::*;
use htn::{Network, Problem};
use nalgebra::Point2;

htn::domain! {
    /// One rover imaging spots.
    name: "survey",
    types: { Rover: robot, Spot: place },
    predicates: {
        at(Rover, Spot),
        link(Spot, Spot),
        visited(Rover, Spot),
        imaged(Spot),
    },
    tasks: [image, navigate, visit, unvisit, image_task_only, go_to, walk, survey, survey_hybrid],
}

htn::operator! {
    /// Hybrid: image `o` from where it is; the path planner brings the rover there.
    pub image(r: Rover, o: Spot) {
        attitude: [reach(r, o)],
        add: [imaged(o)],
    }

    /// Task-only: image `o`, the rover being there.
    #[name = "image"]
    pub image_task_only(r: Rover, o: Spot) {
        pre: [at(r, o)],
        add: [imaged(o)],
    }

    /// Task-only: drive along a roadmap link.
    pub navigate(r: Rover, from: Spot, to: Spot) {
        pre: [at(r, from), link(from, to)],
        del: [at(r, from)],
        add: [at(r, to)],
    }

    /// Bookkeeping: `w` is on the current walk.
    pub visit(r: Rover, w: Spot) { add: [visited(r, w)], cost: 0 }

    /// Bookkeeping: `w` leaves the current walk.
    pub unvisit(r: Rover, w: Spot) { del: [visited(r, w)], cost: 0 }
}

htn::method! {
    /// Task-only navigation: nothing if there; else mark the start and walk.
    pub go_to(r: Rover, to: Spot) {
        there: { pre: [at(r, to)], tasks: [] },
        go: { pre: [at(r, from)], tasks: [visit(r, from), walk(r, from, to), unvisit(r, from)] },
    }

    /// Arrived, or one link to a spot not on the walk, and on (depth first).
    pub walk(r: Rover, from: Spot, to: Spot) {
        arrived: { pre: [from == to], tasks: [] },
        step: {
            pre: [link(from, mid), !visited(r, mid)],
            tasks: [navigate(r, from, mid), visit(r, mid), walk(r, mid, to), unvisit(r, mid)],
        },
    }

    /// Task-only: go to the objective and image it.
    pub survey(r: Rover, o: Spot) {
        walk_there: { tasks: [go_to(r, o), image_task_only(r, o)] },
    }

    /// Hybrid: image the objective (the order hint lets advice rank objectives).
    pub survey_hybrid(r: Rover, o: Spot) {
        drive_there: { order_by: distance(r.pos, o.pos), tasks: [image(r, o)] },
    }
}

/// One generated problem: a map, the objectives, a roadmap over free points.
pub struct Instance {
    /// The map, with the objectives and roadmap waypoints as places.
    pub world: World,
    /// Objective names, in task order.
    pub objectives: Vec<String>,
    /// Roadmap points by name (objectives, extra waypoints, the start).
    pub points: Vec<(String, Point2<f64>)>,
    /// Roadmap links (both directions), by index into `points`.
    pub links: Vec<(usize, usize)>,
}

/// A seeded instance with `objectives` objectives on a map of about 300 obstacle
/// vertices. Objectives the roadmap cannot reach from the start are left out (so both
/// variants face the same goals).
pub fn instance(objectives: usize, seed: u64) -> Instance {
    let base = random_map(seed, 300);
    let robot = base.robots()[0].clone();
    let extra = 60 + 2 * objectives;
    let free = random_free_points(&base, seed + 1, objectives + extra, 1.0);
    let mut points: Vec<(String, Point2<f64>)> = vec![("start".to_owned(), robot.start.pose.position)];
    for (i, p) in free.iter().enumerate() {
        let name = if i < objectives { format!("o{}", i + 1) } else { format!("w{}", i + 1 - objectives) };
        points.push((name, *p));
    }
    let graph = VisibilityGraph::build(&base, robot.radius).expect("a valid generated map");
    let side = base.bounds().extent().x;
    let reach = side / 4.0;
    let mut links = Vec::new();
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            let (a, b) = (points[i].1, points[j].1);
            // The start (a corner) links to everything it sees, so it is never isolated.
            if ((a - b).norm() <= reach || i == 0) && graph.segment_free(&a, &b) {
                links.push((i, j));
            }
        }
    }
    // Keep the objectives connected to the start.
    let mut seen = vec![false; points.len()];
    let mut stack = vec![0];
    seen[0] = true;
    while let Some(i) = stack.pop() {
        for &(a, b) in &links {
            for (x, y) in [(a, b), (b, a)] {
                if x == i && !seen[y] {
                    seen[y] = true;
                    stack.push(y);
                }
            }
        }
    }
    let objectives =
        (1..=objectives.min(points.len() - 1)).filter(|&i| seen[i]).map(|i| points[i].0.clone()).collect();
    let objectives: Vec<String> = objectives;
    let mut spec: WorldSpec = serde_json::from_str(&base.to_json()).expect("the generator's own map");
    for (name, p) in points.iter().filter(|(n, _)| objectives.contains(n)) {
        spec.places.push(geo_planner::Place {
            name: name.clone(),
            shape: geo_planner::PlaceShape::Point(*p),
            representative: None,
        });
    }
    Instance { world: World::new(spec).expect("free points on a valid map"), objectives, points, links }
}

/// What a variant did on an instance.
pub struct Outcome {
    /// Whether a plan was found within the limits.
    pub solved: bool,
    /// Metres driven.
    pub distance: f64,
    /// Search time.
    pub time: Duration,
    /// Map preprocessing before the search (the visibility graph), not in `time`.
    pub preprocessing: Duration,
    /// Search nodes.
    pub nodes: u64,
    /// The rover's trajectory.
    pub trajectory: Vec<Point2<f64>>,
}

fn problem(inst: &Instance, task_only: bool, ordered: bool) -> Problem {
    let mut b = ProblemBuilder::new(&SCHEMA).expect("schema");
    let r = b.add_object::<Rover>("r0").expect("rover");
    // The hybrid problem names only the objectives: the path planner needs no roadmap.
    let spots: Vec<Option<Spot>> = inst
        .points
        .iter()
        .map(|(n, _)| {
            (task_only || inst.objectives.contains(n)).then(|| b.add_object::<Spot>(n).expect("spot"))
        })
        .collect();
    if task_only {
        let spot = |i: usize| spots[i].expect("every point is a spot in the task-only problem");
        b.add_fact(at(r, spot(0))).expect("at");
        for &(i, j) in &inst.links {
            b.add_fact(link(spot(i), spot(j))).expect("link");
            b.add_fact(link(spot(j), spot(i))).expect("link");
        }
    }
    let mut tasks = Vec::new();
    for o in &inst.objectives {
        let i = inst.points.iter().position(|(n, _)| n == o).expect("an objective is a point");
        let o = spots[i].expect("objectives are spots");
        tasks.push(if task_only { Network::of(survey(r, o)) } else { Network::of(survey_hybrid(r, o)) });
    }
    b.network(if ordered { Network::Ordered(tasks) } else { Network::Unordered(tasks) }).expect("tasks");
    b.build()
}

/// Task-only: depth-first walks over the roadmap.
pub fn task_only(inst: &Instance, limits: &SearchConfig) -> Outcome {
    let problem = problem(inst, true, true);
    let started = Instant::now();
    let result = Planner::new(htn::NoGeometry).with_config(limits.clone()).plan(&problem, ());
    let time = started.elapsed();
    let trajectory = |plan: &htn::Plan<()>| {
        let mut points = vec![inst.points[0].1];
        for step in plan.steps.iter().filter(|s| s.name == "navigate") {
            let to = problem.objects.name(step.args[2]);
            points.extend(inst.points.iter().find(|(n, _)| n == to).map(|(_, p)| *p));
        }
        points
    };
    Outcome::of(result, time, Duration::ZERO, trajectory)
}

impl Outcome {
    /// The outcome of a search: the trajectory (and its length) from a plan, or nothing.
    fn of<Path>(
        result: Result<htn::Solution<Path>, htn::Failure>,
        time: Duration,
        preprocessing: Duration,
        trajectory: impl FnOnce(&htn::Plan<Path>) -> Vec<Point2<f64>>,
    ) -> Outcome {
        match result {
            Ok(s) => {
                let trajectory = trajectory(&s.plan);
                let distance = trajectory.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
                Outcome { solved: true, distance, time, preprocessing, nodes: s.stats.nodes, trajectory }
            }
            Err(e) => Outcome {
                solved: false,
                distance: 0.0,
                time,
                preprocessing,
                nodes: e.stats.nodes,
                trajectory: vec![],
            },
        }
    }
}

/// Hybrid: the geometric planner answers "be at the objective"; `nearest_first` also
/// lets the path planner's advice order the objectives.
pub fn hybrid(inst: &Instance, limits: &SearchConfig, nearest_first: bool) -> Outcome {
    let problem = problem(inst, false, !nearest_first);
    let built = Instant::now();
    let geo = GeoPlanner::new(inst.world.clone());
    geo.prepare().expect("a valid generated map");
    let preprocessing = built.elapsed();
    let geo = GeometricPlanner::new(geo, &problem).expect("coherent");
    let start = geo.initial();
    let config =
        limits.clone().with_rank_candidates(nearest_first).with_rank_limit(256).with_advice(nearest_first);
    let started = Instant::now();
    let result = Planner::new(geo).with_config(config).plan(&problem, start);
    let time = started.elapsed();
    Outcome::of(result, time, preprocessing, |plan| {
        let mut points = vec![inst.points[0].1];
        for m in plan.steps.iter().flat_map(|s| s.approach.iter()) {
            points.extend(m.path.points.iter().skip(1));
        }
        points
    })
}

/// The map with both trajectories (hybrid first colour, task-only second).
pub fn svg(inst: &Instance, hybrid: &Outcome, task_only: &Outcome) -> String {
    let graph = GeoPlanner::new(inst.world.clone()).graph_for("r0").ok();
    let opts = SvgOptions {
        graph: graph.as_deref(),
        show_graph: false,
        paths: vec![Path::new(hybrid.trajectory.clone()), Path::new(task_only.trajectory.clone())],
        ..SvgOptions::default()
    };
    to_svg(&inst.world, &opts)
}

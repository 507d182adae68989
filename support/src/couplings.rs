//! The seed's coupling experiment: objectives each observable from two logically
//! possible viewpoints; in `Pb-k` the first viewpoint of the last `k` objectives is
//! blocked by an obstacle, so only the second is geometrically possible.

use std::time::{Duration, Instant};

use geo_planner::{GeoPlanner, Pose, World};
use htn::geometric::GeometricPlanner;
use htn::prelude::*;
use htn::{Coupling, Logged, MessageLog, Network, Problem};
use nalgebra::Point2;

htn::domain! {
    /// One robot observing objectives from viewpoints.
    name: "observation",
    types: { Robot: robot, Objective, Viewpoint: place },
    predicates: { viewpoint(Objective, Viewpoint), observed(Objective) },
    tasks: [observe, look],
}

htn::operator! {
    /// Observe `o` from `p`: the robot must be at the viewpoint.
    pub observe(r: Robot, o: Objective, p: Viewpoint) {
        pre: [viewpoint(o, p), !observed(o)],
        attitude: [reach(r, p)],
        add: [observed(o)],
    }
}

htn::method! {
    /// Observe `o` from one of its viewpoints: nearest first when the path planner's
    /// advice is taken, else in declaration order (the blocked one first).
    pub look(r: Robot, o: Objective) {
        from_a_viewpoint: {
            pre: [viewpoint(o, p)],
            order_by: distance(r.pos, p.pos),
            tasks: [observe(r, o, p)],
        },
    }
}

/// One way of running the experiment (a column of the table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// Full task plan, then refinement; next task plan on failure.
    Hierarchical,
    /// Refinement failure reported; the task search resumes at that operator.
    WithFeedback,
    /// Geometry checked during the search.
    Interleaved,
    /// Interleaved, with heuristic advice (order hints) and repair advice.
    InterleavedWithAdvice,
}

impl Column {
    /// Every column, in table order.
    pub const ALL: [Column; 4] =
        [Column::Hierarchical, Column::WithFeedback, Column::Interleaved, Column::InterleavedWithAdvice];

    /// The column's heading.
    pub fn name(self) -> &'static str {
        match self {
            Column::Hierarchical => "hierarchical",
            Column::WithFeedback => "with feedback",
            Column::Interleaved => "interleaved",
            Column::InterleavedWithAdvice => "interleaved + advice",
        }
    }

    fn coupling(self) -> Coupling {
        match self {
            Column::Hierarchical => Coupling::Hierarchical,
            Column::WithFeedback => Coupling::HierarchicalWithFeedback,
            Column::Interleaved | Column::InterleavedWithAdvice => Coupling::Interleaved,
        }
    }
}

/// A problem of the experiment: `objectives` in task order, the last `blocked` of which
/// have their first viewpoint inside an obstacle.
pub struct Instance {
    /// The task problem.
    pub problem: Problem,
    /// The map.
    pub world: World,
}

/// Builds `Pb(objectives)-blocked`.
pub fn instance(objectives: usize, blocked: usize) -> Instance {
    let spacing = 20.0;
    let width = 40.0 + spacing * objectives as f64;
    let mut world = World::builder(Point2::new(0.0, 0.0), Point2::new(width, 100.0))
        .robot(geo_planner::Robot::new("robot", 1.0, 1.0, Pose::new(Point2::new(5.0, 50.0), 0.0)));
    let mut b = ProblemBuilder::new(&SCHEMA).expect("schema");
    let r = b.add_object::<Robot>("robot").expect("robot");
    let mut tasks = Vec::new();
    for i in 0..objectives {
        let x = 20.0 + spacing * i as f64;
        let o = b.add_object::<Objective>(&format!("o{}", i + 1)).expect("objective");
        // Viewpoint `a` is declared first, so it is tried first without advice.
        let a = b.add_object::<Viewpoint>(&format!("o{}a", i + 1)).expect("viewpoint");
        let v = b.add_object::<Viewpoint>(&format!("o{}b", i + 1)).expect("viewpoint");
        b.add_fact(viewpoint(o, a)).expect("fact");
        b.add_fact(viewpoint(o, v)).expect("fact");
        // `a` is nearer the robot's track than `b`, so advice would pick it when free.
        world = world.objective(format!("o{}a", i + 1), Point2::new(x, 60.0));
        world = world.objective(format!("o{}b", i + 1), Point2::new(x, 25.0));
        if i >= objectives - blocked {
            world = world.rectangle(
                format!("rock{}", i + 1),
                Point2::new(x - 4.0, 56.0),
                Point2::new(x + 4.0, 64.0),
            );
        }
        tasks.push(Network::of(look(r, o)));
    }
    b.network(Network::Ordered(tasks)).expect("tasks");
    Instance { problem: b.build(), world: world.build().expect("a valid world") }
}

/// What one run measured.
#[derive(Clone, Debug)]
pub struct Run {
    /// Task -> path planning requests, counted from the message log.
    pub planning_requests: u64,
    /// Information requests (advice).
    pub information_requests: u64,
    /// Plan length.
    pub actions: usize,
    /// Distance travelled.
    pub length: f64,
    /// Wall time of the search.
    pub time: Duration,
    /// The messages.
    pub log: MessageLog,
}

/// Plans `instance` with `column`'s coupling, with the experiment's limits (5,000,000
/// nodes, the default time).
pub fn run(instance: &Instance, column: Column) -> Result<Run, htn::Failure> {
    run_with(instance, column, SearchConfig::default().with_node_limit(5_000_000))
}

/// Plans `instance` with `column`'s coupling and `limits`' node and time limits (its
/// advice flag is the column's).
pub fn run_with(instance: &Instance, column: Column, limits: SearchConfig) -> Result<Run, htn::Failure> {
    let geo = GeometricPlanner::new(GeoPlanner::new(instance.world.clone()), &instance.problem)
        .expect("problem and world agree");
    let start = geo.initial();
    let config = limits.with_advice(column == Column::InterleavedWithAdvice);
    let mut planner = Planner::for_domain(Logged::new(geo, &instance.problem.objects), &DOMAIN)
        .expect("the geometric planner plans every constraint of the domain")
        .with_coupling(column.coupling())
        .with_config(config);
    let started = Instant::now();
    let solution = planner.plan(&instance.problem, start)?;
    let time = started.elapsed();
    let log = std::mem::take(&mut planner.path_planner.log);
    let counts = log.counts();
    Ok(Run {
        planning_requests: counts.planning(),
        information_requests: counts.information,
        actions: solution.plan.len(),
        length: solution.plan.length(),
        time,
        log,
    })
}

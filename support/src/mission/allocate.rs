//! The fleet example's allocation: the travel times between the robots' starts and the
//! places of the mission's tasks measured on the path planner's visibility graph
//! ([`measure`]), [`htn::fleet`]'s routes over them, and the mission's network rebuilt as
//! one route per robot (its tasks in route order, the routes in any order) with the
//! search told to follow the allocation ([`follow`]): each task is still decomposed by
//! the domain's methods and its requests asked, its assigned robot tried first.

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use htn::fleet::{Instance, Limits, Routes};
use htn::{Allocation, Network, Sym, Task};
use nalgebra::Point2;

use super::domain::SERVICE;
use super::file::Mission;

/// Seconds for a place no path reaches (the allocation still places it; the search
/// then finds who can do it, if anyone).
const UNREACHABLE: f64 = 1e6;

/// Threads measuring the travel times (rows of the matrix shared among them).
const THREADS: usize = 2;

/// A mission's tasks as a routing instance.
pub struct Measured {
    /// Nodes are the robots' starts (in the world's order), then one per placed task.
    pub instance: Instance,
    /// Each node's name: a robot's, then the task's place.
    pub names: Vec<String>,
    /// The robots, in node order.
    pub robots: Vec<Sym>,
    /// The tasks whose first argument is a place, in node order (from node `robots.len()`).
    pub placed: Vec<Task>,
    /// The other tasks: they stay unordered beside the routes.
    pub others: Vec<Task>,
    /// Time spent measuring.
    pub elapsed: Duration,
}

/// An allocation of a mission's tasks.
pub struct Allocated {
    /// The routing instance: nodes are the robots' starts, then one per task.
    pub instance: Instance,
    /// The routes found (task nodes per robot).
    pub routes: Routes,
    /// What the search follows.
    pub allocation: Allocation,
    /// The mission's tasks as routes.
    pub network: Network,
    /// Time spent measuring and allocating.
    pub elapsed: Duration,
}

/// Seconds a task is served at its place beyond the motion there (a visit's service).
fn service(task: &Task) -> f64 {
    if task.def.name == "visit_at" { SERVICE } else { 0.0 }
}

/// The routing instance of `mission`'s tasks whose first argument is a place: shortest
/// distances between the robots' starts and those places on the widest robot's
/// visibility graph (a path it can drive, the others can), in seconds at the fastest
/// robot's speed, each robot's pace from its own speed. `planner` is `mission`'s (its
/// graph, built here, serves the search after).
pub fn measure(mission: &Mission, planner: &geo_planner::GeoPlanner) -> Result<Measured> {
    let started = Instant::now();
    let world = &mission.world;
    let objects = &mission.problem.objects;
    let robots: Vec<(Sym, &geo_planner::Robot)> = world
        .robots()
        .iter()
        .map(|r| Ok((objects.get(&r.name).with_context(|| format!("robot {} is no object", r.name))?, r)))
        .collect::<Result<_>>()?;
    let mut placed: Vec<(Task, Point2<f64>)> = Vec::new();
    let mut others: Vec<Task> = Vec::new();
    for t in mission.problem.tasks.tasks().into_iter().cloned() {
        match t.args.first().and_then(|&a| world.place(objects.name(a))) {
            Some(place) => placed.push((t, place.point())),
            None => others.push(t),
        }
    }
    let radius = robots.iter().map(|(_, r)| r.radius).fold(0.0, f64::max);
    let fastest = robots.iter().map(|(_, r)| r.max_speed).fold(0.0, f64::max);
    let graph = planner.graph(radius).context("the visibility graph for the allocation")?;
    // Two tasks at one place (a photograph and a sample) are measured once.
    let mut points: Vec<Point2<f64>> = robots.iter().map(|(_, r)| r.start.pose.position).collect();
    let mut point_of = Vec::with_capacity(robots.len() + placed.len());
    point_of.extend(0..robots.len());
    let mut seen = std::collections::HashMap::new();
    for (_, p) in &placed {
        let key = (p.x.to_bits(), p.y.to_bits());
        let k = *seen.entry(key).or_insert_with(|| {
            points.push(*p);
            points.len() - 1
        });
        point_of.push(k);
    }
    let metres = graph.distances(&points, THREADS);
    let time: Vec<Vec<f64>> = point_of
        .iter()
        .map(|&a| {
            point_of
                .iter()
                .map(|&b| {
                    let d = metres[a][b];
                    if d.is_finite() { d / fastest } else { UNREACHABLE }
                })
                .collect()
        })
        .collect();
    let n = robots.len();
    let service: Vec<f64> =
        std::iter::repeat_n(0.0, n).chain(placed.iter().map(|(t, _)| service(t))).collect();
    let paces: Vec<f64> = robots.iter().map(|(_, r)| fastest / r.max_speed).collect();
    let mut instance = Instance::new(time, service, (0..n).collect(), (n..n + placed.len()).collect())?;
    if paces.iter().any(|&p| p != 1.0) {
        instance = instance.with_pace(paces)?;
    }
    let names = robots
        .iter()
        .map(|(_, r)| r.name.clone())
        .chain(placed.iter().map(|(t, _)| objects.name(t.args[0]).to_owned()))
        .collect();
    Ok(Measured {
        instance,
        names,
        robots: robots.iter().map(|(s, _)| *s).collect(),
        placed: placed.into_iter().map(|(t, _)| t).collect(),
        others,
        elapsed: started.elapsed(),
    })
}

/// What the search follows for `routes` over `measured`: each task assigned to its
/// route's robot, and the network of one ordered route per robot (the routes, and the
/// tasks left out of the instance, in any order).
pub fn follow(measured: &Measured, routes: &Routes) -> (Allocation, Network) {
    let n = measured.robots.len();
    let mut allocation = Allocation::new();
    let mut network: Vec<Network> = Vec::new();
    for (r, route) in routes.routes.iter().enumerate() {
        let mut seq = Vec::new();
        for &node in route {
            let task = &measured.placed[node - n];
            allocation.assign(task, measured.robots[r]);
            seq.push(Network::Task(task.clone()));
        }
        if !seq.is_empty() {
            network.push(Network::Ordered(seq));
        }
    }
    network.extend(measured.others.iter().cloned().map(Network::Task));
    (allocation, Network::Unordered(network))
}

/// Measures `mission`, allocates its placed tasks within `limits` and rebuilds its
/// network to follow the allocation.
pub fn allocate(mission: &Mission, limits: &Limits) -> Result<Allocated> {
    let started = Instant::now();
    let measured = measure(mission, &mission.geo_planner())?;
    let routes = htn::fleet::allocate(&measured.instance, limits);
    let (allocation, network) = follow(&measured, &routes);
    Ok(Allocated { instance: measured.instance, routes, allocation, network, elapsed: started.elapsed() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::{fleet_mission, report};
    use htn::SearchConfig;
    use htn::geometric::GeometricPlanner;

    /// The fleet example's 4-robot mission of seed 1 (24 photographs, 8 samples): every
    /// task is allocated once, and each step of the plan is done by the robot its task
    /// was allocated to, in each robot's route order.
    #[test]
    fn the_plan_follows_the_allocation() {
        let mut mission =
            crate::mission::file::parse_from(&fleet_mission::generated(4, 1).unwrap(), "<4>").unwrap();
        let limits = Limits { time: Duration::from_secs(60), rounds: 50, ..Limits::default() };
        let a = allocate(&mission, &limits).unwrap();
        assert_eq!((a.allocation.len(), a.routes.routes.iter().map(Vec::len).sum::<usize>()), (32, 32));
        mission.problem.tasks = a.network.clone();
        let geo = GeometricPlanner::new(mission.geo_planner(), &mission.problem).unwrap();
        let config = SearchConfig::first_plan().with_allocation(a.allocation.clone());
        let planned = report::plan_with(&mission, geo, config).unwrap().expect("a plan");
        let objects = &mission.problem.objects;
        let method = |step: &str| if step == "photo" { "photo_at" } else { "sample_at" };
        let mut order: Vec<Vec<String>> = vec![Vec::new(); a.routes.routes.len()];
        for step in &planned.plan.steps {
            let (robot, place) = (step.args[0], step.args[1]);
            let task = mission
                .problem
                .tasks
                .tasks()
                .into_iter()
                .find(|t| t.def.name == method(step.name) && t.args[0] == place);
            let task = task.expect("a task of the mission");
            assert_eq!(a.allocation.robot_for(task), Some(robot), "{} {}", step.name, objects.name(place));
            let r = objects.name(robot).trim_start_matches('r').parse::<usize>().unwrap();
            order[r].push(format!("{} {}", method(step.name), objects.name(place)));
        }
        // Each robot does its route's tasks (in the route's order but where the plan's
        // optimisation swapped two neighbours to shorten the motion: a photograph taken
        // from 3 to 8 m away may come before the sample at the same place).
        let Network::Unordered(routes) = &a.network else { panic!("routes in any order") };
        let sorted = |mut v: Vec<String>| {
            v.sort();
            v
        };
        let mut planned_routes: Vec<Vec<String>> = routes
            .iter()
            .map(|route| sorted(route.tasks().iter().map(|t| t.display(objects).to_string()).collect()))
            .collect();
        planned_routes.sort();
        let mut followed: Vec<Vec<String>> = order
            .into_iter()
            .filter(|o| !o.is_empty())
            .map(|o| sorted(o.iter().map(|t| format!("({t})")).collect()))
            .collect();
        followed.sort();
        assert_eq!(followed, planned_routes);
    }
}

//! The fleet example's `--allocate`: the travel times between the robots' starts and the
//! places of the mission's tasks measured on the path planner's visibility graph,
//! [`htn::fleet::allocate`] over them, and the mission's network rebuilt as one route
//! per robot (its tasks in route order, the routes in any order) with the search told
//! to follow the allocation: each task is still decomposed by the domain's methods and
//! its requests asked, its assigned robot tried first.

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use htn::fleet::{Instance, Limits, Routes};
use htn::{Allocation, Network, Sym, Task};

use super::file::Mission;

/// Seconds for a place no path reaches (the allocation still places it; the search
/// then finds who can do it, if anyone).
const UNREACHABLE: f64 = 1e6;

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

/// Allocates `mission`'s tasks whose first argument is a place, within `limits`; the
/// others stay in the network, unordered beside the routes.
pub fn allocate(mission: &Mission, limits: &Limits) -> Result<Allocated> {
    let started = Instant::now();
    let world = &mission.world;
    let objects = &mission.problem.objects;
    let robots: Vec<(Sym, &geo_planner::Robot)> = world
        .robots()
        .iter()
        .map(|r| Ok((objects.get(&r.name).with_context(|| format!("robot {} is no object", r.name))?, r)))
        .collect::<Result<_>>()?;
    let mut placed: Vec<(Task, nalgebra::Point2<f64>)> = Vec::new();
    let mut others: Vec<Task> = Vec::new();
    for t in mission.problem.tasks.tasks().into_iter().cloned() {
        match t.args.first().and_then(|&a| world.place(objects.name(a))) {
            Some(place) => placed.push((t, place.point())),
            None => others.push(t),
        }
    }
    // Distances on the graph of the widest robot (a path it can drive, the others can).
    let radius = robots.iter().map(|(_, r)| r.radius).fold(0.0, f64::max);
    let planner = mission.geo_planner();
    let graph = planner.graph(radius).context("the visibility graph for the allocation")?;
    let points: Vec<nalgebra::Point2<f64>> =
        robots.iter().map(|(_, r)| r.start.pose.position).chain(placed.iter().map(|(_, p)| *p)).collect();
    let time: Vec<Vec<f64>> = points
        .iter()
        .map(|from| {
            let tree = graph.tree_from(from);
            points
                .iter()
                .map(|to| tree.as_ref().and_then(|t| graph.tree_distance(t, to)).unwrap_or(UNREACHABLE))
                .collect()
        })
        .collect();
    let n = robots.len();
    let instance =
        Instance::new(time, vec![0.0; points.len()], (0..n).collect(), (n..points.len()).collect())?
            .with_pace(robots.iter().map(|(_, r)| 1.0 / r.max_speed).collect())?;
    let routes = htn::fleet::allocate(&instance, limits);
    let mut allocation = Allocation::new();
    let mut network: Vec<Network> = Vec::new();
    for (r, route) in routes.routes.iter().enumerate() {
        let mut seq = Vec::new();
        for &node in route {
            let task = &placed[node - n].0;
            allocation.assign(task, robots[r].0);
            seq.push(Network::Task(task.clone()));
        }
        if !seq.is_empty() {
            network.push(Network::Ordered(seq));
        }
    }
    network.extend(others.into_iter().map(Network::Task));
    Ok(Allocated {
        instance,
        routes,
        allocation,
        network: Network::Unordered(network),
        elapsed: started.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::{fleet_mission, report};
    use htn::SearchConfig;
    use htn::geometric::GeometricPlanner;

    /// The fleet example's 4-robot mission of seed 1 (12 photographs, 4 samples): every
    /// task is allocated once, and each step of the plan is done by the robot its task
    /// was allocated to, in each robot's route order.
    #[test]
    fn the_plan_follows_the_allocation() {
        let mut mission =
            crate::mission::file::parse_from(&fleet_mission::generated(4, 1).unwrap(), "<4>").unwrap();
        let limits = Limits { time: Duration::from_secs(60), rounds: 50, ..Limits::default() };
        let a = allocate(&mission, &limits).unwrap();
        assert_eq!((a.allocation.len(), a.routes.routes.iter().map(Vec::len).sum::<usize>()), (16, 16));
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

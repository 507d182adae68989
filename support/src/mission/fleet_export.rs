//! The fleet example's `--export DIR`: a point-visit mission as a routing instance
//! (`instance.json`: the nodes, the travel times between them by our path planner, the
//! service times, the robots' depots, the tasks) and our plan's routes over it
//! (`ours.json`), so that a routing solver can be scored on exactly our instance and
//! our makespan recomputed from the matrix. Routes are open: a robot ends at its last
//! task.

use std::path::Path;

use anyhow::{Context, Result, bail};
use htn::Plan;
use htn::geometric::Trajectory;
use serde::{Deserialize, Serialize};

use super::allocate::Measured;

/// `instance.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InstanceFile {
    /// Each node's name: the robots' (their depots: where they start), then the places.
    pub nodes: Vec<String>,
    /// Seconds from node `i` to node `j`, by our path planner.
    pub time: Vec<Vec<f64>>,
    /// Seconds of service per node (0 at a depot).
    pub service: Vec<f64>,
    /// The robots.
    pub robots: Vec<RobotNode>,
    /// The task nodes, each visited once by some robot.
    pub tasks: Vec<usize>,
}

/// A robot of `instance.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotNode {
    /// Its name.
    pub name: String,
    /// The node it starts at.
    pub depot: usize,
}

/// `ours.json`: the routes of our plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoutesFile {
    /// One per robot, in `instance.json`'s robot order.
    pub routes: Vec<RouteEntry>,
    /// The latest finish, s.
    pub makespan: f64,
}

/// One robot's route in `ours.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RouteEntry {
    /// The robot's name.
    pub robot: String,
    /// The task nodes it visits, in order.
    pub tasks: Vec<usize>,
    /// When it is done with its last task (from its depot at 0, by the matrix), s.
    pub finish: f64,
}

/// The instance file of `measured`; an error when its robots do not share one pace
/// (one matrix then holds for none of them exactly: use point-visit missions).
pub fn instance_file(measured: &Measured) -> Result<InstanceFile> {
    let i = &measured.instance;
    if !i.pace.is_empty() {
        bail!(
            "the robots drive at different speeds, so no one time matrix holds for all: export point-visit missions (--point-visits)"
        );
    }
    let robots =
        i.depots.iter().map(|&depot| RobotNode { name: measured.names[depot].clone(), depot }).collect();
    Ok(InstanceFile {
        nodes: measured.names.clone(),
        time: i.time.clone(),
        service: i.service.clone(),
        robots,
        tasks: i.tasks.clone(),
    })
}

/// The routes `plan` drives over `measured`'s nodes: per robot, the places of its
/// `visit` steps in plan order, each robot's finish recomputed from the matrix (waits
/// to keep robots apart are not in it: it is the routing problem's finish).
pub fn routes_file(measured: &Measured, plan: &Plan<Trajectory>) -> RoutesFile {
    let robots = measured.robots.len();
    let mut routes: Vec<Vec<usize>> = vec![Vec::new(); robots];
    for step in plan.steps.iter().filter(|s| s.name == "visit") {
        let (Some(&robot), Some(&place)) = (step.args.first(), step.args.get(1)) else { continue };
        let Some(r) = measured.robots.iter().position(|&s| s == robot) else { continue };
        let node = measured.placed.iter().position(|t| t.def.name == "visit_at" && t.args[0] == place);
        if let Some(k) = node {
            routes[r].push(robots + k);
        }
    }
    let entries: Vec<RouteEntry> = routes
        .into_iter()
        .enumerate()
        .map(|(r, tasks)| RouteEntry {
            robot: measured.names[r].clone(),
            finish: measured.instance.finish(r, &tasks),
            tasks,
        })
        .collect();
    let makespan = entries.iter().map(|e| e.finish).fold(0.0, f64::max);
    RoutesFile { routes: entries, makespan }
}

/// Writes `dir/instance.json` and `dir/ours.json` (creating `dir`).
pub fn write(dir: &Path, measured: &Measured, plan: &Plan<Trajectory>) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let instance = instance_file(measured)?;
    for (name, text) in [
        ("instance.json", serde_json::to_string(&instance)?),
        ("ours.json", serde_json::to_string_pretty(&routes_file(measured, plan))?),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::fleet_mission::{Tasks, generated_with};
    use crate::mission::{allocate, file, report};
    use htn::SearchConfig;
    use htn::fleet::Limits;
    use htn::geometric::GeometricPlanner;

    /// A route's finish, added up from the instance file alone.
    fn finish(i: &InstanceFile, depot: usize, tasks: &[usize]) -> f64 {
        let mut at = depot;
        let mut t = 0.0;
        for &v in tasks {
            t += i.time[at][v] + i.service[v];
            at = v;
        }
        t
    }

    /// Two robots, 16 point visits (seed 1): the files written, read back; every task
    /// in exactly one route; each finish and the makespan recomputed from the matrix
    /// alone; and the matrix is the planner's: the plan's makespan (the robots do not
    /// meet here: no wait) is the routes' makespan.
    #[test]
    fn ours_is_recomputed_from_the_instance() {
        let mut mission =
            file::parse_from(&generated_with(2, 1, Tasks::PointVisits).unwrap(), "<2 visits>").unwrap();
        let planner = mission.geo_planner();
        let measured = allocate::measure(&mission, &planner).unwrap();
        let routes = htn::fleet::allocate(&measured.instance, &Limits { rounds: 20, ..Limits::default() });
        let (allocation, network) = allocate::follow(&measured, &routes);
        mission.problem.tasks = network;
        let geo = GeometricPlanner::new(planner, &mission.problem).unwrap();
        let planned =
            report::plan_with(&mission, geo, SearchConfig::first_plan().with_allocation(allocation))
                .unwrap()
                .expect("a plan");
        let dir = std::env::temp_dir().join(format!("htn-fleet-export-{}", std::process::id()));
        write(&dir, &measured, &planned.plan).unwrap();
        let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
        let instance: InstanceFile = serde_json::from_str(&read("instance.json")).unwrap();
        let ours: RoutesFile = serde_json::from_str(&read("ours.json")).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!((instance.nodes.len(), instance.tasks.len(), instance.robots.len()), (18, 16, 2));
        assert_eq!(instance.robots[1], RobotNode { name: "r1".into(), depot: 1 });
        assert_eq!(instance.tasks, (2..18).collect::<Vec<_>>());
        assert_eq!(instance.service[..3], [0.0, 0.0, 5.0]);
        let mut visited: Vec<usize> = ours.routes.iter().flat_map(|r| r.tasks.clone()).collect();
        visited.sort();
        assert_eq!(visited, instance.tasks);
        for (r, route) in ours.routes.iter().enumerate() {
            assert_eq!(route.robot, instance.robots[r].name);
            let f = finish(&instance, instance.robots[r].depot, &route.tasks);
            assert!((f - route.finish).abs() <= 1e-9 * f.max(1.0), "{f} against {}", route.finish);
        }
        let makespan = ours.routes.iter().map(|r| finish(&instance, r_depot(&instance, &r.robot), &r.tasks));
        let makespan = makespan.fold(0.0, f64::max);
        assert!((makespan - ours.makespan).abs() <= 1e-9 * makespan, "{makespan} against {}", ours.makespan);
        assert!(planned.report.waits.is_empty() && planned.report.detours.is_empty());
        let planned_makespan = planned.report.totals.makespan;
        assert!(
            (planned_makespan - ours.makespan).abs() < 1e-6,
            "{planned_makespan} against {}",
            ours.makespan
        );
    }

    fn r_depot(i: &InstanceFile, robot: &str) -> usize {
        i.robots.iter().find(|r| r.name == robot).map(|r| r.depot).unwrap()
    }
}

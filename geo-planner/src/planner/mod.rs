//! [`GeoPlanner`]: owns a world and one visibility graph per robot radius, and answers
//! attitude, behaviour and information requests, with a history of queries.
//!
//! The planner's ideas, one module each: `config` (tuning knobs), `answers` (what a
//! request returns), `cache` (graphs, trees and the history), `queries` (shortest paths,
//! distances, nearest), `attitude` (the cheapest pose of a goal region), `behaviour`
//! (straight legs), `vehicle` (the same requests for robots with a turning radius), `validation` (malformed requests), `within` (requests under a
//! [`Budget`](crate::Budget): deadline, cancel flag, progress).

mod answers;
mod attitude;
mod backend;
mod behaviour;
mod cache;
mod config;
mod queries;
mod validation;
mod vehicle;
mod within;

pub use answers::{Manoeuvre, Motion, Nearest};
pub use backend::{AUTO_NAVMESH_VERTICES, Backend};
pub use config::PlannerConfig;
pub use within::Within;

use crate::error::Impossible;
use crate::history::{History, HistoryStats};
use crate::visibility::VisibilityGraph;
use crate::world::{Robot, World};
use answers::Answer;
use cache::lock;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use validation::invalid;

/// The path planner: answers the geometric requests of a task planner.
///
/// Methods take `&self` (caches live behind mutexes), so a planner can be shared. The
/// robot's current state is always passed in: the planner keeps no robot state, which
/// lets a task planner backtrack freely.
#[derive(Debug)]
pub struct GeoPlanner {
    world: World,
    config: PlannerConfig,
    graphs: Mutex<HashMap<u64, Arc<VisibilityGraph>>>,
    meshes: Mutex<HashMap<u64, Arc<crate::navmesh::NavMesh>>>,
    history: Mutex<History<Answer>>,
}

impl GeoPlanner {
    /// A planner with the default configuration.
    pub fn new(world: World) -> Self {
        Self::with_config(world, PlannerConfig::default())
    }

    /// A planner with a custom configuration.
    pub fn with_config(world: World, config: PlannerConfig) -> Self {
        let cap = config.history_capacity;
        Self {
            world,
            config,
            graphs: Mutex::new(HashMap::new()),
            meshes: Mutex::default(),
            history: Mutex::new(History::new(cap)),
        }
    }

    /// A planner of `world` with this one's configuration and a fresh history, sharing
    /// this one's graphs and meshes when `world` has the same bounds and obstacles (its
    /// robots or places changed, not the free space): a robot slowed down, or a check
    /// on a planner that must not answer from this one's history, builds no graph again.
    /// When `world` has this one's obstacles and more after them (a rock seen), each
    /// graph is extended instead of built again: its old edges that no new obstacle
    /// cuts are kept and only the new corners are cast (the same graph as a build);
    /// the navigation meshes are built again when asked for.
    ///
    /// ```
    /// use geo_planner::{GeoPlanner, Pose, Robot, World};
    /// use nalgebra::Point2;
    ///
    /// let p = Point2::new;
    /// let world = World::builder(p(0.0, 0.0), p(20.0, 20.0))
    ///     .rectangle("block", p(8.0, 8.0), p(12.0, 12.0))
    ///     .robot(Robot::new("r1", 0.5, 1.0, Pose::new(p(2.0, 2.0), 0.0)))
    ///     .build()?;
    /// let planner = GeoPlanner::new(world.clone());
    /// planner.prepare()?;
    /// let mut spec = world.spec().clone();
    /// spec.robots[0].max_speed = 0.5;
    /// let slower = planner.on_world(World::new(spec)?);
    /// assert_eq!(slower.world().robot("r1").map(|r| r.max_speed), Some(0.5));
    /// slower.prepare()?;
    /// assert_eq!(slower.stats().graph_builds, 0, "the graph is shared");
    ///
    /// // A rock changes the free space: the graph is extended by its corners.
    /// let mut spec = world.spec().clone();
    /// spec.obstacles.push(geo_planner::world::Obstacle {
    ///     name: Some("rock".into()),
    ///     vertices: vec![p(15.0, 15.0), p(16.0, 15.0), p(16.0, 16.0)],
    /// });
    /// let rocky = planner.on_world(World::new(spec.clone())?);
    /// rocky.prepare()?;
    /// assert_eq!(rocky.stats().graph_builds, 0, "extended, not built");
    /// let built = GeoPlanner::new(World::new(spec)?);
    /// assert_eq!(rocky.graph_for("r1")?.edges(), built.graph_for("r1")?.edges());
    /// assert!(rocky.graph_for("r1")?.node_count() > planner.graph_for("r1")?.node_count());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn on_world(&self, world: World) -> Self {
        let planner = Self::with_config(world, self.config);
        if planner.world.bounds() != self.world.bounds() {
            return planner;
        }
        let (old, new) = (self.world.obstacles(), planner.world.obstacles());
        if new == old {
            *lock(&planner.graphs) = lock(&self.graphs).clone();
            *lock(&planner.meshes) = lock(&self.meshes).clone();
        } else if new.starts_with(old) {
            let graphs: Vec<(u64, Arc<VisibilityGraph>)> =
                lock(&self.graphs).iter().map(|(k, g)| (*k, g.clone())).collect();
            for (radius, graph) in graphs {
                let space =
                    crate::cspace::CSpace::build(&planner.world, graph.radius(), self.config.arc_segments);
                if let Some(extended) = space.ok().and_then(|cs| graph.extended(cs)) {
                    lock(&planner.graphs).insert(radius, Arc::new(extended));
                }
            }
        }
        planner
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The configuration.
    pub fn config(&self) -> PlannerConfig {
        self.config
    }

    /// Builds the graphs of every robot now (otherwise built on first use), without a
    /// time limit; `planner.within(&budget).prepare()` stops at the budget's limit.
    pub fn prepare(&self) -> Result<(), Impossible> {
        for r in self.world.robots() {
            self.paths_in(r.radius, &crate::limits::Unlimited)
                .map_err(crate::limits::Refusal::into_impossible)?;
            if r.model().turn_radius().is_some() {
                self.graph(r.radius + crate::vehicle::search::MARGIN)?;
            }
        }
        Ok(())
    }

    /// The robot named `name`.
    pub fn robot(&self, name: &str) -> Result<&Robot, Impossible> {
        self.world.robot(name).ok_or_else(|| invalid(format!("unknown robot {name:?}")))
    }

    /// History counters.
    pub fn stats(&self) -> HistoryStats {
        lock(&self.history).stats
    }

    /// Requests answered `Impossible` so far (request key, reason).
    pub fn impossible_requests(&self) -> Vec<(String, Impossible)> {
        lock(&self.history).impossible_requests()
    }

    /// Forgets cached answers, trees and counters (graphs are kept).
    pub fn clear_history(&self) {
        lock(&self.history).clear();
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::world::Pose;
    use nalgebra::Point2;

    /// A 20 m square with a box in the middle, one robot west of it, an objective east.
    pub(crate) fn planner() -> GeoPlanner {
        let w = World::builder(Point2::new(0.0, 0.0), Point2::new(20.0, 20.0))
            .rectangle("box", Point2::new(8.0, 8.0), Point2::new(12.0, 12.0))
            .robot(Robot::new("r", 0.5, 1.0, Pose::new(Point2::new(2.0, 10.0), 0.0)))
            .objective("o", Point2::new(18.0, 10.0))
            .build()
            .unwrap();
        GeoPlanner::new(w)
    }
}

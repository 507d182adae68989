//! The shortest-path backend of a [`GeoPlanner`]: the visibility graph or the navigation
//! mesh, chosen per planner ([`Backend`], default by map size). The requests (attitude,
//! behaviour, information) see one [`Paths`] value: its configuration-space tests and
//! its shortest-path trees are the same for both, and point-to-point and many-target
//! queries go to the mesh's own search when it is the backend.

use super::GeoPlanner;
use super::cache::lock;
use super::validation::invalid;
use crate::cspace::built;
use crate::error::{Impossible, ImpossibleKind};
use crate::limits::{Checkpoint, Refusal};
use crate::navmesh::NavMesh;
use crate::shortest_path::{Path, ShortestPathTree};
use crate::visibility::VisibilityGraph;
use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Which path planner answers the requests (`planner = "navmesh" | "visibility"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Backend {
    /// The visibility graph up to [`AUTO_NAVMESH_VERTICES`] obstacle vertices, the
    /// navigation mesh above (where the graph's quadratic build starts to dominate).
    #[default]
    Auto,
    /// Visibility graph + Dijkstra/A*.
    Visibility,
    /// Navigation mesh + Polyanya.
    Navmesh,
}

/// Obstacle vertices above which [`Backend::Auto`] picks the navigation mesh: at 1,000
/// the graph builds in about 25 ms, at 5,000 in about 0.7 s (see the README).
pub const AUTO_NAVMESH_VERTICES: usize = 1_000;

/// The backend of one robot radius.
#[derive(Debug, Clone)]
pub(crate) enum Paths {
    Graph(Arc<VisibilityGraph>),
    Mesh(Arc<NavMesh>),
}

impl std::ops::Deref for Paths {
    type Target = VisibilityGraph;
    /// The configuration space and extremities (the mesh's carries no edges).
    fn deref(&self) -> &VisibilityGraph {
        match self {
            Paths::Graph(g) => g,
            Paths::Mesh(m) => m.bare(),
        }
    }
}

impl Paths {
    /// Shortest-path tree from a free point (the graph's Dijkstra or the mesh's
    /// exhaustive Polyanya).
    pub(crate) fn tree_from(&self, from: &Point2<f64>) -> Option<ShortestPathTree> {
        match self {
            Paths::Graph(g) => g.tree_from(from),
            Paths::Mesh(m) => m.tree_from(from),
        }
    }

    /// The mesh, when it is the backend.
    pub(crate) fn mesh(&self) -> Option<&NavMesh> {
        match self {
            Paths::Mesh(m) => Some(m),
            Paths::Graph(_) => None,
        }
    }
}

/// Point-to-point on the mesh, with the graph backend's reasons for failing.
pub(crate) fn mesh_path(m: &NavMesh, from: &Point2<f64>, to: &Point2<f64>) -> Result<Path, Impossible> {
    if !m.is_free(from) {
        return Err(Impossible::new(
            ImpossibleKind::StartBlocked,
            format!("start ({}, {}) is inside an inflated obstacle or out of bounds", from.x, from.y),
        ));
    }
    if !m.is_free(to) {
        return Err(Impossible::new(
            ImpossibleKind::RegionBlocked,
            format!("goal ({}, {}) is inside an inflated obstacle or out of bounds", to.x, to.y),
        ));
    }
    m.shortest_path(from, to)
        .ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no collision-free path"))
}

impl GeoPlanner {
    /// The backend this planner uses for its world.
    pub fn backend(&self) -> Backend {
        match self.config.backend {
            Backend::Auto => {
                let n: usize = self.world.obstacles().iter().map(|o| o.vertices.len()).sum();
                if n > AUTO_NAVMESH_VERTICES { Backend::Navmesh } else { Backend::Visibility }
            }
            b => b,
        }
    }

    /// The navigation mesh for a disk of `radius` (built once, then shared).
    pub fn navmesh(&self, radius: f64) -> Result<Arc<NavMesh>, Impossible> {
        self.mesh_in(radius, &crate::limits::Unlimited).map_err(Refusal::into_impossible)
    }

    fn mesh_in<C: Checkpoint>(&self, radius: f64, c: &C) -> Result<Arc<NavMesh>, Refusal<C::Stop>> {
        let mut meshes = lock(&self.meshes);
        if let Some(m) = meshes.get(&radius.to_bits()) {
            return Ok(m.clone());
        }
        c.check(|| format!("building the navigation mesh for radius {radius}")).map_err(Refusal::Stopped)?;
        let m = built::<NavMesh, _>(&self.world, radius, self.config.arc_segments, c)
            .map_err(Refusal::Stopped)?
            .map_err(|e| invalid(e.to_string()))?;
        let m = Arc::new(m);
        meshes.insert(radius.to_bits(), m.clone());
        lock(&self.history).stats.graph_builds += 1;
        Ok(m)
    }

    /// The backend's paths for a disk of `radius`.
    pub(crate) fn paths_in<C: Checkpoint>(&self, radius: f64, c: &C) -> Result<Paths, Refusal<C::Stop>> {
        match self.backend() {
            Backend::Navmesh => self.mesh_in(radius, c).map(Paths::Mesh),
            _ => self.graph_in(radius, c).map(Paths::Graph),
        }
    }

    /// The backend's paths for a robot.
    pub(crate) fn paths_for_in<C: Checkpoint>(&self, robot: &str, c: &C) -> Result<Paths, Refusal<C::Stop>> {
        let r = self.robot(robot)?;
        self.paths_in(r.radius, c)
    }
}

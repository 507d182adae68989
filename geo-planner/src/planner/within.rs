//! [`Within`]: the planner's requests under a [`Budget`]. Every request checks the
//! budget while it builds a graph (per vertex) and while it searches (per candidate), and
//! returns [`QueryError::Stopped`] when the budget runs out; stopped work is not cached,
//! so the same request with more time starts afresh.
//!
//! Why a view rather than a `PlannerConfig` field: the configuration is plain data
//! (copied, serialised), while a deadline belongs to one search and a cancel flag to one
//! caller; the same planner serves many searches, each with its own budget.

use super::GeoPlanner;
use super::answers::{Manoeuvre, Motion, Nearest};
use crate::attitude::{AttitudeGoal, Target};
use crate::behaviour::{Behaviour, Leg};
use crate::limits::{Budget, QueryError};
use crate::shortest_path::Path;
use crate::visibility::VisibilityGraph;
use crate::world::RobotState;
use nalgebra::Point2;
use std::sync::Arc;

/// A [`GeoPlanner`] answering under a [`Budget`] (see [`GeoPlanner::within`]). Same
/// requests, same answers and the same history as the planner's own methods, plus
/// [`QueryError::Stopped`].
#[derive(Debug, Clone, Copy)]
pub struct Within<'a> {
    planner: &'a GeoPlanner,
    budget: &'a Budget,
}

impl GeoPlanner {
    /// The planner's requests under `budget`: graph building and every query stop with
    /// [`QueryError::Stopped`] at its deadline or when its cancel flag is set, and count
    /// the graph vertices done in its [`Progress`](crate::Progress).
    pub fn within<'a>(&'a self, budget: &'a Budget) -> Within<'a> {
        Within { planner: self, budget }
    }
}

impl Within<'_> {
    /// The budget.
    pub fn budget(&self) -> &Budget {
        self.budget
    }

    /// Builds the graph of every robot now ([`GeoPlanner::prepare`] under the budget).
    /// A world too large for the time given stops here, before any search.
    pub fn prepare(&self) -> Result<(), QueryError> {
        for r in self.planner.world.robots() {
            self.planner.paths_in(r.radius, self.budget)?;
        }
        Ok(())
    }

    /// [`GeoPlanner::graph_for`] under the budget.
    pub fn graph_for(&self, robot: &str) -> Result<Arc<VisibilityGraph>, QueryError> {
        Ok(self.planner.graph_for_in(robot, self.budget)?)
    }

    /// [`GeoPlanner::shortest_path`] under the budget.
    pub fn shortest_path(
        &self,
        robot: &str,
        from: &Point2<f64>,
        to: &Point2<f64>,
    ) -> Result<Path, QueryError> {
        Ok(self.planner.shortest_path_in(self.budget, robot, from, to)?)
    }

    /// [`GeoPlanner::distances`] under the budget.
    pub fn distances(
        &self,
        robot: &str,
        from: &Point2<f64>,
        targets: &[Target],
    ) -> Result<Vec<Option<f64>>, QueryError> {
        Ok(self.planner.distances_in(self.budget, robot, from, targets)?)
    }

    /// [`GeoPlanner::distance`] under the budget.
    pub fn distance(&self, robot: &str, from: &Point2<f64>, target: &Target) -> Result<f64, QueryError> {
        Ok(self.planner.distance_in(self.budget, robot, from, target)?)
    }

    /// [`GeoPlanner::nearest`] under the budget.
    pub fn nearest(
        &self,
        robot: &str,
        from: &Point2<f64>,
        candidates: &[Target],
    ) -> Result<Nearest, QueryError> {
        Ok(self.planner.nearest_in(self.budget, robot, from, candidates)?)
    }

    /// [`GeoPlanner::attitude`] under the budget.
    pub fn attitude(
        &self,
        robot: &str,
        from: &RobotState,
        goal: &AttitudeGoal,
    ) -> Result<Motion, QueryError> {
        Ok(self.planner.attitude_in(self.budget, robot, from, goal)?)
    }

    /// [`GeoPlanner::attitude_then_behaviour`] under the budget.
    pub fn attitude_then_behaviour(
        &self,
        robot: &str,
        from: &RobotState,
        goal: &AttitudeGoal,
        behaviour: &Behaviour,
    ) -> Result<Manoeuvre, QueryError> {
        Ok(self.planner.attitude_then_behaviour_in(self.budget, robot, from, goal, behaviour)?)
    }

    /// [`GeoPlanner::behaviour`] under the budget.
    pub fn behaviour(
        &self,
        robot: &str,
        from: &RobotState,
        behaviour: &Behaviour,
    ) -> Result<Leg, QueryError> {
        Ok(self.planner.behaviour_in(self.budget, robot, from, behaviour)?)
    }
}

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
}

/// Each request's budgeted face: the planner's `*_in` with the same arguments under the
/// budget, a refusal or a stop as a [`QueryError`]. One rule instead of a copy of every
/// request's parameter list beside the planner's own method.
macro_rules! under_budget {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $ty:ty),*) -> $out:ty = $inner:ident;)*) => {
        impl Within<'_> {
            $(
                $(#[$doc])*
                pub fn $name(&self, $($arg: $ty),*) -> Result<$out, QueryError> {
                    Ok(self.planner.$inner(self.budget, $($arg),*)?)
                }
            )*
        }
    };
}

under_budget! {
    /// [`GeoPlanner::shortest_path`] under the budget.
    shortest_path(robot: &str, from: &Point2<f64>, to: &Point2<f64>) -> Path = shortest_path_in;
    /// [`GeoPlanner::distances`] under the budget.
    distances(robot: &str, from: &Point2<f64>, targets: &[Target]) -> Vec<Option<f64>> = distances_in;
    /// [`GeoPlanner::distance`] under the budget.
    distance(robot: &str, from: &Point2<f64>, target: &Target) -> f64 = distance_in;
    /// [`GeoPlanner::nearest`] under the budget.
    nearest(robot: &str, from: &Point2<f64>, candidates: &[Target]) -> Nearest = nearest_in;
    /// [`GeoPlanner::attitude`] under the budget.
    attitude(robot: &str, from: &RobotState, goal: &AttitudeGoal) -> Motion = attitude_in;
    /// [`GeoPlanner::attitude_then_behaviour`] under the budget.
    attitude_then_behaviour(robot: &str, from: &RobotState, goal: &AttitudeGoal, behaviour: &Behaviour)
        -> Manoeuvre = attitude_then_behaviour_in;
    /// [`GeoPlanner::behaviour`] under the budget.
    behaviour(robot: &str, from: &RobotState, behaviour: &Behaviour) -> Leg = behaviour_in;
}

//! A graph path planner that refuses chosen places, for the delivery and explanation
//! tests (`mod common { pub mod jumps; }` in each test binary that uses it).

use std::collections::HashSet;

use htn::prelude::*;
use htn::{
    Answer, AttitudeRequest, BehaviourRequest, Impossible, ImpossibleKind, InformationRequest, Motion,
    Satisfied,
};

/// Robots jump between places at unit cost; `(robot, place)` pairs in `refused` are
/// unreachable. Geometry: the place of each robot, indexed by the robot's symbol.
#[derive(Debug, Default)]
pub struct Jumps {
    /// The `(robot, place)` pairs refused.
    pub refused: HashSet<(Sym, Sym)>,
    /// Every `(robot, place)` asked, in order.
    pub requests: Vec<(Sym, Sym)>,
}

impl Jumps {
    fn goal(request: &[Constraint]) -> Option<Sym> {
        request.iter().find_map(|c| match c.quantity {
            Quantity::Distance(_, to) => Some(to.object),
            _ => None,
        })
    }
}

impl PathPlanner for Jumps {
    type Geometry = Vec<(Sym, Sym)>;
    type Path = (Sym, Sym);

    fn attitude(&mut self, geometry: &Self::Geometry, request: &AttitudeRequest) -> Answer<Self> {
        let Some(goal) = Self::goal(&request.constraints) else {
            return Err(Impossible::new(ImpossibleKind::Unsupported, "no goal place"));
        };
        self.requests.push((request.agent, goal));
        if self.refused.contains(&(request.agent, goal)) {
            return Err(Impossible::new(ImpossibleKind::Unreachable, "refused by the test planner"));
        }
        let mut next = geometry.clone();
        let from = match next.iter_mut().find(|(r, _)| *r == request.agent) {
            Some(entry) => std::mem::replace(&mut entry.1, goal),
            None => return Err(Impossible::new(ImpossibleKind::Unsupported, "unknown robot")),
        };
        let length = if from == goal { 0.0 } else { 1.0 };
        Ok(Satisfied {
            motion: Motion { path: (from, goal), length, duration: length, cost: length },
            geometry: next,
        })
    }

    fn behaviour(&mut self, geometry: &Self::Geometry, _: &BehaviourRequest) -> Answer<Self> {
        Ok(Satisfied {
            motion: Motion { path: (Sym::NONE, Sym::NONE), length: 0.0, duration: 0.0, cost: 0.0 },
            geometry: geometry.clone(),
        })
    }

    fn information(&mut self, _: &Self::Geometry, _: &InformationRequest) -> Result<f64, Impossible> {
        Ok(0.0)
    }
}

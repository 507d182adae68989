//! Replays that keep robots where their later steps start. When a step's old motion no
//! longer serves (its path is blocked, or the robot stands elsewhere), its attitude
//! request is first asked for the pose the old motion ended at: that pose answered the
//! same request before (its constraints name only fixed places), so if it is still free
//! and reachable the robot's later steps start where they were planned to and keep their
//! motions, instead of each being asked again from a new pose.

use std::cell::Cell;

use geo_planner::RobotState;
use htn_core::replay::{ReplayError, Replayed, replay};
use htn_core::{
    Answer, AttitudeRequest, BehaviourRequest, ConstraintRefusal, Impossible, InformationRequest,
    OperatorForm, PathPlanner, State, Step, Sym, SystemRequest,
};
use nalgebra::Point2;

use super::monitor::{Graphs, reusable};
use htn_geo::geometric::{GeometricPlanner, Poses, Trajectory};

/// The old end pose of the step being replayed, for its robot standing at `from`.
#[derive(Clone, Copy, Debug)]
struct Pin {
    robot: Sym,
    from: Point2<f64>,
    end: RobotState,
}

/// The executor's path planner during a replay, asking pinned attitudes first.
struct Pinning<'a> {
    geo: &'a mut GeometricPlanner,
    pin: &'a Cell<Option<Pin>>,
}

impl PathPlanner for Pinning<'_> {
    type Geometry = Poses;
    type Path = Trajectory;

    const NAME: &'static str = GeometricPlanner::NAME;

    fn check_operator(&self, form: &OperatorForm<'_>) -> Vec<ConstraintRefusal> {
        self.geo.check_operator(form)
    }

    fn attitude(&mut self, poses: &Poses, request: &AttitudeRequest) -> Answer<Self> {
        if let Some(pin) = self.pin.take()
            && pin.robot == request.agent
            && self
                .geo
                .robot_index(pin.robot)
                .and_then(|i| poses.get(i))
                .is_some_and(|p| (p.pose.position - pin.from).norm() <= 1e-9)
            && let Ok(answer) = self.geo.attitude_at(poses, request, Some(&pin.end))
        {
            return Ok(answer);
        }
        self.geo.attitude(poses, request)
    }

    fn behaviour(&mut self, poses: &Poses, request: &BehaviourRequest) -> Answer<Self> {
        self.geo.behaviour(poses, request)
    }

    fn information(&mut self, poses: &Poses, request: &InformationRequest) -> Result<f64, Impossible> {
        self.geo.information(poses, request)
    }

    fn system(&mut self, request: &SystemRequest) {
        self.geo.system(request);
    }
}

/// Replays `steps` from `state`/`poses` (both moved on) on `geo`: old motions kept where
/// [`reusable`] on `graphs`, the others asked again, pinned to their old end pose when it
/// is still free. `refused(index, why)` hears of every step asked again (`why` as
/// [`reusable`] says).
pub(crate) fn replay_pinned(
    geo: &mut GeometricPlanner,
    objects: &htn_core::Objects,
    state: &mut State,
    poses: &mut Poses,
    steps: &[Step<Trajectory>],
    graphs: &Graphs,
    mut refused: impl FnMut(usize, Option<String>),
) -> Result<Replayed<Trajectory>, ReplayError> {
    let pin = Cell::new(None);
    let mut planner = Pinning { geo, pin: &pin };
    replay(&mut planner, objects, state, poses, steps, |i, step, at| {
        pin.set(None);
        match reusable(step, at, graphs) {
            Ok(next) => Some(next),
            Err(why) => {
                pin.set(step.approach.as_ref().and_then(|m| {
                    let robot = m.path.robot;
                    let (index, graph) = graphs.get(&robot)?;
                    let from = at.get(*index)?.pose.position;
                    graph.is_free(&m.path.end.pose.position).then_some(Pin { robot, from, end: m.path.end })
                }));
                refused(i, why);
                None
            }
        }
    })
}

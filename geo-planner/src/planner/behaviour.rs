//! Behaviour requests: a straight constant-heading, constant-speed leg of
//! `speed * duration`, collision-free for the robot's whole disk.

use super::GeoPlanner;
use super::answers::Answer;
use super::cache::key;
use super::validation::{check_state, invalid};
use crate::behaviour::{Behaviour, Leg};
use crate::error::{Impossible, ImpossibleKind};
use crate::geom::{dir, to_point, to_vec, wrap_angle};
use crate::limits::{Checkpoint, Refusal, Unlimited};
use crate::world::{Pose, Robot, RobotState};
use parry2d_f64::math::Vector;

impl GeoPlanner {
    /// Checks the behaviour's straight leg from the current pose.
    pub fn behaviour(
        &self,
        robot: &str,
        from: &RobotState,
        behaviour: &Behaviour,
    ) -> Result<Leg, Impossible> {
        self.behaviour_in(&Unlimited, robot, from, behaviour).map_err(Refusal::into_impossible)
    }

    pub(crate) fn behaviour_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &RobotState,
        behaviour: &Behaviour,
    ) -> Result<Leg, Refusal<C::Stop>> {
        let k = key(&("behaviour", robot, from, behaviour));
        if let Some(Answer::Leg(a)) = self.cached(&k) {
            return a.map_err(Refusal::No);
        }
        let res = (|| {
            let r = self.robot(robot)?;
            check_state(from)?;
            let speed = behaviour.speed.unwrap_or(from.speed);
            let length = leg_length(r, behaviour, speed)?;
            let g = self.paths_in(r.radius, c)?;
            let a = to_vec(&from.pose.position);
            if !g.cs.point_free(a) {
                return Err(Impossible::new(ImpossibleKind::StartBlocked, "start pose in collision").into());
            }
            let h = wrap_angle(from.pose.heading);
            let b = a + dir(h) * length;
            if !g.cs.segment_free(a, b) {
                return Err(Impossible::new(
                    ImpossibleKind::BehaviourBlocked,
                    format!(
                        "the {length} m leg at heading {}° from ({}, {}) collides",
                        h.to_degrees(),
                        from.pose.position.x,
                        from.pose.position.y
                    ),
                )
                .into());
            }
            Ok(make_leg(*from, b, h, behaviour, length, speed))
        })();
        self.remember(k, res, Answer::Leg)
    }
}

/// The leg's length, once its duration and speed are checked against the robot.
pub(crate) fn leg_length(robot: &Robot, b: &Behaviour, speed: f64) -> Result<f64, Impossible> {
    if !b.duration.is_finite() || b.duration < 0.0 {
        return Err(invalid(format!("behaviour duration {} must be finite and >= 0", b.duration)));
    }
    if !speed.is_finite() || speed < 0.0 || speed > robot.max_speed {
        return Err(Impossible::new(
            ImpossibleKind::EmptyRegion,
            format!("leg speed {speed} outside [0, max_speed {}]", robot.max_speed),
        ));
    }
    Ok(speed * b.duration)
}

/// The leg from `start` to `end`, driven at `speed` with `heading` throughout.
pub(crate) fn make_leg(
    start: RobotState,
    end: Vector,
    heading: f64,
    b: &Behaviour,
    length: f64,
    speed: f64,
) -> Leg {
    // `+ 0.0` turns a -0.0 duration or speed (accepted as >= 0) into 0.0 for printing.
    let speed = speed + 0.0;
    let start = RobotState { pose: Pose::new(start.pose.position, heading), speed };
    Leg {
        start,
        end: RobotState { pose: Pose::new(to_point(end), heading), speed },
        length: length + 0.0,
        duration: b.duration + 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::tests::planner;

    #[test]
    fn leg_length_checks() {
        let pl = planner();
        let r = pl.robot("r").unwrap();
        assert_eq!(leg_length(r, &Behaviour::straight(4.0), 0.5).unwrap(), 2.0);
        assert!(leg_length(r, &Behaviour::straight(f64::NAN), 0.5).is_err());
        assert!(leg_length(r, &Behaviour::straight(1.0), 1.5).is_err());
    }
}

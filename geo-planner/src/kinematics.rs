//! Kinematic model and motion timing.
//!
//! **Implemented (the default and only model): holonomic with turn-in-place cost.** The
//! robot drives each straight segment of a path at its maximum speed, facing along the
//! segment, and turns on the spot at every waypoint (and at the start and the end to
//! reach the required heading). With a turn rate set on the [`Robot`],
//! turning costs `|angle| / turn_rate` seconds; without one it is instantaneous.
//! Acceleration is ignored: the final speed is the one the attitude asks for (0 if
//! unconstrained).
//!
//! **Vehicles with a minimum turning radius** ([`crate::vehicle`]): Dubins (forward only)
//! and Reeds-Shepp (forward and reverse). Their paths are lines and arcs of the turning
//! radius, driven at maximum speed throughout (the curve's length over the speed);
//! `turn_rate` does not apply, as they never turn on the spot.

use crate::shortest_path::Path;
use crate::world::Robot;

/// Time for `robot` to drive `path` from heading `initial` and end facing `final_heading`.
pub fn motion_duration(robot: &Robot, path: &Path, initial: f64, final_heading: f64) -> f64 {
    let drive = path.duration(robot.max_speed);
    match robot.turn_rate {
        Some(rate) if rate > 0.0 => drive + path.turning(initial, final_heading) / rate,
        _ => drive,
    }
}

/// Time for a vehicle with a turning radius to drive a curve of `length` m at its
/// maximum speed.
pub fn curve_duration(robot: &Robot, length: f64) -> f64 {
    crate::shortest_path::Path { waypoints: vec![], length }.duration(robot.max_speed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Pose;
    use nalgebra::Point2;

    #[test]
    fn turn_cost() {
        let r = Robot::new("r", 0.5, 2.0, Pose::new(Point2::origin(), 0.0)).with_turn_rate(1.0);
        let p = Path::new(vec![Point2::new(0.0, 0.0), Point2::new(0.0, 4.0)]);
        let t = motion_duration(&r, &p, 0.0, std::f64::consts::FRAC_PI_2);
        assert!((t - (2.0 + std::f64::consts::FRAC_PI_2)).abs() < 1e-12);
    }
}

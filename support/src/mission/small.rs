//! Small missions for the tests whose figures are worked out by hand: an obstacle-free
//! map of robots and points, written as mission-file text so that it goes through the
//! file reader like any mission.

use std::fmt::Write as _;

/// A robot of a small mission: its name, where it stands and its heading (radians,
/// counter-clockwise from +x); it is a disk of 0.5 m driving at 1 m/s, standing still at
/// the start, and turning takes it no time (no `turn_rate`): a motion's duration is its
/// length.
pub type Robot<'a> = (&'a str, [f64; 2], f64);

/// A place of a small mission: its name and its point.
pub type Place<'a> = (&'a str, [f64; 2]);

/// The text of the mission `name` on the map from (0, 0) to `max` with `robots` and
/// `places`; `mission` holds the lines of its `[mission]` table (objects, facts, tasks,
/// goals and budget).
pub fn text(name: &str, max: [f64; 2], robots: &[Robot], places: &[Place], mission: &str) -> String {
    let mut out =
        format!("name = {name:?}\n\n[world]\nbounds = {{ min = [0, 0], max = [{}, {}] }}\n", max[0], max[1]);
    for (robot, [x, y], heading) in robots {
        let _ = write!(
            out,
            "\n[[world.robots]]\nname = {robot:?}\nradius = 0.5\nmax_speed = 1.0\n\
             start = {{ pose = {{ position = [{x}, {y}], heading = {heading} }}, speed = 0 }}\n"
        );
    }
    for (place, [x, y]) in places {
        let _ = write!(out, "\n[[world.places]]\nname = {place:?}\nshape = {{ point = [{x}, {y}] }}\n");
    }
    let _ = write!(out, "\n[mission]\n{}\n", mission.trim());
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_small_mission_reads_with_its_robots_and_places() {
        let text = super::text(
            "two",
            [40.0, 30.0],
            &[("r1", [5.0, 15.0], 0.0), ("r2", [15.0, 5.0], std::f64::consts::FRAC_PI_2)],
            &[("A", [25.0, 15.0])],
            "objects = [{ name = \"camera\", type = \"camera\" }]\nfacts = [[\"has_camera\", \"r1\", \"camera\"]]\ntasks = [[\"photo_at\", \"A\"]]",
        );
        let m = crate::mission::file::parse(&text).unwrap_or_else(|e| panic!("{e:#}\n{text}"));
        assert_eq!(m.name, "two");
        let r2 = m.world.robot("r2").expect("r2");
        assert_eq!((r2.radius, r2.max_speed), (0.5, 1.0));
        assert_eq!((r2.start.pose.heading, r2.turn_rate), (std::f64::consts::FRAC_PI_2, None));
        assert_eq!(m.problem.tasks.tasks().len(), 1);
    }
}

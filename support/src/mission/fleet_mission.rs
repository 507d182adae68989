//! The fleet example's generated missions: a square world that grows with the robots
//! (about 5,000 m² each), two square obstacles per robot, robots at random starts and
//! [`TASKS_PER_ROBOT`] tasks per robot, in any order: `8 n` tasks for `n` robots. A
//! survey ([`Tasks::Survey`]): every robot with a camera and a drill, [`PER_ROBOT`]
//! objectives per robot to photograph and one in three to sample too. Point visits
//! ([`Tasks::PointVisits`]): robots all alike (so one travel-time matrix holds for all),
//! each task a `visit_at` of its own objective (reach it, serve it
//! [`SERVICE`](super::domain::SERVICE) seconds), the problem the routing solvers solve.

use anyhow::{Context, Result};
use geo_planner::generate::SplitMix64;
use geo_planner::{Backend, Pose, Robot, World};
use nalgebra::Point2;

use super::file::{MissionFile, MissionSpec, ObjectSpec};

/// Objectives per robot in a survey (a photograph each, a sample for one in three).
pub const PER_ROBOT: usize = 6;

/// Tasks per robot, in either kind of mission.
pub const TASKS_PER_ROBOT: usize = 8;

/// What the generated robots do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tasks {
    /// Photographs (3 to 8 m away, facing the objective) and soil samples.
    Survey,
    /// Point visits: reach the objective, serve it.
    PointVisits,
}

/// The robots of a point-visit mission: radius, m, and speed, m/s.
pub const VISITOR: (f64, f64) = (0.5, 1.0);

/// An axis-aligned square obstacle: centre and half side.
struct Square(Point2<f64>, f64);

impl Square {
    fn clear(&self, p: Point2<f64>, clearance: f64) -> bool {
        let d = self.1 + clearance;
        (p.x - self.0.x).abs() > d || (p.y - self.0.y).abs() > d
    }
}

/// Draws a point of the `side` x `side` world at least `clearance` from every square and
/// `apart` from every point drawn before; `None` after many tries (a crowded map).
fn free_point(
    rng: &mut SplitMix64,
    side: f64,
    squares: &[Square],
    taken: &[Point2<f64>],
    clearance: f64,
    apart: f64,
) -> Option<Point2<f64>> {
    (0..10_000).find_map(|_| {
        let p = Point2::new(rng.range(clearance, side - clearance), rng.range(clearance, side - clearance));
        let free =
            squares.iter().all(|s| s.clear(p, clearance)) && taken.iter().all(|q| (p - q).norm() >= apart);
        free.then_some(p)
    })
}

/// The survey mission file of `n` robots from `seed` (see the module's comment), as
/// TOML; an error when the map is too crowded to place a robot or an objective.
pub fn generated(n: usize, seed: u64) -> Result<String> {
    generated_with(n, seed, Tasks::Survey)
}

/// The mission file of `n` robots from `seed` doing `kind` tasks, as TOML; an error when
/// the map is too crowded to place a robot or an objective.
pub fn generated_with(n: usize, seed: u64, kind: Tasks) -> Result<String> {
    let mut rng = SplitMix64::new(seed.wrapping_mul(1_000_003).wrapping_add(n as u64));
    // About 5,000 m² per robot.
    let side = (5_000.0 * n as f64).sqrt() + 30.0;
    let mut squares = Vec::new();
    for _ in 0..2 * n {
        let c = Point2::new(rng.range(8.0, side - 8.0), rng.range(8.0, side - 8.0));
        squares.push(Square(c, rng.range(2.0, 5.0)));
    }
    let mut builder = World::builder(Point2::new(0.0, 0.0), Point2::new(side, side));
    for (i, s) in squares.iter().enumerate() {
        let h = nalgebra::Vector2::new(s.1, s.1);
        builder = builder.rectangle(format!("block{i}"), s.0 - h, s.0 + h);
    }
    // Points apart by more than two robots standing side by side, so that robots parked at
    // two of them do not touch.
    let mut taken = Vec::new();
    for i in 0..n {
        let p = free_point(&mut rng, side, &squares, &taken, 3.0, 8.0).context("no room for a robot")?;
        taken.push(p);
        let (radius, speed) = match kind {
            Tasks::PointVisits => VISITOR,
            Tasks::Survey if i % 2 == 0 => (0.6, 1.5),
            Tasks::Survey => (1.0, 1.0),
        };
        builder =
            builder.robot(Robot::new(format!("r{i}"), radius, speed, Pose::new(p, rng.range(-3.1, 3.1))));
    }
    let objectives = match kind {
        Tasks::Survey => PER_ROBOT * n,
        Tasks::PointVisits => TASKS_PER_ROBOT * n,
    };
    for i in 0..objectives {
        let p =
            free_point(&mut rng, side, &squares, &taken, 10.0, 8.0).context("no room for an objective")?;
        taken.push(p);
        builder = builder.objective(format!("o{i}"), p);
    }
    let world = builder.build().context("the generated world")?;
    let mut objects = Vec::new();
    let mut facts = Vec::new();
    let mut tasks = Vec::new();
    match kind {
        Tasks::Survey => {
            for i in 0..n {
                for (payload, fact) in [("camera", "has_camera"), ("drill", "has_drill")] {
                    objects.push(ObjectSpec { name: format!("{payload}{i}"), ty: payload.to_owned() });
                    facts.push(vec![fact.to_owned(), format!("r{i}"), format!("{payload}{i}")]);
                }
            }
            for i in 0..objectives {
                tasks.push(vec!["photo_at".to_owned(), format!("o{i}")]);
                if i % 3 == 0 {
                    tasks.push(vec!["sample_at".to_owned(), format!("o{i}")]);
                }
            }
        }
        Tasks::PointVisits => {
            facts.extend((0..n).map(|i| vec!["on_duty".to_owned(), format!("r{i}")]));
            tasks.extend((0..objectives).map(|i| vec!["visit_at".to_owned(), format!("o{i}")]));
        }
    }
    let file = MissionFile {
        name: format!("{n} generated robots"),
        planner: Backend::Visibility,
        world: world.spec().clone().into(),
        mission: MissionSpec { ordered: false, objects, facts, tasks, goals: Vec::new(), budget: None },
    };
    toml::to_string(&file).context("writing the generated mission as TOML")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::file;

    /// 6 photos per robot and a sample for objectives 0, 3, 6, ...: 6 n + 2 n = 8 n
    /// tasks; point visits: 8 n objectives, one visit each.
    #[test]
    fn n_robots_have_eight_n_tasks() {
        for n in [1, 2, 4] {
            for kind in [Tasks::Survey, Tasks::PointVisits] {
                let m = file::parse_from(&generated_with(n, 1, kind).unwrap(), "<generated>").unwrap();
                assert_eq!(m.world.robots().len(), n);
                assert_eq!(m.problem.tasks.tasks().len(), 8 * n, "{n} robots, {kind:?}");
                let places = m.world.places().len();
                assert_eq!(places, if kind == Tasks::Survey { 6 * n } else { 8 * n });
            }
        }
        assert_eq!(generated(2, 1).unwrap(), generated(2, 1).unwrap(), "seeded");
    }
}

//! The fleet example's generated missions: a square world that grows with the robots
//! (about 2,500 m² each), two square obstacles per robot, every robot with a camera and a
//! drill at a random start, [`PER_ROBOT`] objectives per robot to photograph and one in
//! three to sample too, in any order: `4 n` tasks for `n` robots.

use anyhow::{Context, Result};
use geo_planner::generate::SplitMix64;
use geo_planner::{Backend, Pose, Robot, World};
use nalgebra::Point2;

use super::file::{MissionFile, MissionSpec, ObjectSpec};

/// Objectives per robot.
pub const PER_ROBOT: usize = 3;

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

/// The mission file of `n` robots from `seed` (see the module's comment), as TOML; an
/// error when the map is too crowded to place a robot or an objective.
pub fn generated(n: usize, seed: u64) -> Result<String> {
    let mut rng = SplitMix64::new(seed.wrapping_mul(1_000_003).wrapping_add(n as u64));
    // About 2,500 m² per robot.
    let side = 50.0 * (n as f64).sqrt() + 30.0;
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
        let (radius, speed) = if i % 2 == 0 { (0.6, 1.5) } else { (1.0, 1.0) };
        builder =
            builder.robot(Robot::new(format!("r{i}"), radius, speed, Pose::new(p, rng.range(-3.1, 3.1))));
    }
    for i in 0..PER_ROBOT * n {
        let p =
            free_point(&mut rng, side, &squares, &taken, 10.0, 8.0).context("no room for an objective")?;
        taken.push(p);
        builder = builder.objective(format!("o{i}"), p);
    }
    let world = builder.build().context("the generated world")?;
    let mut objects = Vec::new();
    let mut facts = Vec::new();
    for i in 0..n {
        for (kind, fact) in [("camera", "has_camera"), ("drill", "has_drill")] {
            objects.push(ObjectSpec { name: format!("{kind}{i}"), ty: kind.to_owned() });
            facts.push(vec![fact.to_owned(), format!("r{i}"), format!("{kind}{i}")]);
        }
    }
    let mut tasks = Vec::new();
    for i in 0..PER_ROBOT * n {
        tasks.push(vec!["photo_at".to_owned(), format!("o{i}")]);
        if i % 3 == 0 {
            tasks.push(vec!["sample_at".to_owned(), format!("o{i}")]);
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

    /// 3 photos per robot and a sample for objectives 0, 3, 6, ...: 3 n + n = 4 n tasks.
    #[test]
    fn n_robots_have_four_n_tasks() {
        for n in [1, 2, 4] {
            let m = file::parse_from(&generated(n, 1).unwrap(), "<generated>").unwrap();
            assert_eq!(m.world.robots().len(), n);
            assert_eq!(m.problem.tasks.tasks().len(), 4 * n, "{n} robots");
        }
        assert_eq!(generated(2, 1).unwrap(), generated(2, 1).unwrap(), "seeded");
    }
}

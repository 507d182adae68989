//! Seeded oversubscribed rover missions: robots with a camera and a drill on a random
//! obstacle map, more photo and sample goals than their energy, the mission deadline and
//! the distance budget allow, written as mission files (so they go through the reader).

use anyhow::{Context, Result};
use geo_planner::generate::{SplitMix64, random_free_points, random_map};
use geo_planner::{Place, PlaceShape, Pose, Robot};
use nalgebra::Point2;

use super::file::{BudgetSpec, GoalSpec, MissionFile, MissionSpec, ObjectSpec};

/// The budgets are this share of what every goal would need (a rough tour): about half
/// the goals fit.
const SHARE: f64 = 0.5;

/// A mission file's text: `goals` goals for `robots` robots, from `seed`.
pub fn mission(seed: u64, goals: usize, robots: usize) -> Result<String> {
    let mut rng =
        SplitMix64::new(seed.wrapping_mul(0x9E37_79B9).wrapping_add(goals as u64 * 7 + robots as u64));
    let world = random_map(seed, 120 + 4 * goals);
    let mut spec = world.spec().clone();
    let free = random_free_points(&world, seed ^ 0xA5A5, goals + robots, 1.5);
    let (starts, sites) = free.split_at(robots.min(free.len()));
    spec.robots = starts
        .iter()
        .enumerate()
        .map(|(i, p)| Robot::new(format!("r{i}"), 0.3, 1.0, Pose::new(*p, 0.0)))
        .collect();
    spec.places = sites
        .iter()
        .enumerate()
        .map(|(j, p)| Place { name: format!("P{j}"), shape: PlaceShape::Point(*p), representative: None })
        .collect();
    let mut objects = Vec::new();
    let mut facts = Vec::new();
    for i in 0..starts.len() {
        for (ty, pred) in [("camera", "has_camera"), ("drill", "has_drill")] {
            let name = format!("{ty}{i}");
            facts.push(vec![pred.to_owned(), format!("r{i}"), name.clone()]);
            objects.push(ObjectSpec { name, ty: ty.to_owned() });
        }
    }
    // Each robot's wish list: its sites, a rough tour (nearest neighbour, straight lines).
    let mut lists: Vec<Vec<(usize, bool)>> = vec![Vec::new(); starts.len()];
    for j in 0..sites.len() {
        let r = (rng.next_u64() % starts.len().max(1) as u64) as usize;
        lists[r].push((j, rng.unit() < 0.3));
    }
    let mut goal_specs = Vec::new();
    let mut energy = std::collections::BTreeMap::new();
    let (mut total, mut longest) = (0.0, 0.0f64);
    for (r, list) in lists.iter().enumerate() {
        let tour = rough_tour(starts[r], list.iter().map(|&(j, _)| sites[j]).collect());
        let actions: f64 = list.iter().map(|&(_, sample)| if sample { 3.0 } else { 1.0 }).sum();
        total += tour;
        longest = longest.max(tour);
        energy.insert(format!("r{r}"), ((tour + actions) * SHARE * rng.range(0.8, 1.2)).round());
        for &(j, sample) in list {
            let task = format!("{} r{r} P{j}", if sample { "sample" } else { "photo" });
            let utility = (1 + rng.next_u64() % 9) as f64;
            let deadline = (rng.unit() < 0.25).then(|| (tour * rng.range(0.2, 0.8)).round());
            goal_specs.push(GoalSpec { task, utility, deadline });
        }
    }
    let file = MissionFile {
        name: format!("oversubscribed seed {seed}: {goals} goals, {robots} robots"),
        planner: geo_planner::Backend::Visibility,
        world: spec.into(),
        mission: MissionSpec {
            ordered: false,
            objects,
            facts,
            tasks: Vec::new(),
            goals: goal_specs,
            budget: Some(BudgetSpec {
                deadline: Some((longest * 1.5 * SHARE * 1.2).round()),
                distance: Some((total * SHARE * 1.1).round()),
                energy,
                energy_per_metre: 1.0,
            }),
        },
    };
    toml::to_string(&file).context("writing the generated mission as TOML")
}

/// A nearest-neighbour tour's length from `start` through `points`, straight lines.
fn rough_tour(start: Point2<f64>, mut points: Vec<Point2<f64>>) -> f64 {
    let mut at = start;
    let mut length = 0.0;
    while !points.is_empty() {
        let (k, d) = points
            .iter()
            .enumerate()
            .map(|(k, p)| (k, (p - at).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        length += d;
        at = points.swap_remove(k);
    }
    length
}

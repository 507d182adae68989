//! Generated multi-robot missions and disruption scenarios, seeded.

use htn::execute::{Event, Scenario};
use htn::geometric::Trajectory;
use htn::{Plan, Problem};
use nalgebra::Point2;

/// geo-planner's seeded generator, with an index draw.
pub struct Rng(geo_planner::generate::SplitMix64);

impl Rng {
    /// The generator of `seed`.
    pub fn new(seed: u64) -> Self {
        Self(geo_planner::generate::SplitMix64::new(seed))
    }
    /// A uniform draw in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        self.0.range(a, b)
    }
    /// A draw below `n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n.max(1) as u64) as usize
    }
}

/// A mission file's text of realistic size: a seeded map of about 200 to 400 obstacle
/// vertices (geo-planner's `random_map`), 4 to 8 rovers at free points, each with a
/// camera (every other one a drill, the first a side sensor), 14 to 25 objectives to
/// photograph (every other one to sample too: 22 to 39 tasks with the sweep of a zone).
pub fn mission(seed: u64) -> String {
    let mut rng = Rng::new(seed);
    let vertices = 200 + rng.below(201);
    let map = geo_planner::generate::random_map(seed, vertices);
    let b = map.bounds();
    let mut s = format!(
        "name = \"generated {seed}\"\n[world]\nbounds = {{ min = [{}, {}], max = [{}, {}] }}\n",
        b.min.x, b.min.y, b.max.x, b.max.y
    );
    for (i, o) in map.obstacles().iter().enumerate() {
        let vs: Vec<String> = o.vertices.iter().map(|v| format!("[{:.3}, {:.3}]", v.x, v.y)).collect();
        s += &format!("[[world.obstacles]]\nname = \"o{i}\"\nvertices = [{}]\n", vs.join(", "));
    }
    let robots = 4 + rng.below(5);
    let places = 14 + rng.below(12);
    // Free points far enough from the obstacles for a rover (radius 0.5 m) within a metre.
    let free = geo_planner::generate::random_free_points(&map, seed, robots + places + 1, 2.0);
    let mut objects = vec!["{ name = \"side\", type = \"side_sensor\" }".to_owned()];
    let mut facts = vec!["[\"has_side_sensor\", \"r0\", \"side\"]".to_owned()];
    for (i, p) in free.iter().take(robots).enumerate() {
        s += &format!(
            "[[world.robots]]\nname = \"r{i}\"\nradius = 0.5\nmax_speed = 2.0\nturn_rate = 1.0\nstart = {{ pose = {{ position = [{:.3}, {:.3}], heading = 0 }}, speed = 0 }}\n",
            p.x, p.y
        );
        objects.push(format!("{{ name = \"cam{i}\", type = \"camera\" }}"));
        facts.push(format!("[\"has_camera\", \"r{i}\", \"cam{i}\"]"));
        if i % 2 == 0 {
            objects.push(format!("{{ name = \"drill{i}\", type = \"drill\" }}"));
            facts.push(format!("[\"has_drill\", \"r{i}\", \"drill{i}\"]"));
        }
    }
    let mut tasks = Vec::new();
    for (i, p) in free.iter().skip(robots).take(places).enumerate() {
        s += &format!("[[world.places]]\nname = \"P{i}\"\nshape = {{ point = [{:.3}, {:.3}] }}\n", p.x, p.y);
        tasks.push(format!("[\"photo_at\", \"P{i}\"]"));
        if i % 2 == 0 {
            tasks.push(format!("[\"sample_at\", \"P{i}\"]"));
        }
    }
    // The zone in the middle of the map, its sweep planned last.
    let (cx, cy) = ((b.min.x + b.max.x) / 2.0, (b.min.y + b.max.y) / 2.0);
    s += &format!(
        "[[world.places]]\nname = \"Z\"\nshape = {{ zone = [[{}, {}], [{}, {}], [{}, {}], [{}, {}]] }}\n",
        cx - 3.0,
        cy - 2.0,
        cx + 3.0,
        cy - 2.0,
        cx + 3.0,
        cy + 2.0,
        cx - 3.0,
        cy + 2.0
    );
    tasks.push("[\"sweep_zone\", \"Z\"]".to_owned());
    s += &format!("[mission]\nobjects = [{}]\n", objects.join(", "));
    s += &format!("facts = [{}]\n", facts.join(", "));
    s += &format!("tasks = [{}]\n", tasks.join(", "));
    s
}

/// Whether a square of half side `h` at `c` stays clear of every place, robot pose and
/// the map's edge (so that the disruption blocks paths, not the goals themselves).
fn clear_of(c: Point2<f64>, h: f64, keep: &[Point2<f64>], bounds: (Point2<f64>, Point2<f64>)) -> bool {
    let inside = c.x - h > bounds.0.x + 3.0
        && c.y - h > bounds.0.y + 3.0
        && c.x + h < bounds.1.x - 3.0
        && c.y + h < bounds.1.y - 3.0;
    inside && keep.iter().all(|p| (p.x - c.x).abs() > h + 2.0 || (p.y - c.y).abs() > h + 2.0)
}

fn square(c: Point2<f64>, h: f64) -> Vec<[f64; 2]> {
    vec![[c.x - h, c.y - h], [c.x + h, c.y - h], [c.x + h, c.y + h], [c.x - h, c.y + h]]
}

/// An obstacle of half side `h` at `c` appearing at `t`.
fn rock(t: f64, name: String, c: Point2<f64>, h: f64) -> Event {
    Event::Obstacle { t, name, vertices: square(c, h) }
}

/// A disruption of `plan` (kind chosen by `seed`) that breaks requests: an obstacle
/// across a remaining trajectory, an obstacle on a photo's viewpoint, a closed zone over
/// a photographed target, a failed action; or, one time in six, a slower robot or a new
/// task. Obstacles keep clear of the robots' start poses and of sampled places (a sample
/// is taken within a metre: a rock there would make the mission impossible, not harder).
pub fn scenario(
    seed: u64,
    plan: &Plan<Trajectory>,
    problem: &Problem,
    world: &geo_planner::World,
) -> Scenario {
    let mut rng = Rng::new(seed);
    let objects = &problem.objects;
    // When each step starts on the schedule: the robots drive at once, so a step late in
    // the plan may start early.
    let starts: Vec<f64> = plan.steps.iter().map(|s| s.start).collect();
    // When the plan ends.
    let t = plan.steps.iter().map(|s| s.end).fold(0.0, f64::max);
    let place_of = |s: &htn::Step<Trajectory>| -> Option<Point2<f64>> {
        let name = objects.name(*s.args.get(1)?);
        world.places().iter().find(|p| p.name == name).map(|p| p.point())
    };
    // What an obstacle must leave free: start poses, every sampled place, the other
    // robots' planned stops.
    let mut keep: Vec<Point2<f64>> = world.robots().iter().map(|r| r.start.pose.position).collect();
    keep.extend(plan.steps.iter().filter(|s| s.name == "sample").filter_map(place_of));
    let b = world.bounds();
    let bounds = (b.min, b.max);
    let moving: Vec<usize> = (1..plan.steps.len())
        .filter(|&i| plan.steps[i].approach.as_ref().is_some_and(|a| a.path.points.len() >= 2))
        .collect();
    let photos: Vec<usize> = moving.iter().copied().filter(|&i| plan.steps[i].name == "photo").collect();
    // A stop another robot holds when the event happens must stay free too.
    let stops = |before: usize| -> Vec<Point2<f64>> {
        plan.steps[..before]
            .iter()
            .flat_map(|s| s.approach.iter().chain(&s.behaviour))
            .map(|m| m.path.end.pose.position)
            .chain(keep.iter().copied())
            .collect()
    };
    let kind = seed % 6;
    let mut event = None;
    for _ in 0..24 {
        event = match kind {
            0 | 1 if !moving.is_empty() => {
                // Across a remaining path, after the robot left its start, before it arrives.
                let i = moving[rng.below(moving.len())];
                let m = plan.steps[i].approach.as_ref().map(|a| a.path.points.clone()).unwrap_or_default();
                let k = rng.below(m.len() - 1);
                let c = m[k] + (m[k + 1] - m[k]) * rng.range(0.3, 0.7);
                let h = rng.range(1.0, 2.0);
                let clear = stops(i);
                let ok = clear_of(c, h, &clear, bounds)
                    && (m[k] - c).norm() > h + 2.0
                    && (m[k + 1] - c).norm() > h + 2.0;
                ok.then(|| rock(starts[i] * rng.range(0.5, 0.95), format!("rock {seed}"), c, h))
            }
            2 if !photos.is_empty() => {
                // On the viewpoint a photo was to be taken from.
                let i = photos[rng.below(photos.len())];
                let a = plan.steps[i].approach.as_ref().map(|a| a.path.end.pose.position);
                let (Some(c), Some(target)) = (a, place_of(&plan.steps[i])) else { continue };
                let h = rng.range(0.6, 1.2);
                let ok = clear_of(c, h, &stops(i), bounds) && (target - c).norm() > h + 1.5;
                ok.then(|| rock(starts[i] * rng.range(0.5, 0.95), format!("boulder {seed}"), c, h))
            }
            3 if !photos.is_empty() => {
                // A zone closed over a photographed target: its viewpoints 3 to 8 m away
                // stay, the nearer ones go.
                let i = photos[rng.below(photos.len())];
                let Some(c) = place_of(&plan.steps[i]) else { continue };
                let h = rng.range(1.5, 2.5);
                let ok = clear_of(c, h, &stops(i), bounds);
                ok.then(|| Event::Forbid {
                    t: starts[i] * rng.range(0.5, 0.95),
                    name: format!("closed {seed}"),
                    vertices: square(c, h),
                })
            }
            4 if !plan.steps.is_empty() => {
                let s = &plan.steps[rng.below(plan.steps.len())];
                Some(Event::Fail { action: s.display(objects).to_string(), effects: rng.below(2) == 1 })
            }
            _ if seed % 12 == 5 => {
                let r = &world.robots()[rng.below(world.robots().len())];
                Some(Event::Delay {
                    t: rng.range(0.0, t.max(1.0) * 0.8),
                    robot: r.name.clone(),
                    factor: rng.range(1.5, 3.0),
                })
            }
            _ => {
                let places: Vec<&str> = world
                    .places()
                    .iter()
                    .filter(|p| matches!(p.shape, geo_planner::PlaceShape::Point(_)))
                    .map(|p| p.name.as_str())
                    .collect();
                let p = places[rng.below(places.len())];
                Some(Event::Goal {
                    t: rng.range(0.0, t.max(1.0) * 0.8),
                    task: vec!["sample_at".to_owned(), p.to_owned()],
                    utility: None,
                })
            }
        };
        if event.is_some() {
            break;
        }
    }
    let event = event.unwrap_or_else(|| Event::Delay {
        t: t * 0.3,
        robot: world.robots()[0].name.clone(),
        factor: 2.0,
    });
    Scenario { name: format!("#{seed} {}", event.describe()), events: vec![event] }
}

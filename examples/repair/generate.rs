//! Generated multi-robot missions and disruption scenarios, seeded.

use htn::execute::{Event, Scenario};
use htn::geometric::Trajectory;
use htn::{Plan, Problem};
use nalgebra::Point2;

/// geo-planner's seeded generator, with an index draw.
pub struct Rng(geo_planner::generate::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(geo_planner::generate::SplitMix64::new(seed))
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        self.0.range(a, b)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n.max(1) as u64) as usize
    }
}

/// A mission file's text: three rovers (camera, drill, side sensor, one of each and a
/// spare camera), a few boxes, objectives and a zone.
pub fn mission(seed: u64) -> String {
    let mut rng = Rng::new(seed);
    let mut s =
        format!("name = \"generated {seed}\"\n[world]\nbounds = {{ min = [0, 0], max = [120, 80] }}\n");
    let boxes = [(30.0, 15.0), (60.0, 45.0), (90.0, 20.0), (45.0, 60.0)];
    for (i, (x, y)) in boxes.iter().enumerate() {
        let (w, h) = (rng.range(4.0, 9.0), rng.range(4.0, 9.0));
        s += &format!(
            "[[world.obstacles]]\nname = \"box{i}\"\nvertices = [[{x}, {y}], [{}, {y}], [{}, {}], [{x}, {}]]\n",
            x + w,
            x + w,
            y + h,
            y + h
        );
    }
    for (i, (x, y)) in [(8.0, 8.0), (8.0, 70.0), (110.0, 40.0)].iter().enumerate() {
        s += &format!(
            "[[world.robots]]\nname = \"r{i}\"\nradius = 1.0\nmax_speed = 2.0\nturn_rate = 1.0\nstart = {{ pose = {{ position = [{x}, {y}], heading = 0 }}, speed = 0 }}\n"
        );
    }
    let spots = [(20.0, 40.0), (50.0, 10.0), (75.0, 65.0), (100.0, 10.0), (80.0, 40.0), (20.0, 60.0)];
    let n = 3 + rng.below(3);
    let mut tasks = Vec::new();
    for (i, (x, y)) in spots.iter().take(n).enumerate() {
        let (x, y) = (x + rng.range(-3.0, 3.0), y + rng.range(-3.0, 3.0));
        s += &format!("[[world.places]]\nname = \"P{i}\"\nshape = {{ point = [{x:.1}, {y:.1}] }}\n");
        tasks.push(format!("[\"photo_at\", \"P{i}\"]"));
        if i % 2 == 0 {
            tasks.push(format!("[\"sample_at\", \"P{i}\"]"));
        }
    }
    s += "[[world.places]]\nname = \"Z\"\nshape = { zone = [[50, 28], [62, 28], [62, 36], [50, 36]] }\n";
    tasks.push("[\"sweep_zone\", \"Z\"]".to_owned());
    s += "[mission]\nobjects = [{ name = \"cam0\", type = \"camera\" }, { name = \"cam1\", type = \"camera\" }, \
          { name = \"drill\", type = \"drill\" }, { name = \"side\", type = \"side_sensor\" }]\n";
    s += "facts = [[\"has_camera\", \"r0\", \"cam0\"], [\"has_camera\", \"r1\", \"cam1\"], \
          [\"has_drill\", \"r2\", \"drill\"], [\"has_side_sensor\", \"r1\", \"side\"], [\"has_drill\", \"r0\", \"drill\"]]\n";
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
    inside && keep.iter().all(|p| (p.x - c.x).abs() > h + 4.0 || (p.y - c.y).abs() > h + 4.0)
}

fn square(c: Point2<f64>, h: f64) -> Vec<[f64; 2]> {
    vec![[c.x - h, c.y - h], [c.x + h, c.y - h], [c.x + h, c.y + h], [c.x - h, c.y + h]]
}

/// A disruption of `plan` (kind chosen by `seed`): an obstacle or a closed zone on a
/// remaining path, a slower robot, a failed action, or a new task.
pub fn scenario(
    seed: u64,
    plan: &Plan<Trajectory>,
    problem: &Problem,
    world: &geo_planner::World,
) -> Scenario {
    let mut rng = Rng::new(seed);
    let objects = &problem.objects;
    let mut starts = Vec::new();
    let mut t = 0.0;
    for s in &plan.steps {
        starts.push(t);
        t += s.duration();
    }
    let mut keep: Vec<Point2<f64>> = world.robots().iter().map(|r| r.start.pose.position).collect();
    keep.extend(world.places().iter().map(|p| p.point()));
    let b = world.bounds();
    let bounds = (b.min, b.max);
    let moving: Vec<usize> = (0..plan.steps.len())
        .filter(|&i| plan.steps[i].approach.as_ref().is_some_and(|a| a.path.points.len() >= 2))
        .collect();
    let kind = seed % 5;
    let event = match kind {
        0 | 1 if !moving.is_empty() => {
            // On the path of a step: after the robot passed its start, before it arrives.
            let i = moving[rng.below(moving.len())];
            let m = plan.steps[i].approach.as_ref().map(|a| a.path.points.clone()).unwrap_or_default();
            let mut ends: Vec<Point2<f64>> = m.clone();
            ends.extend(keep.iter().copied());
            let k = rng.below(m.len() - 1);
            let f = rng.range(0.3, 0.7);
            let c = m[k] + (m[k + 1] - m[k]) * f;
            let h = rng.range(1.5, 3.0);
            let at = starts[i] * rng.range(0.2, 0.9);
            let ok = clear_of(c, h, &keep, bounds)
                && (m[k] - c).norm() > h + 3.0
                && (m[k + 1] - c).norm() > h + 3.0;
            if !ok {
                Event::Delay { t: at, robot: world.robots()[0].name.clone(), factor: 2.0 }
            } else if kind == 0 {
                Event::Obstacle { t: at, name: format!("rock {seed}"), vertices: square(c, h) }
            } else {
                Event::Forbid { t: at, name: format!("closed {seed}"), vertices: square(c, h) }
            }
        }
        2 => {
            let r = &world.robots()[rng.below(world.robots().len())];
            Event::Delay {
                t: rng.range(0.0, t.max(1.0) * 0.8),
                robot: r.name.clone(),
                factor: rng.range(1.5, 3.0),
            }
        }
        3 if !plan.steps.is_empty() => {
            let s = &plan.steps[rng.below(plan.steps.len())];
            Event::Fail { action: s.display(objects).to_string(), effects: rng.below(2) == 1 }
        }
        _ => {
            let places: Vec<&str> = world
                .places()
                .iter()
                .filter(|p| matches!(p.shape, geo_planner::PlaceShape::Point(_)))
                .map(|p| p.name.as_str())
                .collect();
            let p = places[rng.below(places.len())];
            Event::Goal {
                t: rng.range(0.0, t.max(1.0) * 0.8),
                task: vec!["sample_at".to_owned(), p.to_owned()],
            }
        }
    };
    Scenario { name: format!("#{seed} {}", event.describe()), events: vec![event] }
}

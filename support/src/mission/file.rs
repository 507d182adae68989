//! Mission files: the map and the mission (objects, facts, tasks) in TOML, so a user
//! changes the mission without recompiling; the domain stays compiled Rust.

use std::path::Path;

use anyhow::{Context, Result, bail};
use geo_planner::occupancy::{OccupancyMap, OccupancyOptions};
use geo_planner::{Backend, Bounds, Obstacle, Place, PlaceShape, Robot, World, WorldSpec};
use htn::{Network, Problem, ProblemBuilder};
use serde::{Deserialize, Serialize};

use super::domain::{DOMAIN, Objective, Rover, SCHEMA, Zone};

/// A mission file: `name`, the path `planner`, a `[world]` (the `geo-planner` map:
/// bounds, obstacles, robots, places, optionally on an occupancy grid) and a `[mission]`.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MissionFile {
    /// The mission's name.
    pub name: String,
    /// `"navmesh"`, `"visibility"` or `"auto"` (the default: by the map's size).
    #[serde(default)]
    pub planner: Backend,
    /// The map.
    pub world: WorldSection,
    /// What to do.
    pub mission: MissionSpec,
}

/// The `[world]` of a mission file: a [`WorldSpec`] whose obstacles may come from a ROS
/// map_server map (`occupancy`), with `obstacles` added on top (pallets, no-go areas).
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSection {
    /// A map_server YAML file, relative to the mission file; its blocked cells become
    /// obstacles `map0`, `map1`, ...
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub occupancy: Option<toml::Spanned<String>>,
    /// Map bounds (default: the occupancy map's extent; required without a map).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<Bounds>,
    /// Obstacles (beside the map's).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Robots.
    #[serde(default)]
    pub robots: Vec<Robot>,
    /// Places.
    #[serde(default)]
    pub places: Vec<Place>,
}

impl From<WorldSpec> for WorldSection {
    fn from(w: WorldSpec) -> Self {
        Self {
            occupancy: None,
            bounds: Some(w.bounds),
            obstacles: w.obstacles,
            robots: w.robots,
            places: w.places,
        }
    }
}

/// The symbolic part of a mission.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MissionSpec {
    /// Whether the tasks must be done in the order given (default: any order).
    #[serde(default)]
    pub ordered: bool,
    /// Objects beyond the world's robots and places: `{ name = "cam", type = "camera" }`.
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    /// Initial facts: `["has_camera", "r1", "cam"]`.
    #[serde(default)]
    pub facts: Vec<Vec<String>>,
    /// Tasks: `["photo_at", "A"]` (may be empty when the mission has `goals`).
    #[serde(default)]
    pub tasks: Vec<Vec<String>>,
    /// Goals to choose among, each with a utility (goal selection, `htn::selection`):
    /// `[[mission.goals]]` with `task = "photo r1 B"`, `utility = 5`, `deadline = 300`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub goals: Vec<GoalSpec>,
    /// The budgets the goals compete for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<BudgetSpec>,
}

/// A goal of a mission: a task worth `utility`, by `deadline` seconds if given.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GoalSpec {
    /// The task and its arguments, separated by spaces: `"photo r1 B"`.
    pub task: String,
    /// What it is worth (>= 0).
    pub utility: f64,
    /// When it must be done, seconds from the start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deadline: Option<f64>,
}

/// `[mission.budget]`: what the goals compete for.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BudgetSpec {
    /// When the whole mission must end, seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deadline: Option<f64>,
    /// Metres all robots may drive in total.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance: Option<f64>,
    /// Each robot's charge, the `energy` fluent: `energy = { r1 = 120 }`.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub energy: std::collections::BTreeMap<String, f64>,
    /// Energy a metre of motion spends (photos spend 1, samples 3).
    #[serde(default)]
    pub energy_per_metre: f64,
}

/// An object of the mission.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Its name.
    pub name: String,
    /// Its type (`camera`, `drill`, `side_sensor`, ...).
    #[serde(rename = "type")]
    pub ty: String,
}

/// A loaded mission: the problem and the world, named alike.
pub struct Mission {
    /// The mission's name.
    pub name: String,
    /// The task problem: robots and places from the world, then the mission's objects.
    pub problem: Problem,
    /// The map.
    pub world: World,
    /// The occupancy map the world was made from, if any (the picture's background).
    pub occupancy: Option<OccupancyMap>,
    /// The path planner the mission asks for.
    pub backend: Backend,
    /// The goals to choose among (`[[mission.goals]]`), if any.
    pub goals: Vec<htn::selection::Goal>,
    /// Their budgets (`[mission.budget]`).
    pub budgets: htn::selection::Budgets,
}

impl Mission {
    /// The path planner of the mission: its map, with the planner it asks for.
    pub fn geo_planner(&self) -> geo_planner::GeoPlanner {
        let config = geo_planner::PlannerConfig { backend: self.backend, ..Default::default() };
        geo_planner::GeoPlanner::with_config(self.world.clone(), config)
    }
}

/// Reads and checks a mission file.
pub fn load(path: &Path) -> Result<Mission> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    parse_from(&text, &path.display().to_string())
}

/// Parses and checks a mission file's text (messages name it `<mission>`).
pub fn parse(text: &str) -> Result<Mission> {
    parse_from(text, "<mission>")
}

/// `origin:line:col` of a byte offset of `text` (columns count characters, as editors do).
fn position(origin: &str, text: &str, offset: usize) -> String {
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("{origin}:{line}:{column}")
}

/// `known` as `` `a`, `b`, `c` `` with a did-you-mean for `name` when one is close.
fn known_list<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> String {
    let list: Vec<String> = known.into_iter().map(|k| format!("`{k}`")).collect();
    let list = list.join(", ");
    // The hint reads serde's wording; the list is written in it.
    let hint = geo_planner::hint::did_you_mean(&format!("unknown variant `{name}`, expected {list}"));
    match hint {
        Some(h) => format!("{list}; {h}"),
        None => list,
    }
}

/// Parses and checks a mission file's text; `origin` (the file's path) starts every
/// message that has a position.
pub fn parse_from(text: &str, origin: &str) -> Result<Mission> {
    // A BOM is what some editors write first; it is no key.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let file: MissionFile = toml::from_str(text).map_err(|e| {
        let at = e.span().map(|s| format!("{}: ", position(origin, text, s.start))).unwrap_or_default();
        anyhow::anyhow!("{at}{}", geo_planner::hint::toml_message(&e))
    })?;
    let in_file = || format!("in mission file {origin}");
    let dir = Path::new(origin).parent().unwrap_or(Path::new(""));
    let (spec, occupancy) = world_spec(file.world, dir, |at| position(origin, text, at))?;
    let world = World::new(spec).context("in [world]").with_context(in_file)?;
    let mut mission = build(&file.mission, file.name, world).with_context(in_file)?;
    mission.occupancy = occupancy;
    mission.backend = file.planner;
    Ok(mission)
}

/// The world of a `[world]` section: the occupancy map read (relative to `dir`) and
/// turned into obstacles, then the section's own; `at` gives a byte offset's position.
fn world_spec(
    w: WorldSection,
    dir: &Path,
    at: impl Fn(usize) -> String,
) -> Result<(WorldSpec, Option<OccupancyMap>)> {
    let map = match &w.occupancy {
        None => None,
        Some(name) => {
            let path = dir.join(name.get_ref());
            let map = OccupancyMap::load(&path).map_err(|e| {
                let shown = if path.exists() { String::new() } else { " (no such file)".to_owned() };
                anyhow::anyhow!(
                    "{}: [world] occupancy `{}`, read as {}{shown}: {e}; the path is relative to the mission file",
                    at(name.span().start),
                    name.get_ref(),
                    path.display()
                )
            })?;
            Some(map)
        }
    };
    let bounds = match (w.bounds, &map) {
        (Some(b), _) => b,
        (None, Some(m)) => m.bounds(),
        (None, None) => {
            bail!(
                "[world] has no `bounds`: give `bounds = {{ min = [x, y], max = [x, y] }}` or an `occupancy` map"
            )
        }
    };
    let mut obstacles = Vec::new();
    if let Some(m) = &map {
        let (outlines, _) = m.outlines(&OccupancyOptions::default());
        obstacles.extend(
            outlines
                .into_iter()
                .enumerate()
                .map(|(i, v)| Obstacle { name: Some(format!("map{i}")), vertices: v }),
        );
    }
    obstacles.extend(w.obstacles);
    Ok((WorldSpec { bounds, obstacles, robots: w.robots, places: w.places }, map))
}

/// The problem of a parsed mission, checked against the domain and the map.
fn build(spec: &MissionSpec, name: String, world: World) -> Result<Mission> {
    let mut b = ProblemBuilder::new(&SCHEMA)?;
    for robot in world.robots() {
        b.add_object::<Rover>(&robot.name).with_context(|| format!("robot `{}`", robot.name))?;
    }
    for place in world.places() {
        let added = match place.shape {
            PlaceShape::Point(_) => b.add_object::<Objective>(&place.name).map(drop),
            PlaceShape::Zone(_) => b.add_object::<Zone>(&place.name).map(drop),
        };
        added.with_context(|| format!("place `{}`", place.name))?;
    }
    for o in &spec.objects {
        b.object_named(&o.name, &o.ty).with_context(|| format!("[mission] object `{}`", o.name))?;
    }
    let objects: Vec<String> = world
        .robots()
        .iter()
        .map(|r| r.name.clone())
        .chain(world.places().iter().map(|p| p.name.clone()))
        .chain(spec.objects.iter().map(|o| o.name.clone()))
        .collect();
    // An unknown name says which names the mission has.
    let sym = |b: &ProblemBuilder, a: &str| {
        b.sym(a).map_err(|e| {
            anyhow::anyhow!(
                "{e}: the mission has {} (robots and places of [world], then [mission] objects); fix the name or add the object",
                known_list(a, objects.iter().map(String::as_str))
            )
        })
    };
    for (i, fact) in spec.facts.iter().enumerate() {
        let Some((pred, args)) = fact.split_first() else {
            bail!("[mission] fact {} is empty: write it as [\"predicate\", \"object\", ...]", i + 1)
        };
        let context = || format!("[mission] fact {} `({})`", i + 1, fact.join(" "));
        for a in args {
            sym(&b, a).with_context(context)?;
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        b.fact_named(pred, &args).with_context(context)?;
    }
    // A task of the domain, its arguments named as the mission names them.
    let make = |b: &ProblemBuilder, name: &str, args: &[&str]| -> Result<htn::Task> {
        let def = DOMAIN.task(name).ok_or_else(|| {
            anyhow::anyhow!(
                "unknown task `{name}`; the domain has: {}",
                known_list(name, DOMAIN.tasks.iter().map(|t| t.name))
            )
        })?;
        let syms = args.iter().map(|a| sym(b, a)).collect::<Result<Vec<_>>>()?;
        Ok(b.make_task(def, &syms)?)
    };
    let mut tasks = Vec::new();
    for (i, task) in spec.tasks.iter().enumerate() {
        let Some((name, args)) = task.split_first() else {
            bail!("[mission] task {} is empty: write it as [\"task\", \"object\", ...]", i + 1)
        };
        let context = || format!("[mission] task {} `({})`", i + 1, task.join(" "));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        tasks.push(Network::Task(make(&b, name, &args).with_context(context)?));
    }
    if spec.tasks.is_empty() && spec.goals.is_empty() {
        bail!(
            "[mission] has no `tasks` and no `goals`: give `tasks = [[\"photo_at\", \"A\"], ...]` or `[[mission.goals]]`"
        );
    }
    let mut goals = Vec::new();
    for (i, goal) in spec.goals.iter().enumerate() {
        let context = || format!("[mission] goal {} `({})`", i + 1, goal.task);
        let words: Vec<&str> = goal.task.split_whitespace().collect();
        let Some((name, args)) = words.split_first() else {
            bail!("[mission] goal {} has an empty task: write it as task = \"photo r1 B\"", i + 1)
        };
        let task = make(&b, name, args).with_context(context)?;
        if !(goal.utility.is_finite() && goal.utility >= 0.0) {
            bail!("{}: utility = {} is not a number >= 0", context(), goal.utility);
        }
        if let Some(d) = goal.deadline.filter(|d| d.is_nan() || *d < 0.0) {
            bail!("{}: deadline = {d} is not a number of seconds >= 0", context());
        }
        goals.push(htn::selection::Goal { task, utility: goal.utility, deadline: goal.deadline });
    }
    let budgets = budgets(spec.budget.as_ref(), &mut b, &world)?;
    check_reach(spec, &world)?;
    b.network(if spec.ordered { Network::Ordered(tasks) } else { Network::Unordered(tasks) })?;
    Ok(Mission { name, problem: b.build(), world, occupancy: None, backend: Backend::Auto, goals, budgets })
}

/// The budgets of `[mission.budget]`; each robot's `energy` sets its fluent.
fn budgets(
    spec: Option<&BudgetSpec>,
    b: &mut ProblemBuilder,
    world: &World,
) -> Result<htn::selection::Budgets> {
    let Some(spec) = spec else { return Ok(htn::selection::Budgets::default()) };
    let named = [
        ("deadline", spec.deadline),
        ("distance", spec.distance),
        ("energy_per_metre", Some(spec.energy_per_metre)),
    ];
    for (key, value) in named {
        if let Some(v) = value.filter(|v| !v.is_finite() || *v < 0.0) {
            bail!("[mission.budget] {key} = {v} is not a number >= 0");
        }
    }
    let fluent = <super::domain::energy as htn::Fluent>::ID;
    for (robot, &charge) in &spec.energy {
        let Some(r) = world.robot(robot) else {
            bail!(
                "[mission.budget] energy of `{robot}`: no such robot; the robots are {}",
                known_list(robot, world.robots().iter().map(|r| r.name.as_str()))
            )
        };
        if !charge.is_finite() || charge < 0.0 {
            bail!("[mission.budget] energy of `{robot}` = {charge} is not a number >= 0");
        }
        let s = b.sym(&r.name)?;
        b.value(fluent, &[s], charge);
    }
    let energy = (!spec.energy.is_empty())
        .then_some(htn::selection::Energy { fluent, per_metre: spec.energy_per_metre });
    Ok(htn::selection::Budgets { deadline: spec.deadline, distance: spec.distance, energy })
}

/// What a task of the domain needs to be possible at all: the task, the fact that
/// makes it done already, the payload fact some robot must have (and the payload in
/// words), and the largest distance from its target at which its operator can work.
/// Mirrors the operators of `domain.rs` (photo 3 to 8 m, sample within 1 m, sweep 10 to
/// 20 m).
const NEEDS: [(&str, Option<&str>, &str, &str, f64); 3] = [
    ("photo_at", Some("photographed"), "has_camera", "a camera", 8.0),
    ("sample_at", Some("sampled"), "has_drill", "a drill", 1.0),
    ("sweep_zone", None, "has_side_sensor", "a side sensor", 20.0),
];

/// Fast failure before any search: a task that no equipped robot can do, or whose
/// target lies so deep inside an obstacle that no pose near enough is free, is refused
/// with the task and the reason. Cheap and sound: it refuses only what no plan can do.
fn check_reach(spec: &MissionSpec, world: &World) -> Result<()> {
    for (i, task) in spec.tasks.iter().enumerate() {
        let Some((name, args)) = task.split_first() else { continue };
        let Some(&(_, done, needs, payload, reach)) = NEEDS.iter().find(|n| n.0 == name) else { continue };
        let Some(target) = args.first() else { continue };
        let what = || format!("[mission] task {} `({})` cannot be done", i + 1, task.join(" "));
        let fact_is = |pred: &str, f: &[String]| f.first().is_some_and(|p| p == pred);
        if done.is_some_and(|d| spec.facts.iter().any(|f| fact_is(d, f) && f.get(1) == Some(target))) {
            continue;
        }
        let equipped = spec
            .facts
            .iter()
            .any(|f| fact_is(needs, f) && f.get(1).is_some_and(|r| world.robot(r).is_some()));
        if !equipped {
            bail!(
                "{}: no robot has {payload}; add a fact [\"{needs}\", \"ROBOT\", \"PAYLOAD\"] to [mission] facts",
                what()
            );
        }
        let Some(place) = world.place(target) else { continue };
        let p = place.point();
        for (k, obstacle) in world.obstacles().iter().enumerate() {
            let depth = depth_inside(&p, &obstacle.vertices);
            if depth > reach {
                let which = obstacle
                    .name
                    .as_ref()
                    .map_or_else(|| format!("obstacles[{k}]"), |n| format!("obstacle `{n}`"));
                bail!(
                    "{}: `{target}` at ({}, {}) lies {:.1} m inside {which}, and the robot must come within {reach} m of it; move the place or the obstacle",
                    what(),
                    p.x,
                    p.y,
                    depth
                );
            }
        }
    }
    Ok(())
}

/// How far `p` lies inside the polygon `ring` (its distance to the boundary), or 0 when
/// it lies outside.
fn depth_inside(p: &nalgebra::Point2<f64>, ring: &[nalgebra::Point2<f64>]) -> f64 {
    let n = ring.len();
    let mut inside = false;
    let mut nearest = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
        let ab = b - a;
        let t = if ab.norm_squared() > 0.0 {
            ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        nearest = nearest.min((p - (a + ab * t)).norm());
    }
    if inside { nearest } else { 0.0 }
}

/// The stress mission of the limits, as a mission file's text: `n` random squares
/// (`geo_planner::generate::random_squares`, seed 1), robot `r0` with a camera, and a
/// photo of a free point in the far corner, so the robot must cross the whole field.
pub fn generated_squares(n: usize) -> Result<String> {
    let world = geo_planner::generate::random_squares(1, n);
    let mut spec = world.spec().clone();
    let far = spec.bounds.max - nalgebra::Vector2::new(3.0, 3.0);
    // The far corner, or the free point nearest it, keeps the photo possible.
    let target = geo_planner::generate::random_free_points(&world, 7, 200, 1.0)
        .into_iter()
        .min_by(|a, b| (a - far).norm().total_cmp(&(b - far).norm()))
        .unwrap_or(far);
    spec.places.push(geo_planner::Place {
        name: "far".to_owned(),
        shape: PlaceShape::Point(target),
        representative: None,
    });
    let file = MissionFile {
        name: format!("{n} random squares"),
        planner: Backend::Auto,
        world: spec.into(),
        mission: MissionSpec {
            ordered: true,
            objects: vec![ObjectSpec { name: "cam".to_owned(), ty: "camera".to_owned() }],
            facts: vec![vec!["has_camera".to_owned(), "r0".to_owned(), "cam".to_owned()]],
            tasks: vec![vec!["photo_at".to_owned(), "far".to_owned()]],
            goals: Vec::new(),
            budget: None,
        },
    };
    toml::to_string(&file).context("writing the generated mission as TOML")
}

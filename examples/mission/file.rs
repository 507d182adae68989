//! Mission files: the map and the mission (objects, facts, tasks) in TOML, so a user
//! changes the mission without recompiling; the domain stays compiled Rust.
#![allow(dead_code)]

use std::path::Path;

use anyhow::{Context, Result, bail};
use geo_planner::{PlaceShape, World, WorldSpec};
use htn::{Network, Problem, ProblemBuilder};
use serde::Deserialize;

use super::domain::{DOMAIN, Objective, Rover, SCHEMA, Zone};

/// A mission file: `name`, a `[world]` (the `geo-planner` map: bounds, obstacles,
/// robots, places) and a `[mission]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionFile {
    /// The mission's name.
    pub name: String,
    /// The map.
    pub world: WorldSpec,
    /// What to do.
    pub mission: MissionSpec,
}

/// The symbolic part of a mission.
#[derive(Debug, Deserialize)]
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
    /// Tasks: `["photo_at", "A"]`.
    pub tasks: Vec<Vec<String>>,
}

/// An object of the mission.
#[derive(Debug, Deserialize)]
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
}

/// Reads and checks a mission file.
pub fn load(path: &Path) -> Result<Mission> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    parse(&text).with_context(|| format!("in mission file {}", path.display()))
}

/// Parses and checks a mission file's text.
pub fn parse(text: &str) -> Result<Mission> {
    let file: MissionFile = toml::from_str(text)?;
    let world = World::new(file.world).context("in [world]")?;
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
    for o in &file.mission.objects {
        b.object_named(&o.name, &o.ty).with_context(|| format!("[mission] object `{}`", o.name))?;
    }
    for (i, fact) in file.mission.facts.iter().enumerate() {
        let Some((pred, args)) = fact.split_first() else { bail!("[mission] fact {} is empty", i + 1) };
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        b.fact_named(pred, &args)
            .with_context(|| format!("[mission] fact {} `({})`", i + 1, fact.join(" ")))?;
    }
    let mut tasks = Vec::new();
    for (i, task) in file.mission.tasks.iter().enumerate() {
        let Some((name, args)) = task.split_first() else { bail!("[mission] task {} is empty", i + 1) };
        let context = || format!("[mission] task {} `({})`", i + 1, task.join(" "));
        let def = DOMAIN
            .task(name)
            .ok_or_else(|| {
                let known: Vec<&str> = DOMAIN.tasks.iter().map(|t| t.name).collect();
                anyhow::anyhow!("unknown task `{name}`; the domain has: {}", known.join(", "))
            })
            .with_context(context)?;
        let syms = args.iter().map(|a| b.sym(a)).collect::<Result<Vec<_>, _>>().with_context(context)?;
        tasks.push(Network::Task(b.make_task(def, &syms).with_context(context)?));
    }
    b.network(if file.mission.ordered { Network::Ordered(tasks) } else { Network::Unordered(tasks) })?;
    Ok(Mission { name: file.name, problem: b.build(), world })
}

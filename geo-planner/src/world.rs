//! The 2-D world: bounds, polygonal obstacles, disk robots and named places; built in
//! code with [`WorldBuilder`] or loaded from JSON/TOML, always validated.

use crate::cspace::CSpace;
use crate::error::WorldError;
use crate::polygon::validate_ring;
use crate::vehicle::{VehicleKind, VehicleModel};
use nalgebra::{Isometry2, Point2, Vector2};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// An axis-aligned rectangle the robots must stay in (their whole disk).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower-left corner.
    pub min: Point2<f64>,
    /// Upper-right corner.
    pub max: Point2<f64>,
}

impl Bounds {
    /// Builds bounds from two corners.
    pub fn new(min: Point2<f64>, max: Point2<f64>) -> Self {
        Self { min, max }
    }

    /// Is `p` inside the bounds shrunk by `margin` (closed)?
    pub fn contains(&self, p: &Point2<f64>, margin: f64) -> bool {
        p.x >= self.min.x + margin
            && p.x <= self.max.x - margin
            && p.y >= self.min.y + margin
            && p.y <= self.max.y - margin
    }

    /// Width and height.
    pub fn extent(&self) -> Vector2<f64> {
        self.max - self.min
    }
}

/// A planar pose: position and heading (radians, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Position of the robot's centre.
    pub position: Point2<f64>,
    /// Heading in radians, counter-clockwise from the +x axis.
    pub heading: f64,
}

impl Pose {
    /// Builds a pose.
    pub fn new(position: Point2<f64>, heading: f64) -> Self {
        Self { position, heading }
    }

    /// The pose as a nalgebra isometry.
    pub fn to_isometry(&self) -> Isometry2<f64> {
        Isometry2::new(self.position.coords, self.heading)
    }
}

impl From<Isometry2<f64>> for Pose {
    fn from(iso: Isometry2<f64>) -> Self {
        Pose { position: Point2::from(iso.translation.vector), heading: iso.rotation.angle() }
    }
}

impl From<Pose> for Isometry2<f64> {
    fn from(p: Pose) -> Self {
        p.to_isometry()
    }
}

/// The dynamic state of a robot: pose and scalar speed (m/s, along the heading).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotState {
    /// Pose.
    pub pose: Pose,
    /// Speed along the heading.
    #[serde(default)]
    pub speed: f64,
}

impl RobotState {
    /// A state at rest at `position` with `heading`.
    pub fn at(position: Point2<f64>, heading: f64) -> Self {
        Self { pose: Pose::new(position, heading), speed: 0.0 }
    }
}

/// A disk robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Unique name.
    pub name: String,
    /// Disk radius (m), > 0. Obstacles are inflated by it.
    pub radius: f64,
    /// Maximum speed (m/s), > 0. Paths are driven at this speed.
    pub max_speed: f64,
    /// Turn-in-place rate (rad/s), > 0; `None`: turning is instantaneous.
    #[serde(default)]
    pub turn_rate: Option<f64>,
    /// Initial state.
    pub start: RobotState,
    /// Vehicle model; left out, it follows from `min_turn_radius` and `reverse`
    /// (holonomic without a radius, Dubins with one, Reeds-Shepp with one and `reverse`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleKind>,
    /// Minimum turning radius (m), > 0: the robot cannot turn on the spot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_turn_radius: Option<f64>,
    /// May the robot drive backwards (Reeds-Shepp)? Needs `min_turn_radius`.
    #[serde(default, skip_serializing_if = "is_false")]
    pub reverse: bool,
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl Robot {
    /// A robot at rest at `start`.
    pub fn new(name: impl Into<String>, radius: f64, max_speed: f64, start: Pose) -> Self {
        Self {
            name: name.into(),
            radius,
            max_speed,
            turn_rate: None,
            start: RobotState { pose: start, speed: 0.0 },
            vehicle: None,
            min_turn_radius: None,
            reverse: false,
        }
    }

    /// A forward-only vehicle with minimum turning radius `r` (m).
    pub fn with_dubins(mut self, r: f64) -> Self {
        self.vehicle = Some(VehicleKind::Dubins);
        self.min_turn_radius = Some(r);
        self.reverse = false;
        self
    }

    /// A vehicle with minimum turning radius `r` (m) that may reverse.
    pub fn with_reeds_shepp(mut self, r: f64) -> Self {
        self.vehicle = Some(VehicleKind::ReedsShepp);
        self.min_turn_radius = Some(r);
        self.reverse = true;
        self
    }

    /// The vehicle model given by `vehicle`, `min_turn_radius` and `reverse` (checked by
    /// [`World::new`]; a contradiction read here falls back to the model the radius
    /// implies).
    pub fn model(&self) -> VehicleModel {
        match (self.vehicle, self.min_turn_radius) {
            (Some(VehicleKind::Holonomic), _) | (_, None) => VehicleModel::Holonomic,
            (Some(VehicleKind::ReedsShepp), Some(r)) => VehicleModel::ReedsShepp { min_turn_radius: r },
            (Some(VehicleKind::Dubins), Some(r)) => VehicleModel::Dubins { min_turn_radius: r },
            (None, Some(r)) if self.reverse => VehicleModel::ReedsShepp { min_turn_radius: r },
            (None, Some(r)) => VehicleModel::Dubins { min_turn_radius: r },
        }
    }

    fn check_vehicle(&self, label: &str) -> Result<(), WorldError> {
        if let Some(r) = self.min_turn_radius {
            positive(label, "min_turn_radius", r)?;
        }
        let bad =
            |detail: &str| Err(WorldError::BadVehicle { robot: self.name.clone(), detail: detail.into() });
        match (self.vehicle, self.min_turn_radius, self.reverse) {
            (Some(VehicleKind::Holonomic), Some(_), _) => {
                bad("a holonomic vehicle has no min_turn_radius; drop it, or say vehicle = \"dubins\"")
            }
            (Some(VehicleKind::Holonomic), None, true) | (None, None, true) => bad(
                "reverse = true needs a min_turn_radius (a holonomic robot turns on the spot); give one, or drop reverse",
            ),
            (Some(VehicleKind::Dubins | VehicleKind::ReedsShepp), None, _) => bad(
                "a Dubins or Reeds-Shepp vehicle needs min_turn_radius (m); give one, or say vehicle = \"holonomic\"",
            ),
            (Some(VehicleKind::Dubins), Some(_), true) => {
                bad("a Dubins vehicle drives forward only; drop reverse, or say vehicle = \"reeds_shepp\"")
            }
            _ => Ok(()),
        }
    }

    /// Sets the turn-in-place rate (rad/s).
    pub fn with_turn_rate(mut self, rate: f64) -> Self {
        self.turn_rate = Some(rate);
        self
    }
}

/// A solid polygonal obstacle (convex or not).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Optional name (used in error messages).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Vertices of the boundary, either orientation, not closed.
    pub vertices: Vec<Point2<f64>>,
}

/// The geometry of a place.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlaceShape {
    /// An objective: a point.
    Point(Point2<f64>),
    /// A zone: a simple polygon.
    Zone(Vec<Point2<f64>>),
}

/// A named place: an objective (point) or a zone (polygon) with a representative point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Place {
    /// Unique name.
    pub name: String,
    /// Geometry.
    pub shape: PlaceShape,
    /// The point used for distances and bearings; defaults to the point itself or the
    /// zone's area centroid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub representative: Option<Point2<f64>>,
}

impl Place {
    /// The representative point (the point, the given representative, or the centroid).
    pub fn point(&self) -> Point2<f64> {
        if let Some(r) = self.representative {
            return r;
        }
        match &self.shape {
            PlaceShape::Point(p) => *p,
            PlaceShape::Zone(v) => centroid(v),
        }
    }
}

fn centroid(v: &[Point2<f64>]) -> Point2<f64> {
    let n = v.len();
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let p = v[i];
        let q = v[(i + 1) % n];
        let c = p.x * q.y - q.x * p.y;
        a += c;
        cx += (p.x + q.x) * c;
        cy += (p.y + q.y) * c;
    }
    if a.abs() < f64::MIN_POSITIVE {
        let s = v.iter().fold(Vector2::zeros(), |s, p| s + p.coords);
        return Point2::from(s / n.max(1) as f64);
    }
    Point2::new(cx / (3.0 * a), cy / (3.0 * a))
}

/// The serialisable description of a world (what JSON/TOML files contain).
///
/// ```json
/// { "bounds": { "min": [0, 0], "max": [100, 100] },
///   "obstacles": [ { "name": "rock", "vertices": [[10, 10], [20, 10], [15, 20]] } ],
///   "robots": [ { "name": "r1", "radius": 0.5, "max_speed": 1.0,
///                 "start": { "pose": { "position": [1, 1], "heading": 0 } } } ],
///   "places": [ { "name": "o1", "shape": { "point": [90, 90] } } ] }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// Map bounds.
    pub bounds: Bounds,
    /// Obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Robots.
    #[serde(default)]
    pub robots: Vec<Robot>,
    /// Places.
    #[serde(default)]
    pub places: Vec<Place>,
}

/// A validated world. Obstacle and zone rings are normalised (counter-clockwise, no
/// duplicate or collinear vertices).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct World {
    spec: WorldSpec,
}

impl<'de> Deserialize<'de> for World {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let spec = WorldSpec::deserialize(d)?;
        World::new(spec).map_err(serde::de::Error::custom)
    }
}

fn finite(item: &str, field: &str, v: f64) -> Result<(), WorldError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(WorldError::NonFinite { item: item.to_string(), field: field.to_string() })
    }
}

fn positive(item: &str, field: &str, v: f64) -> Result<(), WorldError> {
    finite(item, field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(WorldError::NonPositive { item: item.to_string(), field: field.to_string(), value: v + 0.0 })
    }
}

pub(crate) fn obstacle_label(o: &Obstacle, i: usize) -> String {
    match &o.name {
        Some(n) => format!("obstacle {n:?}"),
        None => format!("obstacles[{i}] (unnamed)"),
    }
}

impl World {
    /// Validates a description into a world.
    pub fn new(mut spec: WorldSpec) -> Result<World, WorldError> {
        let b = spec.bounds;
        for (f, v) in [("min.x", b.min.x), ("min.y", b.min.y), ("max.x", b.max.x), ("max.y", b.max.y)] {
            finite("bounds", f, v)?;
        }
        if b.min.x >= b.max.x || b.min.y >= b.max.y {
            return Err(WorldError::EmptyBounds { min: [b.min.x, b.min.y], max: [b.max.x, b.max.y] });
        }
        let mut names = HashSet::new();
        for (i, o) in spec.obstacles.iter_mut().enumerate() {
            let label = obstacle_label(o, i);
            if let Some(n) = &o.name
                && !names.insert(n.clone())
            {
                return Err(WorldError::DuplicateName { kind: "obstacle".into(), name: n.clone() });
            }
            o.vertices = validate_ring(&label, &o.vertices)?;
        }
        let mut names = HashSet::new();
        for p in spec.places.iter_mut() {
            let label = format!("place {:?}", p.name);
            if !names.insert(p.name.clone()) {
                return Err(WorldError::DuplicateName { kind: "place".into(), name: p.name.clone() });
            }
            match &mut p.shape {
                PlaceShape::Point(q) => {
                    finite(&label, "point.x", q.x)?;
                    finite(&label, "point.y", q.y)?;
                    if !b.contains(q, 0.0) {
                        return Err(WorldError::PlaceOutOfBounds { place: p.name.clone() });
                    }
                }
                PlaceShape::Zone(v) => {
                    *v = validate_ring(&label, v)?;
                    if v.iter().any(|q| !b.contains(q, 0.0)) {
                        return Err(WorldError::PlaceOutOfBounds { place: p.name.clone() });
                    }
                }
            }
            if let Some(r) = p.representative {
                finite(&label, "representative.x", r.x)?;
                finite(&label, "representative.y", r.y)?;
                if !b.contains(&r, 0.0) {
                    return Err(WorldError::PlaceOutOfBounds { place: p.name.clone() });
                }
            }
        }
        let mut names = HashSet::new();
        for r in spec.robots.iter_mut() {
            let label = format!("robot {:?}", r.name);
            if !names.insert(r.name.clone()) {
                return Err(WorldError::DuplicateName { kind: "robot".into(), name: r.name.clone() });
            }
            positive(&label, "radius", r.radius)?;
            positive(&label, "max_speed", r.max_speed)?;
            if let Some(t) = r.turn_rate {
                positive(&label, "turn_rate", t)?;
            }
            r.check_vehicle(&label)?;
            finite(&label, "start.position.x", r.start.pose.position.x)?;
            finite(&label, "start.position.y", r.start.pose.position.y)?;
            finite(&label, "start.heading", r.start.pose.heading)?;
            finite(&label, "start.speed", r.start.speed)?;
            // Headings are kept in (-pi, pi], so a 1e300 in a file never reaches output.
            r.start.pose.heading = crate::geom::wrap_angle(r.start.pose.heading);
            r.start.speed += 0.0; // -0.0 would print as `-0`

            if r.start.speed < 0.0 || r.start.speed > r.max_speed {
                return Err(WorldError::BadInitialSpeed {
                    robot: r.name.clone(),
                    speed: r.start.speed,
                    max_speed: r.max_speed,
                });
            }
        }
        let world = World { spec };
        // Start poses against the configuration space of each robot; robots of one
        // radius share one (a 20,000-obstacle inflation is a fifth of a second).
        let mut spaces: Vec<(f64, CSpace)> = Vec::new();
        for r in &world.spec.robots {
            let p = r.start.pose.position;
            if !b.contains(&p, r.radius) {
                return Err(WorldError::RobotOutOfBounds { robot: r.name.clone() });
            }
            let at = match spaces.iter().position(|(radius, _)| *radius == r.radius) {
                Some(i) => i,
                None => {
                    spaces.push((r.radius, CSpace::build(&world, r.radius, crate::DEFAULT_ARC_SEGMENTS)?));
                    spaces.len() - 1
                }
            };
            if let Some(o) = spaces[at].1.obstacle_at(crate::geom::to_vec(&p)) {
                return Err(WorldError::RobotInObstacle {
                    robot: r.name.clone(),
                    obstacle: obstacle_label(&world.spec.obstacles[o], o),
                });
            }
        }
        Ok(world)
    }

    /// Starts a builder with the given bounds.
    pub fn builder(min: Point2<f64>, max: Point2<f64>) -> WorldBuilder {
        WorldBuilder {
            spec: WorldSpec {
                bounds: Bounds::new(min, max),
                obstacles: vec![],
                robots: vec![],
                places: vec![],
            },
        }
    }

    /// Parses and validates a JSON world (see [`WorldSpec`] for the format).
    pub fn from_json(text: &str) -> Result<World, WorldError> {
        let spec: WorldSpec =
            serde_json::from_str(text).map_err(|e| WorldError::Parse(crate::hint::json_message(&e)))?;
        World::new(spec)
    }

    /// Parses and validates a TOML world (same fields as JSON; points are `[x, y]` arrays).
    pub fn from_toml(text: &str) -> Result<World, WorldError> {
        let spec: WorldSpec =
            toml::from_str(text).map_err(|e| WorldError::Parse(crate::hint::toml_message(&e)))?;
        World::new(spec)
    }

    /// Serialises to pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.spec).unwrap_or_default()
    }

    /// The (normalised) description.
    pub fn spec(&self) -> &WorldSpec {
        &self.spec
    }

    /// Map bounds.
    pub fn bounds(&self) -> Bounds {
        self.spec.bounds
    }

    /// Obstacles (normalised, counter-clockwise).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.spec.obstacles
    }

    /// Robots.
    pub fn robots(&self) -> &[Robot] {
        &self.spec.robots
    }

    /// Places.
    pub fn places(&self) -> &[Place] {
        &self.spec.places
    }

    /// The robot named `name`.
    pub fn robot(&self, name: &str) -> Option<&Robot> {
        self.spec.robots.iter().find(|r| r.name == name)
    }

    /// The place named `name`.
    pub fn place(&self, name: &str) -> Option<&Place> {
        self.spec.places.iter().find(|p| p.name == name)
    }
}

/// Builds a [`World`] in code; [`WorldBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct WorldBuilder {
    spec: WorldSpec,
}

impl WorldBuilder {
    /// Adds a named obstacle.
    pub fn obstacle(mut self, name: impl Into<String>, vertices: Vec<Point2<f64>>) -> Self {
        self.spec.obstacles.push(Obstacle { name: Some(name.into()), vertices });
        self
    }

    /// Adds an axis-aligned rectangular obstacle.
    pub fn rectangle(self, name: impl Into<String>, min: Point2<f64>, max: Point2<f64>) -> Self {
        self.obstacle(name, vec![min, Point2::new(max.x, min.y), max, Point2::new(min.x, max.y)])
    }

    /// Adds a robot.
    pub fn robot(mut self, robot: Robot) -> Self {
        self.spec.robots.push(robot);
        self
    }

    /// Adds an objective (a point place).
    pub fn objective(mut self, name: impl Into<String>, p: Point2<f64>) -> Self {
        self.spec.places.push(Place { name: name.into(), shape: PlaceShape::Point(p), representative: None });
        self
    }

    /// Adds a zone (a polygon place) whose representative point is its centroid.
    pub fn zone(mut self, name: impl Into<String>, vertices: Vec<Point2<f64>>) -> Self {
        self.spec.places.push(Place {
            name: name.into(),
            shape: PlaceShape::Zone(vertices),
            representative: None,
        });
        self
    }

    /// Validates and returns the world.
    pub fn build(self) -> Result<World, WorldError> {
        World::new(self.spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    #[test]
    fn json_round_trip_and_toml() {
        let w = World::builder(p(0., 0.), p(10., 10.))
            .rectangle("box", p(4., 4.), p(6., 6.))
            .robot(Robot::new("r", 0.5, 1.0, Pose::new(p(1., 1.), 0.)))
            .objective("o", p(9., 9.))
            .zone("z", vec![p(1., 8.), p(3., 8.), p(3., 9.)])
            .build()
            .unwrap();
        let j = w.to_json();
        let w2 = World::from_json(&j).unwrap();
        assert_eq!(w, w2);
        let t = r#"
            [bounds]
            min = [0.0, 0.0]
            max = [10.0, 10.0]
            [[obstacles]]
            name = "tri"
            vertices = [[4.0, 4.0], [6.0, 4.0], [5.0, 6.0]]
            [[robots]]
            name = "r"
            radius = 0.5
            max_speed = 1.0
            start = { pose = { position = [1.0, 1.0], heading = 0.0 } }
            [[places]]
            name = "o"
            shape = { point = [9.0, 9.0] }
        "#;
        let w3 = World::from_toml(t).unwrap();
        assert_eq!(w3.obstacles().len(), 1);
        assert_eq!(w3.place("o").unwrap().point(), p(9., 9.));
    }

    #[test]
    fn isometry_conversion() {
        let pose = Pose::new(p(1., 2.), 0.5);
        let iso: Isometry2<f64> = pose.into();
        let back = Pose::from(iso);
        assert!((back.heading - 0.5).abs() < 1e-12);
        assert!((back.position - pose.position).norm() < 1e-12);
    }
}

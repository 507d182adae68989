//! The mission as a picture needs it: the world as it is now (`scene`) and the plan in
//! time and space (`plan`), as the fields of their acks.

use geo_planner::Backend;
use geo_planner::world::PlaceShape;
use htn_exec::executive::Executive;
use nalgebra::Point2;
use serde_json::{Map, Value, json};

/// The most roadmap edges a scene sends (a large map's mesh is cut there, and the ack
/// says so).
pub const MAX_ROADMAP: usize = 20_000;

fn xy(p: &Point2<f64>) -> Value {
    json!([p.x, p.y])
}

/// The `scene` ack's fields: `bounds`, `obstacles` (each `name`, `vertices`, `closed`:
/// whether it is a zone closed by a `forbid`), `places` (`name`, `point`, `zone`),
/// `robots` (`name`, `radius`, `max_speed`, `pose`), `roadmap` (edges `[x1, y1, x2, y2]`)
/// and `roadmap_cut` (whether edges were left out, over [`MAX_ROADMAP`]); without
/// `with_roadmap`, the last two are left out.
pub fn scene(exec: &Executive<'_>, closed: &[String], with_roadmap: bool) -> Map<String, Value> {
    let ex = exec.executor();
    let world = &ex.world;
    let mut out = Map::new();
    let b = world.bounds();
    out.insert("bounds".into(), json!({"min": xy(&b.min), "max": xy(&b.max)}));
    let obstacles: Vec<Value> = world
        .obstacles()
        .iter()
        .map(|o| {
            let name = o.name.clone().unwrap_or_default();
            let is_closed = closed.contains(&name);
            json!({"name": name, "vertices": o.vertices.iter().map(xy).collect::<Vec<_>>(), "closed": is_closed})
        })
        .collect();
    out.insert("obstacles".into(), obstacles.into());
    let places: Vec<Value> = world
        .places()
        .iter()
        .map(|p| {
            let zone = match &p.shape {
                PlaceShape::Zone(v) => Value::Array(v.iter().map(xy).collect()),
                PlaceShape::Point(_) => Value::Null,
            };
            json!({"name": p.name, "point": xy(&p.point()), "zone": zone})
        })
        .collect();
    out.insert("places".into(), places.into());
    let poses = exec.robots();
    let robots: Vec<Value> = world
        .robots()
        .iter()
        .map(|r| {
            let pose = poses.iter().find(|v| v.name == r.name).map(|v| v.pose).unwrap_or([
                r.start.pose.position.x,
                r.start.pose.position.y,
                r.start.pose.heading,
            ]);
            json!({"name": r.name, "radius": r.radius, "max_speed": r.max_speed, "pose": pose})
        })
        .collect();
    out.insert("robots".into(), robots.into());
    if with_roadmap {
        let (roadmap, cut) = roadmap(exec);
        out.insert("roadmap".into(), roadmap.into());
        out.insert("roadmap_cut".into(), cut.into());
    }
    out
}

/// The roadmap of the first robot, faint under the picture: the visibility graph's
/// edges, or the navigation mesh's triangle sides (each once); at most [`MAX_ROADMAP`].
fn roadmap(exec: &Executive<'_>) -> (Vec<Value>, bool) {
    let ex = exec.executor();
    let Some(robot) = ex.world.robots().first() else { return (Vec::new(), false) };
    let geo = &ex.geo.geo;
    let mut edges: Vec<(Point2<f64>, Point2<f64>)> = Vec::new();
    match geo.backend() {
        Backend::Navmesh => {
            if let Ok(mesh) = geo.navmesh(robot.radius) {
                let mut seen = std::collections::HashSet::new();
                for t in mesh.triangles() {
                    for k in 0..3 {
                        let (a, b) = (t[k], t[(k + 1) % 3]);
                        let key = |p: Point2<f64>| (p.x.to_bits(), p.y.to_bits());
                        let pair = if key(a) < key(b) { (key(a), key(b)) } else { (key(b), key(a)) };
                        if seen.insert(pair) {
                            edges.push((a, b));
                        }
                    }
                }
            }
        }
        _ => {
            if let Ok(graph) = geo.graph_for(&robot.name) {
                edges = graph.edges();
            }
        }
    }
    let cut = edges.len() > MAX_ROADMAP;
    let out = edges.iter().take(MAX_ROADMAP).map(|(a, b)| json!([a.x, a.y, b.x, b.y])).collect();
    (out, cut)
}

/// The `plan` ack's fields: `revision`, `time`, `steps` (each a step as `hello` lists
/// it, with `trajectory` `[[t, x, y, heading], ..]`, `waits` (step ids) and `shared`
/// (names)).
pub fn plan(exec: &Executive<'_>) -> Map<String, Value> {
    let mut out = Map::new();
    out.insert("revision".into(), exec.revision().into());
    out.insert("time".into(), exec.time().into());
    out.insert("steps".into(), serde_json::to_value(exec.planned()).unwrap_or_default());
    out
}

//! The mission as a picture: the map, the roadmap (faint), each action's approach, the
//! attitude poses and the sweep legs, drawn from the plan's report.

use geo_planner::vehicle::Segment;
use geo_planner::{Leg, Path, Pose, RobotState, SvgOptions, to_svg};
use nalgebra::Point2;

use super::file::Mission;
use super::report::{Planned, PoseReport};

fn state(p: &PoseReport) -> Pose {
    Pose::new(Point2::new(p.x, p.y), p.heading_deg.to_radians())
}

/// The map picture's width, px.
pub const MAP_WIDTH: f64 = 900.0;

/// The mission as a picture: the map, the visibility graph (faint), each action's
/// approach in its own colour, the attitude poses with their headings, the sweep legs.
pub fn svg(mission: &Mission, planned: &Planned) -> String {
    // The faint visibility graph only when the mission planned on it: a navigation mesh's
    // map may be far too large to build the graph for a picture.
    let on_graph = planned.geo.geo.backend() == geo_planner::Backend::Visibility;
    let graph = mission
        .world
        .robots()
        .first()
        .filter(|_| on_graph)
        .and_then(|r| planned.geo.geo.graph_for(&r.name).ok());
    let mut opts =
        SvgOptions { graph: graph.as_deref(), show_graph: true, width: MAP_WIDTH, ..SvgOptions::default() };
    opts.occupancy = mission.occupancy.as_ref();
    for s in &planned.report.steps {
        // Curved approaches as their arcs (the plan's steps are the report's, in order).
        let curve = s
            .step
            .checked_sub(1)
            .and_then(|i| planned.plan.steps.get(i))
            .and_then(|p| p.approach.as_ref())
            .map(|m| &m.path.segments);
        match (&s.approach, curve) {
            (Some(_), Some(c)) if c.iter().any(|g| matches!(g, Segment::Arc { .. })) => {
                opts.curves.push(c.clone())
            }
            (Some(m), _) => {
                opts.paths.push(Path::new(m.points.iter().map(|p| Point2::new(p[0], p[1])).collect()))
            }
            (None, _) => {}
        }
        if let (Some(a), Some(b), Some(m)) = (&s.attitude, &s.end, &s.behaviour) {
            let start = RobotState { pose: state(a), speed: a.speed };
            let end = RobotState { pose: state(b), speed: b.speed };
            opts.legs.push(Leg { start, end, length: m.length, duration: m.duration });
        }
        if let Some(a) = &s.attitude {
            opts.poses.push((format!("{} {}", s.step, s.action), state(a), 0.8));
        }
    }
    to_svg(&mission.world, &opts)
}

//! Every `WorldError` variant, from code and from files.

use geo_planner::{Pose, Robot, World, WorldError};
use nalgebra::Point2;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn base() -> geo_planner::WorldBuilder {
    World::builder(p(0., 0.), p(10., 10.))
}

fn robot(name: &str, x: f64, y: f64) -> Robot {
    Robot::new(name, 0.5, 1.0, Pose::new(p(x, y), 0.0))
}

#[test]
fn parse_errors() {
    assert!(matches!(World::from_json("{"), Err(WorldError::Parse(_))));
    assert!(matches!(World::from_json(r#"{"bounds": 3}"#), Err(WorldError::Parse(_))));
    assert!(matches!(World::from_toml("bounds = ["), Err(WorldError::Parse(_))));
}

#[test]
fn bounds() {
    let e = World::builder(p(0., 0.), p(0., 10.)).build().unwrap_err();
    assert!(matches!(e, WorldError::EmptyBounds { .. }));
    let e = World::builder(p(0., 0.), p(f64::INFINITY, 10.)).build().unwrap_err();
    assert!(matches!(e, WorldError::NonFinite { .. }));
}

#[test]
fn non_finite_obstacle_names_it() {
    let e = base().obstacle("rock", vec![p(1., 1.), p(f64::NAN, 1.), p(2., 2.)]).build().unwrap_err();
    assert!(matches!(&e, WorldError::NonFinite { item, .. } if item.contains("rock")));
    assert!(e.to_string().contains("rock"));
}

#[test]
fn too_few_vertices() {
    let e = base().obstacle("seg", vec![p(1., 1.), p(2., 2.)]).build().unwrap_err();
    assert!(matches!(e, WorldError::TooFewVertices { count: 2, .. }));
    let e = base().obstacle("dup", vec![p(1., 1.), p(2., 2.), p(2., 2.), p(1., 1.)]).build().unwrap_err();
    assert!(matches!(e, WorldError::TooFewVertices { .. }));
}

#[test]
fn zero_area() {
    let e = base().obstacle("flat", vec![p(1., 1.), p(2., 2.), p(3., 3.), p(4., 4.)]).build().unwrap_err();
    assert!(
        matches!(
            e,
            WorldError::ZeroArea { .. }
                | WorldError::TooFewVertices { .. }
                | WorldError::SelfIntersecting { .. }
        ),
        "{e:?}"
    );
}

#[test]
fn self_intersecting() {
    let e = base().obstacle("bow", vec![p(1., 1.), p(3., 3.), p(3., 1.), p(1., 3.)]).build().unwrap_err();
    assert!(matches!(&e, WorldError::SelfIntersecting { item, .. } if item.contains("bow")));
    let e = base().zone("z", vec![p(1., 1.), p(3., 3.), p(3., 1.), p(1., 3.)]).build().unwrap_err();
    assert!(matches!(&e, WorldError::SelfIntersecting { item, .. } if item.contains('z')));
}

#[test]
fn robots() {
    let mut r = robot("r", 5., 5.);
    r.radius = 0.0;
    assert!(
        matches!(base().robot(r).build(), Err(WorldError::NonPositive { field, .. }) if field == "radius")
    );
    let mut r = robot("r", 5., 5.);
    r.max_speed = -1.0;
    assert!(
        matches!(base().robot(r).build(), Err(WorldError::NonPositive { field, .. }) if field == "max_speed")
    );
    let r = robot("r", 5., 5.).with_turn_rate(0.0);
    assert!(
        matches!(base().robot(r).build(), Err(WorldError::NonPositive { field, .. }) if field == "turn_rate")
    );
    let mut r = robot("r", 5., 5.);
    r.start.speed = 3.0;
    assert!(matches!(base().robot(r).build(), Err(WorldError::BadInitialSpeed { .. })));
    let r = robot("r", f64::NAN, 5.);
    assert!(matches!(base().robot(r).build(), Err(WorldError::NonFinite { .. })));
    // Out of bounds: the disk must fit.
    let r = robot("r", 0.2, 5.);
    assert!(matches!(base().robot(r).build(), Err(WorldError::RobotOutOfBounds { .. })));
    // Inside the inflated obstacle but outside the raw one.
    let e = base().rectangle("box", p(4., 4.), p(6., 6.)).robot(robot("r", 6.3, 5.)).build().unwrap_err();
    assert_eq!(e, WorldError::RobotInObstacle { robot: "r".into(), obstacle: "obstacle \"box\"".into() });
    // Inside a non-convex obstacle.
    let e = base()
        .obstacle("L", vec![p(1., 1.), p(5., 1.), p(5., 2.), p(2., 2.), p(2., 5.), p(1., 5.)])
        .robot(robot("r", 1.5, 3.))
        .build()
        .unwrap_err();
    assert!(matches!(e, WorldError::RobotInObstacle { .. }));
    // Just outside the inflated box is fine.
    assert!(base().rectangle("box", p(4., 4.), p(6., 6.)).robot(robot("r", 6.6, 5.)).build().is_ok());
}

#[test]
fn duplicates() {
    let e = base().robot(robot("r", 2., 2.)).robot(robot("r", 8., 8.)).build().unwrap_err();
    assert!(matches!(e, WorldError::DuplicateName { kind, name } if kind == "robot" && name == "r"));
    let e = base().objective("o", p(1., 1.)).objective("o", p(2., 2.)).build().unwrap_err();
    assert!(matches!(e, WorldError::DuplicateName { kind, .. } if kind == "place"));
    let e =
        base().rectangle("b", p(1., 1.), p(2., 2.)).rectangle("b", p(3., 3.), p(4., 4.)).build().unwrap_err();
    assert!(matches!(e, WorldError::DuplicateName { kind, .. } if kind == "obstacle"));
}

#[test]
fn places_out_of_bounds() {
    let e = base().objective("o", p(11., 1.)).build().unwrap_err();
    assert_eq!(e, WorldError::PlaceOutOfBounds { place: "o".into() });
    let e = base().zone("z", vec![p(8., 8.), p(12., 8.), p(9., 9.)]).build().unwrap_err();
    assert!(matches!(e, WorldError::PlaceOutOfBounds { .. }));
    let e = base().objective("o", p(1., f64::NAN)).build().unwrap_err();
    assert!(matches!(e, WorldError::NonFinite { .. }));
}

#[test]
fn json_errors_are_typed_too() {
    let text = r#"{"bounds": {"min": [0, 0], "max": [10, 10]},
        "obstacles": [{"name": "bow", "vertices": [[1,1],[3,3],[3,1],[1,3]]}]}"#;
    assert!(matches!(World::from_json(text), Err(WorldError::SelfIntersecting { .. })));
    // serde-deserialising World directly validates as well.
    assert!(serde_json::from_str::<World>(text).is_err());
}

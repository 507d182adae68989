//! Bad world files, TOML and JSON: each is refused with what is wrong, where (the TOML
//! line and column, the JSON line and column, or the item's name) and how to fix it;
//! unknown keys are errors with a did-you-mean. Numbers that reach the output are
//! normalised (headings in (-180°, 180°], no `-0`).

use geo_planner::{Behaviour, GeoPlanner, PlannerConfig, World, WorldError};

/// The error message of a world that must be refused.
fn toml_err(text: &str) -> String {
    match World::from_toml(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn json_err(text: &str) -> String {
    match World::from_json(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Every part must be in the message.
#[track_caller]
fn says(msg: &str, parts: &[&str]) {
    for part in parts {
        assert!(msg.contains(part), "{part:?} missing from:\n{msg}");
    }
    assert!(!msg.contains("\\\""), "doubled quoting in:\n{msg}");
}

const BOUNDS: &str = "[bounds]\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]\n";

fn robot_toml(extra: &str) -> String {
    format!(
        "{BOUNDS}\n[[robots]]\nname = \"r\"\nradius = 0.5\nmax_speed = 1.0\n{extra}start = {{ pose = {{ position = [1.0, 1.0], heading = 0.0 }} }}\n"
    )
}

// ---- unknown keys: what (the key), where (line, column), how (did you mean, known keys)

#[test]
fn toml_obstacle_table_typo() {
    let msg = toml_err(&format!("{BOUNDS}\n[[obstacle]]\nvertices = [[4.0, 4.0], [6.0, 4.0], [5.0, 6.0]]\n"));
    says(
        &msg,
        &[
            "unknown field `obstacle`",
            "line 5, column 3",
            "expected one of `bounds`, `obstacles`, `robots`, `places`",
            "did you mean `obstacles`?",
        ],
    );
}

#[test]
fn json_top_level_typo() {
    let msg = json_err(r#"{"bounds": {"min": [0, 0], "max": [10, 10]}, "obstacels": []}"#);
    says(&msg, &["unknown field `obstacels`", "line 1, column 56", "did you mean `obstacles`?"]);
}

#[test]
fn toml_robot_turn_rate_typo() {
    let msg = toml_err(&robot_toml("turn_rte = 1.0\n"));
    says(
        &msg,
        &[
            "unknown field `turn_rte`",
            "line 9, column 1",
            "`name`, `radius`, `max_speed`, `turn_rate`, `start`",
            "did you mean `turn_rate`?",
        ],
    );
}

#[test]
fn json_start_speed_typo() {
    let msg = json_err(
        r#"{"bounds": {"min": [0, 0], "max": [10, 10]},
  "robots": [{"name": "r", "radius": 0.5, "max_speed": 1,
              "start": {"pose": {"position": [1, 1], "heading": 0}, "sped": 0.5}}]}"#,
    );
    says(
        &msg,
        &["unknown field `sped`", "line 3, column", "expected `pose` or `speed`", "did you mean `speed`?"],
    );
}

#[test]
fn toml_pose_heading_typo() {
    let msg = toml_err(&format!(
        "{BOUNDS}\n[[robots]]\nname = \"r\"\nradius = 0.5\nmax_speed = 1.0\n[robots.start.pose]\nposition = [1.0, 1.0]\nheadng = 0.0\n"
    ));
    says(&msg, &["unknown field `headng`", "line 11, column 1", "did you mean `heading`?"]);
}

#[test]
fn toml_obstacle_vertices_typo() {
    let msg = toml_err(&format!(
        "{BOUNDS}\n[[obstacles]]\nname = \"rock\"\nvertice = [[4.0, 4.0], [6.0, 4.0], [5.0, 6.0]]\n"
    ));
    says(
        &msg,
        &[
            "unknown field `vertice`",
            "line 7, column 1",
            "expected `name` or `vertices`",
            "did you mean `vertices`?",
        ],
    );
}

#[test]
fn toml_bounds_typo() {
    let msg = toml_err("[bounds]\nmn = [0.0, 0.0]\nmax = [10.0, 10.0]\n");
    says(&msg, &["unknown field `mn`", "line 2, column 1", "did you mean `min`?"]);
}

#[test]
fn json_place_representative_typo() {
    let msg = json_err(
        r#"{"bounds": {"min": [0, 0], "max": [10, 10]},
  "places": [{"name": "p", "shape": {"point": [5, 5]}, "representive": [5, 5]}]}"#,
    );
    says(
        &msg,
        &[
            "unknown field `representive`",
            "line 2, column",
            "`name`, `shape`, `representative`",
            "did you mean `representative`?",
        ],
    );
}

#[test]
fn toml_place_shape_variant_typo() {
    let msg = toml_err(&format!("{BOUNDS}\n[[places]]\nname = \"p\"\nshape = {{ pont = [5.0, 5.0] }}\n"));
    says(
        &msg,
        &[
            "unknown variant `pont`",
            "line 7, column 11",
            "expected `point` or `zone`",
            "did you mean `point`?",
        ],
    );
}

#[test]
fn toml_zone_polygon_key_typo() {
    let msg = toml_err(&format!(
        "{BOUNDS}\n[[places]]\nname = \"field\"\nshape = {{ zones = [[1.0, 1.0], [3.0, 1.0], [2.0, 3.0]] }}\n"
    ));
    says(&msg, &["unknown variant `zones`", "line 7", "did you mean `zone`?"]);
}

#[test]
fn unknown_key_without_a_close_match_lists_the_known_keys() {
    let msg = toml_err(&format!("colour = \"red\"\n{BOUNDS}"));
    says(
        &msg,
        &[
            "unknown field `colour`",
            "line 1, column 1",
            "expected one of `bounds`, `obstacles`, `robots`, `places`",
        ],
    );
    assert!(!msg.contains("did you mean"), "{msg}");
}

#[test]
fn planner_config_typo() {
    let e = toml::from_str::<PlannerConfig>(
        "arc_segmnets = 8\nregion_angles = 72\nleg_headings = 16\nhistory_capacity = 10\n",
    )
    .unwrap_err();
    let msg = geo_planner::hint::toml_message(&e);
    says(&msg, &["unknown field `arc_segmnets`", "line 1, column 1", "did you mean `arc_segments`?"]);
}

#[test]
fn missing_and_mistyped_fields_are_located() {
    let msg = toml_err(&format!(
        "{BOUNDS}\n[[robots]]\nname = \"r\"\nradius = 0.5\nstart = {{ pose = {{ position = [1.0, 1.0], heading = 0.0 }} }}\n"
    ));
    says(&msg, &["missing field `max_speed`", "line 5"]);
    let msg = toml_err(&robot_toml("").replace("radius = 0.5", "radius = \"big\""));
    says(&msg, &["invalid type: string \"big\", expected f64", "line 7, column 10"]);
    let msg = json_err(r#"{"bounds": {"min": [0], "max": [10, 10]}}"#);
    says(&msg, &["invalid length 1", "line 1, column"]);
}

// ---- numbers and geometry: what, which item, how

#[test]
fn toml_nan_vertex_names_the_obstacle_and_the_vertex() {
    let msg = toml_err(&format!(
        "{BOUNDS}\n[[obstacles]]\nname = \"rock\"\nvertices = [[4.0, 4.0], [nan, 4.0], [5.0, 6.0]]\n"
    ));
    says(&msg, &["obstacle \"rock\"", "vertex 1", "not a finite number", "give every coordinate"]);
}

#[test]
fn toml_infinite_bounds() {
    let msg = toml_err("[bounds]\nmin = [0.0, 0.0]\nmax = [inf, 10.0]\n");
    says(&msg, &["bounds", "max.x", "not a finite number"]);
}

#[test]
fn json_self_intersecting_obstacle_names_the_vertices_given() {
    // Vertex 1 repeats vertex 0's successor: the normalised ring differs from the input,
    // the message still counts the vertices as written.
    let msg = json_err(
        r#"{"bounds": {"min": [0, 0], "max": [10, 10]},
  "obstacles": [{"name": "bow", "vertices": [[1,1], [3,3], [3,3], [3,1], [1,3]]}]}"#,
    );
    says(
        &msg,
        &[
            "obstacle \"bow\"",
            "self-intersecting",
            "edge from vertex 0",
            "edge from vertex 3",
            "in order along the boundary",
        ],
    );
}

#[test]
fn unnamed_obstacles_are_named_by_their_index() {
    let msg = json_err(
        r#"{"bounds": {"min": [0, 0], "max": [10, 10]},
  "obstacles": [{"vertices": [[1,1], [2,1], [2,2]]}, {"vertices": [[4,4], [5,5]]}]}"#,
    );
    says(&msg, &["obstacles[1] (unnamed)", "at least 3 distinct vertices, got 2"]);
}

#[test]
fn toml_robot_inside_an_obstacle_is_quoted_once() {
    let text = format!(
        "{BOUNDS}\n[[obstacles]]\nname = \"ridge\"\nvertices = [[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]]\n\
         [[robots]]\nname = \"r\"\nradius = 0.5\nmax_speed = 1.0\nstart = {{ pose = {{ position = [6.3, 5.0], heading = 0.0 }} }}\n"
    );
    let msg = toml_err(&text);
    says(&msg, &["robot \"r\" starts inside obstacle \"ridge\"", "robot's radius", "move its start"]);
}

#[test]
fn robot_and_place_out_of_bounds_say_how() {
    let msg = toml_err(&robot_toml("").replace("[1.0, 1.0]", "[0.2, 5.0]"));
    says(&msg, &["robot \"r\" starts outside the bounds", "at least its radius inside"]);
    let msg = json_err(
        r#"{"bounds": {"min": [0, 0], "max": [10, 10]}, "places": [{"name": "far", "shape": {"point": [11, 1]}}]}"#,
    );
    says(&msg, &["place \"far\" lies outside the bounds", "move it inside or widen the bounds"]);
}

#[test]
fn json_duplicate_and_non_positive() {
    let msg = json_err(
        r#"{"bounds": {"min": [0, 0], "max": [10, 10]},
  "places": [{"name": "p", "shape": {"point": [1, 1]}}, {"name": "p", "shape": {"point": [2, 2]}}]}"#,
    );
    says(&msg, &["two items of kind place are named \"p\"", "its own name"]);
    let msg = toml_err(&robot_toml("").replace("radius = 0.5", "radius = -0.0"));
    says(&msg, &["robot \"r\": radius must be positive, got 0;", "above 0"]);
}

#[test]
fn toml_bad_initial_speed() {
    let msg = toml_err(&robot_toml("").replace("heading = 0.0 }", "heading = 0.0 }, speed = 3.0"));
    says(&msg, &["robot \"r\": initial speed 3 is not within [0, max_speed 1]", "lower start.speed"]);
}

// ---- normalised numbers in the output

#[test]
fn a_1e300_heading_is_wrapped_in_the_world_and_in_messages() {
    let text = format!(
        "{BOUNDS}\n[[obstacles]]\nname = \"wall\"\nvertices = [[0.0, 3.0], [10.0, 3.0], [10.0, 4.0], [0.0, 4.0]]\n\
         [[robots]]\nname = \"r\"\nradius = 0.5\nmax_speed = 1.0\nstart = {{ pose = {{ position = [5.0, 1.0], heading = 1e300 }} }}\n"
    );
    let world = World::from_toml(&text).unwrap();
    let start = world.robot("r").unwrap().start;
    let h = start.pose.heading;
    assert!(h > -std::f64::consts::PI && h <= std::f64::consts::PI, "{h}");
    assert_eq!(World::from_json(&world.to_json()).unwrap(), world, "normalised once and for all");
    // A 50 m leg leaves the 10 m map at any heading: the message gives the heading
    // asked for (1e300 rad) in (-180°, 180°].
    let planner = GeoPlanner::new(world);
    let mut far = start;
    far.pose.heading = 1e300;
    let e = planner.behaviour("r", &far, &Behaviour::straight_at(50.0, 1.0)).unwrap_err();
    says(&e.reason, &["the 50 m leg at heading ", "° from (5, 1) collides"]);
    let deg: f64 =
        e.reason.split("heading ").nth(1).and_then(|r| r.split('°').next()).unwrap().parse().unwrap();
    assert!(deg > -180.0 && deg <= 180.0, "{}", e.reason);
    let leg = planner.behaviour("r", &start, &Behaviour::straight(0.5)).unwrap();
    assert!(leg.end.pose.heading.abs() <= std::f64::consts::PI);
}

#[test]
fn zero_totals_never_print_negative() {
    let world = World::from_toml(&robot_toml("")).unwrap();
    let planner = GeoPlanner::new(world);
    let start = planner.world().robot("r").unwrap().start;
    // Already there: a one-point path.
    let m = planner.attitude("r", &start, &geo_planner::AttitudeGoal::anywhere()).unwrap();
    assert_eq!(format!("{} {} {}", m.length, m.duration, m.turning), "0 0 0");
    // A leg of -0 s at -0 m/s.
    let leg = planner.behaviour("r", &start, &Behaviour::straight_at(-0.0, -0.0)).unwrap();
    assert_eq!(format!("{} {} {}", leg.length, leg.duration, leg.end.speed), "0 0 0");
    let e = World::from_toml(&robot_toml("").replace("max_speed = 1.0", "max_speed = -0.0")).unwrap_err();
    assert!(matches!(&e, WorldError::NonPositive { value, .. } if value.is_sign_positive()), "{e:?}");
}

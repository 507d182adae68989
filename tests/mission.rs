//! The mission example's library side: mission files plan, the plan round-trips as JSON,
//! an infeasible mission explains itself, and bad mission files say what is wrong.

use htn_support::mission::compare;
use htn_support::mission::file;
use htn_support::mission::gantt;
use htn_support::mission::map;
use htn_support::mission::report;

use std::path::Path;

use geo_planner::VehicleModel;
use geo_planner::vehicle::{Segment, segments_length};

fn mission(name: &str) -> file::Mission {
    file::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission").join(name))
        .expect("a valid mission file")
}

#[test]
fn the_seed_mission_plans_every_task_and_round_trips_as_json() {
    let m = mission("seed.toml");
    let planned = report::plan(&m).expect("coherent").expect("a plan");
    let actions: Vec<&str> = planned.report.steps.iter().map(|s| s.action.as_str()).collect();
    for a in ["photo", "sample", "calibrate", "sweep"] {
        assert!(actions.contains(&a), "{actions:?}");
    }
    assert_eq!(actions.iter().filter(|&&a| a == "photo").count(), 2);
    let sweep = planned.report.steps.iter().find(|s| s.action == "sweep").unwrap();
    let leg = sweep.behaviour.as_ref().expect("the sweep's straight leg");
    assert!((leg.length - 20.0).abs() < 1e-6, "10 s at 2 m/s");
    // Each step starts where the previous one ended.
    for w in planned.report.steps.windows(2) {
        assert_eq!(w[0].end, w[1].start);
    }
    let json = serde_json::to_string(&planned.report).unwrap();
    let back: report::PlanReport = serde_json::from_str(&json).unwrap();
    assert_eq!(back, planned.report);
    assert!(report::table(&planned.report).contains("| **total** | 5 actions |"));
    let svg = map::svg(&m, &planned);
    assert!(svg.starts_with("<svg") && svg.contains("sweep"));
}

#[test]
fn the_search_and_rescue_mission_plans_with_two_rovers() {
    let planned = report::plan(&mission("search_and_rescue.toml")).unwrap().expect("a plan");
    let robots: std::collections::BTreeSet<_> =
        planned.report.steps.iter().filter_map(|s| s.robot.clone()).collect();
    assert_eq!(robots.len(), 2, "{robots:?}");
    assert_eq!(planned.report.steps.iter().filter(|s| s.action == "sweep").count(), 3);
}

#[test]
fn the_infeasible_mission_says_which_task_and_why() {
    let failure = report::plan(&mission("infeasible.toml")).unwrap().err().expect("no plan");
    let dead_end = failure.dead_end.as_ref().expect("an explanation");
    assert_eq!(dead_end.task, "(photo r1 B)");
    assert_eq!(dead_end.actions_done, 1, "photo A was planned before");
    let text = failure.to_string();
    assert!(text.contains("refused the attitude request") && text.contains("unreachable"), "{text}");
}

#[test]
fn bad_mission_files_name_the_mistake() {
    let seed =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission/seed.toml"))
            .unwrap();
    let cases = [
        (
            seed.replace(r#"["has_drill", "r1", "drill"]"#, r#"["has_drill", "r9", "drill"]"#),
            "unknown object `r9`",
        ),
        (seed.replace(r#"["sample_at", "A"]"#, r#"["sample_at", "Z"]"#), "unknown object `Z`"),
        (seed.replace(r#"["photo_at", "B"]"#, r#"["take_photo", "B"]"#), "unknown task `take_photo`"),
        (
            seed.replace(r#"["photo_at", "B"]"#, r#"["photo_at", "C"]"#),
            "must be a `objective`, but `C` is a `zone`",
        ),
        (seed.replace("[6, 20]", "[33, 20]"), "r1"),
        (seed.replace("max_speed = 2.0", "max_speed = nan"), "max_speed"),
    ];
    for (text, expected) in cases {
        let err = file::parse(&text).err().expect("an error");
        let message = format!("{err:#}");
        assert!(message.contains(expected), "expected `{expected}` in: {message}");
    }
}

#[test]
fn mission_file_errors_have_positions_and_fast_failures_name_the_task() {
    let seed =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission/seed.toml"))
            .unwrap();
    let typo = seed.replace("turn_rate = 1.0", "turn_rte = 1.0");
    let message = format!("{:#}", file::parse_from(&typo, "seed.toml").err().expect("an error"));
    assert!(
        message.starts_with("seed.toml:24:1: ") && message.contains("did you mean `turn_rate`?"),
        "{message}"
    );
    let no_camera = seed.replace(r#"["has_camera", "r1", "camera"],"#, "");
    let message = format!("{:#}", file::parse(&no_camera).err().expect("an error"));
    assert!(message.contains("task 1 `(photo_at A)` cannot be done: no robot has a camera"), "{message}");
    // Inside the rock (about 2 m deep), B is still photographed from 3 to 8 m away, but A
    // cannot be sampled from within 1 m.
    let photo_in_rock = seed.replace("point = [80, 10]", "point = [64, 22]");
    assert!(file::parse(&photo_in_rock).is_ok());
    let sample_in_rock = seed.replace("point = [42, 52]", "point = [64, 22]");
    let message = format!("{:#}", file::parse(&sample_in_rock).err().expect("an error"));
    assert!(
        message.contains("`(sample_at A)` cannot be done") && message.contains("obstacle `rock`"),
        "{message}"
    );
}

/// The step's samples: at most 0.1 m apart, from the step's start to its end, headings
/// continuous along a vehicle's curves (a turn is never on the spot).
fn check_samples(step: &report::StepReport, curved: bool) {
    let (Some(start), Some(end)) = (step.start, step.end) else { return };
    let length: f64 = step.approach.iter().chain(&step.behaviour).map(|m| m.length).sum();
    assert!(
        (segments_length(&step.segments) - length).abs() < 1e-6,
        "step {}: segments are the motion",
        step.step
    );
    if step.segments.is_empty() {
        assert!(step.samples.is_empty() && length == 0.0);
        return;
    }
    let (first, last) = (step.samples[0], step.samples[step.samples.len() - 1]);
    assert!((first[0] - start.x).hypot(first[1] - start.y) < 1e-6, "step {} starts at its start", step.step);
    assert!((last[0] - end.x).hypot(last[1] - end.y) < 1e-6, "step {} ends at its end", step.step);
    for w in step.samples.windows(2) {
        let d = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        assert!(d <= report::SAMPLE_STEP + 1e-9, "step {}: samples {d} m apart", step.step);
        if curved {
            let turn = degrees_apart(w[1][2], w[0][2]).to_radians();
            // A chord d of a circle of radius 5 m turns the heading by 2 asin(d / 10).
            assert!(turn <= 2.0 * (d / 10.0).asin() + 1e-9, "step {}: turn {turn} rad over {d} m", step.step);
        }
    }
    if curved {
        assert!(degrees_apart(first[2], start.heading_deg) < 1e-6, "step {}: the start heading", step.step);
        assert!(degrees_apart(last[2], end.heading_deg) < 1e-6, "step {}: the end heading", step.step);
    }
}

fn degrees_apart(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

#[test]
fn the_seed_mission_with_vehicles_plans_and_its_json_has_segments_and_samples() {
    for (file, model) in [
        ("seed_uav.toml", VehicleModel::Dubins { min_turn_radius: 5.0 }),
        ("seed_car.toml", VehicleModel::ReedsShepp { min_turn_radius: 5.0 }),
    ] {
        let m = mission(file);
        assert_eq!(m.world.robot("r1").unwrap().model(), model, "{file}");
        let planned = report::plan(&m).expect("coherent").expect("a plan");
        let steps = &planned.report.steps;
        let actions: Vec<&str> = steps.iter().map(|s| s.action.as_str()).collect();
        assert_eq!(actions.len(), 5, "{file}: {actions:?}");
        for w in steps.windows(2) {
            assert_eq!(w[0].end, w[1].start, "{file}");
        }
        let sweep = steps.iter().find(|s| s.action == "sweep").unwrap();
        assert!((sweep.behaviour.as_ref().unwrap().length - 20.0).abs() < 1e-6, "{file}: 10 s at 2 m/s");
        assert!(
            sweep.segments.iter().any(|s| matches!(s, Segment::Arc { radius, .. } if *radius >= 5.0 - 1e-9))
        );
        for s in steps {
            check_samples(s, true);
        }
        // The JSON shapes of the issue, and the round trip.
        let json = serde_json::to_value(&planned.report).unwrap();
        let first = &json["steps"][0];
        assert!(
            first["segments"]
                .as_array()
                .unwrap()
                .iter()
                .all(|g| g.get("line").is_some() || g.get("arc").is_some())
        );
        let arc = json["steps"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|s| s["segments"].as_array().unwrap())
            .find_map(|g| g.get("arc"))
            .expect("an arc");
        for k in ["center", "radius", "start_deg", "sweep_deg"] {
            assert!(arc.get(k).is_some(), "{arc}");
        }
        assert_eq!(first["samples"][0].as_array().unwrap().len(), 3, "[x, y, heading_deg]");
        let back: report::PlanReport =
            serde_json::from_str(&serde_json::to_string(&planned.report).unwrap()).unwrap();
        assert_eq!(back, planned.report, "{file}");
        let svg = map::svg(&m, &planned);
        assert!(svg.matches(" A").count() >= 2, "{file}: the approaches' arcs drawn as SVG arcs");
        // The comparison with robots that turn on the spot: the same actions, never
        // shorter for a vehicle that cannot.
        let holo = compare::holonomic(&m).unwrap();
        assert_eq!(holo.world.robot("r1").unwrap().model(), VehicleModel::Holonomic);
        let base = report::plan(&holo).unwrap().expect("a holonomic plan");
        let c = compare::compare(&planned.report, &base.report);
        assert!(c.rows.iter().all(|r| r.holonomic.is_some()), "{file}: {c:?}");
        assert!(c.vehicle > c.holonomic + 1.0, "{file}: turning radius costs length: {c:?}");
        assert!(compare::table(&c).contains("| **total** |"));
    }
}

#[test]
fn the_holonomic_seed_json_has_line_segments_too() {
    let planned = report::plan(&mission("seed.toml")).unwrap().expect("a plan");
    for s in &planned.report.steps {
        assert!(s.segments.iter().all(|g| matches!(g, Segment::Line { reverse: false, .. })));
        check_samples(s, false);
    }
    // A mission.json written before the fields existed still reads.
    let mut json = serde_json::to_value(&planned.report).unwrap();
    for s in json["steps"].as_array_mut().unwrap() {
        let o = s.as_object_mut().unwrap();
        o.remove("segments");
        o.remove("samples");
    }
    let old: report::PlanReport = serde_json::from_value(json).unwrap();
    assert!(old.steps.iter().all(|s| s.segments.is_empty() && s.samples.is_empty()));
}

#[test]
fn the_warehouse_mission_plans_on_its_occupancy_map() {
    let m = mission("warehouse.toml");
    let map = m.occupancy.as_ref().expect("the map of [world] occupancy");
    assert_eq!(m.backend, geo_planner::Backend::Navmesh);
    assert!(m.world.obstacles().iter().any(|o| o.name.as_deref() == Some("new pallet")));
    let geo = htn::geometric::GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let config = htn::SearchConfig::first_plan();
    let planned = report::plan_with(&m, geo, config).unwrap().expect("a plan");
    let steps = &planned.report.steps;
    let robots: std::collections::BTreeSet<_> = steps.iter().filter_map(|s| s.robot.clone()).collect();
    assert_eq!(robots.len(), 2, "{robots:?}");
    for a in ["photo", "sample", "sweep"] {
        assert!(steps.iter().any(|s| s.action == a), "no {a}");
    }
    // Every approach runs over free cells of the map itself (read apart from the outlines).
    for s in steps {
        let Some(path) = &s.approach else { continue };
        for w in path.points.windows(2) {
            let (a, b) = (nalgebra::Point2::new(w[0][0], w[0][1]), nalgebra::Point2::new(w[1][0], w[1][1]));
            let n = ((b - a).norm() / 0.01).ceil().max(1.0) as usize;
            for k in 0..=n {
                let p = a + (b - a) * (k as f64 / n as f64);
                assert_eq!(map.cell_at(&p), Some(geo_planner::occupancy::Cell::Free), "step {}: {p}", s.step);
            }
        }
    }
    let svg = map::svg(&m, &planned);
    assert!(svg.contains("data:image/png;base64,") && svg.contains(r#"id="navmesh""#));
    // The picker would drive into the sampler in the aisle: it waits, and the chart shows it.
    assert!(planned.meeting.is_none(), "{:?}", planned.meeting);
    let wait = planned.report.waits.first().expect("a wait");
    assert_eq!((wait.robot.as_str(), wait.other.as_str()), ("picker", "sampler"));
    let disks = planned.geo.disks();
    let tracks = htn::geometric::meet::Tracks::new(&planned.plan.steps, &disks);
    assert_eq!(tracks.first_conflict(0.0, tracks.sampling(0.01), 0.0), None, "apart after the wait");
    let robots = ["picker".to_owned(), "sampler".to_owned()];
    let chart = gantt::gantt(&planned.report, &robots);
    assert_eq!(chart.matches(r#"fill="url(#wait)""#).count(), planned.report.waits.len());
}

#[test]
fn the_gantt_chart_has_a_row_per_robot_and_the_map_time_ticks() {
    let m = mission("search_and_rescue.toml");
    let planned = report::plan(&m).unwrap().expect("a plan");
    let robots: Vec<String> = m.world.robots().iter().map(|r| r.name.clone()).collect();
    let mut plan = planned.report.clone();
    let chart = gantt::gantt(&plan, &robots);
    assert!(chart.starts_with("<svg") && chart.contains("makespan 89.2 s"), "{chart}");
    assert_eq!(chart.matches("<rect x=").count() - chart.matches("width=\"12\"").count(), plan.steps.len());
    assert!(chart.contains(">scout<") && chart.contains(">hauler<"));
    assert!(!chart.contains("stroke-dasharray"), "no object is used by both rovers");
    // An object both robots use is outlined and named.
    let first_hauler = plan.steps.iter().position(|s| s.robot.as_deref() == Some("hauler")).unwrap();
    plan.steps[first_hauler].args.push("access".to_owned());
    assert_eq!(gantt::shared_objects(&plan).into_iter().collect::<Vec<_>>(), ["access"]);
    assert_eq!(gantt::gantt(&plan, &robots).matches("stroke-dasharray").count(), 2);
    // Ticks every 10 s (about 12 over 89 s) along the moving robots' tracks.
    assert_eq!(gantt::tick_interval(89.2, 12.0), 10.0);
    let map = gantt::with_time_ticks(&map::svg(&m, &planned), &m, &planned, map::MAP_WIDTH);
    assert!(map.ends_with("</svg>\n") && map.contains(r#"id="time-ticks""#));
    assert!(
        map.contains(">80s<") && map.contains(">40s<"),
        "the scout still moves at 80 s, the hauler at 40 s"
    );
}

#[test]
fn a_missing_occupancy_map_is_named_with_its_position() {
    let text = "name = \"m\"\n[world]\noccupancy = \"maps/nope.yaml\"\n[mission]\ntasks = []\n";
    let dir = std::env::temp_dir().join("htn-mission-occupancy");
    let origin = dir.join("m.toml");
    let message =
        format!("{:#}", file::parse_from(text, &origin.display().to_string()).err().expect("an error"));
    for want in [
        "m.toml:3:13",
        "[world] occupancy `maps/nope.yaml`",
        "(no such file)",
        "relative to the mission file",
    ] {
        assert!(message.contains(want), "{want:?} not in {message}");
    }
    let no_bounds = "name = \"m\"\n[world]\n[mission]\ntasks = []\n";
    let message = format!("{:#}", file::parse(no_bounds).err().expect("an error"));
    assert!(message.contains("[world] has no `bounds`"), "{message}");
    let typo = "name = \"m\"\nplanner = \"navmesch\"\n[world]\nbounds = { min = [0, 0], max = [1, 1] }\n[mission]\ntasks = []\n";
    let message = format!("{:#}", file::parse(typo).err().expect("an error"));
    assert!(message.contains("<mission>:2:11") && message.contains("navmesh"), "{message}");
}

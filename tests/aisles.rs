//! The narrow-aisle warehouse (`examples/mission/aisles.toml`): four robots cross its
//! one-robot-wide aisles both ways. Resolved, the plan passes the independent meeting
//! check (`htn::geometric::meet::overlaps`); with the resolution switched off, the check
//! finds the robots that drive through each other, and when.

use std::path::Path;

use htn::geometric::GeometricPlanner;
use htn::geometric::meet::{OverlapCheck, overlaps};
use htn::{Planner, SearchConfig};
use htn_support::mission::domain::DOMAIN;
use htn_support::mission::{file, report};

/// The aisles mission with robots' starts replaced (`from`, `to`) and its own tasks
/// (robot, place), planned and resolved.
fn variant(starts: &[(&str, &str)], tasks: &[(&str, &str)]) -> (file::Mission, report::Planned) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission");
    let mut text = std::fs::read_to_string(dir.join("aisles.toml")).unwrap();
    for (from, to) in starts {
        text = text.replace(&format!("position = {from}"), &format!("position = {to}"));
    }
    let head = &text[..text.find("tasks = [").unwrap()];
    let tasks: Vec<String> = tasks.iter().map(|(r, p)| format!("[\"sample\", \"{r}\", \"{p}\"]")).collect();
    let text = format!("{head}tasks = [{}]\n", tasks.join(", "));
    let m =
        file::parse_from(&text, &dir.join("variant.toml").display().to_string()).expect("a valid mission");
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let planned = report::plan_with(&m, geo, SearchConfig::first_plan()).unwrap().expect("a plan");
    (m, planned)
}

fn aisles() -> file::Mission {
    file::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission/aisles.toml"))
        .expect("a valid mission file")
}

/// The check's sampling step on this mission: 1% of the 0.3 m radius at the fastest
/// robot's 0.55 m/s.
const DT: f64 = 0.01 * 0.3 / 0.55;

#[test]
fn the_resolved_aisles_plan_waits_goes_round_takes_other_poses_and_passes_the_overlap_check() {
    let m = aisles();
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let planned = report::plan_with(&m, geo, SearchConfig::first_plan()).unwrap().expect("a plan");
    assert!(planned.meeting.is_none(), "{:?}", planned.meeting);
    // west1 and east1 stand face to face in aisle 1 (at x 5.5 and 10.5 m), each bound
    // for where the other stands: no wait helps and no path to the same pose goes round,
    // so west1 takes another pose for a1_east, from the aisle's east end. east2's goal at
    // the middle aisle's east end is where west1 stands for good: another pose, 2 m on.
    // The others wait at their aisles' mouths (west2 three times for east2 in aisle 3),
    // and west2, bound for the bay, goes round west1 by the west.
    let waits: Vec<(&str, &str, usize, f64)> = planned
        .report
        .waits
        .iter()
        .map(|w| (w.robot.as_str(), w.other.as_str(), w.step, w.seconds))
        .collect();
    let named: Vec<(&str, &str, usize)> = waits.iter().map(|w| (w.0, w.1, w.2)).collect();
    assert_eq!(
        named,
        [
            ("west2", "east2", 5),
            ("west2", "east2", 5),
            ("west2", "east2", 5),
            ("east1", "east2", 8),
            ("east1", "west2", 8)
        ]
    );
    let seconds: Vec<f64> = waits.iter().map(|w| (w.3 * 10.0).round() / 10.0).collect();
    assert_eq!(seconds, [21.3, 21.5, 11.0, 21.7, 37.0]);
    let detours: Vec<(&str, &str, usize)> =
        planned.report.detours.iter().map(|d| (d.robot.as_str(), d.other.as_str(), d.step)).collect();
    assert_eq!(detours, [("west2", "west1", 9)]);
    let reposed: Vec<(&str, &str, usize)> =
        planned.reposed.iter().map(|r| (r.robot.as_str(), r.other.as_str(), r.step)).collect();
    assert_eq!(reposed, [("west1", "east1", 3), ("east2", "west1", 10)]);
    assert_eq!(
        report::meetings_line(&planned, &report::check_overlaps(&planned, &m)),
        "Meetings: 5 waits (112.5 s), 1 detour (5.2 m longer), 2 goals re-posed; overlap check: 0 overlaps."
    );
    let found = overlaps(&planned.plan.steps, &planned.geo.disks(), &OverlapCheck::default()).unwrap();
    assert!(found.is_empty(), "{found:?}");
}

#[test]
fn without_the_resolution_the_overlap_check_finds_the_robots_crossing_in_the_aisles() {
    let m = aisles();
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let start = geo.initial();
    let mut planner = Planner::for_domain(geo, &DOMAIN).unwrap().with_config(SearchConfig::first_plan());
    let solution = planner.plan(&m.problem, start).expect("a plan");
    let found =
        overlaps(&solution.plan.steps, &planner.path_planner.disks(), &OverlapCheck::default()).unwrap();
    let name = |s| m.problem.objects.name(s);
    let pairs: Vec<(&str, &str)> = found.iter().map(|o| (name(o.robots.0), name(o.robots.1))).collect();
    assert_eq!(
        pairs,
        [("west2", "east2"), ("west1", "east1"), ("west1", "west2"), ("west1", "east2")],
        "{found:?}"
    );
    // Aisle 3, from 0 s: west2 from x 1.5 m east at 0.45 m/s, east2 from 16.5 m west at
    // 0.55 m/s, on its centre line. Their distance 15 - t is less than the 0.6 m of
    // their radii from 14.4 s to 15.6 s, and 0 at 15 s.
    let window = |o: &htn::geometric::meet::Overlap, from: f64, to: f64, deepest: f64| {
        assert!(o.from > from && o.from <= from + DT, "{o:?}");
        assert!(o.to < to && o.to >= to - DT, "{o:?}");
        assert!((o.deepest_at - deepest).abs() <= DT / 2.0 + 1e-9, "{o:?}");
        assert!(o.depth <= 0.6 && o.depth > 0.6 - 0.55 * DT, "{o:?}");
    };
    window(&found[0], 14.4, 15.6, 15.0);
    // Aisle 1: west1 from x 5.5 m at 8 s at 0.5 m/s, east1 from 10.5 m at 15 s at
    // 0.4 m/s: their distance 15 - 0.9 t is under 0.6 m from 16 s, 0 at 16.67 s, and
    // 0.9 t - 15 is 0.6 m again at 17.33 s (west1 stops at 10.5 m only at 18 s).
    window(&found[1], 16.0, 52.0 / 3.0, 50.0 / 3.0);
    // Then west2, bound for the bay by the east, drives through west1, which stands at
    // the middle aisle's east mouth from 28.8 s on, and east2 comes to stand where west1
    // stands.
    assert!(found[2].from > 28.7 && found[3].from > found[2].to, "{found:?}");
}

/// West1 and east1 start face to face in aisle 1 (x 5 and 11 m), west1 bound for a1_east
/// (x 11.5 m, within 1 m: its nearest pose 10.5 m, under east1), east1 for a1_west (its
/// pose 5.5 m, under west1). No wait helps and no path to the same pose goes round: west1
/// takes another pose, the nearest clear of east1's disk from the aisle's east end
/// (x 12.5 m, 1 m past a1_east: 2.0 m from the first), driving out by the west end and
/// round through another aisle, while east1 drives on to its own.
#[test]
fn robots_face_to_face_in_an_aisle_are_kept_apart_by_another_pose() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission");
    let text = std::fs::read_to_string(dir.join("aisles.toml")).unwrap();
    let text = text
        .replace("position = [1.5, 2.15]", "position = [5.0, 2.15]")
        .replace("position = [16.5, 2.15]", "position = [11.0, 2.15]");
    let head = &text[..text.find("tasks = [").unwrap()];
    let text = format!(
        "{head}tasks = [[\"sample\", \"west1\", \"a1_east\"], [\"sample\", \"east1\", \"a1_west\"]]\n"
    );
    let m = file::parse_from(&text, &dir.join("face.toml").display().to_string()).expect("a valid mission");
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let planned = report::plan_with(&m, geo, SearchConfig::first_plan()).unwrap().expect("a plan");
    assert!(planned.meeting.is_none(), "{:?}", planned.meeting);
    assert!(planned.report.waits.is_empty() && planned.report.detours.is_empty(), "{:?}", planned.report);
    let reposed: Vec<(&str, &str, usize)> =
        planned.reposed.iter().map(|r| (r.robot.as_str(), r.other.as_str(), r.step)).collect();
    assert_eq!(reposed, [("west1", "east1", 1)]);
    assert!((planned.reposed[0].moved - 2.0).abs() < 0.05, "{:?}", planned.reposed);
    let end = planned.report.steps[0].end.expect("west1's pose");
    assert!((end.x - 12.5).abs() < 0.05, "{end:?}");
    // It leaves by the west end: its first leg heads west.
    let points = &planned.report.steps[0].approach.as_ref().unwrap().points;
    assert!(points[1][0] < 5.0, "{points:?}");
    let east1 = planned.report.steps[1].end.expect("east1's pose");
    assert!((east1.x - 5.5).abs() < 1e-6, "{east1:?}");
    assert_eq!(report::check_overlaps(&planned, &m).map(|o| o.len()), Ok(0));
}

/// The mission example's lines name the robots (a `Blocked` error holds symbols) and
/// count in the singular for one.
#[test]
fn the_report_lines_name_the_robots_and_count_in_the_singular_for_one() {
    let m = aisles();
    let sym = |n: &str| m.problem.objects.get(n).expect("a robot of the mission");
    let blocked = htn::geometric::meet::MeetError::Blocked { a: sym("west1"), b: sym("east1"), time: 6.04 };
    assert_eq!(
        report::meeting_warning(&blocked, &m),
        "Warning: robots west1 and east1 meet at 6.0 s: neither can wait the other out, go round or take another pose; the plan shown lets them meet."
    );
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let mut planned = report::plan_with(&m, geo, SearchConfig::first_plan()).unwrap().expect("a plan");
    planned.report.waits.truncate(1);
    planned.reposed.truncate(1);
    let one =
        report::OverlapReport { a: "west1".into(), b: "east1".into(), from: 16.0, to: 17.3, depth: 0.6 };
    assert_eq!(
        report::meetings_line(&planned, &Ok(vec![one.clone()])),
        "Meetings: 1 wait (21.3 s), 1 detour (5.2 m longer), 1 goal re-posed; overlap check: 1 overlap."
    );
    assert_eq!(report::overlap_line(&one), "west1 and east1 overlap from 16.0 s to 17.3 s (up to 0.60 m).");
    assert_eq!(
        report::repose_line(&planned.reposed[0]),
        "west1 takes another pose in step 3, clear of east1 (2.0 m from the first)."
    );
}

/// East2 ends at a3_east's pose from the west (x 10.5 m) and stands there for good;
/// west2, bound for a3_east too, takes another pose from the aisle's east end (12.5 m),
/// first clear of east1 (in aisle 1 as west2 sets off), then of east1 and east2 both: a
/// world with two robots' disks in it (which the world refused, two obstacles of one
/// name, before).
#[test]
fn a_goal_where_another_robot_stands_for_good_takes_another_pose_clear_of_two_robots() {
    let (m, planned) = variant(
        &[],
        &[
            ("east1", "a1_mid_west"),
            ("east2", "a3_west"),
            ("west2", "a1_mid_west"),
            ("west1", "a1_west"),
            ("east2", "a3_east"),
            ("east1", "a1_west"),
            ("west2", "a3_east"),
        ],
    );
    assert!(planned.meeting.is_none(), "{:?}", planned.meeting);
    let reposed: Vec<(&str, &str, usize)> =
        planned.reposed.iter().map(|r| (r.robot.as_str(), r.other.as_str(), r.step)).collect();
    assert_eq!(reposed, [("west2", "east1", 7), ("west2", "east2", 7)]);
    let end = planned.report.steps[6].end.expect("west2's pose");
    assert!((end.x - 12.5).abs() < 0.05, "{end:?}");
    let east2 = planned.report.steps[4].end.expect("east2's pose");
    assert!((east2.x - 10.5).abs() < 1e-6, "{east2:?}");
    assert_eq!(report::check_overlaps(&planned, &m).map(|o| o.len()), Ok(0));
}

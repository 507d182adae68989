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

fn aisles() -> file::Mission {
    file::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission/aisles.toml"))
        .expect("a valid mission file")
}

/// The check's sampling step on this mission: 1% of the 0.3 m radius at the fastest
/// robot's 0.55 m/s.
const DT: f64 = 0.01 * 0.3 / 0.55;

#[test]
fn the_resolved_aisles_plan_waits_goes_round_and_passes_the_overlap_check() {
    let m = aisles();
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let planned = report::plan_with(&m, geo, SearchConfig::first_plan()).unwrap().expect("a plan");
    assert!(planned.meeting.is_none(), "{:?}", planned.meeting);
    // Each robot of the east lets the one of the west through its aisle before it enters
    // (it waits at its start, in the east cross aisle), and west2, bound for the bay from
    // the east, goes round west1, which stands for good at the middle aisle's east mouth,
    // by the west.
    let waits: Vec<(&str, &str, usize, f64)> = planned
        .report
        .waits
        .iter()
        .map(|w| (w.robot.as_str(), w.other.as_str(), w.step, w.seconds))
        .collect();
    assert_eq!(waits.len(), 2, "{waits:?}");
    let named: Vec<(&str, &str, usize)> = waits.iter().map(|w| (w.0, w.1, w.2)).collect();
    assert_eq!(named, [("east2", "west2", 4), ("east1", "west1", 2)]);
    assert!((waits[0].3 - 21.4).abs() < 1e-9 && (waits[1].3 - 16.8).abs() < 1e-9, "{waits:?}");
    let detours: Vec<(&str, &str, usize)> =
        planned.report.detours.iter().map(|d| (d.robot.as_str(), d.other.as_str(), d.step)).collect();
    assert_eq!(detours, [("west2", "west1", 7)]);
    assert_eq!(
        report::meetings_line(&planned.report, &planned.overlaps),
        "Meetings: 2 waits (38.2 s), 1 detours (5.2 m longer); overlap check: 0 overlaps."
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
    assert_eq!(pairs, [("west2", "east2"), ("west1", "east1"), ("west1", "west2")], "{found:?}");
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
    // Aisle 1: west1 from 1.5 m at 0.5 m/s, east1 from 16.5 m at 0.4 m/s: 15 - 0.9 t <
    // 0.6 from 16 s, they pass at 16.67 s, 0.9 t - 15 >= 0.6 from 17.33 s (west1 stops at
    // 10.5 m only at 18 s).
    window(&found[1], 16.0, 52.0 / 3.0, 50.0 / 3.0);
    // Then west2, bound for the bay by the east, drives through west1, which stands at the
    // middle aisle's east mouth from 28.8 s on.
    assert!(found[2].from > 28.7, "{:?}", found[2]);
}

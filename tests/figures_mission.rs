//! The figures the mission and fleet examples print, pinned on missions small enough to
//! work out by hand: path lengths, durations, start and end times, the makespan, the
//! search's node and request counts, a wait and what it does to the fleet table's row,
//! and the holonomic comparison's percentages.

use std::time::Duration;

use htn_support::mission::fleet::FleetFigures;
use htn_support::mission::{compare, file, report, small};

/// One robot (radius 0.5 m, 1 m/s, facing +x) at (5, 15) and objective A at (25, 15), no
/// obstacle: a photo of A, then a sample at A.
fn one_robot() -> String {
    small::text(
        "one robot",
        [40.0, 30.0],
        &[("r1", [5.0, 15.0], 0.0)],
        &[("A", [25.0, 15.0])],
        r#"objects = [{ name = "camera", type = "camera" }, { name = "drill", type = "drill" }]
facts = [["has_camera", "r1", "camera"], ["has_drill", "r1", "drill"]]
tasks = [["photo_at", "A"], ["sample_at", "A"]]"#,
    )
}

/// The first two lines of a plan table.
const TABLE_HEAD: &str = "| step | action | arguments | start pose | end pose | path (m) | duration (s) | start (s) | end (s) |\n\
                          |---|---|---|---|---|---|---|---|---|\n";

fn planned(text: &str) -> report::Planned {
    let mission = file::parse(text).expect("a valid mission");
    match report::plan(&mission).expect("a coherent mission") {
        Ok(planned) => planned,
        Err(failure) => panic!("no plan: {failure}"),
    }
}

/// The photo needs 3 to 8 m from A facing it: the nearest such pose on the way is 8 m
/// short of A, (17, 15), 12 m ahead, 12 s at 1 m/s, facing A already. The sample needs
/// 1 m or less: (24, 15), 7 m and 7 s further. 19 m, 19 s, one robot: makespan 19 s.
#[test]
fn one_robot_photo_then_sample_has_its_lengths_times_and_makespan() {
    let p = planned(&one_robot());
    assert_eq!(
        report::table(&p.report),
        TABLE_HEAD.to_owned()
            + "| 1 | photo | r1 A | (5.0, 15.0, 0°) | (17.0, 15.0, 0°) | 12.0 | 12.0 | 0.0 | 12.0 |\n\
             | 2 | sample | r1 A | (17.0, 15.0, 0°) | (24.0, 15.0, 0°) | 7.0 | 7.0 | 12.0 | 19.0 |\n\
             | **total** | 2 actions | | | | 19.0 | 19.0 | | makespan 19.0 |\n"
    );
    let t = &p.report.totals;
    assert!((t.length - 19.0).abs() < 1e-6 && (t.makespan - 19.0).abs() < 1e-6, "{t:?}");
    // Costs: photo 1 + 12 m, sample 5 + 7 m.
    assert!((t.cost - 25.0).abs() < 1e-6, "{t:?}");
    assert!(p.advice.is_empty(), "sampling first would make the photo back away from A");
    assert!(p.report.waits.is_empty() && p.report.detours.is_empty());
}

/// Depth first, the root plus one node per child pushed: photo_at's `nearest_camera`
/// (its `done` branch does not apply), the photo, sample_at's `nearest_drill`, the
/// sample: 5 nodes, no backtrack. One attitude request per action, no behaviour request
/// (neither action has one). The tasks are unordered (the file's default), so the root
/// ranks its two candidates nearest first: one information request each (one rover to
/// measure for each method's first decomposition); after that the photo, a primitive
/// task, goes first unmeasured, and then one candidate is left. Ordered, nothing is
/// ranked: no information request.
#[test]
fn one_robot_search_counts_its_nodes_and_requests() {
    let counts = |text: &str| {
        let s = planned(text).stats;
        (s.nodes, s.backtracks, s.attitude_requests, s.behaviour_requests, s.information_requests)
    };
    assert_eq!(counts(&one_robot()), (5, 0, 2, 0, 2));
    let mut s = planned(&one_robot()).stats;
    s.elapsed = Duration::from_micros(2_460);
    assert_eq!(
        report::stats_line(&s),
        "5 nodes, 0 backtracks, 2 attitude + 0 behaviour + 2 information requests, 2.5 ms"
    );
    assert_eq!(counts(&one_robot().replace("[mission]\n", "[mission]\nordered = true\n")), (5, 0, 2, 0, 0));
}

/// r1 drives east from (5, 15) to photograph A at (33, 15) from (25, 15); r2 drives north
/// from (15, 5) to sample B at (15, 26) from (15, 25). Both pass (15, 15) at t = 10 s. With
/// one held back w seconds, the centres are sqrt(u² + (u - w)²) apart, at least w / √2;
/// the disks (0.5 m each, 5 % margin) need 1.025 m: w >= 1.45 s, waits in 0.1 s steps:
/// 1.5 s. Each motion is 20 m, 20 s; the sum is 40 s, the makespan 21.5 s.
fn crossing() -> String {
    small::text(
        "crossing",
        [40.0, 40.0],
        &[("r1", [5.0, 15.0], 0.0), ("r2", [15.0, 5.0], std::f64::consts::FRAC_PI_2)],
        &[("A", [33.0, 15.0]), ("B", [15.0, 26.0])],
        r#"objects = [{ name = "camera", type = "camera" }, { name = "drill", type = "drill" }]
facts = [["has_camera", "r1", "camera"], ["has_drill", "r2", "drill"]]
tasks = [["photo_at", "A"], ["sample_at", "B"]]"#,
    )
}

#[test]
fn two_crossing_robots_one_waits_and_the_fleet_row_shows_it() {
    let p = planned(&crossing());
    let r = &p.report;
    assert!(p.meeting.is_none(), "{:?}", p.meeting);
    assert_eq!(r.waits.len(), 1, "{:?}", r.waits);
    assert!((r.waits[0].seconds - 1.5).abs() < 1e-9, "{:?}", r.waits);
    assert!((r.totals.makespan - 21.5).abs() < 1e-6, "{:?}", r.totals);
    let f = FleetFigures::of(r);
    assert!((f.sequential - 40.0).abs() < 1e-6, "{f:?}");
    // 40 / 21.5 = 1.86.
    assert_eq!(
        f.row(2, 2, Duration::from_millis(3)),
        "| 2 | 2 | 2 | 3.0 | 21.5 | 40.0 | 1.9 | 1.5 in 1 | 0 |"
    );
    let w = &r.waits[0];
    // The plan samples B first (step 1, r2) and photographs A second (step 2, r1): the
    // later step is the one held back, so r1 waits for r2.
    let actions: Vec<&str> = r.steps.iter().map(|s| s.action.as_str()).collect();
    assert_eq!(actions, ["sample", "photo"]);
    assert_eq!((w.step, w.robot.as_str(), w.other.as_str()), (2, "r1", "r2"));
    assert_eq!(
        report::wait_line(w),
        format!("{} waits 1.5 s before step {} to let {} pass.", w.robot, w.step, w.other)
    );
    // The same robots on parallel lanes 10 m apart (r2 from (5, 25) to sample (26, 25))
    // never meet: no wait, both done at 20 s, twice as fast as one after the other.
    let apart = crossing().replace("[15, 5]", "[5, 25]").replace("[15, 26]", "[26, 25]");
    let apart = planned(&apart).report;
    assert!(apart.waits.is_empty() && apart.detours.is_empty(), "{:?}", apart.waits);
    assert_eq!(
        FleetFigures::of(&apart).row(2, 2, Duration::from_millis(3)),
        "| 2 | 2 | 2 | 3.0 | 20.0 | 40.0 | 2.0 | 0.0 in 0 | 0 |"
    );
    let detour = report::DetourReport { step: 3, robot: "r1".into(), other: "r2".into(), longer: 2.46 };
    assert_eq!(report::detour_line(&detour), "r1 goes round r2 in step 3 (2.5 m longer).");
}

/// The tasks in the order C (45, 15) then A (25, 15), from (5, 15): C's photo pose is
/// (37, 15), 32 m; then back to 8 m from A, (33, 15), 4 m more: 36 m. A first: 12 m to
/// (17, 15), then 20 m to (37, 15): 32 m. The advice swaps steps 1 and 2 and saves 4 m.
fn far_first() -> String {
    small::text(
        "far first",
        [60.0, 30.0],
        &[("r1", [5.0, 15.0], 0.0)],
        &[("A", [25.0, 15.0]), ("C", [45.0, 15.0])],
        r#"ordered = true
objects = [{ name = "camera", type = "camera" }]
facts = [["has_camera", "r1", "camera"]]
tasks = [["photo_at", "C"], ["photo_at", "A"]]"#,
    )
}

#[test]
fn the_swap_advice_saves_the_hand_computed_metres() {
    let p = planned(&far_first());
    assert_eq!(p.advice.len(), 1);
    assert_eq!(
        report::advice_line(&p.advice[0]),
        "Advice taken: swapping (photo r1 C) and (photo r1 A) (steps 1 and 2) saves 4.0 m."
    );
    assert!((p.advice[0].saves - 4.0).abs() < 1e-9, "{:?}", p.advice);
    assert!((p.report.totals.length - 32.0).abs() < 1e-6 && (p.report.totals.makespan - 32.0).abs() < 1e-6);
}

/// The holonomic comparison matches steps by action and arguments: a vehicle whose
/// photo approach is 15 m instead of 12 m drives 25 % longer there and 3 / 19 = 15.8 %
/// longer in all.
#[test]
fn the_holonomic_comparison_gives_each_step_its_percentage() {
    let holonomic = planned(&one_robot()).report;
    let mut vehicle = holonomic.clone();
    vehicle.steps[0].approach.as_mut().expect("the photo's approach").length = 15.0;
    vehicle.totals.length += 3.0;
    let c = compare::compare(&vehicle, &holonomic);
    assert_eq!(
        compare::table(&c),
        "| step | action | holonomic (m) | this vehicle (m) | longer |\n\
         |---|---|---|---|---|\n\
         | 1 | photo r1 A | 12.0 | 15.0 | +25.0 % |\n\
         | 2 | sample r1 A | 7.0 | 7.0 | +0.0 % |\n\
         | **total** | | 19.0 | 22.0 | +15.8 % |\n"
    );
    // A step the other plan lacks has no holonomic length and no percentage.
    let mut other = holonomic.clone();
    other.steps[1].args[1] = "B".into();
    let c = compare::compare(&holonomic, &other);
    assert_eq!(c.rows[1].holonomic, None);
    assert!(compare::table(&c).contains("| 2 | sample r1 A | - | 7.0 | - |"));
}

/// A sweep of zone Z (the square 3..7 x 28..32, centre (5, 30)) by r1 at (5, 5): the
/// sensor is calibrated first (no motion); the sweep's attitude asks 10 to 20 m from the
/// centre with the zone abeam to the left at full speed. Turning is free, so any point of
/// the annulus will do: the nearest, (5, 10), 5 m north, facing east. The behaviour is 10
/// s straight at 1 m/s: to (15, 10). The step drives 5 + 10 = 15 m in 15 s. Nodes: the
/// root, sweep_zone's `calibrate_first` (`calibrated_sensor` does not apply), calibrate,
/// sweep: 4; one attitude and one behaviour request, the sweep's.
#[test]
fn a_sweep_adds_its_behaviour_leg_to_its_approach() {
    let zone = "[[world.places]]\nname = \"Z\"\nshape = { zone = [[3, 28], [7, 28], [7, 32], [3, 32]] }\n\n[mission]";
    let text = small::text(
        "sweep",
        [40.0, 40.0],
        &[("r1", [5.0, 5.0], 0.0)],
        &[],
        r#"objects = [{ name = "sensor", type = "side_sensor" }]
facts = [["has_side_sensor", "r1", "sensor"]]
tasks = [["sweep_zone", "Z"]]"#,
    )
    .replace("[mission]", zone);
    let p = planned(&text);
    assert_eq!(
        report::table(&p.report),
        TABLE_HEAD.to_owned()
            + "| 1 | calibrate | r1 sensor | (5.0, 5.0, 0°) | (5.0, 5.0, 0°) | 0.0 | 0.0 | 0.0 | 0.0 |\n\
             | 2 | sweep | r1 Z | (5.0, 5.0, 0°) | (15.0, 10.0, 0°) | 15.0 | 15.0 | 0.0 | 15.0 |\n\
             | **total** | 2 actions | | | | 15.0 | 15.0 | | makespan 15.0 |\n"
    );
    let s = &p.stats;
    assert_eq!(
        (s.nodes, s.backtracks, s.attitude_requests, s.behaviour_requests, s.information_requests),
        (4, 0, 1, 1, 0)
    );
}

/// r1 calibrates the side sensor it shares with r2 (no motion, 0 s), and r2 sweeps zone
/// Z with it: the sweep reads `calibrated(s)`, so it waits for the calibration, and
/// starts `separation` seconds after it ends. Planned with 2 s, the sweep (20.4 s) runs
/// from 2 s to 22.4 s; with none, from 0 to 20.4 s. The advice pass, which schedules a
/// plan again when it exchanges steps, must keep that separation.
#[test]
fn a_step_waiting_for_another_robot_s_step_starts_the_separation_after_it() {
    use htn::SearchConfig;
    use htn::geometric::GeometricPlanner;
    let text = small::text(
        "shared sensor",
        [60.0, 40.0],
        &[("r1", [8.0, 15.0], 0.0), ("r2", [5.0, 15.0], 0.0)],
        &[],
        r#"objects = [{ name = "s", type = "side_sensor" }]
facts = [["has_side_sensor", "r1", "s"], ["has_side_sensor", "r2", "s"]]
tasks = [["calibrate", "r1", "s"], ["sweep", "r2", "Z"]]
ordered = true"#,
    )
    .replace(
        "\n[mission]",
        "\n[[world.places]]\nname = \"Z\"\nshape = { zone = [[28, 26], [36, 26], [36, 32], [28, 32]] }\n\n[mission]",
    );
    let mission = file::parse(&text).expect("a valid mission");
    let times = |separation: f64| {
        let geo =
            GeometricPlanner::new(geo_planner::GeoPlanner::new(mission.world.clone()), &mission.problem)
                .expect("a planner");
        let config = SearchConfig::first_plan().with_separation(separation);
        let p = report::plan_with(&mission, geo, config).expect("coherent").expect("a plan");
        let sweep = &p.report.steps[1];
        assert_eq!((sweep.action.as_str(), p.advice.len()), ("sweep", 0));
        let round = |x: f64| (x * 10.0).round() / 10.0;
        (round(sweep.time.start), round(sweep.time.end), round(p.report.totals.makespan))
    };
    assert_eq!(times(0.0), (0.0, 20.4, 20.4));
    assert_eq!(times(2.0), (2.0, 22.4, 22.4));
}

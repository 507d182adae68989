//! IPC-2002 Rovers, temporal track: every problem p01-p20 planned by `rover --temporal`'s
//! code gets a plan that the independent temporal checker (`common/temporal.rs`, which
//! shares no code with the planner) accepts: durations as the PDDL says, conditions at
//! start, over all and at end, energy never short, one communication at a time on the
//! lander's channel, goals reached. Skips when `../shared/benchmarks` is absent.

use htn_support::check as common;
use htn_support::rovers::temporal;

use std::path::{Path, PathBuf};

use htn::prelude::*;

fn bench_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/rovers-time-ipc2002");
    dir.join("domain.pddl").exists().then_some(dir)
}

#[test]
fn every_temporal_plan_is_valid_and_rovers_act_in_parallel() {
    let Some(dir) = bench_dir() else {
        eprintln!("skipped: ../shared/benchmarks/rovers-time-ipc2002 is absent");
        return;
    };
    let domain = common::temporal::domain(&std::fs::read_to_string(dir.join("domain.pddl")).unwrap());
    let mut total = 0.0;
    let mut overlapping = 0;
    for i in 1..=20 {
        let path = dir.join(format!("p{i:02}.pddl"));
        let (loaded, solved) = temporal::solve(&path, &SearchConfig::default()).unwrap();
        let solution = solved.unwrap();
        let text = temporal::format(&solution.plan, &loaded.problem.objects);
        let src = std::fs::read_to_string(&path).unwrap();
        let makespan =
            common::temporal::check(&domain, &src, &text).unwrap_or_else(|e| panic!("p{i:02}: {e}\n{text}"));
        assert!(
            (makespan - solution.plan.makespan()).abs() < 0.01,
            "p{i:02}: the checker's makespan (3 decimals)"
        );
        if solution.plan.makespan() < solution.plan.sequential_duration() - 1.0 {
            overlapping += 1;
        }
        total += makespan;
    }
    assert!(overlapping >= 15, "steps overlap in most problems: {overlapping}/20");
    assert!(total < 5030.0, "total makespan {total:.1} beats LPG-td's first solutions (about 5,030)");
}

#[test]
fn the_checker_refuses_what_the_pddl_forbids() {
    let Some(dir) = bench_dir() else { return };
    let domain = common::temporal::domain(&std::fs::read_to_string(dir.join("domain.pddl")).unwrap());
    let src = std::fs::read_to_string(dir.join("p01.pddl")).unwrap();
    // rover0 starts at waypoint3 with 50 units of energy.
    let wrong_duration = "0.000: (navigate rover0 waypoint3 waypoint0) [4.000]\n";
    assert!(common::temporal::check(&domain, &src, wrong_duration).unwrap_err().contains("duration"));
    let not_there = "0.000: (navigate rover0 waypoint1 waypoint2) [5.000]\n";
    assert!(common::temporal::check(&domain, &src, not_there).unwrap_err().contains("at start"));
    let moved_away = "0.000: (navigate rover0 waypoint3 waypoint0) [5.000]\n\
                      1.000: (navigate rover0 waypoint0 waypoint3) [5.000]\n";
    assert!(common::temporal::check(&domain, &src, moved_away).is_err(), "not at waypoint0 before arriving");
    let too_little = (0..7)
        .map(|k| {
            let (a, b) = if k % 2 == 0 { ("waypoint3", "waypoint0") } else { ("waypoint0", "waypoint3") };
            format!("{}.000: (navigate rover0 {a} {b}) [5.000]\n", 6 * k)
        })
        .collect::<String>();
    let e = common::temporal::check(&domain, &src, &too_little).unwrap_err();
    assert!(e.contains("energy"), "the seventh drive lacks energy: {e}");
}

#[test]
fn the_checker_lets_one_rover_overlap_only_as_the_pddl_does() {
    let Some(dir) = bench_dir() else { return };
    let domain = common::temporal::domain(&std::fs::read_to_string(dir.join("domain.pddl")).unwrap());
    let src = std::fs::read_to_string(dir.join("p01.pddl")).unwrap();
    let check = |plan: &str| common::temporal::check(&domain, &src, plan);
    // rover0 at waypoint3 samples rock there and calibrates meanwhile (objective1 is
    // visible from waypoint3): both need only `over all (at rover0 waypoint3)`.
    let sample = "0.000: (sample_rock rover0 rover0store waypoint3) [8.000]\n";
    let together = format!("{sample}0.010: (calibrate rover0 camera0 objective1 waypoint3) [5.000]\n");
    // A prefix of a plan: all it checks holds, the goal is not reached yet.
    let e = check(&together).unwrap_err();
    assert!(e.starts_with("goal"), "overlapping at one waypoint is allowed: {e}");
    // Both spend energy at start: closer than VAL's epsilon they interfere.
    let same_instant = format!("{sample}0.000: (calibrate rover0 camera0 objective1 waypoint3) [5.000]\n");
    let e = check(&same_instant).unwrap_err();
    assert!(e.contains("simultaneous") && e.contains("energy"), "{e}");
    // Driving away breaks the sample's `over all (at rover0 waypoint3)`.
    let drives_off = format!("{sample}2.000: (navigate rover0 waypoint3 waypoint0) [5.000]\n");
    assert!(check(&drives_off).unwrap_err().contains("over all"));
    // An image needs `calibrated` over all: not before the calibration ends.
    let early_image = "0.000: (calibrate rover0 camera0 objective1 waypoint3) [5.000]\n\
                       1.000: (take_image rover0 waypoint3 objective1 camera0 high_res) [7.000]\n";
    assert!(check(early_image).unwrap_err().contains("calibrated"));
    // The store is taken at the sample's start: a second sample cannot overlap it.
    let two_samples = format!("{sample}1.000: (sample_soil rover0 rover0store waypoint3) [10.000]\n");
    assert!(check(&two_samples).unwrap_err().contains("empty"));
}

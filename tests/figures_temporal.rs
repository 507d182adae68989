//! The makespan table of `rover --temporal`, pinned on a one-goal problem worked out by
//! hand and on outcomes made up for the table's totals.

use std::time::Duration;

use htn::SearchConfig;
use htn_support::rovers::temporal::{self, Outcome};

/// rover0 at waypoint2 drives waypoint2 - waypoint0 - waypoint1, samples the soil at
/// waypoint1 and sends it to the lander at waypoint0, which it sees from there; 50 units
/// of energy, enough for everything (8 + 8 + 3 + 4).
const ONE_SOIL_GOAL: &str = "(define (problem one-soil) (:domain Rover)
(:objects general - Lander colour - Mode rover0 - Rover rover0store - Store
  waypoint0 waypoint1 waypoint2 - Waypoint camera0 - Camera objective0 - Objective)
(:init
  (visible waypoint1 waypoint0) (visible waypoint0 waypoint1)
  (visible waypoint2 waypoint0) (visible waypoint0 waypoint2)
  (at_soil_sample waypoint1) (at_lander general waypoint0) (channel_free general)
  (at rover0 waypoint2) (available rover0) (store_of rover0store rover0) (empty rover0store)
  (equipped_for_soil_analysis rover0)
  (can_traverse rover0 waypoint2 waypoint0) (can_traverse rover0 waypoint0 waypoint2)
  (can_traverse rover0 waypoint0 waypoint1) (can_traverse rover0 waypoint1 waypoint0)
  (on_board camera0 rover0) (calibration_target camera0 objective0) (supports camera0 colour)
  (visible_from objective0 waypoint0)
  (= (energy rover0) 50) (= (recharge-rate rover0) 11))
(:goal (and (communicated_soil_data waypoint1)))
(:metric minimize (total-time)))";

/// Two navigates (5 s each), sample_soil (10 s), communicate_soil_data (10 s), each
/// waiting for the one before plus VAL's 0.01 s separation: 5 + 0.01 + 5 + 0.01 + 10 +
/// 0.01 + 10 = 30.03 s, 4 steps.
#[test]
fn one_soil_goal_has_its_makespan_and_steps() {
    let dir = std::env::temp_dir().join(format!("htn-figures-temporal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("one-soil.pddl");
    std::fs::write(&path, ONE_SOIL_GOAL).unwrap();
    let base = SearchConfig::default().with_node_limit(100_000);
    let outcomes = temporal::run(std::slice::from_ref(&path), None, &base).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let (makespan, steps) = outcomes[0].result.clone().unwrap();
    assert!((makespan - 30.03).abs() < 1e-9, "{makespan}");
    assert_eq!(steps, 4);
}

#[test]
fn the_table_adds_the_solved_makespans_and_every_time() {
    let outcome =
        |name: &str, result, ms| Outcome { name: name.into(), result, time: Duration::from_millis(ms) };
    let outcomes = [
        outcome("p01", Ok((30.03, 4)), 2),
        outcome("p02", Err("node limit".into()), 5),
        outcome("p03", Ok((12.5, 3)), 1),
    ];
    assert_eq!(
        temporal::table(&outcomes),
        "| problem | makespan | steps | time |\n|---|---:|---:|---:|\n\
         | p01 | 30.03 | 4 | 2.0 ms |\n\
         | p02 | no plan: node limit | | 5.0 ms |\n\
         | p03 | 12.50 | 3 | 1.0 ms |\n\
         | total (2/3) | 42.53 | | 8.0 ms |\n"
    );
}

//! The makespan table of `rover --temporal`, pinned on a one-goal problem worked out by
//! hand and on outcomes made up for the table's totals.

use std::time::Duration;

use htn::SearchConfig;
use htn_support::pddl_inputs;
use htn_support::rovers::temporal::{self, Outcome};

/// The one-soil-goal problem (`pddl_inputs::ONE_SOIL_GOAL`): two navigates (5 s each), sample_soil (10 s), communicate_soil_data (10 s), each
/// waiting for the one before plus VAL's 0.01 s separation: 5 + 0.01 + 5 + 0.01 + 10 +
/// 0.01 + 10 = 30.03 s, 4 steps.
#[test]
fn one_soil_goal_has_its_makespan_and_steps() {
    let dir = pddl_inputs::scratch("figures-temporal");
    let path = dir.join("one-soil.pddl");
    std::fs::write(&path, pddl_inputs::one_soil_goal_temporal()).unwrap();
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

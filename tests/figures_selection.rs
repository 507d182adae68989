//! The figures the oversubscribed example prints for a mission file, pinned on a mission
//! worked out by hand: which goals are chosen out of how many, their utility out of
//! what was offered, the plan's length and makespan, and the excess that explains a
//! dropped goal.

use htn::Planner;
use htn::geometric::GeometricPlanner;
use htn::selection::{self, Limits, Why};
use htn_support::mission::selection_table as table;
use htn_support::mission::{domain, file, small};

/// One rover at (5, 15), facing +x, 1 m/s, no obstacle. A photo needs 3 to 8 m from the
/// place, facing it: A (25, 15) is 12 m ahead (to 8 m short of it), B (5, 35) 12 m to the
/// left (turning costs no metres), C (45, 15) 32 m ahead. The budget is 30 m.
fn three_goals() -> String {
    small::text(
        "three goals",
        [60.0, 50.0],
        &[("r1", [5.0, 15.0], 0.0)],
        &[("A", [25.0, 15.0]), ("B", [5.0, 35.0]), ("C", [45.0, 15.0])],
        r#"objects = [{ name = "camera", type = "camera" }]
facts = [["has_camera", "r1", "camera"]]
goals = [
    { task = "photo r1 A", utility = 3 },
    { task = "photo r1 B", utility = 2 },
    { task = "photo r1 C", utility = 4 },
]
budget = { distance = 30 }"#,
    )
}

/// C alone needs 32 m: 2 m over, whatever else is chosen. A and B together fit: 12 m to
/// A's pose (17, 15), then from 23.32 m away (√(12² + 20²)) to 8 m from B, 15.32 m: 27.32
/// m. Chosen 2 of 3, utility 5 of 9. The greedy first selection's model estimates the
/// leg between two goals from the first one's place (not its pose, 8 m short of it) to
/// the second's, less the second's 8 m standoff (its distance from the start, 20 m, less
/// its approach, 12 m): A to B is √800 - 8 = 20.28 m, A then B 32.28 m, over the budget,
/// and B then A the same: greedy keeps A alone, utility 3; the improvement that follows
/// plans A and B for real (27.32 m) and adds B.
#[test]
fn two_of_three_goals_fit_and_the_third_is_two_metres_over_alone() {
    let m = file::parse(&three_goals()).unwrap_or_else(|e| panic!("{e:#}"));
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let start = geo.initial();
    let mut planner = Planner::for_domain(geo, &domain::DOMAIN).unwrap();
    let s = selection::select(&mut planner, &m.problem, &start, &m.goals, &m.budgets, &Limits::default())
        .unwrap();
    let mut chosen = s.chosen.clone();
    chosen.sort_unstable();
    assert_eq!(chosen, [0, 1]);
    assert_eq!((s.utility, s.greedy_utility), (5.0, 3.0));
    assert_eq!(table::offered(&m.goals), 9.0);
    assert_eq!(
        table::headline(&m.name, m.goals.len(), s.chosen.len(), s.utility, table::offered(&m.goals), 1.26),
        "three goals: 3 goals, chose 2 (utility 5 of 9) in 1.3 ms"
    );
    let plan = &s.solution.as_ref().expect("the chosen goals' plan").plan;
    assert_eq!(plan.steps.len(), 2);
    let metres = 12.0 + (544f64.sqrt() - 8.0);
    assert!((plan.length() - metres).abs() < 1e-6, "{} m, not {metres}", plan.length());
    assert_eq!(s.dropped.len(), 1);
    let d = &s.dropped[0];
    let Why::Distance { by, alone: true } = d.why else { panic!("{d}") };
    assert!((by - 2.0).abs() < 1e-6, "{by}");
    assert_eq!(
        d.to_string(),
        "dropped (photo r1 C) (utility 4): distance budget exceeded by 2.0 m even alone; only a larger budget makes room"
    );
}

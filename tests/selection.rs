//! Goal selection (`htn::selection`) on the mission domain and the real geometric
//! planner: a goal over budget alone, equal utilities, deadlines no plan meets, the best
//! plan so far at a limit, the explanations' texts, and mission files with goals.

use htn_support::mission::domain;
use htn_support::mission::file;

use htn::Planner;
use htn::geometric::{GeometricPlanner, Poses};
use htn::selection::{self, Budgets, Limits, Remedy, Selection, Stop, Why};

/// One rover at (5, 5) on a 100 x 60 map with a 20 m block; places near and far.
const WORLD: &str = r#"
name = "choices"

[world]
bounds = { min = [0, 0], max = [100, 60] }

[[world.obstacles]]
name = "block"
vertices = [[60, 20], [80, 20], [80, 40], [60, 40]]

[[world.robots]]
name = "r1"
radius = 0.5
max_speed = 2.0
start = { pose = { position = [5, 5], heading = 0 } }

[[world.places]]
name = "NEAR"
shape = { point = [15, 5] }

[[world.places]]
name = "FAR"
shape = { point = [95, 55] }

[[world.places]]
name = "A"
shape = { point = [5, 30] }

[[world.places]]
name = "B"
shape = { point = [30, 5] }

[[world.places]]
name = "INSIDE"
shape = { point = [70, 30] }

[mission]
objects = [{ name = "camera", type = "camera" }, { name = "drill", type = "drill" }]
facts = [["has_camera", "r1", "camera"], ["has_drill", "r1", "drill"]]
"#;

/// The world with `mission` (goals and budget) appended.
fn mission(mission: &str) -> file::Mission {
    file::parse(&format!("{WORLD}{mission}")).unwrap_or_else(|e| panic!("{e:#}"))
}

/// The mission's planner on the real geometry, and the robots' start.
fn planner(m: &file::Mission) -> (Planner<GeometricPlanner>, Poses) {
    let geo = GeometricPlanner::new(m.geo_planner(), &m.problem).unwrap();
    let start = geo.initial();
    (Planner::for_domain(geo, &domain::DOMAIN).unwrap(), start)
}

fn select(m: &file::Mission, limits: &Limits) -> Selection<htn::geometric::Trajectory> {
    let (mut planner, start) = planner(m);
    selection::select(&mut planner, &m.problem, &start, &m.goals, &m.budgets, limits).unwrap()
}

fn names(m: &file::Mission, goals: &[usize]) -> Vec<String> {
    goals.iter().map(|&g| m.goals[g].task.display(&m.problem.objects).to_string()).collect()
}

/// The plan of a selection keeps every budget: planned again, alone.
fn keeps_budgets(m: &file::Mission, chosen: &[usize]) -> bool {
    let (mut planner, start) = planner(m);
    selection::plan_subset(&mut planner, &m.problem, &start, &m.goals, &m.budgets, chosen).unwrap().is_some()
}

#[test]
fn a_goal_over_the_distance_budget_alone_is_dropped_with_the_excess() {
    let m = mission(
        r#"
[[mission.goals]]
task = "photo r1 FAR"
utility = 10

[[mission.goals]]
task = "photo r1 NEAR"
utility = 1

[mission.budget]
distance = 40
"#,
    );
    let s = select(&m, &Limits::default());
    assert_eq!(names(&m, &s.chosen), ["(photo r1 NEAR)"]);
    assert_eq!(s.utility, 1.0);
    assert_eq!(s.dropped.len(), 1);
    let d = &s.dropped[0];
    let Why::Distance { by, alone: true } = d.why else { panic!("{d}") };
    // About 100 m to within 8 m of FAR: more than 40 m over.
    assert!(by > 40.0 && by < 70.0, "{by}");
    assert_eq!(d.remedy, Remedy::RaiseBudget { tried: 0 });
    assert!(keeps_budgets(&m, &s.chosen));
}

#[test]
fn energy_over_the_robots_charge_alone_is_explained() {
    let m = mission(
        r#"
[[mission.goals]]
task = "photo r1 FAR"
utility = 10

[[mission.goals]]
task = "sample r1 NEAR"
utility = 2

[mission.budget]
energy = { r1 = 20 }
energy_per_metre = 1.0
"#,
    );
    let s = select(&m, &Limits::default());
    assert_eq!(names(&m, &s.chosen), ["(sample r1 NEAR)"]);
    let text = s.dropped[0].to_string();
    assert!(text.starts_with("dropped (photo r1 FAR) (utility 10): energy of r1 exceeded by "), "{text}");
    assert!(text.ends_with(" even alone; only a larger budget makes room"), "{text}");
}

#[test]
fn equal_utilities_keep_one_and_say_which_to_drop_for_the_other() {
    // A and B are each about 20 m away and 35 m apart: the budget affords one.
    let m = mission(
        r#"
[[mission.goals]]
task = "photo r1 A"
utility = 5

[[mission.goals]]
task = "photo r1 B"
utility = 5

[mission.budget]
distance = 25
"#,
    );
    let s = select(&m, &Limits::default());
    assert_eq!(s.chosen.len(), 1, "{:?}", s.dropped);
    assert_eq!(s.utility, 5.0);
    let kept = names(&m, &s.chosen).remove(0);
    let d = &s.dropped[0];
    assert!(matches!(d.why, Why::Distance { by, alone: false } if by > 0.0), "{d}");
    assert_eq!(d.remedy, Remedy::Drop { goals: vec![kept.clone()], utility: 5.0 });
    assert!(d.to_string().ends_with(&format!("; drop {kept} (utility 5) to afford it")), "{d}");
    assert!(keeps_budgets(&m, &s.chosen));
}

#[test]
fn a_deadline_no_plan_meets_drops_the_goal_even_alone() {
    // The photo of NEAR is at least 2 m away (1 s at 2 m/s); its deadline is 0.5 s.
    let m = mission(
        r#"
[[mission.goals]]
task = "photo r1 NEAR"
utility = 4
deadline = 0.5

[[mission.goals]]
task = "photo r1 B"
utility = 1
"#,
    );
    let s = select(&m, &Limits::default());
    assert_eq!(names(&m, &s.chosen), ["(photo r1 B)"]);
    let d = &s.dropped[0];
    let Why::Deadline { ref goal, by, alone: true } = d.why else { panic!("{d}") };
    assert_eq!(goal, "(photo r1 NEAR)");
    assert!(by > 0.0);
    let text = d.to_string();
    assert!(text.starts_with("dropped (photo r1 NEAR) (utility 4): its deadline missed by "), "{text}");
    assert!(text.ends_with(" s even alone; only a larger budget makes room"), "{text}");
}

#[test]
fn a_mission_deadline_no_plan_meets_chooses_nothing() {
    let m = mission(
        r#"
[[mission.goals]]
task = "photo r1 A"
utility = 3

[[mission.goals]]
task = "photo r1 B"
utility = 3

[mission.budget]
deadline = 0.5
"#,
    );
    let s = select(&m, &Limits::default());
    assert!(s.chosen.is_empty());
    assert_eq!(s.utility, 0.0);
    assert_eq!(s.solution.as_ref().map(|x| x.plan.steps.len()), Some(0), "the empty plan");
    for d in &s.dropped {
        assert!(matches!(d.why, Why::MissionDeadline { by, alone: true } if by > 0.0), "{d}");
        assert!(d.to_string().contains("mission deadline missed by"), "{d}");
    }
}

#[test]
fn an_unreachable_goal_says_why_in_the_planners_words() {
    let m = mission(
        r#"
[[mission.goals]]
task = "photo r1 INSIDE"
utility = 9

[[mission.goals]]
task = "photo r1 NEAR"
utility = 1
"#,
    );
    let s = select(&m, &Limits::default());
    assert_eq!(names(&m, &s.chosen), ["(photo r1 NEAR)"]);
    let d = &s.dropped[0];
    assert!(matches!(d.why, Why::Unreachable { .. }), "{d}");
    assert!(d.to_string().starts_with("dropped (photo r1 INSIDE) (utility 9): unreachable: "), "{d}");
    assert_eq!(d.remedy, Remedy::Nothing);
}

/// Ten goals around the map, a budget for some.
const MANY: &str = r#"
[[mission.goals]]
task = "photo r1 NEAR"
utility = 1
[[mission.goals]]
task = "photo r1 A"
utility = 4
[[mission.goals]]
task = "photo r1 B"
utility = 3
[[mission.goals]]
task = "sample r1 NEAR"
utility = 2
[[mission.goals]]
task = "sample r1 B"
utility = 5
[[mission.goals]]
task = "photo r1 FAR"
utility = 8
[[mission.goals]]
task = "sample r1 A"
utility = 6

[mission.budget]
distance = 90
energy = { r1 = 100 }
energy_per_metre = 1.0
"#;

#[test]
fn a_node_limit_returns_the_best_plan_so_far() {
    let m = mission(MANY);
    let limited = select(&m, &Limits { nodes: 1, ..Limits::default() });
    assert_eq!(limited.stopped, Some(Stop::Nodes(1)));
    assert!(limited.solution.is_some());
    assert!(limited.utility >= limited.greedy_utility);
    assert!(limited.utility > 0.0);
    assert!(keeps_budgets(&m, &limited.chosen), "the plan returned keeps every budget");
    let full = select(&m, &Limits::default());
    assert_eq!(full.stopped, None, "the branch and bound finishes on seven goals");
    assert!(full.utility >= limited.utility);
    assert!(keeps_budgets(&m, &full.chosen));
    assert_eq!(full.dropped.len() + full.chosen.len(), m.goals.len());
}

#[test]
fn a_time_limit_of_zero_still_returns_a_plan() {
    let m = mission(MANY);
    let s = select(&m, &Limits { time: std::time::Duration::ZERO, ..Limits::default() });
    assert_eq!(s.stopped, Some(Stop::Time(std::time::Duration::ZERO)));
    assert!(s.solution.is_some());
    assert!(keeps_budgets(&m, &s.chosen));
}

#[test]
fn the_choice_is_the_best_subset() {
    // Every subset of the seven goals, planned: none keeping the budgets is worth more.
    let m = mission(MANY);
    let s = select(&m, &Limits::default());
    let (mut planner, start) = planner(&m);
    let mut subsets =
        selection::SubsetPlanner::new(&mut planner, &m.problem, &start, &m.goals, &m.budgets).unwrap();
    let mut best = 0.0f64;
    for mask in 0u32..1 << m.goals.len() {
        let subset: Vec<usize> = (0..m.goals.len()).filter(|g| mask >> g & 1 == 1).collect();
        let u: f64 = subset.iter().map(|&g| m.goals[g].utility).sum();
        if u > best && subsets.plan(&subset).is_some() {
            best = u;
        }
    }
    assert_eq!(s.utility, best);
    assert!(s.utility < m.goals.iter().map(|g| g.utility).sum::<f64>(), "oversubscribed");
}

#[test]
fn bad_goals_in_mission_files_are_refused_with_where_and_what() {
    let bad = |text: &str| format!("{:#}", file::parse(&format!("{WORLD}{text}")).err().expect("refused"));
    let e = bad("[[mission.goals]]\ntask = \"photo r1 Q\"\nutility = 1\n");
    assert!(e.contains("[mission] goal 1 `(photo r1 Q)`") && e.contains("`NEAR`"), "{e}");
    let e = bad("[[mission.goals]]\ntask = \"foto r1 A\"\nutility = 1\n");
    assert!(e.contains("unknown task `foto`; the domain has: `photo`, `sample`"), "{e}");
    let e = bad("[[mission.goals]]\ntask = \"photo r1 A\"\nutility = 1\nvalue = 2\n");
    assert!(e.contains("unknown field `value`"), "{e}");
    let e = bad("[[mission.goals]]\ntask = \"photo r1 A\"\nutility = -1\n");
    assert!(e.contains("utility = -1 is not a number >= 0"), "{e}");
    let e =
        bad("[mission.budget]\nenergy = { r9 = 3 }\n[[mission.goals]]\ntask = \"photo r1 A\"\nutility = 1\n");
    assert!(e.contains("energy of `r9`: no such robot"), "{e}");
    let e = bad("[mission.budget]\ndistanse = 3\n");
    assert!(e.contains("unknown field `distanse`") && e.contains("did you mean `distance`?"), "{e}");
    let e = bad("");
    assert!(e.contains("no `tasks` and no `goals`"), "{e}");
}

#[test]
fn utilities_and_budgets_are_checked_by_the_library_too() {
    let m = mission("[[mission.goals]]\ntask = \"photo r1 A\"\nutility = 1\n");
    let (mut planner, start) = planner(&m);
    let mut goals = m.goals.clone();
    goals[0].utility = f64::NAN;
    let e =
        selection::select(&mut planner, &m.problem, &start, &goals, &Budgets::default(), &Limits::default());
    assert!(matches!(e, Err(selection::SelectionError::Utility { goal: 0, .. })));
    let budgets = Budgets { distance: Some(-1.0), ..Budgets::default() };
    let e = selection::select(&mut planner, &m.problem, &start, &m.goals, &budgets, &Limits::default());
    assert_eq!(
        e.err().map(|e| e.to_string()),
        Some("the distance budget is -1: a deadline or budget is a number >= 0".into())
    );
}

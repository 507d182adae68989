//! Online execution and plan repair: the decomposition tree, every event kind, an
//! impossible mission, an event during a behaviour leg, repairs re-checked by replay.

use htn_support::mission::domain;
use htn_support::mission::file;

use htn::execute::{Executor, Mission, Ran, Run, Scenario, Strategy};
use htn::{Planner, SearchConfig, TreeChild};

fn seed() -> file::Mission {
    file::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mission/seed.toml")))
        .unwrap()
}

fn mission(m: file::Mission) -> Mission<'static> {
    let config = SearchConfig::first_plan();
    Mission { domain: &domain::DOMAIN, problem: m.problem, world: m.world, config }
}

fn run(text: &str) -> Run {
    let m = mission(seed());
    let scenario = Scenario::parse(text, "test.toml").unwrap();
    Executor::new(&m).unwrap().run(&scenario).unwrap()
}

fn assert_valid(run: &Run) {
    assert!(run.stopped.is_none(), "{:?}", run.stopped);
    assert!(run.goals_reached);
    for r in &run.repairs {
        assert!(r.valid.is_ok(), "{}: {:?}", r.explanation, r.valid);
    }
}

/// The seed's plan under `config`; the first one is photo r1 A, sample r1 A, calibrate
/// r1 side_sensor, sweep r1 C, photo r1 B.
fn seed_plan(config: SearchConfig) -> htn::Plan<htn::geometric::Trajectory> {
    let m = seed();
    let geo =
        htn::geometric::GeometricPlanner::new(geo_planner::GeoPlanner::new(m.world.clone()), &m.problem)
            .unwrap();
    let start = geo.initial();
    let mut planner = Planner::for_domain(geo, &domain::DOMAIN).unwrap().with_config(config);
    planner.plan(&m.problem, start).unwrap().plan
}

/// Every step of `plan` stands once in its tree, under the seed's four mission tasks.
fn assert_tree_holds_each_step_once_under_the_mission_tasks(plan: &htn::Plan<htn::geometric::Trajectory>) {
    let mut steps = Vec::new();
    plan.tree.iter().for_each(|c| c.steps_into(&mut steps));
    steps.sort_unstable();
    assert_eq!(steps, (0..plan.len()).collect::<Vec<_>>());
    let objects = seed().problem.objects;
    let mut roots: Vec<String> = plan
        .tree
        .iter()
        .filter_map(|c| match c {
            TreeChild::Node(n) => Some(n.task.display(&objects).to_string()),
            TreeChild::Step(_) => None,
        })
        .collect();
    roots.sort();
    assert_eq!(roots, ["(photo_at A)", "(photo_at B)", "(sample_at A)", "(sweep_zone C)"]);
}

#[test]
fn the_tree_holds_every_step_once_under_the_mission_tasks() {
    let plan = seed_plan(SearchConfig::first_plan().with_record_tree(true));
    assert_tree_holds_each_step_once_under_the_mission_tasks(&plan);
    // Without asking, no tree.
    assert!(seed_plan(SearchConfig::first_plan()).tree.is_empty());
}

#[test]
fn stability_is_the_share_of_old_steps_found_with_their_arguments_each_once() {
    use htn::execute::repair::stability;
    let steps = seed_plan(SearchConfig::first_plan()).steps;
    let actions: Vec<String> = steps.iter().map(|s| format!("{} {:?}", s.name, s.args)).collect();
    assert_eq!(steps.len(), 5, "{actions:?}");
    assert_eq!((steps[0].name, steps[4].name), ("photo", "photo"), "{actions:?}");
    assert_ne!(steps[0].args, steps[4].args, "{actions:?}");
    assert_eq!(stability(&steps, &steps), 1.0);
    // photo r1 B dropped: 4 of 5 kept.
    assert_eq!(stability(&steps, &steps[..4]), 0.8);
    // A step added keeps every old one.
    assert_eq!(stability(&steps[..4], &steps), 1.0);
    // photo r1 B replaced by a second photo r1 A: the same action with other arguments
    // is not kept.
    let mut other = steps.clone();
    other[4].args = other[0].args.clone();
    assert_eq!(stability(&steps, &other), 0.8);
    // Matched by action and arguments both: photo r1 B is not photo r1 A, nor sample r1 A.
    assert_eq!(stability(&steps[4..], &steps[..2]), 0.0);
    // A new step matches one old step only: two old photo r1 A, one new.
    let twice = [steps[0].clone(), steps[0].clone()];
    assert_eq!(stability(&twice, &steps[..1]), 0.5);
    assert_eq!(stability(&steps[..4], &steps[1..]), 0.75);
    assert_eq!(stability(&[], &steps), 1.0);
    assert_eq!(stability(&steps, &[]), 0.0);
}

#[test]
fn a_mended_plan_keeps_every_step_once_in_its_tree() {
    let run = run("[[event]]\nkind = \"fail\"\naction = \"(photo r1 A)\"\n");
    assert_valid(&run);
    assert_eq!(run.repairs[0].strategy, Strategy::Subtree("(photo_at A)".to_owned()));
    assert_tree_holds_each_step_once_under_the_mission_tasks(&run.plan);
}

#[test]
fn an_obstacle_on_the_way_to_b_is_seen_and_mended() {
    let run = run(include_str!("../examples/repair/rock.toml"));
    assert_valid(&run);
    let r = &run.repairs[0];
    assert!(
        r.findings.iter().any(|f| f.action == "(photo r1 B)" && f.what.contains("new rock")),
        "{:?}",
        r.findings
    );
    assert!(r.stability >= 0.8);
}

#[test]
fn a_closed_zone_and_a_delay_keep_the_plan() {
    let run = run(
        "[[event]]\nkind = \"forbid\"\nt = 1\nname = \"closed\"\nvertices = [[20, 20], [26, 20], [26, 30], [20, 30]]\n\
         [[event]]\nkind = \"delay\"\nt = 5\nrobot = \"r1\"\nfactor = 2\n",
    );
    assert_valid(&run);
    assert_eq!(run.repairs.len(), 2);
}

#[test]
fn a_failed_action_is_redone_by_its_subtree() {
    let run = run("[[event]]\nkind = \"fail\"\naction = \"(photo r1 A)\"\n");
    assert_valid(&run);
    assert_eq!(run.repairs[0].strategy, Strategy::Subtree("(photo_at A)".to_owned()));
    assert!(run.executed.iter().any(|e| e.ran == Ran::Failed));
    let run = self::run("[[event]]\nkind = \"fail\"\naction = \"(photo r1 A)\"\neffects = true\n");
    assert_valid(&run);
    assert!(run.executed.iter().any(|e| e.ran == Ran::FailedInPlace));
}

#[test]
fn a_new_goal_is_planned_after_the_rest() {
    let run = run("[[event]]\nkind = \"goal\"\nt = 10\ntask = [\"sample_at\", \"B\"]\n");
    assert_valid(&run);
    assert!(matches!(run.repairs[0].strategy, Strategy::Appended(_)));
    assert!(run.plan.steps.iter().any(|s| s.name == "sample"));
}

#[test]
fn an_event_that_makes_the_mission_impossible_is_explained_and_the_prefix_kept() {
    // B walled in at 20 s: no pose sees it.
    let run = run(
        "[[event]]\nkind = \"forbid\"\nt = 20\nname = \"quarry\"\nvertices = [[70, 1], [95, 1], [95, 22], [70, 22]]\n",
    );
    let stopped = run.stopped.as_ref().expect("impossible");
    assert!(stopped.reason.contains("photo r1 B"), "{}", stopped.reason);
    assert!(!run.executed.is_empty());
    assert!(!run.goals_reached);
}

#[test]
fn an_event_during_a_behaviour_leg_stops_the_robot_or_lets_it_finish() {
    let m = mission(seed());
    let ex = Executor::new(&m).unwrap();
    // When the sweep's leg runs, and where.
    let mut t = 0.0;
    let mut at = None;
    for s in &ex.plan.steps {
        if let Some(leg) = &s.behaviour {
            let start = t + s.approach.as_ref().map_or(0.0, |a| a.duration);
            let mid = (leg.path.points[0] + leg.path.points[1].coords) / 2.0;
            at = Some((start + leg.duration * 0.25, mid));
        }
        t += s.duration();
    }
    let (when, mid) = at.expect("the sweep has a leg");
    let text = format!(
        "[[event]]\nkind = \"obstacle\"\nt = {when}\nname = \"boulder\"\nvertices = [[{}, {}], [{}, {}], [{}, {}]]\n",
        mid.x - 1.0,
        mid.y - 1.0,
        mid.x + 1.0,
        mid.y - 1.0,
        mid.x,
        mid.y + 1.0
    );
    let scenario = Scenario::parse(&text, "leg.toml").unwrap();
    let run = ex.run(&scenario).unwrap();
    assert!(
        run.executed.iter().any(|e| e.ran == Ran::Interrupted && e.action.starts_with("(sweep")),
        "{:?}",
        run.executed
    );
    assert!(run.stopped.is_some() || run.goals_reached);
    for r in &run.repairs {
        if r.strategy != Strategy::Impossible {
            assert!(r.valid.is_ok(), "{:?}", r.valid);
        }
    }
}

#[test]
fn unknown_keys_and_kinds_are_refused_with_a_hint() {
    let e = Scenario::parse("[[event]]\nkind = \"obstacel\"\nt = 1\n", "s.toml").unwrap_err().to_string();
    assert!(e.contains("obstacle"), "{e}");
    let e = Scenario::parse("[[event]]\nkind = \"delay\"\nt = 1\nrobot = \"r1\"\nfactr = 2\n", "s.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("factor"), "{e}");
    let e = Scenario::parse("[[event]]\nkind = \"delay\"\nt = 1\nrobot = \"r1\"\nfactor = 0.5\n", "s.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("1 or more"), "{e}");
}

#[test]
fn a_robot_driven_around_a_new_rock_still_ends_where_its_later_steps_start() {
    // A small rock on the middle of the first step's path, off its end pose: the step is
    // asked again for its old end pose, so the robot's later steps keep their motions.
    let m = mission(seed());
    let before = Executor::new(&m).unwrap().plan;
    let first = before.steps[0].approach.as_ref().unwrap();
    let pts = &first.path.points;
    // On the last leg, a little before the viewpoint: the way around it comes at the
    // photo's distance ring from another side, where the nearest viewpoint differs.
    let (a, b) = (pts[pts.len() - 2], pts[pts.len() - 1]);
    let h = 0.8;
    let c = b + (a - b).normalize() * 3.5;
    let text = format!(
        "[[event]]\nkind = \"obstacle\"\nt = 0\nname = \"pebble\"\nvertices = [[{}, {}], [{}, {}], [{}, {}], [{}, {}]]\n",
        c.x - h,
        c.y - h,
        c.x + h,
        c.y - h,
        c.x + h,
        c.y + h,
        c.x - h,
        c.y + h
    );
    let run = run(&text);
    assert_valid(&run);
    let r = &run.repairs[0];
    assert_eq!(r.findings.len(), 1, "{:?}", r.findings);
    assert!(r.findings[0].what.contains("pebble"), "{:?}", r.findings);
    let after = run.plan.steps[0].approach.as_ref().unwrap();
    assert!(after.path.points != first.path.points, "the path goes around the pebble");
    assert_eq!(after.path.end, first.path.end);
    for (old, new) in before.steps[1..].iter().zip(&run.plan.steps[1..]) {
        assert_eq!(
            old.approach.as_ref().map(|m| &m.path.points),
            new.approach.as_ref().map(|m| &m.path.points)
        );
    }
}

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
    assert_eq!(run.repairs.len(), 1);
    let r = &run.repairs[0];
    let findings: Vec<(usize, &str, &str)> =
        r.findings.iter().map(|f| (f.step, f.action.as_str(), f.what.as_str())).collect();
    assert_eq!(findings, [(4, "(photo r1 B)", "its approach is blocked by `new rock`; asked again")]);
    // The way to B is asked again around the rock and the rest holds: every step kept.
    assert_eq!(r.strategy, Strategy::Kept);
    assert_eq!(r.explanation, "no step broken: every remaining step kept");
    assert_eq!((r.stability, r.assignments), (1.0, 1.0));
    assert_eq!(
        r.advice,
        ["(photo r1 B): pose (72.5, 12.7) replaced by the nearest free one, (75.7, 16.8), 5.3 m away"]
    );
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

/// `ex` with `polygon` added to its world behind the events' back: no event names it, so
/// the monitor knows of no fresh obstacle.
fn with_unnamed_obstacle(ex: &mut Executor<'_>, polygon: &[[f64; 2]]) {
    let mut spec = ex.world.spec().clone();
    spec.obstacles.push(geo_planner::world::Obstacle {
        name: None,
        vertices: polygon.iter().map(|&[x, y]| nalgebra::Point2::new(x, y)).collect(),
    });
    ex.world = geo_planner::World::new(spec).unwrap();
    ex.geo = htn::execute::planner_on(&ex.world, &ex.mission().problem).unwrap();
}

/// (step, action, what) of each finding.
fn findings(watch: &htn::execute::Watch) -> Vec<(usize, String, String)> {
    watch.findings.iter().map(|f| (f.step, f.action.clone(), f.what.clone())).collect()
}

#[test]
fn the_monitor_names_the_blocked_step_by_its_place_in_the_plan_and_what_blocks_it() {
    let m = mission(seed());
    let mut ex = Executor::new(&m).unwrap();
    // The rock of examples/repair/rock.toml, on the last step's way to B (step 4 of 5),
    // with no event to name it.
    with_unnamed_obstacle(&mut ex, &[[64.0, 6.0], [72.0, 4.0], [74.0, 12.0], [66.0, 14.0]]);
    let watch = htn::execute::monitor::watch(&mut ex);
    assert_eq!(watch.broken, None, "its approach is asked again and found");
    assert_eq!(
        findings(&watch),
        [(4, "(photo r1 B)".to_owned(), "its approach is blocked; asked again".to_owned())]
    );
    // Named by the event that brought it, the finding says so.
    ex.fresh = vec!["new rock".to_owned(), "old wall".to_owned()];
    let watch = htn::execute::monitor::watch(&mut ex);
    assert_eq!(
        findings(&watch),
        [(
            4,
            "(photo r1 B)".to_owned(),
            "its approach is blocked by `new rock`, `old wall`; asked again".to_owned()
        )]
    );
}

#[test]
fn the_monitor_sees_a_robot_that_is_not_where_its_next_motion_starts() {
    let m = mission(seed());
    let mut ex = Executor::new(&m).unwrap();
    let start = ex.poses[0].pose.position;
    ex.poses[0].pose.position = start + nalgebra::Vector2::new(1.0, 0.0);
    let watch = htn::execute::monitor::watch(&mut ex);
    assert_eq!(watch.broken, None);
    assert_eq!(
        findings(&watch),
        [(0, "(photo r1 A)".to_owned(), "it starts elsewhere than planned; asked again".to_owned())]
    );
    // Where it was planned to start, nothing to say.
    ex.poses[0].pose.position = start;
    assert_eq!(findings(&htn::execute::monitor::watch(&mut ex)), []);
}

#[test]
fn the_monitor_breaks_the_plan_at_the_first_step_that_no_longer_replays() {
    let m = mission(seed());
    let mut ex = Executor::new(&m).unwrap();
    // B walled in: no pose sees it, so step 4, photo r1 B, cannot be asked again.
    with_unnamed_obstacle(&mut ex, &[[70.0, 1.0], [95.0, 1.0], [95.0, 22.0], [70.0, 22.0]]);
    let watch = htn::execute::monitor::watch(&mut ex);
    assert_eq!(watch.broken, Some(4));
    let reason = watch.reason.as_deref().unwrap();
    assert!(reason.starts_with("(photo r1 B): the attitude request"), "{reason}");
    assert!(watch.replayed.is_none());
}

#[test]
fn a_failed_later_action_is_redone_by_the_innermost_subtree_that_holds_it() {
    for (action, task) in [("(sample r1 A)", "(sample_at A)"), ("(photo r1 B)", "(photo_at B)")] {
        let run = run(&format!("[[event]]\nkind = \"fail\"\naction = \"{action}\"\n"));
        assert_valid(&run);
        assert_eq!(run.repairs.len(), 1);
        let r = &run.repairs[0];
        assert_eq!(r.strategy, Strategy::Subtree(task.to_owned()));
        let why = format!("{action} failed: its effects are missing, so its task is not done");
        assert_eq!(r.explanation, format!("{why}: re-decomposed {task}, the rest kept"));
        assert_eq!((r.stability, r.assignments), (1.0, 1.0));
        let ran: Vec<(&str, &Ran)> = run.executed.iter().map(|e| (e.action.as_str(), &e.ran)).collect();
        let failed = ran.iter().position(|(a, r)| *a == action && **r == Ran::Failed).unwrap();
        assert_eq!(ran[failed + 1], (action, &Ran::Done), "redone at once: {ran:?}");
        assert_tree_holds_each_step_once_under_the_mission_tasks(&run.plan);
    }
}

/// The seed's mission with its goals nested one level deeper: `(survey_at A)` (a photo
/// and a sample of A, each by its own method), then the sweep of C and the photo of B.
fn nested_seed() -> Mission<'static> {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mission/seed.toml")).unwrap();
    let (head, _) = text.split_once("tasks = [").unwrap();
    let text =
        format!("{head}tasks = [[\"survey_at\", \"A\"], [\"sweep_zone\", \"C\"], [\"photo_at\", \"B\"]]\n");
    mission(file::parse(&text).unwrap())
}

/// The tree as nested task names, steps by their index: `(survey_at A)[(photo_at A)[0] ...]`.
fn tree_outline(plan: &htn::Plan<htn::geometric::Trajectory>, objects: &htn::Objects) -> String {
    fn outline(c: &TreeChild, objects: &htn::Objects) -> String {
        match c {
            TreeChild::Step(i) => i.to_string(),
            TreeChild::Node(n) => {
                let inner: Vec<String> = n.children.iter().map(|k| outline(k, objects)).collect();
                format!("{}[{}]", n.task.display(objects), inner.join(" "))
            }
        }
    }
    plan.tree.iter().map(|c| outline(c, objects)).collect::<Vec<_>>().join(" ")
}

#[test]
fn a_failed_action_in_a_nested_tree_is_redone_by_its_innermost_subtree_and_the_tree_keeps_its_shape() {
    let m = nested_seed();
    let objects = &m.problem.objects;
    let shape = "(survey_at A)[(photo_at A)[0] (sample_at A)[1]] (sweep_zone C)[2 3] (photo_at B)[4]";
    assert_eq!(tree_outline(&Executor::new(&m).unwrap().plan, objects), shape);
    // The photo of A fails: its own subtree is redone, not the survey around it.
    let scenario =
        Scenario::parse("[[event]]\nkind = \"fail\"\naction = \"(photo r1 A)\"\n", "t.toml").unwrap();
    let run = Executor::new(&m).unwrap().run(&scenario).unwrap();
    assert_valid(&run);
    assert_eq!(run.repairs[0].strategy, Strategy::Subtree("(photo_at A)".to_owned()));
    assert_eq!(tree_outline(&run.plan, objects), shape);
    // The sample of A fails after the photo ran: the survey cannot be redone (its photo
    // is done), the sample's subtree can.
    let scenario =
        Scenario::parse("[[event]]\nkind = \"fail\"\naction = \"(sample r1 A)\"\n", "t.toml").unwrap();
    let run = Executor::new(&m).unwrap().run(&scenario).unwrap();
    assert_valid(&run);
    assert_eq!(run.repairs[0].strategy, Strategy::Subtree("(sample_at A)".to_owned()));
    assert_eq!(tree_outline(&run.plan, objects), shape);
}

#[test]
fn replanning_keeps_the_tree_of_what_ran_and_replans_each_subtree_not_begun() {
    let m = nested_seed();
    let objects = &m.problem.objects;
    let mut ex = Executor::new(&m).unwrap();
    // The photo of A has run: the robot is where it took it.
    ex.poses[0] = ex.plan.steps[0].approach.as_ref().unwrap().path.end;
    ex.done = 1;
    let plan = htn::execute::repair::replan(&mut ex).unwrap();
    let names: Vec<String> = plan.steps.iter().map(|s| ex.name(s)).collect();
    assert_eq!(
        names,
        ["(photo r1 A)", "(sample r1 A)", "(calibrate r1 side_sensor)", "(sweep r1 C)", "(photo r1 B)"]
    );
    // The survey was under way: its part that ran stays under it, its sample (not begun)
    // is a task of its own again, and so are the sweep and the photo of B.
    assert_eq!(
        tree_outline(&plan, objects),
        "(survey_at A)[(photo_at A)[0]] (sample_at A)[1] (sweep_zone C)[2 3] (photo_at B)[4]"
    );
}

#[test]
fn the_check_of_a_plan_refuses_a_blocked_motion_a_step_out_of_the_tree_and_a_goal_without_subtree() {
    use htn::execute::RepairError;
    use htn::execute::repair::check;
    let m = mission(seed());
    let mut ex = Executor::new(&m).unwrap();
    assert!(check(&ex).is_ok());
    let plan = ex.plan.clone();
    // The last root, (photo_at B) over step 4, gone from the tree.
    ex.plan.tree.pop();
    assert!(matches!(check(&ex), Err(RepairError::Tree)), "{:?}", check(&ex));
    ex.plan = plan.clone();
    // A goal that arrived and has no subtree yet.
    ex.goals.push(ex.goals[0].clone());
    assert!(matches!(check(&ex), Err(RepairError::Goal)), "{:?}", check(&ex));
    ex.goals.pop();
    // As many goals as subtrees, but (photo_at A) twice and its subtree once: one has none.
    let goals = ex.goals.clone();
    ex.goals[1] = ex.goals[0].clone();
    assert!(matches!(check(&ex), Err(RepairError::Goal)), "{:?}", check(&ex));
    ex.goals = goals;
    // A rock on the way to B that the plan's motion was not asked around.
    with_unnamed_obstacle(&mut ex, &[[64.0, 6.0], [72.0, 4.0], [74.0, 12.0], [66.0, 14.0]]);
    match check(&ex) {
        Err(RepairError::Motion { step, reason }) => {
            assert_eq!((step.as_str(), reason.as_str()), ("(photo r1 B)", "its approach is blocked"))
        }
        other => panic!("{other:?}"),
    }
}

/// The seed's mission with a second rover, `r2`, with a camera (and a drill if `drill`),
/// parked in a pocket of rock east of B that opens to the west: the nearest camera to B,
/// so the plan gives it the photo of B (r1 stays the nearest drill to A).
fn two_rovers(drill: bool) -> Mission<'static> {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mission/seed.toml")).unwrap();
    let text = text
        .replace(
            "[[world.places]]\nname = \"A\"",
            "[[world.obstacles]]\nname = \"pocket\"\n\
             vertices = [[86, 0.5], [99.5, 0.5], [99.5, 9.5], [86, 9.5], [86, 8], [98, 8], [98, 2], [86, 2]]\n\n\
             [[world.robots]]\nname = \"r2\"\nradius = 1.0\nmax_speed = 2.0\nturn_rate = 1.0\n\
             start = { pose = { position = [94, 5], heading = 3.14159 }, speed = 0 }\n\n\
             [[world.places]]\nname = \"A\"",
        )
        .replace(
            "{ name = \"camera\", type = \"camera\" },",
            "{ name = \"camera\", type = \"camera\" },\n    { name = \"camera2\", type = \"camera\" },",
        )
        .replace(
            "[\"has_camera\", \"r1\", \"camera\"],",
            "[\"has_camera\", \"r1\", \"camera\"],\n    [\"has_camera\", \"r2\", \"camera2\"],",
        );
    let text = if drill {
        text.replace(
            "{ name = \"drill\", type = \"drill\" },",
            "{ name = \"drill\", type = \"drill\" },\n    { name = \"drill2\", type = \"drill\" },",
        )
        .replace(
            "[\"has_drill\", \"r1\", \"drill\"],",
            "[\"has_drill\", \"r1\", \"drill\"],\n    [\"has_drill\", \"r2\", \"drill2\"],",
        )
    } else {
        text
    };
    mission(file::parse(&text).unwrap())
}

#[test]
fn a_repair_that_gives_one_of_four_tasks_to_another_robot_keeps_three_quarters_of_the_assignments() {
    let m = two_rovers(false);
    let ex = Executor::new(&m).unwrap();
    let objects = &m.problem.objects;
    let shape = "(photo_at B)[0] (photo_at A)[1] (sample_at A)[2] (sweep_zone C)[3 4]";
    assert_eq!(tree_outline(&ex.plan, objects), shape);
    assert_eq!(ex.name(&ex.plan.steps[0]), "(photo r2 B)");
    // The pocket's mouth closes before anyone moves: r2 is walled in.
    let scenario = Scenario::parse(
        "[[event]]\nkind = \"obstacle\"\nt = 0\nname = \"landslide\"\nvertices = [[84, 1], [87, 1], [87, 9], [84, 9]]\n",
        "t.toml",
    )
    .unwrap();
    let run = ex.run(&scenario).unwrap();
    assert_valid(&run);
    let r = &run.repairs[0];
    assert_eq!(r.strategy, Strategy::Subtree("(photo_at B)".to_owned()));
    // (photo_at A, r1), (sample_at A, r1), (sweep_zone C, r1) kept; (photo_at B, r2) now r1's.
    assert_eq!(r.assignments, 0.75);
    // Of the five steps, the photo of B by r2 is replaced by one by r1, in its place.
    assert_eq!(r.stability, 0.8);
    assert_eq!(tree_outline(&run.plan, objects), shape);
    assert_eq!(run.executed[0].action, "(photo r1 B)");
}

#[test]
fn a_step_broken_behind_a_step_still_to_run_is_mended_in_its_place_and_the_steps_around_it_kept() {
    use htn_support::mission::domain::has_camera;
    let m = two_rovers(false);
    let objects = &m.problem.objects;
    let mut ex = Executor::new(&m).unwrap();
    let shape = "(photo_at B)[0] (photo_at A)[1] (sample_at A)[2] (sweep_zone C)[3 4]";
    assert_eq!(tree_outline(&ex.plan, objects), shape);
    // r1's camera is lost before anything runs: its photo of A (step 1) no longer
    // replays, r2's photo of B before it (step 0) and r1's steps after it still do.
    let (r1, camera) = (objects.get("r1").unwrap(), objects.get("camera").unwrap());
    assert!(ex.state.remove(has_camera::ID, &[r1, camera]));
    let watch = htn::execute::monitor::watch(&mut ex);
    assert_eq!(watch.broken, Some(1));
    let r = htn::execute::repair::repair(&mut ex, &watch);
    assert_eq!(r.strategy, Strategy::Subtree("(photo_at A)".to_owned()));
    assert!(r.valid.is_ok(), "{:?}", r.valid);
    let names: Vec<String> = ex.plan.steps.iter().map(|s| ex.name(s)).collect();
    assert_eq!(
        names,
        ["(photo r2 B)", "(photo r2 A)", "(sample r1 A)", "(calibrate r1 side_sensor)", "(sweep r1 C)"]
    );
    assert_eq!(tree_outline(&ex.plan, objects), shape);
    // 4 of 5 steps kept; (photo_at A) moved from r1 to r2, 3 of 4 assignments kept.
    assert_eq!((r.stability, r.assignments), (0.8, 0.75));
}

#[test]
fn after_a_step_ran_a_later_broken_step_is_mended_in_its_place_between_kept_steps() {
    let m = two_rovers(true);
    let objects = &m.problem.objects;
    let mut ex = Executor::new(&m).unwrap();
    let names = |ex: &Executor<'_>| -> Vec<String> { ex.plan.steps.iter().map(|s| ex.name(s)).collect() };
    assert_eq!(
        names(&ex),
        ["(photo r2 B)", "(photo r1 A)", "(sample r1 A)", "(calibrate r1 side_sensor)", "(sweep r1 C)"]
    );
    // r2's photo of B has run; then r1 loses its drill: step 2 breaks, step 1 before it
    // and steps 3 and 4 after it still replay.
    let r2 = ex.geo.robot_index(objects.get("r2").unwrap()).unwrap();
    ex.poses[r2] = ex.plan.steps[0].approach.as_ref().unwrap().path.end;
    ex.done = 1;
    let r = without_r1_s_drill_r2_samples_a(&mut ex);
    // Of the 4 remaining steps 3 kept; of the 3 remaining tasks' robots, (sample_at A) moved.
    assert_eq!((r.stability, r.assignments), (0.75, 2.0 / 3.0));
    // Before anything ran: two steps still to run before the broken one keep their places.
    let r = without_r1_s_drill_r2_samples_a(&mut Executor::new(&m).unwrap());
    assert_eq!((r.stability, r.assignments), (0.8, 0.75));
}

/// r1 loses its drill: step 2, its sample of A, breaks and is re-decomposed in its place
/// for r2, the steps around it kept.
fn without_r1_s_drill_r2_samples_a(ex: &mut Executor<'_>) -> htn::execute::Repair {
    use htn_support::mission::domain::has_drill;
    let objects = &ex.mission().problem.objects;
    let (r1, drill) = (objects.get("r1").unwrap(), objects.get("drill").unwrap());
    assert!(ex.state.remove(has_drill::ID, &[r1, drill]));
    let watch = htn::execute::monitor::watch(ex);
    assert_eq!(watch.broken, Some(2));
    let r = htn::execute::repair::repair(ex, &watch);
    assert_eq!(r.strategy, Strategy::Subtree("(sample_at A)".to_owned()));
    assert!(r.valid.is_ok(), "{:?}", r.valid);
    let names: Vec<String> = ex.plan.steps.iter().map(|s| ex.name(s)).collect();
    assert_eq!(
        names,
        ["(photo r2 B)", "(photo r1 A)", "(sample r2 A)", "(calibrate r1 side_sensor)", "(sweep r1 C)"]
    );
    let objects = &ex.mission().problem.objects;
    assert_eq!(
        tree_outline(&ex.plan, objects),
        "(photo_at B)[0] (photo_at A)[1] (sample_at A)[2] (sweep_zone C)[3 4]"
    );
    r
}

#[test]
fn a_broken_plan_with_a_goal_not_yet_planned_is_replanned_whole_not_mended_by_a_subtree() {
    use htn_support::mission::domain::has_camera;
    let m = two_rovers(false);
    let objects = &m.problem.objects;
    let mut ex = Executor::new(&m).unwrap();
    let (r1, camera) = (objects.get("r1").unwrap(), objects.get("camera").unwrap());
    assert!(ex.state.remove(has_camera::ID, &[r1, camera]));
    // A goal has arrived too: a second photo of B (the plan has one subtree for one).
    let photo_b = ex.goals.iter().find(|g| g.display(objects).to_string() == "(photo_at B)").unwrap().clone();
    ex.goals.push(photo_b);
    let watch = htn::execute::monitor::watch(&mut ex);
    assert_eq!(watch.broken, Some(1));
    let r = htn::execute::repair::repair(&mut ex, &watch);
    assert_eq!(r.strategy, Strategy::Replanned, "{}", r.explanation);
    assert!(r.valid.is_ok(), "{:?}", r.valid);
    let names: Vec<String> = ex.plan.steps.iter().map(|s| ex.name(s)).collect();
    assert_eq!(
        names,
        ["(photo r2 B)", "(photo r2 A)", "(sample r1 A)", "(calibrate r1 side_sensor)", "(sweep r1 C)"]
    );
    // The second photo of B finds B photographed: its subtree holds no step.
    assert_eq!(
        tree_outline(&ex.plan, objects),
        "(photo_at B)[0] (photo_at A)[1] (sample_at A)[2] (sweep_zone C)[3 4] (photo_at B)[]"
    );
}

#[test]
fn advice_names_each_moved_viewpoint_once_against_the_same_step_of_the_old_plan() {
    // The rock of examples/repair/rock.toml before anything runs: only the photo of B's
    // viewpoint moves; the photo and the sample of A, same name or same arguments, do not.
    let run = run(&include_str!("../examples/repair/rock.toml").replace("t = 30.0", "t = 0.0"));
    assert_valid(&run);
    assert_eq!(run.repairs.len(), 1);
    assert_eq!(
        run.repairs[0].advice,
        ["(photo r1 B): pose (72.5, 12.7) replaced by the nearest free one, (75.7, 16.8), 5.3 m away"]
    );
}

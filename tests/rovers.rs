//! Every IPC-2002 Rovers problem is solved by the hybrid domain and each plan is valid
//! for the PDDL domain, checked by the independent STRIPS checker.

use htn_support::check as common;

use htn_support::rovers::generate;
use htn_support::rovers::hand::hybrid as rovers_hybrid_hand;
use htn_support::rovers::hand::schema as rovers_schema_hand;
use htn_support::rovers::hybrid;
use htn_support::rovers::ipc;
use htn_support::rovers::load;
use htn_support::rovers::task_only;
use htn_support::rovers::vocabulary;
use htn_support::rovers::{domain_check, reach};

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::strips::check_plan_files;
use htn::Planner;

/// The repository's own copy of the IPC-2002 Rovers set (`data/rovers-ipc2002/`).
fn data() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data/rovers-ipc2002"))
}

#[test]
fn task_only_plans_for_all_twenty_problems_validate() {
    let dir = data();
    let domain = load::domain(&dir.join("domain.pddl")).expect("the Rovers domain of data/rovers-ipc2002");
    for i in 1..=20 {
        let path = dir.join(format!("p{i:02}.pddl"));
        let loaded = load::load(&domain, &path, load::Variant::TaskOnly, task_only::goal_task).unwrap();
        let solution = Planner::new(htn::NoGeometry)
            .plan(&loaded.problem, ())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let (text, len) = ipc::format(&solution.plan, &loaded.problem.objects, &domain);
        assert!(!text.contains("visit"), "bookkeeping operators stay out of IPC plans");
        let report = check_plan_files(dir.join("domain.pddl"), &path, &text)
            .unwrap_or_else(|e| panic!("{}: invalid plan: {e}\n{text}", path.display()));
        assert_eq!(report.steps, len);
    }
}

#[test]
fn hybrid_plans_for_all_twenty_problems_validate() {
    let dir = data();
    let domain = load::domain(&dir.join("domain.pddl")).expect("the Rovers domain of data/rovers-ipc2002");
    let mut total = 0;
    for i in 1..=20 {
        let path = dir.join(format!("p{i:02}.pddl"));
        let loaded = load::load(&domain, &path, load::Variant::Hybrid, hybrid::goal_task).unwrap();
        let config = htn::SearchConfig::first_plan();
        let mut planner = Planner::new(loaded.planner).with_config(config);
        let solution = planner
            .plan(&loaded.problem, loaded.positions.clone())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let (text, len) = ipc::format(&solution.plan, &loaded.problem.objects, &domain);
        let report = check_plan_files(dir.join("domain.pddl"), &path, &text)
            .unwrap_or_else(|e| panic!("{}: invalid plan: {e}\n{text}", path.display()));
        assert_eq!(report.steps, len);
        total += len;
    }
    // Fast Downward's LAMA-first totals 719 steps on these problems.
    assert!(total <= 719, "total plan length {total}");
}

#[test]
fn a_broken_hybrid_plan_is_rejected() {
    let dir = data();
    let domain = load::domain(&dir.join("domain.pddl")).unwrap();
    let path = dir.join("p03.pddl");
    let loaded = load::load(&domain, &path, load::Variant::Hybrid, hybrid::goal_task).unwrap();
    let solution = Planner::new(loaded.planner).plan(&loaded.problem, loaded.positions.clone()).unwrap();
    let (text, _) = ipc::format(&solution.plan, &loaded.problem.objects, &domain);
    // Drop the first navigate step: the rover is then not where its next action needs it.
    let broken: String = {
        let mut lines: Vec<&str> = text.lines().collect();
        let first_nav = lines.iter().position(|l| l.starts_with("(navigate")).expect("p03 needs to drive");
        lines.remove(first_nav);
        lines.join("\n")
    };
    let err = check_plan_files(dir.join("domain.pddl"), &path, &broken).unwrap_err();
    assert!(err.message.contains("does not hold"), "{err}");
}

#[test]
fn a_problem_with_an_unknown_goal_names_file_line_and_column() {
    let dir = data();
    let domain = load::domain(&dir.join("domain.pddl")).unwrap();
    let src = std::fs::read_to_string(dir.join("p01.pddl")).unwrap();
    let bad = src.replace("(communicated_soil_data waypoint2)", "(communicated_soil_data waypoint9)");
    let file = std::env::temp_dir().join("htn-rovers-bad-goal.pddl");
    std::fs::write(&file, bad).unwrap();
    let err = load::load(&domain, &file, load::Variant::Hybrid, hybrid::goal_task).err().expect("an error");
    let message = format!("{err:#}");
    assert!(message.contains("htn-rovers-bad-goal.pddl:"), "{message}");
    assert!(message.contains("waypoint9"), "{message}");
}

#[test]
fn the_dsl_and_hand_written_hybrid_domains_give_the_same_plans() {
    let dir = data();
    let domain = load::domain(&dir.join("domain.pddl")).unwrap();
    // The hand-written domain indexes predicates by hand: same order as the DSL's.
    for (i, p) in vocabulary::SCHEMA.predicates.iter().enumerate() {
        assert_eq!(rovers_schema_hand::SCHEMA.predicates[i].name, p.name);
    }
    for i in 1..=20 {
        let path = dir.join(format!("p{i:02}.pddl"));
        let plans: Vec<String> = [hybrid::goal_task as fn(&str) -> _, rovers_hybrid_hand::goal_task]
            .into_iter()
            .map(|goal_task| {
                let loaded = load::load(&domain, &path, load::Variant::Hybrid, goal_task).unwrap();
                let config = htn::SearchConfig::first_plan();
                let solution = Planner::new(loaded.planner)
                    .with_config(config)
                    .plan(&loaded.problem, loaded.positions.clone())
                    .unwrap();
                ipc::format(&solution.plan, &loaded.problem.objects, &domain).0
            })
            .collect();
        assert_eq!(plans[0], plans[1], "{}", path.display());
    }
}

/// p20 with every `can_traverse` edge into waypoint23 (a soil sample goal) removed.
fn p20_without_a_way_to_waypoint23() -> String {
    let src = std::fs::read_to_string(data().join("p20.pddl")).unwrap();
    let cut: String = src
        .lines()
        .filter(|l| !(l.contains("(can_traverse ") && l.trim_end().ends_with(" waypoint23)")))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(cut.len() < src.len(), "p20 has edges into waypoint23");
    cut
}

/// The unreachable goals of a problem text, and how long the check took.
fn unreachable(src: &str) -> (Vec<reach::Unreachable>, Duration) {
    let parsed = htn::pddl::parse_problem(src).unwrap();
    let started = Instant::now();
    let found = reach::unreachable_goals(&parsed);
    (found, started.elapsed())
}

#[test]
fn every_goal_of_the_ipc_and_generated_problems_is_reachable() {
    // The check must never refuse a solvable problem.
    for i in 1..=20 {
        let src = std::fs::read_to_string(data().join(format!("p{i:02}.pddl"))).unwrap();
        assert_eq!(unreachable(&src).0, vec![], "p{i:02}");
    }
    for scale in [1, 2, 4] {
        assert_eq!(unreachable(&generate::generate(&generate::preset(scale))).0, vec![], "x{scale}");
    }
}

#[test]
fn an_unreachable_goal_of_a_modified_p20_is_named_before_any_search() {
    let src = p20_without_a_way_to_waypoint23();
    let (found, took) = unreachable(&src);
    eprintln!("reachability check of p20 (modified): {took:?}");
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].goal, "(communicated_soil_data waypoint23)");
    assert!(
        found[0].why.starts_with(
            "no rover equipped for soil analysis (rover0, rover3, rover6) can traverse to waypoint23"
        ),
        "{}",
        found[0].why
    );
    // A debug build, on a loaded machine: the release build takes microseconds.
    assert!(took < Duration::from_millis(50), "{took:?}");
    // Through the loader, with file, line and column, for both variants.
    let path = Path::new("p20-cut.pddl");
    let domain = load::domain(&data().join("domain.pddl")).unwrap();
    for (variant, goal_task) in [
        (load::Variant::Hybrid, hybrid::goal_task as fn(&str) -> _),
        (load::Variant::TaskOnly, task_only::goal_task),
    ] {
        let loaded = load::load_str(&domain, &src, path, variant, goal_task).unwrap();
        assert_eq!(loaded.unreachable.len(), 1);
        let line = src.lines().position(|l| l == "(communicated_soil_data waypoint23)").unwrap() + 1;
        assert!(
            loaded.unreachable[0].starts_with(&format!(
                "p20-cut.pddl:{line}:1: goal `(communicated_soil_data waypoint23)` cannot be reached"
            )),
            "{}",
            loaded.unreachable[0]
        );
    }
}

#[test]
fn unreachable_goals_of_generated_problems_say_why() {
    let src = generate::generate(&generate::preset(1));
    let lander = src.lines().find_map(|l| l.trim().strip_prefix("(at_lander general ")).unwrap();
    let lander = lander.trim_end_matches(')');
    // No waypoint sees the lander: nothing can be sent.
    let blind: String = src
        .lines()
        .filter(|l| !(l.contains("(visible ") && l.trim_end().ends_with(&format!(" {lander})"))))
        .map(|l| format!("{l}\n"))
        .collect();
    let (found, _) = unreachable(&blind);
    assert_eq!(found.len(), 20, "every goal");
    assert!(
        found[0].why.starts_with(&format!("no waypoint is visible from the lander's waypoint {lander}")),
        "{}",
        found[0].why
    );
    // No imaging rover: the image goals, and only them.
    let no_camera: String =
        src.lines().filter(|l| !l.contains("(equipped_for_imaging ")).map(|l| format!("{l}\n")).collect();
    let (found, _) = unreachable(&no_camera);
    assert_eq!(found.len(), 5, "the 5 image goals: {found:?}");
    assert!(found.iter().all(|u| u.goal.starts_with("(communicated_image_data ")));
    assert!(
        found[0].why.contains("is on board an `available`, placed rover equipped for imaging"),
        "{}",
        found[0].why
    );
    // No rock samples left at a goal waypoint.
    let rock =
        src.lines().find_map(|l| l.strip_prefix("(communicated_rock_data ")).unwrap().trim_end_matches(')');
    let no_sample = src.replace(&format!("(at_rock_sample {rock})"), "");
    let (found, _) = unreachable(&no_sample);
    assert_eq!(found.len(), 1);
    assert_eq!(
        found[0].why,
        format!("there is no rock sample at {rock} (no `(at_rock_sample {rock})` in :init)")
    );
}

#[test]
fn a_domain_that_differs_from_the_compiled_one_is_refused_with_the_differences() {
    let compiled = htn::pddl::parse_domain(load::COMPILED_DOMAIN).unwrap();
    let differences = |edit: &dyn Fn(String) -> String| {
        let found = htn::pddl::parse_domain(&edit(load::COMPILED_DOMAIN.to_owned())).unwrap();
        domain_check::differences("domain.pddl", &found, &compiled)
    };
    assert_eq!(differences(&|s| s), Vec::<String>::new());
    // Renamed parameters and reordered literals are the same domain.
    let renamed = |s: String| {
        let (a, b) = (s.find("(:action drop").unwrap(), s.find("(:action calibrate").unwrap());
        let drop = s[a..b]
            .replace("?y", "?s")
            .replace("?x", "?r")
            .replace("(and (store_of ?s ?r) (full ?s)", "(and (full ?s) (store_of ?s ?r)");
        format!("{}{drop}{}", &s[..a], &s[b..])
    };
    assert_eq!(differences(&renamed), Vec::<String>::new());
    assert_eq!(
        differences(&|s| s.replace(
            ":parameters (?x - rover ?y - waypoint ?z - waypoint)",
            ":parameters (?x - rover ?y - rover ?z - waypoint)"
        )),
        vec![
            "action `navigate` in domain.pddl has 3 parameters, the compiled domain has 3 but parameter 2 is `?y - rover`, expected `waypoint`"
        ]
    );
    assert_eq!(
        differences(&|s| s.replace("(:action drop", "(:action drop_sample")),
        vec![
            "action `drop` of the compiled domain is missing from domain.pddl (renamed `drop_sample`?)",
            "action `drop_sample` in domain.pddl is not in the compiled domain, which has: navigate, sample_soil, sample_rock, drop, calibrate, take_image, communicate_soil_data, communicate_rock_data, communicate_image_data",
        ]
    );
    assert_eq!(
        differences(&|s| s.replacen("(at ?x ?p) (at_soil_sample ?p)", "(at_soil_sample ?p)", 1)),
        vec![
            "action `sample_soil` in domain.pddl lacks the precondition `(at ?x ?p)` of the compiled domain"
        ]
    );
    assert_eq!(
        differences(&|s| s.replace(":effect (and (not (full ?y)) (empty ?y)", ":effect (and (empty ?y) (not (available ?x))")),
        vec![
            "action `drop` in domain.pddl has the delete effect `(available ?x)`, which the compiled domain does not",
            "action `drop` in domain.pddl lacks the delete effect `(full ?y)` of the compiled domain",
        ]
        .into_iter()
        .rev()
        .collect::<Vec<_>>()
    );
    // Through the loader: the message names the file and says how to go on.
    let file = std::env::temp_dir().join(format!("htn-rovers-domain-{}.pddl", std::process::id()));
    std::fs::write(&file, load::COMPILED_DOMAIN.replace("(:action drop", "(:action drop_sample")).unwrap();
    let message = format!("{:#}", load::domain(&file).unwrap_err());
    let _ = std::fs::remove_file(&file);
    assert!(
        message.contains("does not match the Rovers domain compiled into this program (2 difference(s))"),
        "{message}"
    );
    assert!(message.contains("leave out --domain"), "{message}");
}

#[test]
fn a_negated_goal_is_refused_as_such() {
    let domain = load::domain(&data().join("domain.pddl")).unwrap();
    let src = std::fs::read_to_string(data().join("p01.pddl")).unwrap();
    let bad = src.replace("(communicated_soil_data waypoint2)", "(not (communicated_soil_data waypoint2))");
    let err = load::load_str(&domain, &bad, Path::new("neg.pddl"), load::Variant::Hybrid, hybrid::goal_task)
        .err()
        .expect("refused");
    let message = format!("{err:#}");
    assert!(message.starts_with("neg.pddl:"), "{message}");
    assert!(
        message.contains(
            "negated goal `(not (communicated_soil_data waypoint2))`: negated goals are not supported"
        ),
        "{message}"
    );
    assert!(!message.contains("not a Rovers goal"), "{message}");
}

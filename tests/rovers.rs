//! Every IPC-2002 Rovers problem is solved by the hybrid domain and each plan is valid
//! for the PDDL domain, checked by the independent STRIPS checker.

mod common;

#[path = "../examples/rover/hybrid.rs"]
mod hybrid;
#[path = "../examples/rover/ipc.rs"]
mod ipc;
#[path = "../examples/rover/load.rs"]
mod load;
#[path = "domains/rovers_hybrid_hand.rs"]
mod rovers_hybrid_hand;
#[path = "domains/rovers_schema_hand.rs"]
mod rovers_schema_hand;
#[path = "../examples/rover/task_only.rs"]
mod task_only;
#[path = "../examples/rover/vocabulary.rs"]
mod vocabulary;

use std::path::PathBuf;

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
        let config = htn::SearchConfig { rank_candidates: true, ..Default::default() };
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
                let config = htn::SearchConfig { rank_candidates: true, ..Default::default() };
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

//! The rover example's command line under bad inputs: each case runs the built example
//! and checks the exit code and that the message says what is wrong, where, and how to
//! go on.
//!
//! The example is built (if it is not up to date) once per test process with the same
//! profile and target folder as this test, so no release build happens here.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;

use htn_support::example_bin::{self, Run};

/// The example binary, built once.
fn rover_binary() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::build("rover"))
}

fn rover(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Run {
    let mut cmd = Command::new(rover_binary());
    for a in args {
        cmd.arg(a);
    }
    Run::of(cmd.stdin(Stdio::null()).output().expect("running the rover example"))
}

fn data(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/rovers-ipc2002").join(file)
}

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("htn-bad-rover-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `file` in `dir` holding p01 with `from` replaced by `to`.
fn p01_with(dir: &Path, file: &str, from: &str, to: &str) -> PathBuf {
    let src = std::fs::read_to_string(data("p01.pddl")).unwrap();
    assert!(src.contains(from), "{from:?} is in p01");
    let path = dir.join(file);
    std::fs::write(&path, src.replacen(from, to, 1)).unwrap();
    path
}

/// `domain.pddl` in `dir` with `from` replaced by `to`.
fn domain_with(dir: &Path, from: &str, to: &str) -> PathBuf {
    let src = std::fs::read_to_string(data("domain.pddl")).unwrap();
    assert!(src.contains(from), "{from:?} is in domain.pddl");
    let path = dir.join("domain.pddl");
    std::fs::write(&path, src.replacen(from, to, 1)).unwrap();
    path
}

#[test]
fn a_good_problem_is_solved_with_exit_code_0() {
    let dir = scratch("good");
    let run = rover(&[&data("p01.pddl"), &"--out", &dir]);
    run.expect(0, &[]);
    assert!(run.stdout.contains("| p01 | 3 | yes | 10 |"), "{}", run.stdout);
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    // Atomic writes leave no temporary file behind.
    assert_eq!(files, ["p01.plan", "p01.task-only.plan"]);
}

#[test]
fn a_missing_problem_file() {
    rover(&[&"no-such-problem.pddl"])
        .expect(1, &["problem file `no-such-problem.pddl` does not exist", "check the path"]);
}

#[test]
fn a_folder_given_as_a_problem() {
    let dir = data("");
    rover(&[&dir]).expect(1, &["is a folder, not a problem file", "name the .pddl files in it"]);
}

#[test]
fn an_unclosed_paren_names_file_line_and_column() {
    let dir = scratch("unclosed");
    let bad = p01_with(&dir, "p01.pddl", "(:goal (and", "(:goal (and (");
    let run = rover(&[&bad]);
    run.expect(1, &[&format!("{}:", bad.display()), "never closed"]);
}

#[test]
fn an_unknown_object_in_a_goal() {
    let dir = scratch("object");
    let bad = p01_with(
        &dir,
        "p01.pddl",
        "(communicated_soil_data waypoint2)",
        "(communicated_soil_data waypoint9)",
    );
    rover(&[&bad]).expect(1, &[&format!("{}:", bad.display()), "waypoint9"]);
}

#[test]
fn an_unknown_predicate_in_init() {
    let dir = scratch("predicate");
    let bad = p01_with(&dir, "p01.pddl", "(channel_free general)", "(chanel_free general)");
    rover(&[&bad])
        .expect(1, &[&format!("{}:", bad.display()), "unknown predicate `chanel_free`", "channel_free"]);
}

#[test]
fn an_empty_problem_file() {
    let dir = scratch("empty");
    let bad = dir.join("empty.pddl");
    std::fs::write(&bad, "").unwrap();
    rover(&[&bad]).expect(1, &[&bad.display().to_string()]);
}

#[test]
fn a_problem_that_is_not_utf8() {
    let dir = scratch("utf8");
    let bad = dir.join("binary.pddl");
    std::fs::write(&bad, b"(define\n  (pro\xffblem p)").unwrap();
    rover(&[&bad]).expect(
        1,
        &[&format!(
            "{}:2:7: invalid UTF-8: byte 0xff at byte offset 14 is not UTF-8 text; save the file as UTF-8",
            bad.display()
        )],
    );
}

#[test]
fn a_negated_goal_says_negated_goals_are_not_supported() {
    let dir = scratch("negated");
    let bad = p01_with(
        &dir,
        "p01.pddl",
        "(communicated_soil_data waypoint2)",
        "(not (communicated_soil_data waypoint2))",
    );
    let run = rover(&[&bad]);
    run.expect(1, &[&format!("{}:", bad.display()), "negated goals are not supported", "remove the `not`"]);
    assert!(!run.stderr.contains("not a Rovers goal"), "{}", run.stderr);
}

#[test]
fn a_goal_that_is_not_a_rovers_goal() {
    let dir = scratch("goal");
    let bad = p01_with(&dir, "p01.pddl", "(communicated_soil_data waypoint2)", "(at rover0 waypoint2)");
    rover(&[&bad]).expect(
        1,
        &[
            &format!("{}:", bad.display()),
            "goal `(at rover0 waypoint2)` is not a Rovers goal",
            "expected communicated_soil_data",
        ],
    );
}

#[test]
fn a_domain_with_a_renamed_action() {
    let dir = scratch("renamed");
    let domain = domain_with(&dir, "(:action navigate", "(:action drive");
    let run = rover(&[&"--domain", &domain, &data("p01.pddl")]);
    run.expect(
        1,
        &[
            "does not match the Rovers domain compiled into this program",
            &format!(
                "action `navigate` of the compiled domain is missing from {} (renamed `drive`?)",
                domain.display()
            ),
            "leave out --domain",
        ],
    );
    assert!(run.stdout.is_empty(), "nothing planned: {}", run.stdout);
}

#[test]
fn a_domain_with_a_precondition_removed() {
    let dir = scratch("precondition");
    let domain = domain_with(&dir, "(at ?x ?p) (at_soil_sample ?p)", "(at_soil_sample ?p)");
    rover(&[&"--domain", &domain, &data("p01.pddl")]).expect(
        1,
        &[&format!(
            "action `sample_soil` in {} lacks the precondition `(at ?x ?p)` of the compiled domain",
            domain.display()
        )],
    );
}

#[test]
fn a_domain_with_an_effect_removed() {
    let dir = scratch("effect");
    let domain = domain_with(&dir, ":effect (and (not (full ?y)) (empty ?y)", ":effect (and (not (full ?y))");
    rover(&[&"--domain", &domain, &data("p01.pddl")])
        .expect(1, &["action `drop` in", "lacks the add effect `(empty ?y)` of the compiled domain"]);
}

#[test]
fn a_missing_domain_file() {
    rover(&[&"--domain", &"no-such-domain.pddl", &data("p01.pddl")])
        .expect(1, &["reading the Rovers domain no-such-domain.pddl", "cannot read"]);
}

#[test]
fn an_unreachable_goal_is_named_at_once() {
    let dir = scratch("unreachable");
    let src = std::fs::read_to_string(data("p20.pddl")).unwrap();
    let cut: String = src
        .lines()
        .filter(|l| !(l.contains("(can_traverse ") && l.trim_end().ends_with(" waypoint23)")))
        .map(|l| format!("{l}\n"))
        .collect();
    let bad = dir.join("p20.pddl");
    std::fs::write(&bad, cut).unwrap();
    let run = rover(&[&bad, &"--variant", &"hybrid"]);
    run.expect(1, &[]);
    // The row says unsolved with no search node spent; the note says which goal and why.
    assert!(run.stdout.contains("| p20 | 20 | no | - |"), "{}", run.stdout);
    assert!(run.stdout.contains(" | 0 | 0 |\n"), "no node, no path request: {}", run.stdout);
    assert!(run.stdout.contains("goal `(communicated_soil_data waypoint23)` cannot be reached: no rover equipped for soil analysis (rover0, rover3, rover6) can traverse to waypoint23"), "{}", run.stdout);
    assert!(run.stdout.contains(&format!("{}:", bad.display())), "{}", run.stdout);
}

#[test]
fn out_naming_a_file() {
    let dir = scratch("outfile");
    let file = dir.join("plans");
    std::fs::write(&file, "not a folder").unwrap();
    let run = rover(&[&data("p01.pddl"), &"--out", &file]);
    run.expect(1, &[&format!("--out `{}` is a file, not a folder", file.display()), "give a folder"]);
    assert!(!run.stderr.contains("File exists"), "{}", run.stderr);
}

#[test]
fn two_problems_with_the_same_stem_are_refused_before_any_work() {
    let dir = scratch("stems");
    let (a, b) = (dir.join("a"), dir.join("b"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    std::fs::copy(data("p01.pddl"), a.join("p01.pddl")).unwrap();
    std::fs::copy(data("p02.pddl"), b.join("p01.pddl")).unwrap();
    let out = dir.join("out");
    let run = rover(&[&a.join("p01.pddl"), &b.join("p01.pddl"), &"--out", &out]);
    run.expect(2, &["would both write", &out.join("p01.plan").display().to_string(), "distinct file names"]);
    assert!(!out.exists(), "nothing written");
    assert!(run.stdout.is_empty());
}

#[test]
fn an_unsolved_problem_loses_its_old_plan() {
    let dir = scratch("stale");
    let out = dir.join("out");
    rover(&[&data("p01.pddl"), &"--out", &out, &"--variant", &"hybrid"]).expect(0, &[]);
    assert!(out.join("p01.plan").is_file());
    // The same problem, now with a goal no rover can reach.
    let bad = p01_with(&dir, "p01.pddl", "(at_soil_sample waypoint2)", "");
    let run = rover(&[&bad, &"--out", &out, &"--variant", &"hybrid"]);
    run.expect(1, &[]);
    assert!(!out.join("p01.plan").exists(), "the stale plan is gone");
    assert!(run.stdout.contains("there is no soil sample at waypoint2"), "{}", run.stdout);
    assert!(run.stdout.contains("(its old plan"), "{}", run.stdout);
}

#[test]
fn a_tiny_node_limit_names_the_flag() {
    let run = rover(&[&data("p03.pddl"), &"--node-limit", &"5"]);
    run.expect(1, &[]);
    assert!(run.stdout.contains("| p03 | 3 | no |"), "{}", run.stdout);
    assert!(
        run.stdout
            .contains("the --node-limit of 5 nodes was reached before a plan was found; raise --node-limit"),
        "{}",
        run.stdout
    );
    assert!(!run.stdout.contains("SearchConfig"), "{}", run.stdout);
}

#[test]
fn a_tiny_time_limit_names_the_flag() {
    let run = rover(&[&data("p20.pddl"), &"--time-limit", &"0.000001"]);
    run.expect(1, &["the --time-limit of 0.000001 s ran out before", "raise --time-limit"]);
}

#[test]
fn a_closed_stdout_ends_quietly_after_the_files_are_written() {
    let dir = scratch("pipe");
    let (p01, p02) = (data("p01.pddl"), data("p02.pddl"));
    let args = [p01.as_os_str(), p02.as_os_str(), "--out".as_ref(), dir.as_os_str()];
    let run = example_bin::run_with_closed_stdout(rover_binary(), &args);
    run.expect(0, &[]);
    assert!(run.stderr.is_empty(), "quiet: {}", run.stderr);
    for f in ["p01.plan", "p01.task-only.plan", "p02.plan", "p02.task-only.plan"] {
        assert!(dir.join(f).is_file(), "{f} written");
    }
}

#[test]
fn an_unknown_flag_is_a_usage_error() {
    rover(&[&"--bogus"]).expect(2, &["unexpected argument '--bogus'", "--help"]);
}

#[test]
fn a_bad_time_limit_value_is_a_usage_error() {
    rover(&[&"--time-limit", &"soon"]).expect(2, &["`soon` is not a number of seconds"]);
    rover(&[&"--time-limit=0"]).expect(2, &["give more than 0 seconds"]);
    rover(&[&"--time-limit=-3"]).expect(2, &["give more than 0 seconds"]);
    rover(&[&"--time-limit=inf"]).expect(2, &["too long"]);
}

#[test]
fn a_zero_node_limit_is_a_usage_error() {
    rover(&[&"--node-limit", &"0"]).expect(2, &["invalid value '0' for '--node-limit <N>'"]);
}

#[test]
fn a_bad_variant_is_a_usage_error() {
    rover(&[&"--variant", &"fast"]).expect(2, &["invalid value 'fast'", "hybrid", "task-only"]);
}

//! The mission and couplings examples' command lines under bad inputs: each case runs the
//! built example and checks the exit code and that the message says what is wrong,
//! where, and how to go on.

use htn_support::example_bin;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use example_bin::Run;

fn mission_binary() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::build("mission"))
}

fn couplings_binary() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::build("couplings"))
}

fn run(bin: &Path, args: &[&dyn AsRef<OsStr>]) -> Run {
    let mut cmd = Command::new(bin);
    for a in args {
        cmd.arg(a);
    }
    Run::of(cmd.stdin(Stdio::null()).output().expect("running the example"))
}

fn mission(args: &[&dyn AsRef<OsStr>]) -> Run {
    run(mission_binary(), args)
}

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("htn-bad-mission-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn seed() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission/seed.toml")).unwrap()
}

/// `dir/mission.toml` holding the seed mission with `from` replaced by `to`, and the
/// 1-based line where `to` starts.
fn seed_with(dir: &Path, from: &str, to: &str) -> (PathBuf, usize) {
    let src = seed();
    let at = src.find(from).unwrap_or_else(|| panic!("{from:?} is in seed.toml"));
    let line = src[..at].matches('\n').count() + 1;
    let path = dir.join("mission.toml");
    std::fs::write(&path, src.replacen(from, to, 1)).unwrap();
    (path, line)
}

/// Runs the seed mission with one replacement; `out` is a scratch folder.
fn bad_seed(name: &str, from: &str, to: &str) -> (Run, String) {
    let dir = scratch(name);
    let (path, line) = seed_with(&dir, from, to);
    let run = mission(&[&path, &"--out", &dir.join("out")]);
    (run, format!("{}:{line}:", path.display()))
}

#[test]
fn the_seed_mission_plans_with_exit_code_0_and_atomic_files() {
    let dir = scratch("good");
    let run = mission(&[&"--out", &dir, &"--log", &dir.join("log.json")]);
    run.expect(0, &[]);
    assert!(run.stdout.contains("| **total** | 5 actions |"), "{}", run.stdout);
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files, ["gantt.svg", "log.json", "mission.json", "mission.svg"], "no temporary file is left");
}

#[test]
fn an_unknown_top_level_key_has_its_position_and_a_did_you_mean() {
    let (run, at) = bad_seed("top", "name = \"seed\"", "nmae = \"seed\"");
    run.expect(1, &[&at, "unknown field `nmae`", "did you mean `name`?"]);
}

#[test]
fn an_unknown_key_in_the_mission_table() {
    let (run, at) = bad_seed("mission-key", "tasks = [", "taks = [");
    run.expect(1, &[&at, "unknown field `taks`", "did you mean `tasks`?"]);
}

#[test]
fn an_unknown_key_in_a_mission_object() {
    let (run, _) = bad_seed(
        "object-key",
        r#"{ name = "drill", type = "drill" }"#,
        r#"{ name = "drill", typ = "drill" }"#,
    );
    run.expect(1, &["mission.toml:", "unknown field `typ`", "did you mean `type`?"]);
}

#[test]
fn a_singular_world_obstacle_table_is_refused() {
    let (run, at) =
        bad_seed("obstacle", "[[world.obstacles]]\nname = \"rock\"", "[[world.obstacle]]\nname = \"rock\"");
    run.expect(1, &[&at, "unknown field `obstacle`", "did you mean `obstacles`?"]);
}

#[test]
fn a_misspelt_obstacles_table_is_refused() {
    let (run, at) = bad_seed(
        "obstacels",
        "[[world.obstacles]]\nname = \"ridge\"",
        "[[world.obstacels]]\nname = \"ridge\"",
    );
    run.expect(1, &[&at, "unknown field `obstacels`", "did you mean `obstacles`?"]);
}

#[test]
fn a_misspelt_robot_key_is_refused() {
    let (run, at) = bad_seed("turn_rte", "turn_rate = 1.0", "turn_rte = 1.0");
    run.expect(1, &[&at, "unknown field `turn_rte`", "did you mean `turn_rate`?"]);
}

#[test]
fn a_misspelt_start_key_is_refused() {
    let (run, at) = bad_seed("sped", "speed = 0 }", "sped = 0 }");
    run.expect(1, &[&at, "unknown field `sped`", "did you mean `speed`?"]);
}

#[test]
fn a_missing_mission_file() {
    mission(&[&"no-such-mission.toml"]).expect(1, &["reading no-such-mission.toml", "No such file"]);
}

#[test]
fn a_folder_given_as_the_mission() {
    let dir = scratch("folder");
    mission(&[&dir]).expect(1, &[&format!("reading {}", dir.display())]);
}

#[test]
fn invalid_utf8_says_where() {
    let dir = scratch("utf8");
    let path = dir.join("mission.toml");
    let mut bytes = b"name = \"x\"\n# caf".to_vec();
    bytes.push(0xe9);
    bytes.extend_from_slice(b"\n");
    std::fs::write(&path, bytes).unwrap();
    mission(&[&path, &"--out", &dir]).expect(
        1,
        &[&format!("{}:2:6", path.display()), "byte 0xe9 at byte offset 16", "save the file as UTF-8"],
    );
}

#[test]
fn a_nan_coordinate_is_refused_with_the_item() {
    let (run, _) = bad_seed("nan", "[58, 20]", "[nan, 20]");
    run.expect(1, &["in [world]", "rock", "mission.toml"]);
    assert!(run.stderr.to_lowercase().contains("finite"), "{}", run.stderr);
}

#[test]
fn a_robot_starting_inside_an_obstacle() {
    let (run, _) = bad_seed("robot-in-rock", "position = [6, 20]", "position = [33, 20]");
    run.expect(1, &["in [world]", "r1", "ridge"]);
}

#[test]
fn an_unknown_task_lists_the_known_ones() {
    let (run, _) = bad_seed("task", r#"["photo_at", "B"]"#, r#"["photo_att", "B"]"#);
    run.expect(
        1,
        &[
            "[mission] task 2 `(photo_att B)`",
            "unknown task `photo_att`",
            "`sample_at`",
            "did you mean `photo_at`?",
        ],
    );
}

#[test]
fn an_unknown_object_lists_the_known_ones() {
    let (run, _) = bad_seed("object", r#"["sample_at", "A"]"#, r#"["sample_at", "a"]"#);
    run.expect(
        1,
        &[
            "[mission] task 3 `(sample_at a)`",
            "unknown object `a`",
            "`r1`, `A`, `B`, `C`",
            "did you mean `A`?",
        ],
    );
}

#[test]
fn a_task_no_robot_is_equipped_for_fails_before_the_search() {
    let (run, _) = bad_seed("no-drill", r#"["has_drill", "r1", "drill"],"#, "");
    run.expect(1, &["[mission] task 3 `(sample_at A)` cannot be done", "no robot has a drill", "has_drill"]);
}

#[test]
fn a_target_buried_in_an_obstacle_fails_before_the_search() {
    // A sits in the middle of a 20 m square: no pose within 1 m of it is free.
    let (run, _) = bad_seed(
        "buried",
        "[[world.places]]\nname = \"A\"",
        "[[world.obstacles]]\nname = \"mesa\"\nvertices = [[32, 42], [52, 42], [52, 59], [32, 59]]\n\n[[world.places]]\nname = \"A\"",
    );
    run.expect(
        1,
        &[
            "`(sample_at A)` cannot be done",
            "inside obstacle `mesa`",
            "within 1 m",
            "move the place or the obstacle",
        ],
    );
}

#[test]
fn a_tiny_node_limit_names_its_flag_and_removes_the_stale_plan() {
    let dir = scratch("nodes");
    mission(&[&"--out", &dir]).expect(0, &[]);
    assert!(dir.join("mission.json").is_file());
    mission(&[&"--out", &dir, &"--node-limit", &"2"])
        .expect(1, &["the --node-limit of 2 nodes was reached", "raise --node-limit", "stale, was removed"]);
    assert!(!dir.join("mission.json").exists() && !dir.join("mission.svg").exists());
    assert!(!dir.join("gantt.svg").exists());
}

#[test]
fn the_infeasible_mission_says_which_task_and_exits_1() {
    let infeasible = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/mission/infeasible.toml");
    let dir = scratch("infeasible");
    mission(&[&infeasible, &"--out", &dir]).expect(1, &["no plan", "(photo r1 B)", "unreachable"]);
}

#[test]
fn out_naming_a_file_is_refused() {
    let dir = scratch("out-file");
    let file = dir.join("taken");
    std::fs::write(&file, "x").unwrap();
    mission(&[&"--out", &file]).expect(1, &["is a file, not a folder", "give a folder"]);
}

#[test]
fn a_closed_stdout_ends_quietly_after_the_files_are_written() {
    let dir = scratch("pipe");
    let run = example_bin::run_with_closed_stdout(mission_binary(), &[OsStr::new("--out"), dir.as_os_str()]);
    run.expect(0, &[]);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert!(dir.join("mission.json").is_file() && dir.join("mission.svg").is_file());
}

#[test]
fn an_unknown_flag_is_a_usage_error() {
    mission(&[&"--time-limt", &"2"]).expect(2, &["unexpected argument '--time-limt'", "--time-limit"]);
    mission(&[&"--time-limit", &"0"]).expect(2, &["leaves no time"]);
    run(couplings_binary(), &[&"--nodes", &"3"]).expect(2, &["unexpected argument '--nodes'"]);
}

#[test]
fn couplings_with_a_tiny_node_limit_names_its_flag() {
    let run = run(couplings_binary(), &[&"--node-limit", &"3"]);
    run.expect(
        1,
        &["of the runs were not planned", "the --node-limit of 3 nodes was reached", "raise --node-limit"],
    );
    assert!(run.stdout.contains("| Pb1-0 | no plan |"), "{}", run.stdout);
}

#[test]
fn twenty_thousand_squares_stop_at_the_time_limit() {
    let dir = scratch("squares");
    let started = Instant::now();
    let run = mission(&[&"--generate-squares", &"20000", &"--time-limit", &"2", &"--out", &dir]);
    let took = started.elapsed();
    // Reading 20,000 obstacles may itself use up a debug build's 2 s; either way the
    // run stops at the limit and names the flag. How soon it stops is a benchmark's
    // business (README: 2.02 s in release); here only that it does not run on (today,
    // unbounded, it does not finish in minutes), with room for a loaded CI machine.
    run.expect(1, &["the --time-limit of 2 s ran out", "raise --time-limit"]);
    assert!(took < Duration::from_secs(60), "took {took:?}");
}

//! Inputs shared by the PDDL bad-input, fuzz-corpus and figures tests: the Rovers
//! domain the fuzz targets use, the IPC-2002 Rovers benchmark files when
//! present, a Rovers problem of one goal worked out by hand, and a scratch folder for
//! files.

use std::path::{Path, PathBuf};

use htn::pddl::{Domain, domain_from_bytes};

/// The IPC-2002 Rovers domain, as committed for the fuzz targets.
pub const ROVERS_DOMAIN: &str = include_str!("../../fuzz/rovers-domain.pddl");

/// The Rovers domain, parsed and checked.
pub fn rovers_domain() -> Domain {
    domain_from_bytes(ROVERS_DOMAIN.as_bytes()).expect("the committed Rovers domain reads")
}

/// A Rovers problem of one soil goal: rover0 at waypoint2 drives waypoint2 - waypoint0 -
/// waypoint1 (both ways), the lander sits at waypoint0 and sees waypoint1 and waypoint2,
/// the soil sample is at waypoint1. The plan: two navigates, sample_soil,
/// communicate_soil_data from waypoint1.
pub const ONE_SOIL_GOAL: &str = "(define (problem one-soil) (:domain Rover)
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
  (visible_from objective0 waypoint0))
(:goal (and (communicated_soil_data waypoint1))))";

/// [`ONE_SOIL_GOAL`] for the temporal track: 50 units of energy (enough for two
/// navigates, the sample and the message: 8 + 8 + 3 + 4), a recharge rate, and the
/// makespan to minimise.
pub fn one_soil_goal_temporal() -> String {
    ONE_SOIL_GOAL
        .replace(
            "(visible_from objective0 waypoint0))",
            "(visible_from objective0 waypoint0)\n  (= (energy rover0) 50) (= (recharge-rate rover0) 11))",
        )
        .replace(
            "(communicated_soil_data waypoint1))))",
            "(communicated_soil_data waypoint1)))\n(:metric minimize (total-time)))",
        )
}

/// The folder of the IPC-2002 Rovers STRIPS files: `data/rovers-ipc2002` in the
/// repository when it holds them, else `../shared/benchmarks/rovers-ipc2002`
/// beside it; `None`, with a printed note, when neither exists.
pub fn rovers_dir(test: &str) -> Option<PathBuf> {
    let root = Path::new(crate::REPO_ROOT);
    let candidates = [root.join("data/rovers-ipc2002"), root.join("../shared/benchmarks/rovers-ipc2002")];
    let found = candidates.iter().find(|d| d.join("p01.pddl").is_file()).cloned();
    if found.is_none() {
        eprintln!(
            "note: {test}: skipped, no Rovers files in data/rovers-ipc2002 or ../shared/benchmarks/rovers-ipc2002"
        );
    }
    found
}

/// The problems p01..p20 of `dir` that exist, with their text.
pub fn rovers_problems(dir: &Path) -> Vec<(PathBuf, String)> {
    (1..=20)
        .map(|i| dir.join(format!("p{i:02}.pddl")))
        .filter_map(|p| std::fs::read_to_string(&p).ok().map(|t| (p, t)))
        .collect()
}

/// A fresh scratch folder for this test (under the system's temporary folder).
pub fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("htn-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// Whether `message` starts with a position: `FILE:LINE:COL: ` or `line L, column C: `.
pub fn names_a_position(message: &str) -> bool {
    let numbers = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if let Some(rest) = message.strip_prefix("line ") {
        let mut parts = rest.splitn(2, ", column ");
        let line = parts.next().unwrap_or_default();
        let col = parts.next().and_then(|r| r.split(": ").next()).unwrap_or_default();
        return numbers(line) && numbers(col);
    }
    // FILE:LINE:COL: the last two `:`-separated fields before ": ".
    let Some(head) = message.split(": ").next() else { return false };
    let fields: Vec<&str> = head.rsplitn(3, ':').collect();
    fields.len() == 3 && numbers(fields[0]) && numbers(fields[1])
}

//! Inputs shared by the PDDL bad-input and fuzz-corpus tests: the Rovers
//! domain the fuzz targets use, the IPC-2002 Rovers benchmark files when
//! present, and a scratch folder for files.

use std::path::{Path, PathBuf};

use htn::pddl::{Domain, domain_from_bytes};

/// The IPC-2002 Rovers domain, as committed for the fuzz targets.
pub const ROVERS_DOMAIN: &str = include_str!("../../fuzz/rovers-domain.pddl");

/// The Rovers domain, parsed and checked.
pub fn rovers_domain() -> Domain {
    domain_from_bytes(ROVERS_DOMAIN.as_bytes()).expect("the committed Rovers domain reads")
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

//! The short CI run of the fuzzing: every committed fuzz corpus file through
//! the readers the fuzz targets call (see `fuzz/README.md`), and a few hundred
//! random mutations of valid Rovers files. No input may panic; every PDDL
//! error must name a position inside the input.

use htn_support::pddl_inputs;

use std::path::{Path, PathBuf};

use htn::pddl::{self, Domain, PddlError, PddlErrorKind};
use pddl_inputs::{ROVERS_DOMAIN, names_a_position, rovers_dir, rovers_domain, rovers_problems};

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("a corpus entry").path())
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = std::fs::read(&p).expect("a corpus file");
            (p, bytes)
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no corpus in {}", dir.display());
    files
}

/// Checks that `e`, from reading `input`, names a line and column that exist.
fn positioned(e: &PddlError, input: &[u8], what: &str) {
    let msg = e.to_string();
    assert!(names_a_position(&msg), "{what}: no position in: {msg}");
    let input = input.strip_prefix(&[0xef, 0xbb, 0xbf]).unwrap_or(input);
    let lines = input.iter().filter(|&&b| b == b'\n').count() + 1;
    assert!(e.line() >= 1 && e.line() as usize <= lines, "{what}: line {} of {lines}: {msg}", e.line());
    if !matches!(*e.kind, PddlErrorKind::InvalidUtf8 { .. })
        && let Ok(text) = std::str::from_utf8(input)
    {
        let line = text.split('\n').nth(e.line() as usize - 1).unwrap_or_default();
        let cols = line.chars().count() + 1;
        assert!(
            e.column() >= 1 && e.column() as usize <= cols,
            "{what}: column {} of {cols}: {msg}",
            e.column()
        );
    }
}

fn read_domain(bytes: &[u8], what: &str) {
    if let Err(e) = pddl::domain_from_bytes(bytes) {
        positioned(&e, bytes, what);
    }
}

fn read_problem(bytes: &[u8], domain: &Domain, what: &str) {
    if let Err(e) = pddl::problem_from_bytes(bytes, domain) {
        positioned(&e, bytes, what);
    }
}

#[test]
fn pddl_corpus_replays_without_panics() {
    for (path, bytes) in corpus("pddl_domain") {
        read_domain(&bytes, &path.display().to_string());
    }
    let domain = rovers_domain();
    for (path, bytes) in corpus("pddl_problem") {
        read_problem(&bytes, &domain, &path.display().to_string());
    }
}

#[test]
fn world_corpus_replays_without_panics() {
    for (path, bytes) in corpus("world_toml") {
        if let Ok(text) = std::str::from_utf8(&bytes)
            && let Err(e) = htn::geo::World::from_toml(text)
        {
            assert!(!e.to_string().is_empty(), "{}: an empty message", path.display());
        }
    }
    for (path, bytes) in corpus("world_json") {
        if let Ok(text) = std::str::from_utf8(&bytes)
            && let Err(e) = htn::geo::World::from_json(text)
        {
            assert!(!e.to_string().is_empty(), "{}: an empty message", path.display());
        }
    }
}

/// A small deterministic generator (xorshift64*): the cases are the same on
/// every run, so a failure reproduces from its case number.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Bytes that matter to the reader: parentheses, separators, the starts of
/// variables, keywords and comments, a type dash, a quote, a bad byte and a
/// byte order mark's first byte.
const HOSTILE: &[u8] = b"()()(( ))\n\t;?:-\"\xff\xef";

/// One to four random edits: delete a range, duplicate a range, insert
/// hostile bytes, or drop a parenthesis.
fn mutate(base: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = base.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(out.len() + 1);
        match rng.below(4) {
            0 => {
                let end = (at + 1 + rng.below(40)).min(out.len());
                out.drain(at.min(end)..end);
            }
            1 => {
                let end = (at + 1 + rng.below(200)).min(out.len());
                let copy = out[at.min(end)..end].to_vec();
                let to = rng.below(out.len() + 1);
                out.splice(to..to, copy);
            }
            2 => {
                let n = 1 + rng.below(8);
                let bytes: Vec<u8> = (0..n).map(|_| HOSTILE[rng.below(HOSTILE.len())]).collect();
                out.splice(at..at, bytes);
            }
            _ => {
                let parens: Vec<usize> = out
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| matches!(b, b'(' | b')'))
                    .map(|(i, _)| i)
                    .collect();
                if !parens.is_empty() {
                    out.remove(parens[rng.below(parens.len())]);
                }
            }
        }
    }
    out
}

#[test]
fn mutated_rovers_files_give_positioned_errors() {
    let domain = rovers_domain();
    // The committed domain always; the twenty problems when present.
    let mut problems: Vec<Vec<u8>> = corpus("pddl_problem").into_iter().map(|(_, b)| b).take(8).collect();
    match rovers_dir("mutated_rovers_files_give_positioned_errors") {
        Some(dir) => problems.extend(rovers_problems(&dir).into_iter().map(|(_, t)| t.into_bytes())),
        None => eprintln!("note: mutating the committed corpus only"),
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut refused, cases) = (0, 400);
    for case in 0..cases {
        let what = format!("case {case}");
        if case % 4 == 0 {
            let input = mutate(ROVERS_DOMAIN.as_bytes(), &mut rng);
            refused += usize::from(pddl::domain_from_bytes(&input).is_err());
            read_domain(&input, &what);
        } else {
            let base = &problems[rng.below(problems.len())];
            let input = mutate(base, &mut rng);
            refused += usize::from(pddl::problem_from_bytes(&input, &domain).is_err());
            read_problem(&input, &domain, &what);
        }
    }
    // Most edits break something: the generator must really be hostile.
    assert!(refused > cases / 2, "only {refused} of {cases} mutated files were refused");
}

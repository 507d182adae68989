//! A domain that is not compiled into the `hddl` example, compiled on demand: a crate of
//! its own under the target folder (`TARGET/hddl-cache/hddl-domain-HASH/`, HASH of the
//! domain's text) whose `main` is [`run::main`](super::run::main) over that one domain,
//! built by cargo into the same target folder (so `htn` and every dependency already
//! built for the example are reused, and the domain is expanded by the same
//! `hddl_domain!`), then run with the example's own arguments.
//!
//! Why compile rather than interpret: the search runs over compiled code
//! (`OperatorDef`'s function pointers, typed bindings), and a second, interpreted
//! implementation of every construct would be a second semantics to keep equal to the
//! first; compiled, a domain read at run time plans exactly as one compiled in (the same
//! macro, the same search), at the cost of one build per distinct domain text (tens of
//! seconds), after which it starts at once. Cargo is there wherever the example is (the
//! example is built by it), and a domain that does not compile gives the macro's own
//! positioned error.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

use anyhow::{Context, Result, bail};

/// Where the example runs from: the target folder and the profile it was built with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// The target folder (`target`).
    pub target: PathBuf,
    /// The profile's folder name in it: `release`, `debug`, ...
    pub profile: String,
}

impl Place {
    /// The place of the running binary, an example (`TARGET/PROFILE/examples/NAME`) or a
    /// test (`TARGET/PROFILE/deps/NAME`).
    pub fn of_current_exe() -> Result<Place> {
        let exe = std::env::current_exe().context("cannot find the running binary")?;
        let profile_dir = exe.parent().and_then(Path::parent);
        match (profile_dir, profile_dir.and_then(Path::parent)) {
            (Some(p), Some(target)) => Ok(Place {
                target: target.to_path_buf(),
                profile: p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
            }),
            _ => bail!("cannot find the target folder above {}", exe.display()),
        }
    }

    fn profile_args(&self) -> Vec<String> {
        match self.profile.as_str() {
            "debug" => Vec::new(),
            "release" => vec!["--release".into()],
            other => vec!["--profile".into(), other.into()],
        }
    }
}

/// The repository this crate was built from: the cached crates depend on it by path.
fn repository() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// FNV-1a, 64 bits: a stable name for a domain's text (std's hasher may change between
/// releases, and the name must not).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// The cached crate's name for a domain text.
pub fn crate_name(text: &str) -> String {
    format!("hddl-domain-{:016x}", fnv1a(text.as_bytes()))
}

/// The workspace's `[profile.*]` tables, for the cached crate (a workspace of its own)
/// to build as the example was built.
fn profiles(root: &Path) -> Result<String> {
    let manifest = root.join("Cargo.toml");
    let text =
        std::fs::read_to_string(&manifest).with_context(|| format!("cannot read {}", manifest.display()))?;
    let table: toml::Table = text.parse().with_context(|| format!("cannot parse {}", manifest.display()))?;
    let mut out = toml::Table::new();
    if let Some(p) = table.get("profile") {
        out.insert("profile".into(), p.clone());
    }
    Ok(toml::to_string(&out)?)
}

/// Writes `contents` to `path` unless it holds them already (an unchanged file keeps its
/// time, so cargo does not rebuild for it).
fn write_if_changed(path: &Path, contents: &[u8]) -> Result<()> {
    if std::fs::read(path).ok().as_deref() == Some(contents) {
        return Ok(());
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    std::fs::write(path, contents).with_context(|| format!("cannot write {}", path.display()))
}

/// Builds (or finds fresh) the binary for the domain `text`, read from `file`, at
/// `place`; cargo's messages go to the standard error.
pub fn build(file: &Path, text: &str, place: &Place) -> Result<PathBuf> {
    let name = crate_name(text);
    let dir = place.target.join("hddl-cache").join(&name);
    let bin = place.target.join(&place.profile).join(&name);
    let root = repository();
    if !root.join("Cargo.toml").is_file() {
        bail!(
            "cannot compile {} on demand: the htn repository this binary was built from ({}) is gone; \
             compile the domain in instead (HTN_HDDL_BENCHMARKS=DIR cargo build --release --example hddl)",
            file.display(),
            root.display()
        );
    }
    // The domain file keeps its name, so that the macro's errors name it.
    let shown = file.file_name().map_or("domain.hddl".into(), |n| n.to_string_lossy().into_owned());
    let quoted = |p: &Path| toml::Value::String(p.display().to_string()).to_string();
    let manifest = format!(
        "# Generated by htn_support::hddl::on_demand for {}\n[package]\nname = \"{name}\"\nversion = \"0.0.0\"\n\
         edition = \"2024\"\npublish = false\n\n[dependencies]\nhtn = {{ path = {} }}\nhtn-support = {{ path = {} }}\n\n\
         # A workspace of its own (it lies below the repository's).\n[workspace]\n\n{}",
        file.display(),
        quoted(&root),
        quoted(&root.join("support")),
        profiles(&root)?
    );
    let main = format!(
        "//! {} compiled on demand by the `hddl` example.\n\
         mod domain {{\n    htn::hddl_domain!({shown:?});\n}}\n\n\
         static COMPILED: &[(&str, &htn::pddl::hddl::Compiled)] = &[(\"compiled on demand\", &domain::HDDL)];\n\n\
         fn main() -> std::process::ExitCode {{\n    \
         htn_support::hddl::run::main(COMPILED, \"(compiled on demand)\", htn_support::hddl::run::NotCompiled::Refuse)\n}}\n",
        file.display()
    );
    write_if_changed(&dir.join("Cargo.toml"), manifest.as_bytes())?;
    write_if_changed(&dir.join("src/main.rs"), main.as_bytes())?;
    write_if_changed(&dir.join(&shown), text.as_bytes())?;
    // The repository's versions of every dependency, so that what is built is reused.
    if !dir.join("Cargo.lock").is_file()
        && let Ok(lock) = std::fs::read(root.join("Cargo.lock"))
    {
        write_if_changed(&dir.join("Cargo.lock"), &lock)?;
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.arg("build")
        .args(place.profile_args())
        .arg("--manifest-path")
        .arg(dir.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", &place.target)
        .stdout(Stdio::null());
    // htn-support's build script lists the domains of HTN_HDDL_BENCHMARKS: the value it
    // was built with, so that it is not rebuilt (and the example with it).
    match option_env!("HTN_HDDL_BENCHMARKS") {
        Some(v) => cmd.env("HTN_HDDL_BENCHMARKS", v),
        None => cmd.env_remove("HTN_HDDL_BENCHMARKS"),
    };
    let status = cmd.status().with_context(|| {
        format!("cannot run cargo ({}) to compile {} on demand", Path::new(&cargo).display(), file.display())
    })?;
    if !status.success() {
        bail!(
            "{} did not compile (cargo's messages above, the domain's errors with their line and column); \
             the crate is {}",
            file.display(),
            dir.display()
        );
    }
    if !bin.is_file() {
        bail!("cargo built {} but {} is not there", dir.display(), bin.display());
    }
    Ok(bin)
}

/// Whether `bin` was built after the running binary (which is rebuilt whenever `htn`
/// changes, so a cached binary older than it may be stale).
fn fresh(bin: &Path) -> bool {
    let time = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let exe = std::env::current_exe().ok();
    matches!((time(bin), exe.as_deref().and_then(time)), (Some(b), Some(e)) if b >= e)
}

/// Plans with the domain in `file` (text `text`), not compiled into the running
/// binary: builds its cached binary unless one is fresh, then runs it with the same
/// arguments and returns its exit code.
pub fn exec(file: &Path, text: &str) -> Result<ExitCode> {
    let place = Place::of_current_exe()?;
    let name = crate_name(text);
    let cached = place.target.join(&place.profile).join(&name);
    let bin = if cached.is_file() && fresh(&cached) {
        cached
    } else {
        eprintln!(
            "{} is not compiled into this binary: compiling it once into {} (later runs start at once)",
            file.display(),
            place.target.join("hddl-cache").join(&name).display()
        );
        build(file, text, &place)?
    };
    eprintln!(
        "{}: planning with the domain compiled on demand ({}); compiling it into the example saves a process: \
         HTN_HDDL_BENCHMARKS=DIR cargo build --release --example hddl",
        file.display(),
        bin.display()
    );
    let status = Command::new(&bin)
        .args(std::env::args_os().skip(1))
        .status()
        .with_context(|| format!("cannot run {}", bin.display()))?;
    Ok(match status.code() {
        Some(c) => ExitCode::from(u8::try_from(c).unwrap_or(1)),
        None => bail!("{} was stopped by a signal", bin.display()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_domain_text_has_one_stable_name() {
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(crate_name("(define)"), crate_name("(define)"));
        assert_ne!(crate_name("(define (domain a))"), crate_name("(define (domain b))"));
    }
}

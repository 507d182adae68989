//! The domain language's rejections: each file of `tests/ui/` must fail to compile with
//! the message of its `.stderr` (rustc 1.95; regenerate with `TRYBUILD=overwrite`). And
//! the complete domain of `docs/dsl.md` must compile and run as written.

use std::path::Path;

/// The "A complete domain" example of the reference, as a file.
fn reference_domain() -> std::path::PathBuf {
    let doc = include_str!("../docs/dsl.md");
    let section = &doc[doc.find("## A complete domain").expect("the section")..];
    let start = section.find("```rust\n").expect("a code block") + "```rust\n".len();
    let end = start + section[start..].find("```").expect("the end of the block");
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join("dsl_reference_domain.rs");
    std::fs::write(&path, &section[start..end]).expect("write the example");
    path
}

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
    t.pass(reference_domain());
}

//! HDDL names as Rust identifiers.

use proc_macro2::Span;
use syn::Ident;

/// Rust keywords (strict and reserved): names that need a suffix to be identifiers.
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for", "if",
    "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "static",
    "struct", "super", "trait", "true", "type", "unsafe", "use", "where", "while", "async", "await", "dyn",
    "abstract", "become", "box", "do", "final", "macro", "override", "priv", "typeof", "unsized", "virtual",
    "yield", "try", "gen", "union",
];

/// An identifier for an HDDL name: `-` and other signs become `_`, a keyword gets `_`.
pub(super) fn mangle(name: &str) -> String {
    let mut s: String = name
        .trim_start_matches('?')
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    if KEYWORDS.contains(&s.as_str()) || s == "_" {
        s.push('_');
    }
    s
}

pub(super) fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

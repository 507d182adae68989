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

/// The name of the item whose `(` is at `at` (`(:action Drive ..`, `(:task ..`,
/// `(:method ..`) as `src` spells it: the reader lowercases names, and plans name
/// actions, tasks and methods as the domain does (validators compare them
/// case-sensitively). `lowered`, the name read, if the text there says otherwise.
pub(super) fn spelled(src: &str, at: htn_lang::pddl::Span, lowered: &str) -> String {
    let line = src.lines().nth(at.line.saturating_sub(1) as usize).unwrap_or_default();
    let offset = line.char_indices().nth(at.col.saturating_sub(1) as usize).map_or(line.len(), |(i, _)| i);
    // The line's own position in `src`, then the item's.
    let start = line.as_ptr() as usize - src.as_ptr() as usize + offset;
    let rest = src.get(start..).unwrap_or_default().trim_start_matches('(');
    let is_end = |c: char| c.is_whitespace() || c == '(' || c == ')' || c == ';';
    // `:action` (or `:task`, `:method`), then the name.
    let mut words = rest.split(is_end).filter(|w| !w.is_empty());
    match (words.next(), words.next()) {
        (Some(keyword), Some(name))
            if [":action", ":task", ":method"].contains(&keyword.to_lowercase().as_str())
                && name.to_lowercase() == lowered =>
        {
            name.to_owned()
        }
        _ => lowered.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use htn_lang::pddl::Span;

    #[test]
    fn names_keep_the_domain_spelling() {
        let src =
            "(define (domain d)\n  (:action Drive\n :parameters ())\n (:method\n   m-Go-Far :task (t)))";
        assert_eq!(spelled(src, Span { line: 2, col: 3 }, "drive"), "Drive");
        assert_eq!(spelled(src, Span { line: 1, col: 9 }, "d"), "d", "not an action: as read");
        assert_eq!(spelled(src, Span { line: 4, col: 2 }, "m-go-far"), "m-Go-Far");
    }
}

//! Error accumulation (after serde_derive's `internals::ctxt`): checks push every error
//! they find, and the macro reports them all in one pass.

use std::fmt::Display;

use proc_macro2::Span;

/// Errors found so far.
#[derive(Default)]
pub struct Errors {
    first: Option<syn::Error>,
}

impl Errors {
    /// No error yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records `message` at `span`.
    pub fn error(&mut self, span: Span, message: impl Display) {
        self.push(syn::Error::new(span, message));
    }

    /// Records `message` over the tokens from `first` to `last` (spans cannot be joined
    /// on stable, but an error spanned over two tokens covers what lies between them).
    pub fn error_between(&mut self, first: Span, last: Span, message: impl Display) {
        let a = proc_macro2::Ident::new("a", first);
        let b = proc_macro2::Ident::new("b", last);
        self.push(syn::Error::new_spanned(quote::quote!(#a #b), message));
    }

    /// Records an error.
    pub fn push(&mut self, error: syn::Error) {
        match &mut self.first {
            Some(first) => first.combine(error),
            None => self.first = Some(error),
        }
    }

    /// Records every error of `other`, after these.
    pub fn extend(&mut self, other: Errors) {
        if let Some(e) = other.first {
            self.push(e);
        }
    }

    /// Whether an error was recorded.
    pub fn any(&self) -> bool {
        self.first.is_some()
    }

    /// The combined error, if any.
    pub fn finish(self) -> Result<(), syn::Error> {
        match self.first {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// The closest of `candidates` to `name` (edit distance at most a third of its length),
/// for "did you mean" hints.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let len = name.chars().count();
    let limit = (len / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (distance(name, c), c))
        .filter(|&(d, _)| d <= limit && d < len)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_accumulate() {
        assert!(Errors::new().finish().is_ok());
        let mut e = Errors::new();
        e.error(Span::call_site(), "one");
        e.error(Span::call_site(), "two");
        let all: Vec<String> = e.finish().unwrap_err().into_iter().map(|e| e.to_string()).collect();
        assert_eq!(all, ["one", "two"]);
    }

    #[test]
    fn suggestions() {
        assert_eq!(closest("poss", ["pos", "heading", "speed"]), Some("pos"));
        assert_eq!(closest("xyz", ["pos", "heading"]), None);
        assert_eq!(closest("atitude", ["pre", "attitude"]), Some("attitude"));
        assert_eq!(closest("zz", ["r", "z"]), Some("z"));
        assert_eq!(closest("x", ["r", "z"]), None, "no guess for one-letter names");
    }
}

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
}

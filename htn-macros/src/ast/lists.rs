//! The punctuation of the language: `[a, b]` lists, `{ A, B }` blocks and
//! `key: value,` sections.

use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Ident, Token, braced, bracketed, token};

/// `[a, b, c]`.
pub fn parse_list<T>(input: ParseStream, f: fn(ParseStream) -> syn::Result<T>) -> syn::Result<Vec<T>> {
    if !input.peek(token::Bracket) {
        return Err(input.error("expected a list in brackets: `[...]`"));
    }
    let content;
    bracketed!(content in input);
    Ok(Punctuated::<T, Token![,]>::parse_terminated_with(&content, f)?.into_iter().collect())
}

/// `key: value,` entries of a block, in any order, each at most once.
pub fn parse_entries(
    input: ParseStream,
    what: &str,
    keys: &[&str],
    mut f: impl FnMut(&Ident, ParseStream) -> syn::Result<()>,
) -> syn::Result<()> {
    let mut seen: Vec<String> = Vec::new();
    while !input.is_empty() {
        let key = input.call(Ident::parse_any)?;
        let name = key.to_string();
        if !keys.contains(&name.as_str()) {
            let hint = crate::ctxt::closest(&name, keys.iter().copied())
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            return Err(syn::Error::new(
                key.span(),
                format!("unknown {what} section `{name}`{hint}; expected one of: {}", keys.join(", ")),
            ));
        }
        if seen.contains(&name) {
            return Err(syn::Error::new(key.span(), format!("section `{name}` appears twice; merge them")));
        }
        seen.push(name);
        input.parse::<Token![:]>()?;
        f(&key, input)?;
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(())
}

pub fn parse_braced<T: Parse>(input: ParseStream) -> syn::Result<Vec<T>> {
    if !input.peek(token::Brace) {
        return Err(input.error("expected a block in braces: `{ ... }`"));
    }
    let content;
    braced!(content in input);
    Ok(Punctuated::<T, Token![,]>::parse_terminated(&content)?.into_iter().collect())
}

//! The punctuation of the language: `[a, b]` lists, `{ A, B }` blocks and `key: value,`
//! sections, parsed so that one mistake gives one error.
//!
//! Each comma-separated entry is parsed from its own tokens: an entry that does not
//! parse is recorded and the parse resumes after the next comma, and a missing comma
//! between two entries is recorded once while both entries are kept. [`Syntax`] tells
//! the expansion whether the definition is still complete (then it compiles as usual,
//! besides the error) or lost an entry (then it emits its fallback items only, since a
//! lost entry would make later names look unbound).

use proc_macro2::{Delimiter, Span, TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::discouraged::Speculative;
use syn::parse::{ParseStream, Parser};
use syn::{Ident, Token, braced, bracketed, token};

use crate::ctxt::Errors;

/// The syntax errors of one definition, and whether parsing lost part of it.
#[derive(Default)]
pub struct Syntax {
    /// The errors, in source order.
    pub errors: Errors,
    /// Whether an entry or section was skipped.
    pub incomplete: bool,
    /// The predicates and tasks named in skipped tokens: the fallback still names them,
    /// so the imports they use are not reported unused.
    pub lost_names: Vec<syn::Path>,
}

impl Syntax {
    /// An error after which the parse lost tokens.
    pub fn lost(&mut self, error: syn::Error) {
        self.errors.push(error);
        self.incomplete = true;
    }

    /// Records the names of `tokens`, which the parse skipped: every `path(..)` that is
    /// not a form of the language.
    pub fn skipped(&mut self, tokens: TokenStream) {
        const FORMS: [&str; 7] =
            ["distance", "angle", "duration", "constant", "reach", "ordered", "unordered"];
        let mut path: Vec<Ident> = Vec::new();
        // The `:` just read: two separate the segments of a path.
        let mut colons = 0;
        for tt in tokens {
            match tt {
                TokenTree::Ident(i) if colons == 2 => {
                    path.push(i);
                    colons = 0;
                }
                TokenTree::Punct(p) if p.as_char() == ':' && !path.is_empty() && colons < 2 => colons += 1,
                TokenTree::Group(g) => {
                    let call = g.delimiter() == Delimiter::Parenthesis && !path.is_empty() && colons == 0;
                    let form = path.len() == 1 && FORMS.contains(&path[0].to_string().as_str());
                    if call && !form {
                        let segments = path.drain(..).map(syn::PathSegment::from).collect();
                        self.lost_names.push(syn::Path { leading_colon: None, segments });
                    }
                    path.clear();
                    self.skipped(g.stream());
                }
                TokenTree::Ident(i) => {
                    path = vec![i];
                    colons = 0;
                }
                _ => {
                    path.clear();
                    colons = 0;
                }
            }
        }
    }

    /// An error after which the parse kept every entry (a missing comma).
    pub fn recovered(&mut self, error: syn::Error) {
        self.errors.push(error);
    }
}

/// Splits `tokens` at its top-level commas: each entry, with the span of the comma after
/// it (if any). Commas inside groups belong to their entry.
fn split_commas(tokens: TokenStream) -> Vec<(TokenStream, Option<Span>)> {
    let mut out = Vec::new();
    let mut current = TokenStream::new();
    for tt in tokens {
        match &tt {
            TokenTree::Punct(p) if p.as_char() == ',' => {
                out.push((std::mem::take(&mut current), Some(p.span())));
            }
            _ => current.extend([tt]),
        }
    }
    if !current.is_empty() {
        out.push((current, None));
    }
    out
}

/// Parses comma-separated entries with `f`, recovering at each comma (see the module
/// documentation).
pub fn parse_separated<T>(
    tokens: TokenStream,
    syntax: &mut Syntax,
    mut f: impl FnMut(ParseStream, &mut Syntax) -> syn::Result<T>,
) -> Vec<T> {
    let mut out = Vec::new();
    for (entry, comma) in split_commas(tokens) {
        if entry.is_empty() {
            let span = comma.unwrap_or_else(Span::call_site);
            syntax.lost(syn::Error::new(span, "unexpected `,`: an entry is missing before it"));
            continue;
        }
        let parser = |input: ParseStream| -> syn::Result<()> {
            // Bounded: every round consumes at least one token, or stops.
            out.push(f(input, syntax)?);
            while !input.is_empty() {
                // A missing comma if what follows is an entry; else one error for the rest.
                let missing = input.error("expected `,` before this entry");
                let fork = input.fork();
                let mut trial = Syntax::default();
                match f(&fork, &mut trial) {
                    Ok(item) if fork.cursor() != input.cursor() => {
                        input.advance_to(&fork);
                        syntax.recovered(missing);
                        syntax.errors.extend(trial.errors);
                        syntax.incomplete |= trial.incomplete;
                        out.push(item);
                    }
                    _ => return Err(input.error("unexpected token: expected `,` or the end of the list")),
                }
            }
            Ok(())
        };
        if let Err(e) = parser.parse2(entry.clone()) {
            syntax.lost(e);
            syntax.skipped(entry);
        }
    }
    out
}

/// `[a, b, c]`.
pub fn parse_list<T>(
    input: ParseStream,
    syntax: &mut Syntax,
    f: impl FnMut(ParseStream, &mut Syntax) -> syn::Result<T>,
) -> syn::Result<Vec<T>> {
    if !input.peek(token::Bracket) {
        return Err(input.error("expected a list in brackets: `[...]`"));
    }
    let content;
    bracketed!(content in input);
    Ok(parse_separated(content.parse()?, syntax, f))
}

/// `{ A, B }`.
pub fn parse_braced<T>(
    input: ParseStream,
    syntax: &mut Syntax,
    f: impl FnMut(ParseStream, &mut Syntax) -> syn::Result<T>,
) -> syn::Result<Vec<T>> {
    if !input.peek(token::Brace) {
        return Err(input.error("expected a block in braces: `{ ... }`"));
    }
    let content;
    braced!(content in input);
    Ok(parse_separated(content.parse()?, syntax, f))
}

/// The keys that open a block rather than a section: `when(cond) { .. }`,
/// `forall(x: T) { .. }`, followed by their parenthesis, not by `:`, and repeatable.
const BLOCKS: [&str; 2] = ["when", "forall"];

/// `key: value,` entries of a block, in any order, each at most once; `f` parses the
/// value of a key (for a key of [`BLOCKS`] among `keys`, what follows the key).
pub fn parse_entries(
    tokens: TokenStream,
    syntax: &mut Syntax,
    what: &str,
    keys: &[&str],
    mut f: impl FnMut(&Ident, ParseStream, &mut Syntax) -> syn::Result<()>,
) {
    let mut seen: Vec<String> = Vec::new();
    parse_separated(tokens, syntax, |input, syntax| {
        let key = input.call(Ident::parse_any)?;
        let name = key.to_string();
        if !keys.contains(&name.as_str()) {
            let hint = htn_lang::did_you_mean::closest(&name, keys.iter().copied())
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            return Err(syn::Error::new(
                key.span(),
                format!("unknown {what} section `{name}`{hint}; expected one of: {}", keys.join(", ")),
            ));
        }
        // An effect block (`when(..) { .. }`, `forall(..) { .. }`): no `:`, repeatable.
        if BLOCKS.contains(&name.as_str()) && input.peek(token::Paren) {
            return f(&key, input, syntax);
        }
        if seen.contains(&name) {
            return Err(syn::Error::new(key.span(), format!("section `{name}` appears twice; merge them")));
        }
        seen.push(name);
        input.parse::<Token![:]>()?;
        f(&key, input, syntax)
    });
}

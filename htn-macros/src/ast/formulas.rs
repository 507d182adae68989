//! Compound conditions of a precondition: `and(..)`, `or(..)`, `imply(a, b)`,
//! `forall(x: T, ..)` and `exists(x: T, ..)`, each possibly negated (`!or(..)`).
//!
//! They bind nothing outside themselves; what they mean is in [`crate::check`].

use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Ident, Token, parenthesized, token};

use super::preconditions::Literal;

/// The words that open a compound condition when a parenthesis follows.
pub const KEYWORDS: [&str; 5] = ["and", "or", "imply", "forall", "exists"];

/// The geometric forms, which belong in `attitude:` and `behaviour:`, never in `pre:`.
const GEOMETRIC: [&str; 5] = ["distance", "angle", "reach", "duration", "constant"];

/// Whether the input starts a compound condition (after an optional `!`).
pub fn peek_formula(input: ParseStream) -> bool {
    let fork = input.fork();
    let _ = fork.parse::<Option<Token![!]>>();
    fork.peek(Ident)
        && fork.peek2(token::Paren)
        && fork.parse::<Ident>().is_ok_and(|kw| KEYWORDS.contains(&kw.to_string().as_str()))
}

/// Refuses a geometric constraint where a condition on the state is expected, saying why.
pub fn refuse_geometry(input: ParseStream) -> syn::Result<()> {
    if input.peek(Ident) && input.peek2(token::Paren) {
        let fork = input.fork();
        let name: Ident = fork.parse()?;
        if GEOMETRIC.contains(&name.to_string().as_str()) {
            return Err(syn::Error::new(
                name.span(),
                format!(
                    "`{name}(..)` is a geometric constraint, not a condition on the state: write it in \
                     `attitude:` or `behaviour:`. Preconditions (and `or`, `forall`, `exists` within them) \
                     test facts; the pose is chosen by the path planner once per action, for its agent"
                ),
            ));
        }
    }
    if input.peek(Ident) && input.peek2(Token![.]) {
        let fork = input.fork();
        let name: Ident = fork.parse()?;
        return Err(syn::Error::new(
            name.span(),
            format!(
                "`{name}.` names a property of a pose, which the path planner chooses: compare it in \
                 `attitude:` or `behaviour:`; preconditions (and `or`, `forall`, `exists` within them) \
                 test facts of the state"
            ),
        ));
    }
    Ok(())
}

/// A compound condition.
pub enum Formula {
    /// `and(a, b, ..)`: every part, binding left to right.
    And(Vec<Literal>),
    /// `or(a, b, ..)`: some part.
    Or(Vec<Literal>),
    /// `imply(a, b)`: every binding of `a` satisfies `b`.
    Imply(Box<Literal>, Box<Literal>),
    /// `forall(x: T, a, ..)`: every object of type `T` satisfies the parts.
    Forall { var: Ident, ty: syn::Type, body: Vec<Literal> },
    /// `exists(x: T, a, ..)`: some object of type `T` satisfies the parts.
    Exists { var: Ident, ty: syn::Type, body: Vec<Literal> },
}

/// A compound condition as written: `!`, what it says, and its text.
pub struct Compound {
    pub not: Option<Token![!]>,
    pub formula: Formula,
    pub text: String,
}

impl Parse for Compound {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let start = input.cursor();
        let not: Option<Token![!]> = input.parse()?;
        let kw: Ident = input.parse()?;
        let content;
        parenthesized!(content in input);
        let formula = match kw.to_string().as_str() {
            "and" | "or" => {
                let parts: Vec<Literal> =
                    Punctuated::<Literal, Token![,]>::parse_terminated(&content)?.into_iter().collect();
                if parts.is_empty() {
                    return Err(syn::Error::new(kw.span(), format!("`{kw}()` is empty: give it conditions")));
                }
                if kw == "and" { Formula::And(parts) } else { Formula::Or(parts) }
            }
            "imply" => {
                let parts = Punctuated::<Literal, Token![,]>::parse_terminated(&content)?;
                let n = parts.len();
                let mut parts = parts.into_iter();
                match (parts.next(), parts.next()) {
                    (Some(a), Some(b)) if n == 2 => Formula::Imply(Box::new(a), Box::new(b)),
                    _ => {
                        return Err(syn::Error::new(
                            kw.span(),
                            format!("`imply` takes two conditions, `imply(a, b)`, not {n}"),
                        ));
                    }
                }
            }
            _ => {
                let var: Ident = content.parse()?;
                content.parse::<Token![:]>()?;
                let ty: syn::Type = content.parse()?;
                if content.is_empty() {
                    return Err(syn::Error::new(
                        kw.span(),
                        format!("`{kw}({var}: ..)` needs a condition: `{kw}({var}: T, p({var}))`"),
                    ));
                }
                content.parse::<Token![,]>()?;
                let body: Vec<Literal> =
                    Punctuated::<Literal, Token![,]>::parse_terminated(&content)?.into_iter().collect();
                if body.is_empty() {
                    return Err(syn::Error::new(
                        kw.span(),
                        format!("`{kw}({var}: ..)` needs a condition: `{kw}({var}: T, p({var}))`"),
                    ));
                }
                if kw == "forall" {
                    Formula::Forall { var, ty, body }
                } else {
                    Formula::Exists { var, ty, body }
                }
            }
        };
        let text = super::text::written(&super::text::tokens_between(start, input.cursor()));
        Ok(Compound { not, formula, text })
    }
}

impl Formula {
    /// The predicates the condition names, nested ones included.
    pub fn names<'a>(&'a self, out: &mut Vec<&'a syn::Path>) {
        let parts: Vec<&Literal> = match self {
            Formula::And(parts) | Formula::Or(parts) => parts.iter().collect(),
            Formula::Imply(a, b) => vec![a, b],
            Formula::Forall { body, .. } | Formula::Exists { body, .. } => body.iter().collect(),
        };
        for part in parts {
            part.names(out);
        }
    }
}

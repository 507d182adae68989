//! Effects that depend on the state before the step: conditional effects
//! `when(cond) { add: [..], del: [..], change: [..] }` and universal effects
//! `forall(x: T) { .. }`, nested in any order.

use proc_macro2::TokenStream;
use syn::parse::ParseStream;
use syn::punctuated::Punctuated;
use syn::{Ident, Token, braced, parenthesized, token};

use super::lists::{Syntax, parse_entries, parse_list};
use super::preconditions::{Call, Change, Literal};

/// The sections of an effect block.
pub const KEYS: [&str; 5] = ["add", "del", "change", "when", "forall"];

/// What an effect block does.
#[derive(Default)]
pub struct EffectBody {
    pub del: Vec<Call>,
    pub add: Vec<Call>,
    pub change: Vec<Change>,
    pub blocks: Vec<EffectBlock>,
}

/// `when(cond) { .. }` or `forall(x: T) { .. }`.
pub enum EffectBlock {
    /// The body applies once per binding of the condition's new variables that
    /// satisfies it, in the state before the step.
    When { cond: Vec<Literal>, body: EffectBody },
    /// The body applies for every object of type `ty`.
    Forall { var: Ident, ty: Box<syn::Type>, body: EffectBody },
}

impl EffectBody {
    /// The body's braces and sections.
    fn parse(input: ParseStream, syntax: &mut Syntax) -> syn::Result<Self> {
        if !input.peek(token::Brace) {
            return Err(input.error("expected the effects in braces: `{ add: [..], del: [..] }`"));
        }
        let content;
        braced!(content in input);
        let tokens: TokenStream = content.parse()?;
        let mut body = EffectBody::default();
        parse_entries(tokens, syntax, "effect block", &KEYS, |key, input, syntax| {
            body.entry(key, input, syntax)
        });
        Ok(body)
    }

    /// One entry of an effect block or of an operator body (`key` already read).
    pub fn entry(&mut self, key: &Ident, input: ParseStream, syntax: &mut Syntax) -> syn::Result<()> {
        match key.to_string().as_str() {
            "add" => self.add = parse_list(input, syntax, |i, _| i.parse())?,
            "del" => self.del = parse_list(input, syntax, |i, _| i.parse())?,
            "change" => self.change = parse_list(input, syntax, |i, _| i.parse())?,
            _ => self.blocks.push(EffectBlock::parse(key, input, syntax)?),
        }
        Ok(())
    }

    /// The predicates the body names, nested blocks included.
    pub fn names<'a>(&'a self, out: &mut Vec<&'a syn::Path>) {
        out.extend(self.del.iter().chain(&self.add).map(|c| &c.path));
        for b in &self.blocks {
            b.names(out);
        }
    }
}

impl EffectBlock {
    /// The predicates the block names.
    pub fn names<'a>(&'a self, out: &mut Vec<&'a syn::Path>) {
        match self {
            EffectBlock::When { cond, body } => {
                for l in cond {
                    l.names(out);
                }
                body.names(out);
            }
            EffectBlock::Forall { body, .. } => body.names(out),
        }
    }

    /// A block opened by `kw` (`when` or `forall`, already read).
    pub fn parse(kw: &Ident, input: ParseStream, syntax: &mut Syntax) -> syn::Result<Self> {
        if kw == "when" { Self::parse_when(kw, input, syntax) } else { Self::parse_forall(input, syntax) }
    }

    fn parse_when(kw: &Ident, input: ParseStream, syntax: &mut Syntax) -> syn::Result<Self> {
        let content;
        parenthesized!(content in input);
        let cond: Vec<Literal> =
            Punctuated::<Literal, Token![,]>::parse_terminated(&content)?.into_iter().collect();
        if cond.is_empty() {
            return Err(syn::Error::new(
                kw.span(),
                "`when()` needs a condition: `when(wet(s)) { add: [..] }`",
            ));
        }
        Ok(EffectBlock::When { cond, body: EffectBody::parse(input, syntax)? })
    }

    fn parse_forall(input: ParseStream, syntax: &mut Syntax) -> syn::Result<Self> {
        let content;
        parenthesized!(content in input);
        let var: Ident = content.parse()?;
        content.parse::<Token![:]>()?;
        let ty: syn::Type = content.parse()?;
        if !content.is_empty() {
            return Err(content.error(
                "a universal effect names its variable only, `forall(x: T) { .. }`; put a condition in a `when(..)` inside",
            ));
        }
        Ok(EffectBlock::Forall { var, ty: Box::new(ty), body: EffectBody::parse(input, syntax)? })
    }
}

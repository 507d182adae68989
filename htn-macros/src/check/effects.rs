//! Effects: add and delete atoms over bound variables only, and the conditional and
//! universal effect blocks, whose conditions and quantifiers bind variables of their
//! own for their bodies.

use proc_macro2::{Span, TokenStream};
use syn::Ident;

use super::preconditions::{Lit, literal};
use super::scope::{Scope, args};
use crate::ast::{Call, EffectBlock, EffectBody};
use crate::ctxt::Errors;

/// A checked atom of an effect: its path, parenthesis and arguments.
pub type Atom = (syn::Path, Span, Vec<Ident>);

/// Checks effect atoms: every argument bound, no `_`.
pub fn effects(errors: &mut Errors, scope: &Scope, calls: &[Call], section: &str) -> Vec<Atom> {
    calls.iter().map(|c| (c.path.clone(), c.paren.span.join(), args(errors, scope, c, section))).collect()
}

/// A checked effect block.
pub enum Block {
    /// Applies `body` for each binding of `cond` in the state before the step.
    When { cond: Vec<Lit>, body: Body },
    /// Applies `body` for each object of the type.
    Forall { var: Ident, ty: Box<syn::Type>, body: Body },
}

/// The checked contents of an effect block.
pub struct Body {
    pub del: Vec<Atom>,
    pub add: Vec<Atom>,
    /// Numeric effects: the statements assigning their new values.
    pub change: Vec<TokenStream>,
    pub blocks: Vec<Block>,
}

/// Checks effect blocks in `scope`.
pub fn blocks(errors: &mut Errors, scope: &Scope, blocks: &[EffectBlock]) -> Vec<Block> {
    blocks.iter().map(|b| block(errors, scope, b)).collect()
}

fn block(errors: &mut Errors, scope: &Scope, b: &EffectBlock) -> Block {
    let mut inner = scope.clone();
    match b {
        EffectBlock::When { cond, body: b } => {
            let cond = cond.iter().map(|l| literal(errors, &mut inner, l)).collect();
            Block::When { cond, body: body(errors, &inner, b) }
        }
        EffectBlock::Forall { var, ty, body: b } => {
            inner.quantify(errors, var);
            Block::Forall { var: var.clone(), ty: ty.clone(), body: body(errors, &inner, b) }
        }
    }
}

fn body(errors: &mut Errors, scope: &Scope, b: &EffectBody) -> Body {
    Body {
        del: effects(errors, scope, &b.del, "effects"),
        add: effects(errors, scope, &b.add, "effects"),
        change: b.change.iter().map(|c| super::numeric::change(errors, scope, c)).collect(),
        blocks: blocks(errors, scope, &b.blocks),
    }
}

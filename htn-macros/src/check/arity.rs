//! Uses of predicates that cannot exist: `domain!` refuses a predicate of more than
//! [`MAX_ARITY`] arguments at its declaration (one error), so a literal or effect with
//! more arguments is a use of a refused declaration (or of no predicate at all, which
//! rustc reports at the name). The definition using it then emits its fallback items
//! with no error of its own: its code would only trip rustc over the missing
//! positions ("index out of bounds"), a second error for one mistake.

use htn_lang::MAX_ARITY;

use crate::ast::{Call, EffectBlock, EffectBody, Formula, Literal};

/// Whether a literal of `pre` names more arguments than a predicate may have.
pub fn pre_over_arity(pre: &[Literal]) -> bool {
    pre.iter().any(literal_over_arity)
}

fn literal_over_arity(lit: &Literal) -> bool {
    match lit {
        Literal::Atom { call, .. } => call.args.len() > MAX_ARITY,
        Literal::Formula(c) => match &c.formula {
            Formula::And(parts) | Formula::Or(parts) => pre_over_arity(parts),
            Formula::Imply(a, b) => literal_over_arity(a) || literal_over_arity(b),
            Formula::Forall { body, .. } | Formula::Exists { body, .. } => pre_over_arity(body),
        },
        Literal::Compare { .. } | Literal::Numeric(_) => false,
    }
}

/// Whether an effect (`add`, `del`, or in a block) names more arguments than a
/// predicate may have.
pub fn effects_over_arity(add: &[Call], del: &[Call], blocks: &[EffectBlock]) -> bool {
    add.iter().chain(del).any(|c| c.args.len() > MAX_ARITY)
        || blocks.iter().any(|b| match b {
            EffectBlock::When { cond, body } => pre_over_arity(cond) || body_over_arity(body),
            EffectBlock::Forall { body, .. } => body_over_arity(body),
        })
}

fn body_over_arity(b: &EffectBody) -> bool {
    effects_over_arity(&b.add, &b.del, &b.blocks)
}

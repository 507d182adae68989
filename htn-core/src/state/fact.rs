//! A ground atom's arguments, and the word-wise comparisons the indexes sort them by.

use crate::symbol::Sym;

pub use htn_lang::MAX_ARITY;

/// A ground atom's arguments, padded with [`Sym::NONE`] up to [`MAX_ARITY`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Fact(pub [Sym; MAX_ARITY]);

impl Fact {
    /// The fact with these arguments (at most [`MAX_ARITY`]; extra ones are ignored, and
    /// schemas with larger arities are refused when a [`State`](super::State) is made).
    #[inline(always)]
    pub fn new(args: &[Sym]) -> Self {
        // Slot by slot: a copy of a length known only at run time would be a call.
        Fact(std::array::from_fn(|i| args.get(i).copied().unwrap_or(Sym::NONE)))
    }

    /// Argument `i`.
    #[inline]
    pub fn arg(&self, i: usize) -> Sym {
        self.0[i]
    }
}

/// Two arguments as one word whose order is theirs in order (`i` is even).
#[inline(always)]
pub(super) fn pair(fact: &Fact, i: usize) -> u64 {
    (u64::from(fact.0[i].0) << 32) | u64::from(fact.0[i + 1].0)
}

/// `a.cmp(b)`, three word comparisons instead of six.
#[inline(always)]
pub(super) fn order(a: &Fact, b: &Fact) -> std::cmp::Ordering {
    (pair(a, 0), pair(a, 2), pair(a, 4)).cmp(&(pair(b, 0), pair(b, 2), pair(b, 4)))
}

/// `a == b` without a branch per argument.
#[inline(always)]
pub(super) fn same(a: &Fact, b: &Fact) -> bool {
    ((pair(a, 0) ^ pair(b, 0)) | (pair(a, 2) ^ pair(b, 2)) | (pair(a, 4) ^ pair(b, 4))) == 0
}

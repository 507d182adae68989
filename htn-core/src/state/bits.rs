//! The bit set of a large relation whose facts span a small box of values.

use super::MAX_ARITY;
use super::fact::Fact;
use crate::symbol::Sym;

/// The largest box of [`Lookup::Bits`](super::relation::Lookup::Bits), in bits (8 KiB).
pub(super) const MAX_BITS: usize = 1 << 16;

/// One bit per tuple of values within `low[pos]..low[pos] + span[pos]`, position by
/// position: beyond the arity, the box is the padding [`Sym::NONE`] alone.
#[derive(Clone, Debug)]
pub(super) struct Bits {
    pub(super) low: [u32; MAX_ARITY],
    pub(super) span: [u32; MAX_ARITY],
    /// How far apart the bits of consecutive values at each position are.
    pub(super) stride: [usize; MAX_ARITY],
    pub(super) words: Vec<u64>,
}

impl Bits {
    /// The box of `facts`, if it has at most [`MAX_BITS`] and every fact is padded.
    /// Inlined, so that a caller's constant arity unrolls its loops.
    #[inline(always)]
    pub(super) fn new<'a>(arity: usize, facts: impl Iterator<Item = &'a Fact> + Clone) -> Option<Self> {
        let (mut low, mut high) = ([Sym::NONE.0; MAX_ARITY], [Sym::NONE.0; MAX_ARITY]);
        low[..arity].fill(u32::MAX);
        high[..arity].fill(0);
        for f in facts.clone() {
            for pos in 0..arity {
                low[pos] = low[pos].min(f.0[pos].0);
                high[pos] = high[pos].max(f.0[pos].0);
            }
        }
        let (mut span, mut stride) = ([1u32; MAX_ARITY], [0usize; MAX_ARITY]);
        let mut size: usize = 1;
        for pos in (0..arity).rev() {
            span[pos] = high[pos].checked_sub(low[pos])?.checked_add(1)?;
            stride[pos] = size;
            size = size.checked_mul(span[pos] as usize).filter(|&n| n <= MAX_BITS)?;
        }
        let mut bits = Self { low, span, stride, words: vec![0; size.div_ceil(64)] };
        for f in facts {
            let at = bits.at(f)?;
            bits.words[at / 64] |= 1 << (at % 64);
        }
        Some(bits)
    }

    /// [`Bits::new`] of `facts` (a fill's): for the arities of most predicates, with
    /// the arity a constant (its loops unrolled).
    pub(super) fn of_facts(arity: usize, facts: &[Fact]) -> Option<Self> {
        match arity {
            1 => Self::new(1, facts.iter()),
            2 => Self::new(2, facts.iter()),
            3 => Self::new(3, facts.iter()),
            _ => Self::new(arity, facts.iter()),
        }
    }

    /// The bit of `fact`, if inside the box (and so padded).
    #[inline(always)]
    pub(super) fn at(&self, fact: &Fact) -> Option<usize> {
        let mut at = 0usize;
        let mut inside = true;
        for pos in 0..MAX_ARITY {
            let v = fact.0[pos].0.wrapping_sub(self.low[pos]);
            inside &= v < self.span[pos];
            at = at.wrapping_add((v as usize).wrapping_mul(self.stride[pos]));
        }
        inside.then_some(at)
    }

    #[inline]
    pub(super) fn contains(&self, fact: &Fact) -> bool {
        self.at(fact).is_some_and(|at| self.words[at / 64] & (1 << (at % 64)) != 0)
    }
}

//! The hashes of facts and fluent values that a state's fingerprint is the XOR of.

use super::fact::Fact;
use crate::schema::FunId;
use crate::symbol::Sym;

/// A 64-bit mix (splitmix64's finaliser): spreads nearby inputs over all bits, so that
/// XORs of fact hashes do not cancel by structure.
pub(crate) fn mix(mut x: u64) -> u64 {
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The hash of `syms` in order, from `seed`: a fact's arguments, a task's.
pub(crate) fn hash_syms(seed: u64, syms: &[Sym]) -> u64 {
    syms.iter().fold(seed, |h, s| mix(h ^ u64::from(s.0)))
}

/// The hash of fact `fact` of predicate number `pred`.
pub(super) fn fact_hash(pred: usize, fact: &Fact) -> u64 {
    hash_syms(fact_seed(pred), &fact.0)
}

/// Where [`fact_hash`] starts for predicate number `pred`.
pub(super) fn fact_seed(pred: usize) -> u64 {
    mix(pred as u64 + 1)
}

/// The hash of fluent `fun` at `fact` having `value` (0 when undefined).
pub(super) fn value_hash(fun: FunId, fact: &Fact, value: Option<f64>) -> u64 {
    match value {
        Some(v) => mix(fact_hash(fun.index(), fact) ^ 0x9e37_79b9_7f4a_7c15 ^ v.to_bits()),
        None => 0,
    }
}

//! What a byte is, and names' bytes eight at a time: where a name ends, its key
//! (lowercased) and its hash.

/// What a byte may be, outside a name.
pub(super) const SPACE: u8 = 0;
pub(super) const OPEN: u8 = 1;
pub(super) const CLOSE: u8 = 2;
pub(super) const COMMENT: u8 = 3;
pub(super) const NAME: u8 = 4;
/// Left to the careful reader: other control characters, `!`, `"` (strings), `#` to
/// `'`, `` ` ``, `{` to DEL, bytes beyond ASCII. A name ends at each of them (see
/// [`stops`]).
pub(super) const BAD: u8 = 5;

pub(super) static CLASS: [u8; 256] = {
    let mut t = [BAD; 256];
    let mut c = 0x2a;
    while c <= 0x7a {
        t[c] = NAME;
        c += 1;
    }
    t[b'`' as usize] = BAD;
    t[b' ' as usize] = SPACE;
    t[b'\t' as usize] = SPACE;
    t[b'\n' as usize] = SPACE;
    t[b'\r' as usize] = SPACE;
    t[0x0b] = SPACE;
    t[0x0c] = SPACE;
    t[b'(' as usize] = OPEN;
    t[b')' as usize] = CLOSE;
    t[b';' as usize] = COMMENT;
    t
};

/// `0x01` in each byte.
pub(super) const ONES: u64 = u64::MAX / 0xff;
pub(super) const HIGH: u64 = 0x80 * ONES;

/// The high bit of each zero byte of `x`: exact up to the first one (above it, the
/// borrow may mark others), which is all that is read of it.
#[inline(always)]
pub(super) fn zeros(x: u64) -> u64 {
    x.wrapping_sub(ONES) & !x & HIGH
}

/// The high bit of each byte of `x` (8 bytes of text, the first in the low byte) that is
/// not a [`NAME`] byte, exact up to the first: below `*`, past `z`, `;` and `` ` ``.
#[inline(always)]
pub(super) fn stops(x: u64) -> u64 {
    // Subtracting 0x2a sets the high bit of a byte below it, adding 0x05 that of one
    // past `z` (and a byte beyond ASCII has it); a borrow or carry only comes from a
    // byte so marked.
    let out = (x.wrapping_sub(0x2a * ONES) & !x) | x.wrapping_add(0x05 * ONES) | x;
    (out & HIGH) | zeros(x ^ (0x3b * ONES)) | zeros(x ^ (0x60 * ONES))
}

/// The high bit of each byte of `x` below `*` or beyond ASCII, exact up to the first:
/// where a name ends, nearly always (see [`stops`] for every end).
#[inline(always)]
pub(super) fn ends(x: u64) -> u64 {
    ((x.wrapping_sub(0x2a * ONES) & !x) | x) & HIGH
}

/// Whether `raw` (zeros past its end) has `` ` `` or a byte from `{` on: among a name's
/// bytes, one of no name's but keyed as a name's (as `@`, `[` to `_` are); among a key's,
/// the key of one of these.
#[inline(always)]
pub(super) fn unkeyed(raw: [u64; 2]) -> bool {
    let bad = |x: u64| zeros(x ^ (0x60 * ONES)) | (x.wrapping_add(0x05 * ONES) & HIGH);
    (bad(raw[0]) | bad(raw[1])) != 0
}

/// The key of a name's bytes: each byte with its 0x20 bit set, which lowercases ASCII
/// capitals and, among [`NAME`] bytes, makes no two others alike (the bytes it would
/// make alike, `` ` `` and `{` to DEL, are not [`NAME`] bytes).
#[inline(always)]
pub(super) fn fold(x: u64) -> u64 {
    x | (0x20 * ONES)
}

/// The first `n` bytes of `x` (`n` below 8).
#[inline(always)]
pub(super) fn first_bytes(x: u64, n: usize) -> u64 {
    x & ((1u64 << (8 * n)) - 1)
}

/// The hash of a name's key words.
#[inline(always)]
pub(super) fn hash_words(head: [u64; 2], rest: &[u64]) -> u64 {
    let mix = |h: u64, w: u64| (h.rotate_left(29) ^ w).wrapping_mul(0xf135_7aea_2e62_a9c5);
    rest.iter().fold(mix(head[0], head[1]), |h, &w| mix(h, w))
}

/// The 8 bytes of `chunk` from `at`.
#[inline(always)]
pub(super) fn array8(chunk: &[u8; 16], at: usize) -> [u8; 8] {
    std::array::from_fn(|k| chunk[at + k])
}

/// The 8 bytes of `b` from `i`, zeros past its end (a zero byte ends a name).
#[inline(always)]
pub(super) fn word_at(b: &[u8], i: usize) -> u64 {
    match b.get(i..i + 8).and_then(|w| <[u8; 8]>::try_from(w).ok()) {
        Some(w) => u64::from_le_bytes(w),
        None => word_at_end(b, i),
    }
}

#[cold]
pub(super) fn word_at_end(b: &[u8], i: usize) -> u64 {
    let rest = b.get(i..).unwrap_or_default();
    let mut w = [0u8; 8];
    let n = rest.len().min(8);
    w[..n].copy_from_slice(&rest[..n]);
    u64::from_le_bytes(w)
}

/// The key of `name` (of [`NAME`] bytes) in words: its first two, and the rest.
pub(super) fn key(name: &[u8]) -> ([u64; 2], Vec<u64>) {
    let word = |c: &[u8]| {
        let mut w = [0u8; 8];
        w[..c.len()].copy_from_slice(c);
        let w = fold(u64::from_le_bytes(w));
        if c.len() == 8 { w } else { first_bytes(w, c.len()) }
    };
    let mut words = name.chunks(8).map(word);
    let head = [words.next().unwrap_or(0), words.next().unwrap_or(0)];
    (head, words.collect())
}

//! The quick way of reading an HDDL problem into a compiled domain: one pass over the
//! bytes, each name interned as it is scanned (so that a name seen again is a number at
//! once, and every later lookup an index), the domain's signatures from the tables
//! `hddl_domain!` emits (its text is not parsed again). It reads the plain problems of
//! the IPC (ASCII, sections written once, conjunctions of atoms) and declines anything
//! else, and anything wrong, by returning `None`: [`load_problem`](super::load_problem)
//! then reads the problem the careful way, which says what is wrong and where. What it
//! accepts, the careful reader accepts too, into the same problem (the same objects,
//! facts and tasks in the same order).

use rustc_hash::FxHashMap;

use htn_lang::pddl::{OBJECT, UNSUPPORTED_FORMULAS};

use super::load::to_network;
use super::{
    CONST_PREDICATE, Compiled, HDDL_REQUIREMENTS, Loaded, Order, Signatures, TYPE_PREDICATE, order_tree,
};
use crate::problem::ProblemBuilder;
use crate::schema::PredId;
use crate::symbol::Sym;
use crate::task::TaskDef;

/// The names the reader looks for, interned before the text so that each one's number
/// is its position here. First the heads that the careful reader refuses as an atom
/// ([`UNSUPPORTED_FORMULAS`], the same list) or reads as a formula (see [`not_atom`]).
const KEYWORDS: [&str; UNSUPPORTED_FORMULAS.len() + FORMULAS.len() + WORDS.len()] =
    concat_words([UNSUPPORTED_FORMULAS, &FORMULAS, &WORDS]);

/// The heads the careful reader reads as formulas, which are no atoms either.
const FORMULAS: [&str; 3] = ["and", "not", "either"];

/// The other names the reader looks for: sections, keys, the root type.
const WORDS: [&str; 17] = [
    "define",
    "problem",
    ":domain",
    ":requirements",
    ":objects",
    ":init",
    ":goal",
    ":htn",
    "-",
    ":parameters",
    ":ordered-subtasks",
    ":ordered-tasks",
    ":subtasks",
    ":tasks",
    ":ordering",
    ":constraints",
    OBJECT,
];

/// `parts`, one after the other (`N` names in all: a compile error otherwise).
const fn concat_words<const N: usize>(parts: [&[&'static str]; 3]) -> [&'static str; N] {
    let mut out = [""; N];
    let (mut n, mut p) = (0, 0);
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            out[n] = parts[p][i];
            n += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(n == N, "the keyword count");
    out
}

/// The heads below this number are [`not_atom`].
const NOT_ATOMS: u32 = kw("define");

/// The number of keyword `name` (a compile error if it is none).
const fn kw(name: &str) -> u32 {
    let mut i = 0;
    while i < KEYWORDS.len() {
        let k = KEYWORDS[i].as_bytes();
        let n = name.as_bytes();
        if k.len() == n.len() {
            let mut j = 0;
            while j < k.len() && k[j] == n[j] {
                j += 1;
            }
            if j == k.len() {
                return i as u32;
            }
        }
        i += 1;
    }
    panic!("not a keyword")
}

const AND: u32 = kw("and");
const NOT: u32 = kw("not");
const BEFORE: u32 = kw("<");
const AFTER: u32 = kw(">");
const DEFINE: u32 = kw("define");
const PROBLEM: u32 = kw("problem");
const DOMAIN: u32 = kw(":domain");
const REQUIREMENTS: u32 = kw(":requirements");
const OBJECTS: u32 = kw(":objects");
const INIT: u32 = kw(":init");
const GOAL: u32 = kw(":goal");
const HTN: u32 = kw(":htn");
const MINUS: u32 = kw("-");
const PARAMETERS: u32 = kw(":parameters");
const ORDERED_SUBTASKS: u32 = kw(":ordered-subtasks");
const ORDERED_TASKS: u32 = kw(":ordered-tasks");
const SUBTASKS: u32 = kw(":subtasks");
const TASKS: u32 = kw(":tasks");
const ORDERING: u32 = kw(":ordering");
const CONSTRAINTS: u32 = kw(":constraints");
const OBJECT_TYPE: u32 = kw(OBJECT);

/// Whether the careful reader refuses head `name` or reads it as a formula, never as an atom.
fn not_atom(name: u32) -> bool {
    name < NOT_ATOMS
}

/// What a byte may be, outside a name.
const SPACE: u8 = 0;
const OPEN: u8 = 1;
const CLOSE: u8 = 2;
const COMMENT: u8 = 3;
const NAME: u8 = 4;
/// Left to the careful reader: other control characters, `!`, `"` (strings), `#` to
/// `'`, `` ` ``, `{` to DEL, bytes beyond ASCII. A name ends at each of them (see
/// [`stops`]).
const BAD: u8 = 5;

static CLASS: [u8; 256] = {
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
const ONES: u64 = u64::MAX / 0xff;
const HIGH: u64 = 0x80 * ONES;

/// The high bit of each zero byte of `x`: exact up to the first one (above it, the
/// borrow may mark others), which is all that is read of it.
#[inline(always)]
fn zeros(x: u64) -> u64 {
    x.wrapping_sub(ONES) & !x & HIGH
}

/// The high bit of each byte of `x` (8 bytes of text, the first in the low byte) that is
/// not a [`NAME`] byte, exact up to the first: below `*`, past `z`, `;` and `` ` ``.
#[inline(always)]
fn stops(x: u64) -> u64 {
    // Subtracting 0x2a sets the high bit of a byte below it, adding 0x05 that of one
    // past `z` (and a byte beyond ASCII has it); a borrow or carry only comes from a
    // byte so marked.
    let out = (x.wrapping_sub(0x2a * ONES) & !x) | x.wrapping_add(0x05 * ONES) | x;
    (out & HIGH) | zeros(x ^ (0x3b * ONES)) | zeros(x ^ (0x60 * ONES))
}

/// The high bit of each byte of `x` below `*` or beyond ASCII, exact up to the first:
/// where a name ends, nearly always (see [`stops`] for every end).
#[inline(always)]
fn ends(x: u64) -> u64 {
    ((x.wrapping_sub(0x2a * ONES) & !x) | x) & HIGH
}

/// Whether `raw` (zeros past its end) has `` ` `` or a byte from `{` on: among a name's
/// bytes, one of no name's but keyed as a name's (as `@`, `[` to `_` are); among a key's,
/// the key of one of these.
#[inline(always)]
fn unkeyed(raw: [u64; 2]) -> bool {
    let bad = |x: u64| zeros(x ^ (0x60 * ONES)) | (x.wrapping_add(0x05 * ONES) & HIGH);
    (bad(raw[0]) | bad(raw[1])) != 0
}

/// The key of a name's bytes: each byte with its 0x20 bit set, which lowercases ASCII
/// capitals and, among [`NAME`] bytes, makes no two others alike (the bytes it would
/// make alike, `` ` `` and `{` to DEL, are not [`NAME`] bytes).
#[inline(always)]
fn fold(x: u64) -> u64 {
    x | (0x20 * ONES)
}

/// The first `n` bytes of `x` (`n` below 8).
#[inline(always)]
fn first_bytes(x: u64, n: usize) -> u64 {
    x & ((1u64 << (8 * n)) - 1)
}

/// The hash of a name's key words.
#[inline(always)]
fn hash_words(head: [u64; 2], rest: &[u64]) -> u64 {
    let mix = |h: u64, w: u64| (h.rotate_left(29) ^ w).wrapping_mul(0xf135_7aea_2e62_a9c5);
    rest.iter().fold(mix(head[0], head[1]), |h, &w| mix(h, w))
}

/// The 8 bytes of `chunk` from `at`.
#[inline(always)]
fn array8(chunk: &[u8; 16], at: usize) -> [u8; 8] {
    std::array::from_fn(|k| chunk[at + k])
}

/// The 8 bytes of `b` from `i`, zeros past its end (a zero byte ends a name).
#[inline(always)]
fn word_at(b: &[u8], i: usize) -> u64 {
    match b.get(i..i + 8).and_then(|w| <[u8; 8]>::try_from(w).ok()) {
        Some(w) => u64::from_le_bytes(w),
        None => word_at_end(b, i),
    }
}

#[cold]
fn word_at_end(b: &[u8], i: usize) -> u64 {
    let rest = b.get(i..).unwrap_or_default();
    let mut w = [0u8; 8];
    let n = rest.len().min(8);
    w[..n].copy_from_slice(&rest[..n]);
    u64::from_le_bytes(w)
}

/// The key of `name` (of [`NAME`] bytes) in words: its first two, and the rest.
fn key(name: &[u8]) -> ([u64; 2], Vec<u64>) {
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

/// One name of the table.
struct Entry {
    /// The key words past its first two, from here in [`Names::rest`].
    rest: u32,
    /// Its length in bytes, and where its text (lowercase) starts in [`Names::text`].
    len: u32,
    text: u32,
}

/// A slot of the table: the key of a name's first 16 bytes (zeros past its end, all
/// zeros in a free slot: a name's first byte is not zero), its number, whether it is
/// plain (not a variable, keyword or `-`), whether it has a byte whose key is also a
/// byte of no name's (see [`Lex::word`]).
#[derive(Clone, Copy, Default)]
struct Slot {
    head: [u64; 2],
    id: u32,
    plain: bool,
    shared_key: bool,
}

/// The names of a problem, each numbered once (the [`KEYWORDS`] first).
///
/// A name is looked up by its key ([`fold`]) in words of 8 bytes (the last padded with
/// zeros), at least two: a name shorter than 16 bytes (every name of the IPC's problems
/// nearly) is its first two words, compared in the slot.
struct Names {
    /// Open addressing, a power of two long, at most half full.
    slots: Vec<Slot>,
    /// `hash >> shift` is a name's first slot.
    shift: u32,
    entries: Vec<Entry>,
    rest: Vec<u64>,
    text: String,
}

impl Names {
    /// The table for a text of `len` bytes, its keywords in.
    fn new(len: usize) -> Self {
        // About as many names as the IPC's problems have for their length, and room
        // for them: grown rarely.
        let names = KEYWORDS.len() + 32 + len / 256;
        let slots = (2 * names).next_power_of_two();
        let mut table = Self {
            slots: vec![Slot::default(); slots],
            shift: 64 - slots.trailing_zeros(),
            entries: Vec::with_capacity(names),
            rest: Vec::new(),
            text: String::with_capacity(8 * names),
        };
        for k in KEYWORDS {
            table.intern(k);
        }
        table
    }

    fn len(&self) -> usize {
        self.entries.len()
    }

    fn name(&self, id: u32) -> &str {
        let e = &self.entries[id as usize];
        &self.text[e.text as usize..][..e.len as usize]
    }

    /// The number of `name` (of [`NAME`] bytes), given so when it is new.
    fn intern(&mut self, name: &str) -> u32 {
        debug_assert!(name.bytes().all(|c| CLASS[c as usize] == NAME));
        let (head, rest) = key(name.as_bytes());
        self.find_or_add(hash_words(head, &rest), name, head, &rest).0
    }

    /// The number of the name of `len` bytes whose key words are `head` then `rest` (and
    /// their hash `hash`), if it has one; and whether it is plain.
    #[inline(always)]
    fn find(&self, hash: u64, len: usize, head: [u64; 2], rest: &[u64]) -> Option<(u32, bool)> {
        let mask = self.slots.len() - 1;
        let mut at = (hash >> self.shift) as usize & mask;
        loop {
            let slot = self.slots.get(at)?;
            if slot.head == head {
                // Shorter than 16 bytes, a name is its head (it has a zero byte, which no
                // name of 16 bytes or more has there).
                if len < 16 || self.same_tail(slot.id, len, rest) {
                    return Some((slot.id, slot.plain));
                }
            } else if slot.head[0] == 0 {
                return None;
            }
            at = (at + 1) & mask;
        }
    }

    /// The slot of the name shorter than 16 bytes whose key words are `head` (and their
    /// hash `hash`), if it has one.
    #[inline(always)]
    fn find_short(&self, hash: u64, head: [u64; 2]) -> Option<&Slot> {
        let mask = self.slots.len() - 1;
        let mut at = (hash >> self.shift) as usize & mask;
        loop {
            let slot = self.slots.get(at)?;
            if slot.head == head {
                return Some(slot);
            }
            if slot.head[0] == 0 {
                return None;
            }
            at = (at + 1) & mask;
        }
    }

    /// Whether name `id`, of the same first 16 bytes as one of `len` bytes whose key
    /// words past those are `rest`, is that name.
    #[cold]
    fn same_tail(&self, id: u32, len: usize, rest: &[u64]) -> bool {
        let e = &self.entries[id as usize];
        e.len as usize == len && self.rest.get(e.rest as usize..e.rest as usize + rest.len()) == Some(rest)
    }

    /// The number of `name` (of [`NAME`] bytes), whose key words are `head` then `rest`
    /// (and their hash `hash`), given so when it is new; and whether it is plain.
    fn find_or_add(&mut self, hash: u64, name: &str, head: [u64; 2], rest: &[u64]) -> (u32, bool) {
        if let Some(found) = self.find(hash, name.len(), head, rest) {
            return found;
        }
        self.add(hash, name, head, rest)
    }

    /// [`Names::find_or_add`] of a name not in the table.
    fn add(&mut self, hash: u64, name: &str, head: [u64; 2], rest: &[u64]) -> (u32, bool) {
        let id = self.entries.len() as u32;
        let plain = !matches!(name.as_bytes(), [b'?' | b':', ..] | [b'-']);
        // The text's length is checked before any name is read: offsets fit 32 bits.
        self.entries.push(Entry {
            rest: self.rest.len() as u32,
            len: name.len() as u32,
            text: self.text.len() as u32,
        });
        if !rest.is_empty() {
            self.rest.extend_from_slice(rest);
        }
        let start = self.text.len();
        self.text.push_str(name);
        self.text[start..].make_ascii_lowercase();
        if 2 * self.entries.len() > self.slots.len() {
            self.grow();
        }
        // `@`, `[` to `_`: keyed as `` ` ``, `{` to DEL.
        let shared_key = unkeyed(head) || rest.iter().any(|&w| unkeyed([w, 0]));
        self.place(hash, Slot { head, id, plain, shared_key });
        (id, plain)
    }

    /// `slot` into its first free slot.
    fn place(&mut self, hash: u64, slot: Slot) {
        let mask = self.slots.len() - 1;
        let mut at = (hash >> self.shift) as usize & mask;
        while self.slots[at].head[0] != 0 {
            at = (at + 1) & mask;
        }
        self.slots[at] = slot;
    }

    #[cold]
    fn grow(&mut self) {
        let size = 2 * self.slots.len();
        let old = std::mem::replace(&mut self.slots, vec![Slot::default(); size]);
        self.shift -= 1;
        for slot in old.into_iter().filter(|s| s.head[0] != 0) {
            let e = &self.entries[slot.id as usize];
            let rest = &self.rest[e.rest as usize..][..(e.len as usize).saturating_sub(9) / 8];
            self.place(hash_words(slot.head, rest), slot);
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Tok {
    Open,
    Close,
    /// A plain name: not a variable, keyword or `-`.
    Name(u32),
    /// Another name: a variable (`?x`), keyword (`:init`) or `-`.
    Key(u32),
    End,
    /// A byte left to the careful reader.
    Bad,
}

impl Tok {
    /// The name, plain or not.
    fn any_name(self) -> Option<u32> {
        match self {
            Tok::Name(n) | Tok::Key(n) => Some(n),
            _ => None,
        }
    }

    fn of(id: u32, plain: bool) -> Self {
        if plain { Tok::Name(id) } else { Tok::Key(id) }
    }
}

struct Lex<'a> {
    s: &'a str,
    b: &'a [u8],
    i: usize,
    names: Names,
    /// The key words past the first two of the name being read.
    rest: Vec<u64>,
}

impl<'a> Lex<'a> {
    fn new(s: &'a str) -> Self {
        Self { s, b: s.as_bytes(), i: 0, names: Names::new(s.len()), rest: Vec::new() }
    }

    #[inline(always)]
    fn next(&mut self) -> Tok {
        let b = self.b;
        let mut i = self.i;
        loop {
            let Some(&c) = b.get(i) else {
                self.i = i;
                return Tok::End;
            };
            // The commonest first, tested in turn.
            let class = CLASS[c as usize];
            if class == NAME {
                let (tok, end) = self.word(i);
                self.i = end;
                return tok;
            }
            if class == SPACE {
                i += 1;
                continue;
            }
            match class {
                OPEN => {
                    self.i = i + 1;
                    return Tok::Open;
                }
                CLOSE => {
                    self.i = i + 1;
                    return Tok::Close;
                }
                COMMENT => match comment(b, i) {
                    Some(end) => i = end,
                    None => return Tok::Bad,
                },
                _ => return Tok::Bad,
            }
        }
    }

    /// The name starting at `i`: its number and where it ends.
    ///
    /// Most names are shorter than 16 bytes and seen before. The bytes up to the first
    /// below `*` or beyond ASCII (where nearly every name ends) are looked up by their
    /// key: a name of the table has only a name's bytes, which their keys tell apart from
    /// any other bytes but `` ` ``, `{` to DEL (keyed as `@`, `[` to `_` are), looked for
    /// when the name has one of those. A name not in the table and without those bytes
    /// (nor a `;`, which would end it) is new; any other case is read by
    /// [`Lex::exact_word`], to the first byte that is not a name's.
    #[inline(always)]
    fn word(&mut self, i: usize) -> (Tok, usize) {
        let Some(&chunk) = self.b.get(i..).and_then(|r| r.first_chunk::<16>()) else {
            return self.word_near_end(i);
        };
        let (x, y) = (u64::from_le_bytes(array8(&chunk, 0)), u64::from_le_bytes(array8(&chunk, 8)));
        let stop = ends(x);
        let (raw, head, len) = if stop != 0 {
            // At least 1: the first byte is a name's.
            let n = stop.trailing_zeros() as usize / 8;
            ([first_bytes(x, n), 0], [first_bytes(fold(x), n), 0], n)
        } else {
            let stop = ends(y);
            if stop == 0 {
                return self.exact_word(i);
            }
            let n = stop.trailing_zeros() as usize / 8;
            ([x, first_bytes(y, n)], [fold(x), first_bytes(fold(y), n)], 8 + n)
        };
        let hash = hash_words(head, &[]);
        match self.names.find_short(hash, head) {
            Some(slot) if !slot.shared_key || !unkeyed(raw) => (Tok::of(slot.id, slot.plain), i + len),
            None => self.new_short(i, raw, head, len, hash),
            _ => self.exact_word(i),
        }
    }

    /// [`Lex::word`] for bytes `raw` at `i` (key `head`, hash `hash`), shorter than 16,
    /// that no name of the table has: a new name, if no byte of these ends it or is no
    /// name's.
    #[cold]
    #[inline(never)]
    fn new_short(&mut self, i: usize, raw: [u64; 2], head: [u64; 2], len: usize, hash: u64) -> (Tok, usize) {
        let semi = zeros(raw[0] ^ (0x3b * ONES)) | zeros(raw[1] ^ (0x3b * ONES));
        if unkeyed(raw) || semi != 0 {
            return self.exact_word(i);
        }
        // At ASCII bytes (see `CLASS`): the ends are chars'.
        let (id, plain) = self.names.add(hash, &self.s[i..i + len], head, &[]);
        (Tok::of(id, plain), i + len)
    }

    /// The name starting at `i`, to the first byte that is not a name's ([`stops`]), 8
    /// bytes at a time: its number (from its key) and where it ends.
    #[inline(never)]
    fn exact_word(&mut self, i: usize) -> (Tok, usize) {
        let b = self.b;
        // Both words at once (one bounds check), but near the end.
        let Some(&chunk) = b.get(i..).and_then(|r| r.first_chunk::<16>()) else {
            return self.word_near_end(i);
        };
        let (x, y) = (u64::from_le_bytes(array8(&chunk, 0)), u64::from_le_bytes(array8(&chunk, 8)));
        let stop = stops(x);
        let (head, len) = if stop != 0 {
            // At least 1: the first byte is a name's.
            let n = stop.trailing_zeros() as usize / 8;
            ([first_bytes(fold(x), n), 0], n)
        } else {
            let stop = stops(y);
            if stop == 0 {
                return self.long_word(i, [fold(x), fold(y)]);
            }
            let n = stop.trailing_zeros() as usize / 8;
            ([fold(x), first_bytes(fold(y), n)], 8 + n)
        };
        self.short_word(i, len, head)
    }

    /// [`Lex::word`] where fewer than 16 bytes are left (the zeros past the end stop the
    /// name).
    #[cold]
    fn word_near_end(&mut self, i: usize) -> (Tok, usize) {
        let b = self.b;
        let x = word_at(b, i);
        let stop = stops(x);
        let (head, len) = if stop != 0 {
            let n = stop.trailing_zeros() as usize / 8;
            ([first_bytes(fold(x), n), 0], n)
        } else {
            // At most 7 more.
            let n = (stops(word_at(b, i + 8)).trailing_zeros() as usize / 8).min(7);
            ([fold(x), first_bytes(fold(word_at(b, i + 8)), n)], 8 + n)
        };
        self.short_word(i, len, head)
    }

    /// The name of `len` bytes at `i` (under 16, key `head`): its number, found or added,
    /// and where it ends.
    fn short_word(&mut self, i: usize, len: usize, head: [u64; 2]) -> (Tok, usize) {
        let hash = hash_words(head, &[]);
        let tok = match self.names.find(hash, len, head, &[]) {
            Some((id, plain)) => Tok::of(id, plain),
            None => self.new_word(hash, i, len, head),
        };
        (tok, i + len)
    }

    /// The name of `len` bytes at `i`, seen first (key `head`, hash `hash`).
    #[cold]
    fn new_word(&mut self, hash: u64, i: usize, len: usize, head: [u64; 2]) -> Tok {
        // At ASCII bytes (see `CLASS`): the ends are chars'.
        let (id, plain) = self.names.find_or_add(hash, &self.s[i..i + len], head, &[]);
        Tok::of(id, plain)
    }

    /// [`Lex::word`] for a name of 16 bytes or more, whose first 16 have key `head`.
    #[cold]
    fn long_word(&mut self, start: usize, head: [u64; 2]) -> (Tok, usize) {
        let b = self.b;
        let mut i = start + 16;
        self.rest.clear();
        loop {
            let x = word_at(b, i);
            let stop = stops(x);
            if stop == 0 {
                self.rest.push(fold(x));
                i += 8;
                continue;
            }
            let n = stop.trailing_zeros() as usize / 8;
            if n > 0 {
                self.rest.push(first_bytes(fold(x), n));
            }
            i += n;
            break;
        }
        let (id, plain) =
            self.names.find_or_add(hash_words(head, &self.rest), &self.s[start..i], head, &self.rest);
        (Tok::of(id, plain), i)
    }

    /// A plain name: not a variable, keyword or `-`.
    fn name(&mut self) -> Option<u32> {
        match self.next() {
            Tok::Name(n) => Some(n),
            _ => None,
        }
    }

    fn close(&mut self) -> Option<()> {
        (self.next() == Tok::Close).then_some(())
    }

    fn open(&mut self) -> Option<()> {
        (self.next() == Tok::Open).then_some(())
    }

    /// Atoms to a `)` (`:init`'s), appended to `atoms`: [`Atoms::push`] in one loop.
    fn atoms(&mut self, atoms: &mut Atoms) -> Option<()> {
        loop {
            // Nearly always a line each.
            if let Some(b"\n(") = self.b.get(self.i..self.i + 2) {
                self.i += 2;
            } else {
                match self.next() {
                    Tok::Close => return Some(()),
                    Tok::Open => {}
                    _ => return None,
                }
            }
            let start = atoms.args.len() as u32;
            // Nearly always right after the `(`.
            let head = match self.b.get(self.i) {
                Some(&c) if CLASS[c as usize] == NAME => {
                    let (tok, end) = self.word(self.i);
                    self.i = end;
                    let Tok::Name(head) = tok else { return None };
                    head
                }
                _ => self.name()?,
            };
            if not_atom(head) {
                return None;
            }
            loop {
                if self.b.get(self.i) == Some(&b')') {
                    self.i += 1;
                    break;
                }
                match self.next() {
                    Tok::Close => break,
                    Tok::Name(n) => atoms.args.push(n),
                    _ => return None,
                }
            }
            atoms.heads.push((head, start));
        }
    }

    /// The rest of an atom after its `(`: `pred args... )`, arguments appended to `args`.
    fn atom(&mut self, args: &mut Vec<u32>) -> Option<u32> {
        let head = self.name()?;
        if not_atom(head) {
            return None;
        }
        loop {
            match self.next() {
                Tok::Close => return Some(head),
                Tok::Name(n) => args.push(n),
                _ => return None,
            }
        }
    }
}

/// Past the comment at `i`, to the end of its line, if it is ASCII without a string.
#[cold]
fn comment(b: &[u8], mut i: usize) -> Option<usize> {
    while let Some(&c) = b.get(i) {
        if c == b'\n' {
            break;
        }
        if c >= 0x80 || c == b'"' {
            return None;
        }
        i += 1;
    }
    Some(i)
}

/// Atoms read: (predicate or task, where its arguments start in the shared list).
struct Atoms {
    heads: Vec<(u32, u32)>,
    args: Vec<u32>,
}

impl Atoms {
    fn new() -> Self {
        Self { heads: Vec::new(), args: Vec::new() }
    }

    fn push(&mut self, lex: &mut Lex<'_>) -> Option<()> {
        let start = self.args.len() as u32;
        let head = lex.atom(&mut self.args)?;
        self.heads.push((head, start));
        Some(())
    }

    fn iter(&self) -> impl Iterator<Item = (u32, &[u32])> {
        self.heads.iter().enumerate().map(|(i, &(h, start))| {
            let end = self.heads.get(i + 1).map_or(self.args.len(), |n| n.1 as usize);
            (h, &self.args[start as usize..end])
        })
    }
}

/// A problem as read, names as numbers.
struct Raw {
    domain: Option<u32>,
    objects: Vec<(u32, u32)>,
    init: Atoms,
    goal: Atoms,
    positive: Vec<bool>,
    tasks: Atoms,
    ids: Vec<Option<u32>>,
    /// The subtasks were `:ordered-subtasks` (or `-tasks`).
    ordered: bool,
    /// The pairs of `:ordering`, as subtask positions.
    pairs: Vec<(usize, usize)>,
}

fn read(src: &str) -> Option<(Raw, Names)> {
    // Offsets into the names' table are 32 bits (the text's names and the domain's
    // constants).
    if src.len() > u32::MAX as usize / 2 {
        return None;
    }
    let mut lex = Lex::new(src);
    lex.open()?;
    (lex.next() == Tok::Name(DEFINE)).then_some(())?;
    lex.open()?;
    (lex.next() == Tok::Name(PROBLEM)).then_some(())?;
    lex.name()?;
    lex.close()?;
    // About what the IPC's problems hold per byte of text: grown at most once or twice.
    let mut init = Atoms::new();
    init.heads.reserve(src.len() / 32);
    init.args.reserve(src.len() / 10);
    let mut raw = Raw {
        domain: None,
        objects: Vec::new(),
        init,
        goal: Atoms::new(),
        positive: Vec::new(),
        tasks: Atoms::new(),
        ids: Vec::new(),
        ordered: false,
        pairs: Vec::new(),
    };
    let mut seen: Vec<u32> = Vec::new();
    loop {
        match lex.next() {
            Tok::Close => break,
            Tok::Open => {}
            _ => return None,
        }
        let key = lex.next().any_name()?;
        if seen.contains(&key) {
            return None;
        }
        match key {
            DOMAIN => {
                raw.domain = Some(lex.name()?);
                lex.close()?;
            }
            REQUIREMENTS => loop {
                match lex.next() {
                    Tok::Close => break,
                    tok if tok.any_name().is_some_and(|n| HDDL_REQUIREMENTS.contains(&lex.names.name(n))) => {
                    }
                    _ => return None,
                }
            },
            OBJECTS => objects(&mut lex, &mut raw.objects)?,
            INIT => lex.atoms(&mut raw.init)?,
            GOAL => {
                goal(&mut lex, &mut raw)?;
                lex.close()?;
            }
            HTN => htn(&mut lex, &mut raw)?,
            _ => return None,
        }
        seen.push(key);
    }
    (lex.next() == Tok::End && raw.domain.is_some()).then_some((raw, lex.names))
}

fn objects(lex: &mut Lex<'_>, out: &mut Vec<(u32, u32)>) -> Option<()> {
    let mut pending = 0;
    loop {
        match lex.next() {
            Tok::Close => break,
            Tok::Key(MINUS) => {
                if pending == 0 {
                    return None;
                }
                let ty = lex.name()?;
                let at = out.len() - pending;
                for o in &mut out[at..] {
                    o.1 = ty;
                }
                pending = 0;
            }
            Tok::Name(n) => {
                out.push((n, OBJECT_TYPE));
                pending += 1;
            }
            _ => return None,
        }
    }
    Some(())
}

/// `(:goal` after its keyword: `(and literal ...)`, one literal or `()`.
fn goal(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    lex.open()?;
    let literal = |lex: &mut Lex<'_>, raw: &mut Raw, first: Tok| -> Option<()> {
        let positive = first != Tok::Name(NOT);
        if positive {
            let Tok::Name(head) = first else { return None };
            if not_atom(head) {
                return None;
            }
            let start = raw.goal.args.len() as u32;
            loop {
                match lex.next() {
                    Tok::Close => break,
                    Tok::Name(n) => raw.goal.args.push(n),
                    _ => return None,
                }
            }
            raw.goal.heads.push((head, start));
        } else {
            lex.open()?;
            raw.goal.push(lex)?;
            lex.close()?;
        }
        raw.positive.push(positive);
        Some(())
    };
    conjunction(lex, |lex, first| {
        if first == Tok::Close || first == Tok::Name(AND) {
            return None;
        }
        literal(lex, raw, first)
    })
}

/// After a formula's `(`: `)`, `and` with its parenthesised items, or one item. `item`
/// reads an item on from its first token (its `(` read) through its `)`.
fn conjunction<'a>(lex: &mut Lex<'a>, mut item: impl FnMut(&mut Lex<'a>, Tok) -> Option<()>) -> Option<()> {
    match lex.next() {
        Tok::Close => Some(()),
        Tok::Name(AND) => loop {
            match lex.next() {
                Tok::Close => return Some(()),
                Tok::Open => {
                    let first = lex.next();
                    item(lex, first)?;
                }
                _ => return None,
            }
        },
        first => item(lex, first),
    }
}

/// `(:htn` after its keyword: `:parameters ()`, the subtasks, their `:ordering`.
fn htn(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    let mut ordered = None;
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    let mut keys: Vec<u32> = Vec::new();
    loop {
        let key = match lex.next() {
            Tok::Close => break,
            tok => tok.any_name()?,
        };
        // A key given twice: the careful reader says what it makes of it.
        if keys.contains(&key) {
            return None;
        }
        match key {
            PARAMETERS => {
                lex.open()?;
                lex.close()?;
            }
            ORDERED_SUBTASKS | ORDERED_TASKS | SUBTASKS | TASKS => {
                if ordered.is_some() {
                    return None;
                }
                ordered = Some(key == ORDERED_SUBTASKS || key == ORDERED_TASKS);
                subtasks(lex, raw)?;
            }
            ORDERING => ordering(lex, &mut pairs)?,
            // None at all, `()` or `(and)`, as in 20 of the IPC's problems; the careful
            // reader refuses any constraint.
            CONSTRAINTS => {
                lex.open()?;
                match lex.next() {
                    Tok::Close => {}
                    Tok::Name(AND) => lex.close()?,
                    _ => return None,
                }
            }
            _ => return None,
        }
        keys.push(key);
    }
    raw.ordered = ordered == Some(true);
    // Each id's subtask, by the id's number; an id given twice is declined.
    let mut at = vec![usize::MAX; lex.names.len()];
    for (i, id) in raw.ids.iter().enumerate() {
        if let Some(id) = *id {
            let slot = &mut at[id as usize];
            if *slot != usize::MAX {
                return None;
            }
            *slot = i;
        }
    }
    let index = |id: u32| at.get(id as usize).copied().filter(|&i| i != usize::MAX);
    for &(a, b) in &pairs {
        let (a, b) = (index(a)?, index(b)?);
        raw.pairs.push((a, b));
    }
    Some(())
}

/// One subtask after its `(`: `id (task args))` or `task args)`.
fn subtask(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    let first = lex.name()?;
    if not_atom(first) {
        return None;
    }
    let start = raw.tasks.args.len() as u32;
    match lex.next() {
        Tok::Open => {
            let head = lex.atom(&mut raw.tasks.args)?;
            lex.close()?;
            raw.tasks.heads.push((head, start));
            raw.ids.push(Some(first));
        }
        tok => {
            let mut tok = tok;
            loop {
                match tok {
                    Tok::Close => break,
                    Tok::Name(n) => raw.tasks.args.push(n),
                    _ => return None,
                }
                tok = lex.next();
            }
            raw.tasks.heads.push((first, start));
            raw.ids.push(None);
        }
    }
    Some(())
}

fn subtasks(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    lex.open()?;
    match lex.next() {
        Tok::Close => Some(()),
        Tok::Name(AND) => loop {
            match lex.next() {
                Tok::Close => return Some(()),
                Tok::Open => subtask(lex, raw)?,
                _ => return None,
            }
        },
        // One subtask, not in an `(and`: give the name back by reading it again.
        _ => None,
    }
}

fn ordering(lex: &mut Lex<'_>, out: &mut Vec<(u32, u32)>) -> Option<()> {
    lex.open()?;
    let pair = |lex: &mut Lex<'_>, out: &mut Vec<(u32, u32)>, op: Tok| -> Option<()> {
        let Tok::Name(op) = op else { return None };
        let (a, b) = (lex.name()?, lex.name()?);
        lex.close()?;
        match op {
            BEFORE => out.push((a, b)),
            AFTER => out.push((b, a)),
            _ => return None,
        }
        Some(())
    };
    conjunction(lex, |lex, op| pair(lex, out, op))
}

/// Whether type `ty` is `ancestor` or below it (a walk bounded like the careful one).
fn is_subtype(sig: &Signatures, ty: &str, ancestor: &str) -> bool {
    if ancestor == OBJECT {
        return true;
    }
    let mut cur = ty;
    for _ in 0..=sig.types.len() {
        if cur == ancestor {
            return true;
        }
        match sig.types.iter().find(|t| t.0 == cur) {
            Some(t) => cur = t.1,
            None => return false,
        }
    }
    false
}

fn type_known(sig: &Signatures, ty: &str) -> bool {
    ty == OBJECT || sig.types.iter().any(|t| t.0 == ty || t.1 == ty)
}

/// Not looked up yet, in a table by name number.
const UNSEEN: u32 = u32::MAX;
/// Looked up, and not there.
const UNKNOWN: u32 = u32::MAX - 1;

/// A predicate or task looked up by its name's number, once: its entry in `found`.
struct Lookups<T> {
    by_name: Vec<u32>,
    found: Vec<(T, Params)>,
}

/// The types of the parameters of a predicate or task (no more than [`Syms`] holds).
struct Params {
    len: usize,
    types: [u16; 16],
}

impl Params {
    /// The types of `params`, if they are few enough.
    fn of(types: &mut Types<'_>, params: &[&'static str]) -> Option<Self> {
        let mut out = Self { len: params.len(), types: [0; 16] };
        for (slot, t) in out.types.get_mut(..params.len())?.iter_mut().zip(params) {
            *slot = types.id(t);
        }
        Some(out)
    }

    #[inline(always)]
    fn get(&self) -> &[u16] {
        &self.types[..self.len.min(16)]
    }
}

impl<T> Lookups<T> {
    fn new(names: usize) -> Self {
        Self { by_name: vec![UNSEEN; names], found: Vec::with_capacity(32) }
    }

    /// The entry of name `id` and its parameters' types, looked up by `find` the first
    /// time.
    #[inline(always)]
    fn get(&mut self, id: u32, find: impl FnOnce() -> Option<(T, Params)>) -> Option<(&T, &[u16])> {
        let slot = *self.by_name.get(id as usize)?;
        if slot == UNSEEN {
            return self.first(id, find);
        }
        self.found.get(slot as usize).map(|(t, p)| (t, p.get()))
    }

    #[cold]
    #[inline(never)]
    fn first(&mut self, id: u32, find: impl FnOnce() -> Option<(T, Params)>) -> Option<(&T, &[u16])> {
        let slot = match find() {
            Some(f) => {
                self.found.push(f);
                (self.found.len() - 1) as u32
            }
            None => UNKNOWN,
        };
        self.by_name[id as usize] = slot;
        self.found.get(slot as usize).map(|(t, p)| (t, p.get()))
    }
}

/// Reads `src` into `compiled` as [`load_problem`](super::load_problem) does, or
/// `None` (see the module's documentation).
pub(super) fn load(compiled: &Compiled, src: &str) -> Option<Loaded> {
    let (raw, mut names) = read(src)?;
    let sig = compiled.signatures;
    // The domain the problem names is not checked, as the careful reader does not (the
    // IPC's partial-order Transport problems name `domain_htn`).
    raw.domain?;
    // The domain's constants, numbered like the problem's names (a constant of other
    // bytes than a name's, which the problem could only name in a way declined, is left
    // to the careful reader).
    let mut constants = Vec::with_capacity(sig.constants.len());
    for (c, _) in sig.constants {
        constants.push(c.bytes().all(|c| CLASS[c as usize] == NAME).then(|| names.intern(c))?);
    }
    let names = &names;
    let mut types = Types::new(sig);
    // Every name the problem may use: constants, then objects, each once.
    let mut declared = vec![false; names.len()];
    for &c in &constants {
        declared[c as usize] = true;
    }
    for &(o, ty) in &raw.objects {
        if std::mem::replace(&mut declared[o as usize], true) || !type_known(sig, names.name(ty)) {
            return None;
        }
    }
    let schema = compiled.domain.schema;
    let mut b = ProblemBuilder::new(schema).ok()?;
    // The problem's facts, and about two type facts per object.
    b.reserve_facts(raw.init.heads.len() + 2 * (sig.constants.len() + raw.objects.len()));
    b.reserve_objects(sig.constants.len() + raw.objects.len());
    let constants = constants.iter().zip(sig.constants).map(|(&n, (_, ty))| (n, *ty));
    let objects = raw.objects.iter().map(|&(n, ty)| (n, names.name(ty)));
    // Each name's symbol; each symbol's type; the type facts of each type, walked up
    // the hierarchy once.
    let mut fits = Fits { objects: vec![(Sym::NONE, u16::MAX); names.len()] };
    let mut chains: Vec<Option<Vec<PredId>>> = Vec::new();
    let mut name_buf = String::new();
    // Every object is of the schema's type `object` (`hddl_domain!` makes HDDL's types
    // predicates); objects of a type are declared together.
    let object = schema.type_named(OBJECT)?;
    let mut last: Option<(&str, u16)> = None;
    for (i, (id, ty)) in constants.chain(objects).enumerate() {
        let name = names.name(id);
        let sym = b.object(name, object).ok()?;
        let t = match last {
            Some((l, t)) if std::ptr::eq(l, ty) => t,
            _ => types.id(ty),
        };
        last = Some((ty, t));
        fits.objects[id as usize] = (sym, t);
        let fresh;
        let chain: &[PredId] = if t == u16::MAX {
            // Shared by the types beyond `u16`'s numbers: each one's own.
            fresh = type_chain(compiled, ty, &mut name_buf);
            &fresh
        } else {
            if chains.len() <= t as usize {
                chains.resize(t as usize + 1, None);
            }
            chains[t as usize].get_or_insert_with(|| type_chain(compiled, ty, &mut name_buf))
        };
        for &p in chain {
            b.fact(p, &[sym]).ok()?;
        }
        if i < sig.constants.len() {
            name_buf.clear();
            name_buf.push_str(CONST_PREDICATE);
            name_buf.push_str(name);
            if let Some(p) = schema.predicate_named(&name_buf) {
                b.fact(p, &[sym]).ok()?;
            }
        }
    }
    let mut preds: Lookups<PredId> = Lookups::new(names.len());
    let mut syms = Syms::default();
    for (name, args) in raw.init.iter() {
        let (p, params) = preds.get(name, || predicate(compiled, &mut types, names.name(name)))?;
        b.fact(*p, fits.check(&mut types, params, args, &mut syms)?).ok()?;
    }
    for ((name, args), &positive) in raw.goal.iter().zip(&raw.positive) {
        let (p, params) = preds.get(name, || predicate(compiled, &mut types, names.name(name)))?;
        b.goal(*p, fits.check(&mut types, params, args, &mut syms)?, positive).ok()?;
    }
    let mut defs: Lookups<&'static TaskDef> = Lookups::new(names.len());
    let mut tasks = Vec::with_capacity(raw.ids.len());
    for (name, args) in raw.tasks.iter() {
        let (def, params) = defs.get(name, || {
            let name = names.name(name);
            // Tasks before actions, as `HddlDomain::signature` looks them up.
            let (_, params) = sig.tasks.iter().find(|t| t.0 == name)?;
            Some((compiled.domain.task(name)?, Params::of(&mut types, params)?))
        })?;
        tasks.push(b.make_task(def, fits.check(&mut types, params, args, &mut syms)?).ok()?);
    }
    b.network(to_network(&order_of(tasks.len(), raw.ordered, &raw.pairs)?, &tasks)).ok()?;
    Some(Loaded { problem: b.build() })
}

/// The predicate called `name` and its parameters' types: its first declaration, as in
/// the careful reader.
fn predicate(compiled: &Compiled, types: &mut Types<'_>, name: &str) -> Option<(PredId, Params)> {
    let (_, params) = compiled.signatures.predicates.iter().find(|p| p.0 == name)?;
    let p = compiled.domain.schema.predicate_named(name)?;
    Some((p, Params::of(types, params)?))
}

/// The type predicates of an object of type `ty`: its own, its parent's, and so on up.
fn type_chain(compiled: &Compiled, mut ty: &str, name_buf: &mut String) -> Vec<PredId> {
    let (sig, schema) = (compiled.signatures, compiled.domain.schema);
    let mut out = Vec::new();
    for _ in 0..=sig.types.len() {
        name_buf.clear();
        name_buf.push_str(TYPE_PREDICATE);
        name_buf.push_str(ty);
        if let Some(p) = schema.predicate_named(name_buf) {
            out.push(p);
        }
        match sig.types.iter().find(|t| t.0 == ty) {
            Some(t) if ty != OBJECT => ty = t.1,
            _ => break,
        }
    }
    out
}

/// The order of `n` subtasks, [`order_tree`]'s: worked out at once for a list given in
/// order or a set with no order (what `order_tree` makes of them, without its closure of
/// `n` by `n`).
fn order_of(n: usize, ordered: bool, pairs: &[(usize, usize)]) -> Option<Order> {
    if pairs.is_empty() {
        return Some(match n {
            1 => Order::Task(0),
            _ if ordered || n == 0 => Order::Ordered((0..n).map(Order::Task).collect()),
            _ => Order::Unordered((0..n).map(Order::Task).collect()),
        });
    }
    // As the careful reader lists them: the chain of ordered subtasks first.
    let mut all: Vec<(usize, usize)> =
        if ordered { (1..n).map(|i| (i - 1, i)).collect() } else { Vec::new() };
    all.extend_from_slice(pairs);
    order_tree(n, &all)
}

/// Room for the arguments of an atom or a task.
struct Syms([Sym; 16]);

impl Default for Syms {
    fn default() -> Self {
        Self([Sym::NONE; 16])
    }
}

/// Checks a list of arguments, by the table of the objects.
struct Fits {
    /// Each name's symbol and type (`u16::MAX`, no type's, for a name that is no object).
    objects: Vec<(Sym, u16)>,
}

impl Fits {
    /// The symbols of `args`, if each is an object of its parameter's type.
    #[inline(always)]
    fn check<'s>(
        &self,
        types: &mut Types<'_>,
        params: &[u16],
        args: &[u32],
        syms: &'s mut Syms,
    ) -> Option<&'s [Sym]> {
        // No more than a schema's predicates and tasks have (more are refused).
        if params.len() != args.len() || args.len() > syms.0.len() {
            return None;
        }
        for ((&want, &a), slot) in params.iter().zip(args).zip(&mut syms.0) {
            let (sym, found) = *self.objects.get(a as usize)?;
            if found != want || found == u16::MAX {
                types.sub(found, want).then_some(())?;
            }
            *slot = sym;
        }
        Some(&syms.0[..args.len()])
    }
}

/// The type names seen, numbered, and which is below which, worked out when first asked.
struct Types<'a> {
    sig: &'a Signatures,
    ids: FxHashMap<&'a str, u16>,
    names: Vec<&'a str>,
    below: FxHashMap<(u16, u16), bool>,
}

impl<'a> Types<'a> {
    fn new(sig: &'a Signatures) -> Self {
        Self { sig, ids: FxHashMap::default(), names: Vec::new(), below: FxHashMap::default() }
    }

    fn id(&mut self, name: &'a str) -> u16 {
        if let Some(&i) = self.ids.get(name) {
            return i;
        }
        // More types than `u16` numbers: they share the last, and each question about
        // one of them is answered by its own walk below.
        let i = u16::try_from(self.names.len()).unwrap_or(u16::MAX);
        self.names.push(name);
        self.ids.insert(name, i);
        i
    }

    #[inline]
    fn sub(&mut self, ty: u16, ancestor: u16) -> bool {
        if ty == u16::MAX || ancestor == u16::MAX {
            return false;
        }
        if ty == ancestor {
            return true;
        }
        let (sig, names) = (self.sig, &self.names);
        *self
            .below
            .entry((ty, ancestor))
            .or_insert_with(|| is_subtype(sig, names[ty as usize], names[ancestor as usize]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tokens as text: what the reader before the interning made of `src` (lowercased
    /// whole, split at spaces, parentheses and comments), `None` at a byte it left to
    /// the careful reader.
    fn plain_tokens(src: &str) -> Vec<Option<String>> {
        let s = src.to_ascii_lowercase();
        let b = s.as_bytes();
        let (mut i, mut out) = (0, Vec::new());
        while i < b.len() {
            match b[i] {
                b'(' | b')' => {
                    out.push(Some((b[i] as char).to_string()));
                    i += 1;
                }
                b';' => {
                    while i < b.len() && b[i] != b'\n' {
                        i += 1;
                    }
                }
                c if c.is_ascii_whitespace() || c == 0x0b => i += 1,
                _ => {
                    let start = i;
                    while i < b.len() && !b" \t\n\r\x0b\x0c();".contains(&b[i]) {
                        i += 1;
                    }
                    out.push(Some(s[start..i].to_string()));
                }
            }
        }
        out
    }

    fn tokens(src: &str) -> Vec<Option<String>> {
        let mut lex = Lex::new(src);
        let mut out = Vec::new();
        loop {
            match lex.next() {
                Tok::End => return out,
                Tok::Open => out.push(Some("(".into())),
                Tok::Close => out.push(Some(")".into())),
                tok @ (Tok::Name(n) | Tok::Key(n)) => {
                    let name = lex.names.name(n).to_string();
                    let plain = !matches!(name.as_bytes(), [b'?' | b':', ..] | [b'-']);
                    assert_eq!(matches!(tok, Tok::Name(_)), plain, "{name}");
                    out.push(Some(name));
                }
                Tok::Bad => {
                    out.push(None);
                    return out;
                }
            }
        }
    }

    #[test]
    fn names_of_every_length_and_case_read_as_the_plain_tokenizer_does() {
        // Names across the 8- and 16-byte words (and the 16 bytes read at once), at the
        // end of the text, before every kind of stop; the same name in two cases.
        let alphabet = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-?:<=>@[]^*+,./";
        let stops = [" ", "\t", "\n", "\r\n", "(", ")", ";;; a comment (here)\n", "\x0b", "\x0c"];
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut rand = |n: usize| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % n as u64) as usize
        };
        for round in 0..300 {
            let mut src = String::new();
            for _ in 0..rand(12) + 1 {
                let len = rand(40) + 1;
                for _ in 0..len {
                    src.push(alphabet[rand(alphabet.len())] as char);
                }
                if round % 7 == 0 {
                    src.push_str(" WayPoint12 waypoint12 ");
                }
                src.push_str(stops[rand(stops.len())]);
            }
            // Ending in a name, with fewer than 16 bytes after its start.
            src.push_str(&"Zz9".repeat(rand(6) + 1)[..rand(3) + 1]);
            assert_eq!(tokens(&src), plain_tokens(&src), "{src:?}");
        }
    }

    #[test]
    fn a_name_is_one_number_whatever_its_case() {
        let mut names = Names::new(0);
        let long = "a_name_longer_than_sixteen_bytes";
        let ids: Vec<u32> = (0..500).map(|i| names.intern(&format!("{long}{i}"))).collect();
        let src: String = (0..500).map(|i| format!("{} ", format!("{long}{i}").to_uppercase())).collect();
        let mut lex = Lex { names, ..Lex::new(&src) };
        for &id in &ids {
            assert!(lex.next() == Tok::Name(id));
        }
        assert!(lex.next() == Tok::End);
        let prefix = lex.names.intern(&long[..16]);
        assert_ne!(prefix, lex.names.intern(long));
        assert_eq!(lex.names.name(prefix), &long[..16]);
        assert_eq!(lex.names.intern("AND"), AND);
    }

    #[test]
    fn bytes_of_no_plain_name_are_left_to_the_careful_reader() {
        for bad in
            ["a!b", "#a", "a`b", "{a}", "a|b", "a~b", "a\x7fb", "a\x01b", "caf\u{e9}", "\"a\"", "; \"\na"]
        {
            assert_eq!(tokens(&format!("(x {bad})")).last(), Some(&None), "{bad:?}");
        }
    }

    #[test]
    fn a_name_seen_before_is_told_from_a_byte_keyed_like_one_of_its() {
        // Each pair has the same key: the second is no name (declined), or ends at `;`.
        for (seen, other) in [("a_b", "a\x7fb"), ("a[", "a{"), ("x@y", "x`y"), ("a^", "a~"), ("a]", "a}")] {
            let src = format!("({seen} {seen} {other})");
            assert_eq!(tokens(&src).last(), Some(&None), "{src:?}");
        }
        let src = "(ab AB ab;ab\n ab)";
        assert_eq!(tokens(src), plain_tokens(src));
        assert_eq!(tokens(src).len(), 6);
    }

    #[test]
    fn an_order_given_whole_is_order_trees() {
        for n in 0..7 {
            let chain: Vec<(usize, usize)> = (1..n).map(|i| (i - 1, i)).collect();
            assert_eq!(order_of(n, true, &[]), order_tree(n, &chain), "{n} ordered");
            assert_eq!(order_of(n, false, &[]), order_tree(n, &[]), "{n} unordered");
            if n >= 2 {
                let pairs = [(n - 1, 0)];
                assert_eq!(order_of(n, false, &pairs), order_tree(n, &pairs), "{n}");
                assert_eq!(order_of(n, true, &pairs), None, "{n}: a cycle");
            }
        }
    }
}

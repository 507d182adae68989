//! The table of a problem's names, each numbered once.

use super::bytes::{CLASS, NAME, hash_words, key, unkeyed};
use super::keywords::KEYWORDS;

/// One name of the table.
pub(super) struct Entry {
    /// The key words past its first two, from here in [`Names::rest`].
    pub(super) rest: u32,
    /// Its length in bytes, and where its text (lowercase) starts in [`Names::text`].
    pub(super) len: u32,
    pub(super) text: u32,
}

/// A slot of the table: the key of a name's first 16 bytes (zeros past its end, all
/// zeros in a free slot: a name's first byte is not zero), its number, whether it is
/// plain (not a variable, keyword or `-`), whether it has a byte whose key is also a
/// byte of no name's (see [`Lex::word`]).
#[derive(Clone, Copy, Default)]
pub(super) struct Slot {
    pub(super) head: [u64; 2],
    pub(super) id: u32,
    pub(super) plain: bool,
    pub(super) shared_key: bool,
}

/// The names of a problem, each numbered once (the [`KEYWORDS`] first).
///
/// A name is looked up by its key ([`fold`]) in words of 8 bytes (the last padded with
/// zeros), at least two: a name shorter than 16 bytes (every name of the IPC's problems
/// nearly) is its first two words, compared in the slot.
pub(super) struct Names {
    /// Open addressing, a power of two long, at most half full.
    pub(super) slots: Vec<Slot>,
    /// `hash >> shift` is a name's first slot.
    pub(super) shift: u32,
    pub(super) entries: Vec<Entry>,
    pub(super) rest: Vec<u64>,
    pub(super) text: String,
}

impl Names {
    /// The table for a text of `len` bytes, its keywords in.
    pub(super) fn new(len: usize) -> Self {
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

    pub(super) fn len(&self) -> usize {
        self.entries.len()
    }

    pub(super) fn name(&self, id: u32) -> &str {
        let e = &self.entries[id as usize];
        &self.text[e.text as usize..][..e.len as usize]
    }

    /// The number of `name` (of [`NAME`] bytes), given so when it is new.
    pub(super) fn intern(&mut self, name: &str) -> u32 {
        debug_assert!(name.bytes().all(|c| CLASS[c as usize] == NAME));
        let (head, rest) = key(name.as_bytes());
        self.find_or_add(hash_words(head, &rest), name, head, &rest).0
    }

    /// The number of the name of `len` bytes whose key words are `head` then `rest` (and
    /// their hash `hash`), if it has one; and whether it is plain.
    #[inline(always)]
    pub(super) fn find(&self, hash: u64, len: usize, head: [u64; 2], rest: &[u64]) -> Option<(u32, bool)> {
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
    pub(super) fn find_short(&self, hash: u64, head: [u64; 2]) -> Option<&Slot> {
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
    pub(super) fn same_tail(&self, id: u32, len: usize, rest: &[u64]) -> bool {
        let e = &self.entries[id as usize];
        e.len as usize == len && self.rest.get(e.rest as usize..e.rest as usize + rest.len()) == Some(rest)
    }

    /// The number of `name` (of [`NAME`] bytes), whose key words are `head` then `rest`
    /// (and their hash `hash`), given so when it is new; and whether it is plain.
    pub(super) fn find_or_add(&mut self, hash: u64, name: &str, head: [u64; 2], rest: &[u64]) -> (u32, bool) {
        if let Some(found) = self.find(hash, name.len(), head, rest) {
            return found;
        }
        self.add(hash, name, head, rest)
    }

    /// [`Names::find_or_add`] of a name not in the table.
    pub(super) fn add(&mut self, hash: u64, name: &str, head: [u64; 2], rest: &[u64]) -> (u32, bool) {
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
    pub(super) fn place(&mut self, hash: u64, slot: Slot) {
        let mask = self.slots.len() - 1;
        let mut at = (hash >> self.shift) as usize & mask;
        while self.slots[at].head[0] != 0 {
            at = (at + 1) & mask;
        }
        self.slots[at] = slot;
    }

    #[cold]
    pub(super) fn grow(&mut self) {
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

//! The quick reader's tokens: names as numbers, parentheses, and a byte it leaves
//! to the careful reader.

use super::bytes::{
    CLASS, CLOSE, COMMENT, NAME, ONES, OPEN, SPACE, array8, ends, first_bytes, fold, hash_words, stops,
    unkeyed, word_at, zeros,
};
use super::keywords::not_atom;
use super::names::Names;

#[derive(Clone, Copy, PartialEq)]
pub(super) enum Tok {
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
    pub(super) fn any_name(self) -> Option<u32> {
        match self {
            Tok::Name(n) | Tok::Key(n) => Some(n),
            _ => None,
        }
    }

    pub(super) fn of(id: u32, plain: bool) -> Self {
        if plain { Tok::Name(id) } else { Tok::Key(id) }
    }
}

pub(super) struct Lex<'a> {
    pub(super) s: &'a str,
    pub(super) b: &'a [u8],
    pub(super) i: usize,
    pub(super) names: Names,
    /// The key words past the first two of the name being read.
    pub(super) rest: Vec<u64>,
}

impl<'a> Lex<'a> {
    pub(super) fn new(s: &'a str) -> Self {
        Self { s, b: s.as_bytes(), i: 0, names: Names::new(s.len()), rest: Vec::new() }
    }

    #[inline(always)]
    pub(super) fn next(&mut self) -> Tok {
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
    pub(super) fn word(&mut self, i: usize) -> (Tok, usize) {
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
    pub(super) fn new_short(
        &mut self,
        i: usize,
        raw: [u64; 2],
        head: [u64; 2],
        len: usize,
        hash: u64,
    ) -> (Tok, usize) {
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
    pub(super) fn exact_word(&mut self, i: usize) -> (Tok, usize) {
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
    pub(super) fn word_near_end(&mut self, i: usize) -> (Tok, usize) {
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
    pub(super) fn short_word(&mut self, i: usize, len: usize, head: [u64; 2]) -> (Tok, usize) {
        let hash = hash_words(head, &[]);
        let tok = match self.names.find(hash, len, head, &[]) {
            Some((id, plain)) => Tok::of(id, plain),
            None => self.new_word(hash, i, len, head),
        };
        (tok, i + len)
    }

    /// The name of `len` bytes at `i`, seen first (key `head`, hash `hash`).
    #[cold]
    pub(super) fn new_word(&mut self, hash: u64, i: usize, len: usize, head: [u64; 2]) -> Tok {
        // At ASCII bytes (see `CLASS`): the ends are chars'.
        let (id, plain) = self.names.find_or_add(hash, &self.s[i..i + len], head, &[]);
        Tok::of(id, plain)
    }

    /// [`Lex::word`] for a name of 16 bytes or more, whose first 16 have key `head`.
    #[cold]
    pub(super) fn long_word(&mut self, start: usize, head: [u64; 2]) -> (Tok, usize) {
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
    pub(super) fn name(&mut self) -> Option<u32> {
        match self.next() {
            Tok::Name(n) => Some(n),
            _ => None,
        }
    }

    pub(super) fn close(&mut self) -> Option<()> {
        (self.next() == Tok::Close).then_some(())
    }

    pub(super) fn open(&mut self) -> Option<()> {
        (self.next() == Tok::Open).then_some(())
    }

    /// Atoms to a `)` (`:init`'s), appended to `atoms`: [`Atoms::push`] in one loop.
    pub(super) fn atoms(&mut self, atoms: &mut Atoms) -> Option<()> {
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
    pub(super) fn atom(&mut self, args: &mut Vec<u32>) -> Option<u32> {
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
pub(super) fn comment(b: &[u8], mut i: usize) -> Option<usize> {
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
pub(super) struct Atoms {
    pub(super) heads: Vec<(u32, u32)>,
    pub(super) args: Vec<u32>,
}

impl Atoms {
    pub(super) fn new() -> Self {
        Self { heads: Vec::new(), args: Vec::new() }
    }

    pub(super) fn push(&mut self, lex: &mut Lex<'_>) -> Option<()> {
        let start = self.args.len() as u32;
        let head = lex.atom(&mut self.args)?;
        self.heads.push((head, start));
        Some(())
    }

    pub(super) fn iter(&self) -> impl Iterator<Item = (u32, &[u32])> {
        self.heads.iter().enumerate().map(|(i, &(h, start))| {
            let end = self.heads.get(i + 1).map_or(self.args.len(), |n| n.1 as usize);
            (h, &self.args[start as usize..end])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::keywords::AND;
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
}

//! Lexer and s-expression reader for PDDL text.
//!
//! PDDL is case-insensitive: every name is lowercased here, so the rest of the
//! reader compares plain strings. `;` starts a comment that runs to the end of
//! the line. Every token keeps its [`Span`] (1-based line and column, columns
//! counted in characters, a tab counting as one column). A UTF-8 byte order
//! mark at the start is skipped.
//!
//! The reader is iterative and refuses lists nested deeper than
//! [`MAX_NESTING`], so that the recursive walks over the tree after it (the
//! derived `Drop`, `Clone` and `PartialEq`, the formula readers) stay within a
//! small, known stack depth whatever the input.

use crate::pddl::Span;
use crate::pddl::{PddlError, PddlErrorKind};

/// One s-expression: a name (symbol, variable, keyword or number) or a
/// parenthesised list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SExpr {
    /// A name, lowercased, e.g. `rover0`, `?x`, `:parameters`, `-`.
    Atom {
        /// The lowercased text of the name.
        text: String,
        /// Where the name starts.
        span: Span,
    },
    /// A parenthesised list.
    List {
        /// The elements between the parentheses.
        items: Vec<SExpr>,
        /// Where the opening `(` is.
        span: Span,
        /// Where the closing `)` is.
        end: Span,
    },
}

impl SExpr {
    /// Where this expression starts (the name, or the opening parenthesis).
    pub fn span(&self) -> Span {
        match self {
            SExpr::Atom { span, .. } | SExpr::List { span, .. } => *span,
        }
    }

    /// Where this expression ends: the closing `)` of a list, the start of a name.
    pub fn end(&self) -> Span {
        match self {
            SExpr::Atom { span, .. } => *span,
            SExpr::List { end, .. } => *end,
        }
    }

    /// The text of a name, `None` for a list.
    pub fn as_atom(&self) -> Option<&str> {
        match self {
            SExpr::Atom { text, .. } => Some(text),
            SExpr::List { .. } => None,
        }
    }

    /// The elements of a list, `None` for a name.
    pub fn as_list(&self) -> Option<&[SExpr]> {
        match self {
            SExpr::List { items, .. } => Some(items),
            SExpr::Atom { .. } => None,
        }
    }

    /// The head name of a list (`and` in `(and ...)`), if it has one.
    pub fn head(&self) -> Option<&str> {
        self.as_list()?.first()?.as_atom()
    }

    /// A short rendering for error messages: a name as itself, a list as
    /// `(head` (or `(` followed by a nested `(` when the head is a list, or
    /// `()` when empty).
    pub fn describe(&self) -> String {
        match self {
            SExpr::Atom { text, .. } => format!("`{text}`"),
            SExpr::List { items, .. } => match items.first() {
                None => "`()`".to_string(),
                Some(SExpr::Atom { text, .. }) => format!("`({text}`"),
                Some(SExpr::List { .. }) => "`((`".to_string(),
            },
        }
    }
}

/// A lexical token.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Token {
    /// `(`
    Open,
    /// `)`
    Close,
    /// A name, lowercased.
    Name(String),
}

/// How deeply lists may nest. Real PDDL rarely goes past ten levels; the
/// limit keeps every recursive walk over the tree (including the drop of the
/// tree itself) far from a stack overflow, even on a 2 MB thread stack.
pub const MAX_NESTING: usize = 256;

/// The byte order mark some editors put at the start of a UTF-8 file.
const BOM: char = '\u{feff}';

/// The text of a PDDL file from its bytes: UTF-8, with a leading byte order
/// mark skipped.
///
/// Errors: [`PddlErrorKind::InvalidUtf8`] at the line and column of the first
/// byte that is not UTF-8 (its byte offset is in the error).
pub fn decode(bytes: &[u8]) -> Result<&str, PddlError> {
    let bytes = bytes.strip_prefix("\u{feff}".as_bytes()).unwrap_or(bytes);
    std::str::from_utf8(bytes).map_err(|e| {
        let offset = e.valid_up_to();
        // The prefix up to the bad byte is valid UTF-8 by definition.
        let before = std::str::from_utf8(&bytes[..offset]).unwrap_or_default();
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().unwrap_or_default().chars().count() + 1;
        let span = Span { line: saturate(line), col: saturate(col) };
        PddlError::new(span, PddlErrorKind::InvalidUtf8 { offset, byte: bytes[offset] })
    })
}

fn saturate(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// Splits PDDL text into tokens with their positions, dropping whitespace,
/// `;` comments and a leading byte order mark.
pub fn tokenize(src: &str) -> Vec<(Token, Span)> {
    let src = src.strip_prefix(BOM).unwrap_or(src);
    if src.is_ascii() { tokenize_ascii(src) } else { tokenize_chars(src) }
}

/// [`tokenize`] character by character (text beyond ASCII).
fn tokenize_chars(src: &str) -> Vec<(Token, Span)> {
    let mut tokens = Vec::new();
    let mut line = 1u32;
    let mut col = 1u32;
    let mut chars = src.chars().peekable();
    let mut name = String::new();
    let mut name_start = Span { line, col };

    // The buffer is kept across names, so each name costs one allocation, its own.
    fn flush(name: &mut String, start: Span, tokens: &mut Vec<(Token, Span)>) {
        if !name.is_empty() {
            tokens.push((Token::Name(name.to_lowercase()), start));
            name.clear();
        }
    }

    while let Some(c) = chars.next() {
        let here = Span { line, col };
        match c {
            '(' | ')' => {
                flush(&mut name, name_start, &mut tokens);
                tokens.push((if c == '(' { Token::Open } else { Token::Close }, here));
            }
            ';' => {
                flush(&mut name, name_start, &mut tokens);
                while let Some(&n) = chars.peek() {
                    if n == '\n' {
                        break;
                    }
                    chars.next();
                    col = col.saturating_add(1);
                }
            }
            c if c.is_whitespace() => flush(&mut name, name_start, &mut tokens),
            c => {
                if name.is_empty() {
                    name_start = here;
                }
                name.push(c);
            }
        }
        if c == '\n' {
            line = line.saturating_add(1);
            col = 1;
        } else {
            col = col.saturating_add(1);
        }
    }
    flush(&mut name, name_start, &mut tokens);
    tokens
}

/// [`tokenize`] for ASCII text (every benchmark file), by bytes: the same tokens and
/// spans (a byte is a character there), a name lowercased in one copy.
fn tokenize_ascii(src: &str) -> Vec<(Token, Span)> {
    // `char::is_whitespace` on ASCII, which `u8::is_ascii_whitespace` is not (vertical tab).
    fn blank(b: u8) -> bool {
        matches!(b, b' ' | b'\t' | b'\n' | b'\x0B' | b'\x0C' | b'\r')
    }
    let bytes = src.as_bytes();
    let mut tokens = Vec::with_capacity(bytes.len() / 4);
    let (mut line, mut col) = (1u32, 1u32);
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        let here = Span { line, col };
        match b {
            b'(' | b')' => {
                tokens.push((if b == b'(' { Token::Open } else { Token::Close }, here));
                i += 1;
                col = col.saturating_add(1);
            }
            b';' => {
                let end = bytes[i..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |n| i + n);
                col = col.saturating_add(saturate(end - i));
                i = end;
            }
            b'\n' => {
                line = line.saturating_add(1);
                col = 1;
                i += 1;
            }
            b if blank(b) => {
                i += 1;
                col = col.saturating_add(1);
            }
            _ => {
                let start = i;
                while bytes.get(i).is_some_and(|&b| !blank(b) && !matches!(b, b'(' | b')' | b';')) {
                    i += 1;
                }
                tokens.push((Token::Name(src[start..i].to_ascii_lowercase()), here));
                col = col.saturating_add(saturate(i - start));
            }
        }
    }
    tokens
}

/// Reads exactly one top-level s-expression (a `(define ...)` form) from `src`.
///
/// Errors: empty input, a `(` never closed (pointing, when the indentation
/// tells, at the list that lacks its `)`), a stray `)`, lists nested deeper
/// than [`MAX_NESTING`], a quoted string, or anything after the first
/// complete form.
pub fn parse_one(src: &str) -> Result<SExpr, PddlError> {
    let mut tokens = tokenize(src);
    let mut pos = 0;
    let Some((_, first_span)) = tokens.first() else {
        return Err(PddlError::new(
            Span { line: 1, col: 1 },
            PddlErrorKind::Expected {
                expected: "`(define`".into(),
                found: "end of input".into(),
                hint: "the file is empty or holds only comments".into(),
            },
        ));
    };
    if tokens[0].0 != Token::Open {
        return Err(PddlError::new(
            *first_span,
            PddlErrorKind::Expected {
                expected: "`(define`".into(),
                found: describe_token(&tokens[0].0),
                hint: "a PDDL file holds one `(define ...)` form".into(),
            },
        ));
    }
    let expr = parse_expr(&mut tokens, &mut pos)?;
    if let Some((tok, span)) = tokens.get(pos) {
        let kind = if *tok == Token::Close {
            PddlErrorKind::UnexpectedClose
        } else {
            PddlErrorKind::TrailingInput { found: describe_token(tok) }
        };
        return Err(PddlError::new(*span, kind));
    }
    Ok(expr)
}

fn describe_token(tok: &Token) -> String {
    match tok {
        Token::Open => "`(`".into(),
        Token::Close => "`)`".into(),
        Token::Name(n) => format!("`{n}`"),
    }
}

/// A list that may lack its `)`: one of its elements is a list on a later
/// line at the very column of the list's own `(`, where a sibling would be.
struct Suspect {
    /// The suspect list's `(`.
    open: Span,
    /// The sibling-looking element's `(`.
    next: Span,
    /// Its token index.
    index: usize,
}

/// An open list during reading.
struct Frame {
    items: Vec<SExpr>,
    open: Span,
}

/// Parses from `pos`, taking the names out of the tokens it consumes (the tokens before
/// `pos` keep their kind, which is all an error report reads of them).
fn parse_expr(tokens: &mut [(Token, Span)], pos: &mut usize) -> Result<SExpr, PddlError> {
    // Iterative, so deeply nested input cannot overflow the stack.
    let mut stack: Vec<Frame> = Vec::new();
    let mut suspects: Vec<Suspect> = Vec::new();
    loop {
        let Some((tok, span)) = tokens.get_mut(*pos) else {
            return Err(unclosed(tokens, &stack, &suspects));
        };
        let index = *pos;
        *pos += 1;
        let done = match tok {
            Token::Open => {
                if stack.len() >= MAX_NESTING {
                    return Err(PddlError::new(*span, PddlErrorKind::TooDeep { limit: MAX_NESTING }));
                }
                // The root `(define` is left out: its sections are flush
                // with it by convention.
                if let [_, .., parent] = stack.as_slice()
                    && span.line > parent.open.line
                    && span.col == parent.open.col
                {
                    suspects.push(Suspect { open: parent.open, next: *span, index });
                }
                stack.push(Frame { items: Vec::new(), open: *span });
                None
            }
            Token::Close => match stack.pop() {
                Some(f) => Some(SExpr::List { items: f.items, span: f.open, end: *span }),
                None => return Err(PddlError::new(*span, PddlErrorKind::UnexpectedClose)),
            },
            Token::Name(n) if n.contains('"') => {
                return Err(PddlError::new(
                    *span,
                    PddlErrorKind::Expected {
                        expected: "a name".into(),
                        found: format!("`{n}`"),
                        hint: "PDDL has no quoted strings: write the name without quotes".into(),
                    },
                ));
            }
            Token::Name(n) => Some(SExpr::Atom { text: std::mem::take(n), span: *span }),
        };
        if let Some(expr) = done {
            match stack.last_mut() {
                Some(f) => f.items.push(expr),
                None => return Ok(expr),
            }
        }
    }
}

/// The error for input that ends inside a list.
///
/// With every `)` shifted by a missing one, the innermost open list at the
/// end is usually the root, far from the mistake. So the first suspect list
/// (see [`Suspect`]) is blamed instead, if closing it right before its
/// sibling-looking element would leave the rest of the file balanced (never
/// closing the root before the last token); else the innermost open `(`.
fn unclosed(tokens: &[(Token, Span)], stack: &[Frame], suspects: &[Suspect]) -> PddlError {
    // depth[i]: lists open after token i.
    let mut depth = Vec::with_capacity(tokens.len());
    let mut d = 0usize;
    for (t, _) in tokens {
        match t {
            Token::Open => d += 1,
            Token::Close => d = d.saturating_sub(1),
            Token::Name(_) => {}
        }
        depth.push(d);
    }
    // min_after[i]: the least depth after any token from i to the one before last.
    let mut min_after = vec![usize::MAX; tokens.len() + 1];
    for i in (0..tokens.len().saturating_sub(1)).rev() {
        min_after[i] = min_after[i + 1].min(depth[i]);
    }
    // Inserting `)` before token k lowers every later depth by one; the
    // root must stay open until the last token.
    let blamed = suspects.iter().find(|s| min_after[s.index] >= 2);
    match blamed {
        Some(s) => PddlError::new(s.open, PddlErrorKind::UnclosedBefore { next: s.next }),
        None => {
            let open = stack.last().map(|f| f.open).unwrap_or_default();
            PddlError::new(open, PddlErrorKind::UnclosedParen)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_ascii_tokenizer_gives_the_tokens_and_spans_of_the_general_one(
            src in "[(); \t\n\r\x0B\x0Ca-zA-Z0-9?:=.-]{0,80}"
        ) {
            prop_assert_eq!(tokenize_ascii(&src), tokenize_chars(&src));
        }
    }

    #[test]
    fn tokens_carry_positions_and_are_lowercased() {
        let toks = tokenize("(Define ; comment (\n  (Domain Rover))");
        let names: Vec<_> = toks
            .iter()
            .filter_map(|(t, s)| match t {
                Token::Name(n) => Some((n.as_str(), s.line, s.col)),
                _ => None,
            })
            .collect();
        assert_eq!(names, vec![("define", 1, 2), ("domain", 2, 4), ("rover", 2, 11)]);
        assert_eq!(toks.last().unwrap().1, Span { line: 2, col: 17 });
    }

    #[test]
    fn parses_nested_lists() {
        let e = parse_one("(a (b c) ())").unwrap();
        let items = e.as_list().unwrap();
        assert_eq!(items.len(), 3);
        assert_eq!(items[1].head(), Some("b"));
        assert_eq!(items[2].describe(), "`()`");
        assert_eq!(items[1].span(), Span { line: 1, col: 4 });
    }

    #[test]
    fn unclosed_paren_points_at_the_innermost_open() {
        let err = parse_one("(define\n  (domain x)\n  (:types a b\n").unwrap_err();
        assert_eq!(*err.kind, PddlErrorKind::UnclosedParen);
        assert_eq!((err.span.line, err.span.col), (3, 3));
    }

    #[test]
    fn stray_close_and_trailing_input() {
        let err = parse_one("(a))").unwrap_err();
        assert_eq!(*err.kind, PddlErrorKind::UnexpectedClose);
        assert_eq!((err.span.line, err.span.col), (1, 4));
        let err = parse_one("(a)\n(b)").unwrap_err();
        assert!(matches!(*err.kind, PddlErrorKind::TrailingInput { .. }));
        assert_eq!((err.span.line, err.span.col), (2, 1));
    }

    #[test]
    fn empty_and_non_list_input() {
        let err = parse_one("  ; nothing\n").unwrap_err();
        assert!(matches!(*err.kind, PddlErrorKind::Expected { .. }));
        let err = parse_one("\n  define").unwrap_err();
        assert_eq!((err.span.line, err.span.col), (2, 3));
    }
}

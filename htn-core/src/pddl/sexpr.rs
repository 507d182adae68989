//! Lexer and s-expression reader for PDDL text.
//!
//! PDDL is case-insensitive: every name is lowercased here, so the rest of the
//! reader compares plain strings. `;` starts a comment that runs to the end of
//! the line. Every token keeps its [`Span`] (1-based line and column, columns
//! counted in characters, a tab counting as one column).

use super::ast::Span;
use super::error::{PddlError, PddlErrorKind};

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

/// Splits PDDL text into tokens with their positions, dropping whitespace and
/// `;` comments.
pub fn tokenize(src: &str) -> Vec<(Token, Span)> {
    let mut tokens = Vec::new();
    let mut line = 1u32;
    let mut col = 1u32;
    let mut chars = src.chars().peekable();
    let mut name = String::new();
    let mut name_start = Span { line, col };

    fn flush(name: &mut String, start: Span, tokens: &mut Vec<(Token, Span)>) {
        if !name.is_empty() {
            tokens.push((Token::Name(std::mem::take(name).to_lowercase()), start));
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
                    col += 1;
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
            line += 1;
            col = 1;
        } else {
            col += 1;
        }
    }
    flush(&mut name, name_start, &mut tokens);
    tokens
}

/// Reads exactly one top-level s-expression (a `(define ...)` form) from `src`.
///
/// Errors: empty input, a `(` never closed, a stray `)`, or anything after
/// the first complete form.
pub fn parse_one(src: &str) -> Result<SExpr, PddlError> {
    let tokens = tokenize(src);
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
    let expr = parse_expr(&tokens, &mut pos)?;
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

fn parse_expr(tokens: &[(Token, Span)], pos: &mut usize) -> Result<SExpr, PddlError> {
    // Iterative, so deeply nested input cannot overflow the stack.
    let mut stack: Vec<(Vec<SExpr>, Span)> = Vec::new();
    loop {
        let Some((tok, span)) = tokens.get(*pos) else {
            let open = stack.last().map(|(_, s)| *s).unwrap_or_default();
            return Err(PddlError::new(open, PddlErrorKind::UnclosedParen));
        };
        *pos += 1;
        let done = match tok {
            Token::Open => {
                stack.push((Vec::new(), *span));
                None
            }
            Token::Close => match stack.pop() {
                Some((items, open)) => Some(SExpr::List { items, span: open, end: *span }),
                None => return Err(PddlError::new(*span, PddlErrorKind::UnexpectedClose)),
            },
            Token::Name(n) => Some(SExpr::Atom { text: n.clone(), span: *span }),
        };
        if let Some(expr) = done {
            match stack.last_mut() {
                Some((items, _)) => items.push(expr),
                None => return Ok(expr),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

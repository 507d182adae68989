//! The author's text of a construct, for messages: the source itself where the compiler
//! gives it (whitespace normalised), else the tokens printed compactly
//! (`distance(r.pos, o.pos) in 10.0..=20.0`, never `r . pos`).

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};
use syn::buffer::Cursor;

/// The tokens from `start` up to `end`, two cursors of one buffer.
pub fn tokens_between(start: Cursor, end: Cursor) -> TokenStream {
    let mut out = TokenStream::new();
    let mut cursor = start;
    // Bounded: each round moves past one token tree of the buffer.
    while cursor < end {
        let Some((tt, next)) = cursor.token_tree() else { break };
        out.extend([tt]);
        cursor = next;
    }
    out
}

/// The text of `tokens` as written.
pub fn written(tokens: &TokenStream) -> String {
    let mut iter = tokens.clone().into_iter();
    let first = iter.next().map(|t| t.span());
    let last = tokens.clone().into_iter().last().map(|t| t.span());
    let source = first.zip(last).and_then(|(a, b)| a.join(b)).and_then(|s| s.source_text());
    match source {
        Some(text) => text.split_whitespace().collect::<Vec<_>>().join(" "),
        None => {
            let mut w = Writer::default();
            w.stream(tokens.clone());
            w.out
        }
    }
}

/// What was written last, which decides the space before the next token.
#[derive(Clone, Copy, Default, PartialEq, Eq)]
enum Prev {
    /// Nothing yet.
    #[default]
    Start,
    /// A name or a number.
    Word,
    /// The keyword `in`.
    In,
    /// A token glued to what follows: `.`, `..=`, `/`, a unary `-`.
    Glue,
    /// A binary operator or a comma: a space follows.
    Spaced,
    /// A closing delimiter.
    Close,
}

#[derive(Default)]
struct Writer {
    out: String,
    prev: Prev,
}

/// The operators of the language, longest first.
const OPERATORS: [&str; 13] =
    ["..=", "...", "..", "::", "==", "!=", "<=", ">=", "+-", "->", "=>", "&&", "||"];

impl Writer {
    fn stream(&mut self, tokens: TokenStream) {
        let mut iter = tokens.into_iter().peekable();
        while let Some(tt) = iter.next() {
            match tt {
                TokenTree::Ident(i) => self.word(&i.to_string()),
                TokenTree::Literal(l) => self.word(&l.to_string()),
                TokenTree::Group(g) => self.group(g.delimiter(), g.stream()),
                TokenTree::Punct(p) => {
                    let mut run = String::from(p.as_char());
                    // `+ -` is the tolerance `+-`, however it is spaced.
                    let tolerance = |run: &str, next: Option<&TokenTree>| {
                        run.ends_with('+') && matches!(next, Some(TokenTree::Punct(q)) if q.as_char() == '-')
                    };
                    let mut joint = p.spacing() == Spacing::Joint || tolerance(&run, iter.peek());
                    while joint {
                        match iter.peek() {
                            Some(TokenTree::Punct(q)) => {
                                run.push(q.as_char());
                                let spacing = q.spacing();
                                iter.next();
                                joint = spacing == Spacing::Joint || tolerance(&run, iter.peek());
                            }
                            _ => break,
                        }
                    }
                    let mut rest = run.as_str();
                    while !rest.is_empty() {
                        let len = OPERATORS.iter().find(|o| rest.starts_with(**o)).map_or(1, |o| o.len());
                        let (op, tail) = rest.split_at(len);
                        self.op(op);
                        rest = tail;
                    }
                }
            }
        }
    }

    fn space_if(&mut self, cond: bool) {
        if cond {
            self.out.push(' ');
        }
    }

    fn word(&mut self, s: &str) {
        self.space_if(matches!(self.prev, Prev::Word | Prev::In | Prev::Spaced | Prev::Close));
        self.out.push_str(s);
        self.prev = if s == "in" { Prev::In } else { Prev::Word };
    }

    fn op(&mut self, op: &str) {
        match op {
            "." | "::" | "/" => {
                self.out.push_str(op);
                self.prev = Prev::Glue;
            }
            ".." | "..=" => {
                self.space_if(matches!(self.prev, Prev::In | Prev::Spaced));
                self.out.push_str(op);
                self.prev = Prev::Glue;
            }
            "," | ":" => {
                self.out.push_str(op);
                self.prev = Prev::Spaced;
            }
            "-" | "!" | "&" | "*"
                if matches!(self.prev, Prev::Start | Prev::Glue | Prev::Spaced | Prev::In) =>
            {
                self.space_if(matches!(self.prev, Prev::Spaced | Prev::In));
                self.out.push_str(op);
                self.prev = Prev::Glue;
            }
            _ => {
                self.space_if(!matches!(self.prev, Prev::Start | Prev::Glue));
                self.out.push_str(op);
                self.prev = Prev::Spaced;
            }
        }
    }

    fn group(&mut self, delimiter: Delimiter, inner: TokenStream) {
        let mut w = Writer::default();
        w.stream(inner);
        let (open, close, pad) = match delimiter {
            Delimiter::Parenthesis => ("(", ")", ""),
            Delimiter::Bracket => ("[", "]", ""),
            Delimiter::Brace => ("{", "}", if w.out.is_empty() { "" } else { " " }),
            Delimiter::None => {
                self.space_if(matches!(self.prev, Prev::Word | Prev::In | Prev::Spaced | Prev::Close));
                self.out.push_str(&w.out);
                self.prev = if w.prev == Prev::Start { self.prev } else { w.prev };
                return;
            }
        };
        let space = match delimiter {
            Delimiter::Brace => !matches!(self.prev, Prev::Start | Prev::Glue),
            _ => matches!(self.prev, Prev::In | Prev::Spaced | Prev::Close),
        };
        self.space_if(space);
        self.out.push_str(open);
        self.out.push_str(pad);
        self.out.push_str(&w.out);
        self.out.push_str(pad);
        self.out.push_str(close);
        self.prev = Prev::Close;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    #[test]
    fn constraints_print_as_written() {
        let cases = [
            (quote!(distance(r.pos, o.pos) in 10.0..=20.0), "distance(r.pos, o.pos) in 10.0..=20.0"),
            (quote!(r.speed <= 0.5), "r.speed <= 0.5"),
            (quote!(r.speed in ..=10 km/h), "r.speed in ..=10 km/h"),
            (
                quote!(angle(r.pos, o.pos, r.heading) == 90 deg +- 5 deg),
                "angle(r.pos, o.pos, r.heading) == 90 deg +- 5 deg",
            ),
            (quote!(duration(10.0 s)), "duration(10.0 s)"),
            (quote!(constant(r.heading)), "constant(r.heading)"),
            (quote!(reach(r, w)), "reach(r, w)"),
            (quote!(r.heading in -90deg..=90deg), "r.heading in -90deg..=90deg"),
            (quote!(r.speed == { LIMIT * 2.0 }), "r.speed == { LIMIT * 2.0 }"),
            (
                quote!(angle(a.pos, b.pos, a.heading) == 90deg + -1deg),
                "angle(a.pos, b.pos, a.heading) == 90deg +- 1deg",
            ),
            (quote!(r.speed == r.max_speed), "r.speed == r.max_speed"),
            (quote!(forall(x: Robot, !p(x))), "forall(x: Robot, !p(x))"),
        ];
        for (tokens, expected) in cases {
            assert_eq!(written(&tokens), expected);
        }
    }
}

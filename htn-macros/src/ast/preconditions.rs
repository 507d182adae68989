//! Symbolic preconditions, effects and subtasks: predicates or tasks applied to
//! variables, and comparisons of variables.

use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Ident, Token, parenthesized, token};

use super::formulas::{Compound, peek_formula, refuse_geometry};
use super::lists::{Syntax, parse_list};

/// A literal's argument: a variable or `_`.
#[derive(Clone)]
pub enum Arg {
    Var(Ident),
    Any(Token![_]),
}

impl Parse for Arg {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if input.peek(Token![_]) {
            return Ok(Arg::Any(input.parse()?));
        }
        if input.peek(Ident) {
            return Ok(Arg::Var(input.parse()?));
        }
        Err(input.error("expected a variable or `_`"))
    }
}

/// `path(args)`: a predicate applied to variables, or a task.
pub struct Call {
    pub path: syn::Path,
    pub paren: token::Paren,
    pub args: Vec<Arg>,
}

impl Parse for Call {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let path = input.call(syn::Path::parse_mod_style)?;
        if !input.peek(token::Paren) {
            return Err(syn::Error::new(
                input.span(),
                format!("expected `(` after `{}`: write `{}(x, y)`", path_text(&path), path_text(&path)),
            ));
        }
        let content;
        let paren = parenthesized!(content in input);
        let args = Punctuated::<Arg, Token![,]>::parse_terminated(&content)?;
        Ok(Call { path, paren, args: args.into_iter().collect() })
    }
}

/// The path as written, for messages.
pub fn path_text(path: &syn::Path) -> String {
    let segs: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
    let lead = if path.leading_colon.is_some() { "::" } else { "" };
    format!("{lead}{}", segs.join("::"))
}

/// One precondition.
pub enum Literal {
    /// `p(x, y)` or `!p(x, y)`.
    Atom { not: Option<Token![!]>, call: Call },
    /// `x == y` or `x != y`.
    Compare { lhs: Ident, eq: bool, rhs: Ident },
    /// `energy(r) >= 8`: a comparison of numeric expressions over fluents.
    Numeric(Box<NumericLiteral>),
    /// `or(..)`, `forall(x: T, ..)`, ..: a condition that binds nothing outside itself.
    Formula(Box<Compound>),
}

impl Literal {
    /// The predicates the literal names, nested ones included.
    pub fn names<'a>(&'a self, out: &mut Vec<&'a syn::Path>) {
        match self {
            Literal::Atom { call, .. } => out.push(&call.path),
            Literal::Formula(c) => c.formula.names(out),
            Literal::Compare { .. } | Literal::Numeric(_) => {}
        }
    }
}

/// `lhs op rhs` over numbers, and its text as written.
pub struct NumericLiteral {
    pub lhs: syn::Expr,
    pub op: syn::BinOp,
    pub rhs: syn::Expr,
    pub text: String,
}

/// Whether `op` compares numbers.
fn is_comparison(op: &syn::BinOp) -> bool {
    matches!(
        op,
        syn::BinOp::Lt(_)
            | syn::BinOp::Le(_)
            | syn::BinOp::Gt(_)
            | syn::BinOp::Ge(_)
            | syn::BinOp::Eq(_)
            | syn::BinOp::Ne(_)
    )
}

/// Whether the input starts a numeric comparison rather than a literal: a number, a
/// parenthesis or a minus first, or a call followed by a comparison operator.
fn starts_numeric(input: ParseStream) -> bool {
    if input.peek(syn::Lit) || input.peek(token::Paren) || input.peek(Token![-]) {
        return true;
    }
    let fork = input.fork();
    fork.parse::<Call>().is_ok()
        && (fork.peek(Token![>=])
            || fork.peek(Token![<=])
            || fork.peek(Token![<])
            || fork.peek(Token![>])
            || fork.peek(Token![==])
            || fork.peek(Token![!=])
            || fork.peek(Token![+])
            || fork.peek(Token![-])
            || fork.peek(Token![*])
            || fork.peek(Token![/]))
}

/// A numeric effect: `increase f(x) by e`, `decrease f(x) by e`, `assign f(x) to e`.
pub struct Change {
    pub kind: ChangeKind,
    pub fluent: Call,
    pub amount: syn::Expr,
}

/// Which numeric effect.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum ChangeKind {
    Increase,
    Decrease,
    Assign,
}

impl Parse for Change {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let kw: Ident = input.parse()?;
        let (kind, word) = match kw.to_string().as_str() {
            "increase" => (ChangeKind::Increase, "by"),
            "decrease" => (ChangeKind::Decrease, "by"),
            "assign" => (ChangeKind::Assign, "to"),
            other => {
                return Err(syn::Error::new(
                    kw.span(),
                    format!(
                        "expected `increase f(x) by e`, `decrease f(x) by e` or `assign f(x) to e`, found `{other}`"
                    ),
                ));
            }
        };
        let fluent: Call = input.parse()?;
        let by: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), format!("expected `{word}`")))?;
        if by != word {
            return Err(syn::Error::new(by.span(), format!("expected `{word}`: `{kw} f(x) {word} e`")));
        }
        let amount: syn::Expr = input.parse()?;
        Ok(Change { kind, fluent, amount })
    }
}

impl Parse for Literal {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if peek_formula(input) {
            return Ok(Literal::Formula(Box::new(input.parse()?)));
        }
        refuse_geometry(input)?;
        if input.peek(Ident) && (input.peek2(Token![==]) || input.peek2(Token![!=])) {
            let lhs: Ident = input.parse()?;
            let eq = if input.peek(Token![==]) {
                input.parse::<Token![==]>()?;
                true
            } else {
                input.parse::<Token![!=]>()?;
                false
            };
            let rhs: Ident = input.parse()?;
            return Ok(Literal::Compare { lhs, eq, rhs });
        }
        if starts_numeric(input) {
            let start = input.cursor();
            let e: syn::Expr = input.parse()?;
            let text = super::text::written(&super::text::tokens_between(start, input.cursor()));
            return match e {
                syn::Expr::Binary(b) if is_comparison(&b.op) => {
                    Ok(Literal::Numeric(Box::new(NumericLiteral {
                        lhs: *b.left,
                        op: b.op,
                        rhs: *b.right,
                        text,
                    })))
                }
                other => Err(syn::Error::new_spanned(
                    other,
                    "expected a comparison of numbers: `energy(r) >= 8`, `f(x) + 2 < g(y)`",
                )),
            };
        }
        let not: Option<Token![!]> = input.parse()?;
        Ok(Literal::Atom { not, call: input.parse()? })
    }
}

/// A subtask list entry.
pub enum TaskItem {
    Task(Call),
    /// `ordered[..]`.
    Ordered(Vec<TaskItem>),
    /// `unordered[..]`.
    Unordered(Vec<TaskItem>),
}

impl TaskItem {
    /// Parses a subtask or a nested `ordered[..]` / `unordered[..]` list.
    pub fn parse(input: ParseStream, syntax: &mut Syntax) -> syn::Result<Self> {
        if input.peek(Ident) && input.peek2(token::Bracket) {
            let kw: Ident = input.parse()?;
            let items = parse_list(input, syntax, TaskItem::parse)?;
            return match kw.to_string().as_str() {
                "ordered" => Ok(TaskItem::Ordered(items)),
                "unordered" => Ok(TaskItem::Unordered(items)),
                other => Err(syn::Error::new(
                    kw.span(),
                    format!("expected `ordered[..]` or `unordered[..]`, found `{other}[..]`"),
                )),
            };
        }
        Ok(TaskItem::Task(input.parse()?))
    }
}

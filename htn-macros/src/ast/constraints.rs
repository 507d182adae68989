//! Geometric constraints: quantities (`distance`, `angle`, properties), comparisons,
//! ranges, and the `duration` / `constant` / `reach` forms.

use proc_macro2::Span;
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;
use syn::{Ident, Token, parenthesized, token};

use super::values::Value;

/// `x.prop`.
#[derive(Clone)]
pub struct PropRef {
    pub var: Ident,
    pub prop: Ident,
}

impl PropRef {
    pub fn span(&self) -> Span {
        self.var.span()
    }

    /// The first and last spans of `var.prop`.
    pub fn spans(&self) -> (Span, Span) {
        (self.var.span(), self.prop.span())
    }
}

/// An operand of `distance` or `angle`, or one side of a comparison.
#[derive(Clone)]
pub enum Operand {
    Prop(PropRef),
    Value(Value),
    /// `distance(..)`, `angle(..)`, or a bare variable (`r` instead of `r.pos`).
    Quantity(Box<Quantity>),
}

/// A measurable quantity.
#[derive(Clone)]
pub enum Quantity {
    /// `distance(a, b)`.
    Distance { kw: Ident, args: Vec<Operand> },
    /// `angle(a, b, c)`.
    Angle { kw: Ident, args: Vec<Operand> },
    /// `x.prop`.
    Prop(PropRef),
    /// A bare variable, where a property was expected (rejected by the checker).
    Var(Ident),
    /// `duration` (the global property), rejected outside `duration(..)`.
    Duration(Ident),
}

impl Quantity {
    pub fn span(&self) -> Span {
        match self {
            Quantity::Distance { kw, .. } | Quantity::Angle { kw, .. } => kw.span(),
            Quantity::Prop(p) => p.span(),
            Quantity::Var(v) | Quantity::Duration(v) => v.span(),
        }
    }
}

fn parse_operand(input: ParseStream) -> syn::Result<Operand> {
    if Value::peek(input) {
        return Ok(Operand::Value(input.parse()?));
    }
    match parse_quantity(input)? {
        Quantity::Prop(p) => Ok(Operand::Prop(p)),
        q => Ok(Operand::Quantity(Box::new(q))),
    }
}

/// Parses a quantity: `distance(..)`, `angle(..)`, `x.prop`.
pub fn parse_quantity(input: ParseStream) -> syn::Result<Quantity> {
    let ident = input.call(Ident::parse_any)?;
    let name = ident.to_string();
    if (name == "distance" || name == "angle") && input.peek(token::Paren) {
        let content;
        parenthesized!(content in input);
        let args = Punctuated::<Operand, Token![,]>::parse_terminated_with(&content, parse_operand)?;
        let args = args.into_iter().collect();
        return Ok(if name == "distance" {
            Quantity::Distance { kw: ident, args }
        } else {
            Quantity::Angle { kw: ident, args }
        });
    }
    if input.peek(Token![.]) {
        input.parse::<Token![.]>()?;
        let prop = input.call(Ident::parse_any)?;
        return Ok(Quantity::Prop(PropRef { var: ident, prop }));
    }
    if input.peek(token::Paren) {
        return Err(syn::Error::new(
            ident.span(),
            format!(
                "unknown quantity `{name}(..)`; quantities are `distance(a.pos, b.pos)`, `angle(a.pos, b.pos, a.heading)` and properties like `r.speed`"
            ),
        ));
    }
    if name == "duration" {
        return Ok(Quantity::Duration(ident));
    }
    Ok(Quantity::Var(ident))
}

/// A comparison operator.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Cmp {
    Eq,
    Ge,
    Le,
    /// `>`, `<`, `!=`: rejected by the checker.
    Other(&'static str),
}

/// `lo..=hi`, `lo..`, `..=hi` (and `lo..hi`, rejected by the checker).
#[derive(Clone)]
pub struct Range {
    pub lo: Option<Value>,
    pub hi: Option<Value>,
    pub exclusive: Option<Span>,
    /// The first and last spans of the range.
    pub spans: (Span, Span),
}

impl Parse for Range {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let start = input.span();
        let lo = if Value::peek(input) { Some(input.parse::<Value>()?) } else { None };
        let mut exclusive = None;
        if input.peek(Token![..=]) {
            input.parse::<Token![..=]>()?;
        } else if input.peek(Token![..]) {
            let dots: Token![..] = input.parse()?;
            exclusive = Some(dots.span());
        } else {
            return Err(input.error("expected a range: `10.0..=20.0`, `10.0..` or `..=20.0`"));
        }
        let hi = if Value::peek(input) { Some(input.parse::<Value>()?) } else { None };
        if hi.is_none() {
            // `lo..` is open above: not exclusive of anything.
            exclusive = None;
        }
        if lo.is_none() && hi.is_none() {
            return Err(syn::Error::new(start, "a range needs at least one bound"));
        }
        let end = hi.as_ref().map_or(start, |v| v.spans().1);
        Ok(Range { lo, hi, exclusive, spans: (start, end) })
    }
}

/// The right side of a comparison.
#[derive(Clone)]
pub enum Rhs {
    Value(Value),
    Quantity(Quantity),
}

/// One geometric constraint, in either section.
#[derive(Clone)]
pub enum Constraint {
    /// `q in range`.
    In { lhs: Quantity, range: Range },
    /// `q == v [+- t]`, `q >= v`, `q <= v`, `q == q2 [+- t]`.
    Compare { lhs: Quantity, op: Cmp, op_span: Span, rhs: Rhs, tolerance: Option<(Span, Value)> },
    /// `duration(v)`.
    Duration { kw: Ident, value: Value },
    /// `constant(q)`.
    Constant { kw: Ident, quantity: Quantity },
    /// `reach(a, b)`: `distance(a.pos, b.pos) == 0`.
    Reach { kw: Ident, robot: Ident, place: Ident },
}

impl Parse for Constraint {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if input.peek(Ident) && input.peek2(token::Paren) {
            let fork = input.fork();
            let kw: Ident = fork.parse()?;
            match kw.to_string().as_str() {
                "duration" => {
                    input.parse::<Ident>()?;
                    let content;
                    parenthesized!(content in input);
                    let value: Value = content.parse()?;
                    if !content.is_empty() {
                        return Err(content.error("`duration` takes one value: `duration(10.0 s)`"));
                    }
                    return Ok(Constraint::Duration { kw, value });
                }
                "constant" => {
                    input.parse::<Ident>()?;
                    let content;
                    parenthesized!(content in input);
                    let quantity = parse_quantity(&content)?;
                    if !content.is_empty() {
                        return Err(content.error("`constant` takes one quantity: `constant(r.heading)`"));
                    }
                    return Ok(Constraint::Constant { kw, quantity });
                }
                "reach" => {
                    input.parse::<Ident>()?;
                    let content;
                    parenthesized!(content in input);
                    let robot: Ident = content.parse()?;
                    content.parse::<Token![,]>()?;
                    let place: Ident = content.parse()?;
                    content.parse::<Option<Token![,]>>()?;
                    if !content.is_empty() {
                        return Err(content.error("`reach` takes a robot and a place: `reach(r, p)`"));
                    }
                    return Ok(Constraint::Reach { kw, robot, place });
                }
                _ => {}
            }
        }
        let lhs = parse_quantity(input)?;
        if input.peek(Token![in]) {
            input.parse::<Token![in]>()?;
            let range: Range = input.parse()?;
            return Ok(Constraint::In { lhs, range });
        }
        let (op, op_span) = if input.peek(Token![==]) {
            (Cmp::Eq, input.parse::<Token![==]>()?.span())
        } else if input.peek(Token![>=]) {
            (Cmp::Ge, input.parse::<Token![>=]>()?.span())
        } else if input.peek(Token![<=]) {
            (Cmp::Le, input.parse::<Token![<=]>()?.span())
        } else if input.peek(Token![!=]) {
            (Cmp::Other("!="), input.parse::<Token![!=]>()?.span())
        } else if input.peek(Token![>]) {
            (Cmp::Other(">"), input.parse::<Token![>]>()?.span)
        } else if input.peek(Token![<]) {
            (Cmp::Other("<"), input.parse::<Token![<]>()?.span)
        } else if input.peek(Token![=]) {
            let eq: Token![=] = input.parse()?;
            return Err(syn::Error::new(eq.span, "write `==` to compare (`=` is not a comparison)"));
        } else {
            return Err(input.error("expected `in`, `==`, `>=` or `<=` after the quantity"));
        };
        let rhs = if Value::peek(input) {
            Rhs::Value(input.parse()?)
        } else {
            Rhs::Quantity(parse_quantity(input)?)
        };
        let tolerance = if input.peek(Token![+]) && input.peek2(Token![-]) {
            let plus: Token![+] = input.parse()?;
            input.parse::<Token![-]>()?;
            Some((plus.span, input.parse::<Value>()?))
        } else {
            None
        };
        Ok(Constraint::Compare { lhs, op, op_span, rhs, tolerance })
    }
}

/// A constraint and its text as the author wrote it (`r.speed in ..=10 km/h`), for
/// messages that name it.
#[derive(Clone)]
pub struct Written {
    pub constraint: Constraint,
    pub text: String,
}

impl Parse for Written {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let start = input.cursor();
        let constraint: Constraint = input.parse()?;
        let tokens = super::text::tokens_between(start, input.cursor());
        Ok(Written { constraint, text: super::text::written(&tokens) })
    }
}

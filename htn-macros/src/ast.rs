//! The typed syntax tree of the domain language, and its parser.
//!
//! Parsing only recognises the shape of the input; names, bindings, units and sections
//! are checked in [`crate::check`].

use proc_macro2::{Span, TokenStream};
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;
use syn::{Attribute, Ident, LitStr, Token, Type, Visibility, braced, bracketed, parenthesized, token};

/// Doc comments and `#[name = "..."]` on an item.
#[derive(Default)]
pub struct Attrs {
    /// `#[doc = ...]` attributes, passed through.
    pub docs: Vec<Attribute>,
    /// `#[name = "..."]`: the name problems and plans use, if not the item's.
    pub name: Option<LitStr>,
}

impl Attrs {
    pub fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut out = Attrs::default();
        for attr in input.call(Attribute::parse_outer)? {
            if attr.path().is_ident("doc") {
                out.docs.push(attr);
            } else if attr.path().is_ident("name") {
                let nv = attr.meta.require_name_value()?;
                match &nv.value {
                    syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) if out.name.is_none() => {
                        out.name = Some(s.clone());
                    }
                    syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(_), .. }) => {
                        return Err(syn::Error::new_spanned(attr, "duplicate `#[name]` attribute"));
                    }
                    other => {
                        return Err(syn::Error::new_spanned(other, "expected a string: `#[name = \"...\"]`"));
                    }
                }
            } else {
                return Err(syn::Error::new_spanned(
                    attr.path(),
                    "unsupported attribute: only doc comments and `#[name = \"...\"]` are allowed here",
                ));
            }
        }
        Ok(out)
    }
}

/// `name: Type`.
pub struct Param {
    pub name: Ident,
    pub ty: Type,
}

impl Parse for Param {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let name: Ident = input.parse()?;
        input.parse::<Token![:]>()?;
        let ty: Type = input.parse()?;
        Ok(Param { name, ty })
    }
}

/// `#[attrs] pub name(params)`: what an operator or method starts with.
pub struct Header {
    pub attrs: Attrs,
    pub vis: Visibility,
    pub name: Ident,
    pub params: Vec<Param>,
}

impl Parse for Header {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = Attrs::parse(input)?;
        let vis: Visibility = input.parse()?;
        let name: Ident = input.parse()?;
        let content;
        parenthesized!(content in input);
        let params = Punctuated::<Param, Token![,]>::parse_terminated(&content)?;
        Ok(Header { attrs, vis, name, params: params.into_iter().collect() })
    }
}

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
}

impl Parse for Literal {
    fn parse(input: ParseStream) -> syn::Result<Self> {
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
        let not: Option<Token![!]> = input.parse()?;
        Ok(Literal::Atom { not, call: input.parse()? })
    }
}

/// A number's unit, as written (`deg`, `m/s`).
#[derive(Clone)]
pub struct UnitName {
    pub text: String,
    pub span: Span,
}

/// A number in a constraint.
#[derive(Clone)]
pub enum Value {
    /// A literal with an optional unit: `90 deg`, `90deg`, `-1.5 rad`, `10.0`.
    Number { value: f64, span: Span, unit: Option<UnitName> },
    /// `{ expr }`: any `f64` Rust expression, in SI units.
    Expr { tokens: TokenStream, span: Span },
}

impl Value {
    pub fn span(&self) -> Span {
        self.spans().0
    }

    /// The first and last spans of the value (number and unit).
    pub fn spans(&self) -> (Span, Span) {
        match self {
            Value::Number { span, unit: Some(u), .. } => (*span, u.span),
            Value::Number { span, .. } | Value::Expr { span, .. } => (*span, *span),
        }
    }

    pub fn peek(input: ParseStream) -> bool {
        input.peek(syn::LitFloat)
            || input.peek(syn::LitInt)
            || (input.peek(Token![-]) && (input.peek2(syn::LitFloat) || input.peek2(syn::LitInt)))
            || input.peek(token::Brace)
    }
}

impl Parse for Value {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if input.peek(token::Brace) {
            let content;
            let brace = braced!(content in input);
            let tokens: TokenStream = content.parse()?;
            return Ok(Value::Expr { tokens, span: brace.span.join() });
        }
        let minus: Option<Token![-]> = input.parse()?;
        let (digits, suffix, span) = if input.peek(syn::LitFloat) {
            let lit: syn::LitFloat = input.parse()?;
            (lit.base10_digits().to_owned(), lit.suffix().to_owned(), lit.span())
        } else if input.peek(syn::LitInt) {
            let lit: syn::LitInt = input.parse()?;
            (lit.base10_digits().to_owned(), lit.suffix().to_owned(), lit.span())
        } else {
            return Err(input.error("expected a number (`10.0`, `90 deg`) or `{ expr }`"));
        };
        let span = minus.as_ref().map_or(span, |m| m.span);
        let value: f64 =
            digits.parse().map_err(|_| syn::Error::new(span, format!("`{digits}` is not a number")))?;
        let value = if minus.is_some() { -value } else { value };
        let mut unit = if suffix.is_empty() { None } else { Some(UnitName { text: suffix, span }) };
        if unit.is_none() && input.peek(Ident) {
            let ident: Ident = input.parse()?;
            unit = Some(UnitName { text: ident.to_string(), span: ident.span() });
        }
        if let Some(u) = &mut unit
            && input.peek(Token![/])
            && input.peek2(Ident)
        {
            input.parse::<Token![/]>()?;
            let per: Ident = input.parse()?;
            u.text = format!("{}/{}", u.text, per);
            u.span = per.span();
        }
        Ok(Value::Number { value, span, unit })
    }
}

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

/// A subtask list entry.
pub enum TaskItem {
    Task(Call),
    /// `ordered[..]`.
    Ordered(Vec<TaskItem>),
    /// `unordered[..]`.
    Unordered(Vec<TaskItem>),
}

impl Parse for TaskItem {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if input.peek(Ident) && input.peek2(token::Bracket) {
            let kw: Ident = input.parse()?;
            let items = parse_list(input, TaskItem::parse)?;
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

/// `[a, b, c]`.
fn parse_list<T>(input: ParseStream, f: fn(ParseStream) -> syn::Result<T>) -> syn::Result<Vec<T>> {
    if !input.peek(token::Bracket) {
        return Err(input.error("expected a list in brackets: `[...]`"));
    }
    let content;
    bracketed!(content in input);
    Ok(Punctuated::<T, Token![,]>::parse_terminated_with(&content, f)?.into_iter().collect())
}

/// `key: value,` entries of a block, in any order, each at most once.
fn parse_entries(
    input: ParseStream,
    what: &str,
    keys: &[&str],
    mut f: impl FnMut(&Ident, ParseStream) -> syn::Result<()>,
) -> syn::Result<()> {
    let mut seen: Vec<String> = Vec::new();
    while !input.is_empty() {
        let key = input.call(Ident::parse_any)?;
        let name = key.to_string();
        if !keys.contains(&name.as_str()) {
            let hint = crate::ctxt::closest(&name, keys.iter().copied())
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            return Err(syn::Error::new(
                key.span(),
                format!("unknown {what} section `{name}`{hint}; expected one of: {}", keys.join(", ")),
            ));
        }
        if seen.contains(&name) {
            return Err(syn::Error::new(key.span(), format!("section `{name}` appears twice; merge them")));
        }
        seen.push(name);
        input.parse::<Token![:]>()?;
        f(&key, input)?;
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(())
}

/// The body of an operator.
#[derive(Default)]
pub struct OperatorBody {
    pub agent: Option<Ident>,
    pub pre: Vec<Literal>,
    pub attitude: Vec<Constraint>,
    pub behaviour: Vec<Constraint>,
    pub del: Vec<Call>,
    pub add: Vec<Call>,
    pub cost: Option<syn::Expr>,
}

impl Parse for OperatorBody {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut body = OperatorBody::default();
        let keys = ["agent", "pre", "attitude", "behaviour", "del", "add", "cost"];
        parse_entries(input, "operator", &keys, |key, input| {
            match key.to_string().as_str() {
                "agent" => body.agent = Some(input.parse()?),
                "pre" => body.pre = parse_list(input, Literal::parse)?,
                "attitude" => body.attitude = parse_list(input, Constraint::parse)?,
                "behaviour" => body.behaviour = parse_list(input, Constraint::parse)?,
                "del" => body.del = parse_list(input, Call::parse)?,
                "add" => body.add = parse_list(input, Call::parse)?,
                _ => body.cost = Some(input.parse()?),
            }
            Ok(())
        })?;
        Ok(body)
    }
}

/// One operator definition.
pub struct Operator {
    pub header: Header,
    /// The body; a syntax error here still lets the header's items be emitted.
    pub body: syn::Result<OperatorBody>,
}

/// One labelled decomposition of a method.
pub struct Decomposition {
    pub label: Ident,
    pub pre: Vec<Literal>,
    pub order_by: Option<Quantity>,
    pub tasks: Vec<TaskItem>,
}

impl Parse for Decomposition {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let label = input.call(Ident::parse_any)?;
        input.parse::<Token![:]>()?;
        if !input.peek(token::Brace) {
            return Err(input.error(format!(
                "expected the decomposition's block: `{label}: {{ pre: [..], tasks: [..] }}`"
            )));
        }
        let content;
        braced!(content in input);
        let mut d = Decomposition { label, pre: Vec::new(), order_by: None, tasks: Vec::new() };
        parse_entries(&content, "decomposition", &["pre", "order_by", "tasks"], |key, input| {
            match key.to_string().as_str() {
                "pre" => d.pre = parse_list(input, Literal::parse)?,
                "order_by" => d.order_by = Some(parse_quantity(input)?),
                _ => d.tasks = parse_list(input, TaskItem::parse)?,
            }
            Ok(())
        })?;
        Ok(d)
    }
}

/// One method definition.
pub struct Method {
    pub header: Header,
    pub body: syn::Result<Vec<Decomposition>>,
}

/// Parses `header { body }` definitions until the input ends.
fn parse_definitions<B>(
    input: ParseStream,
    body: fn(ParseStream) -> syn::Result<B>,
) -> syn::Result<Vec<(Header, syn::Result<B>)>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        let header: Header = input.parse()?;
        if !input.peek(token::Brace) {
            return Err(input.error(format!("expected the body of `{}`: `{{ ... }}`", header.name)));
        }
        let content;
        braced!(content in input);
        let parsed = body(&content);
        // Skip what the body parser left, so the next definition still parses.
        if parsed.is_err() {
            content.parse::<TokenStream>()?;
        }
        out.push((header, parsed));
    }
    Ok(out)
}

/// The input of `operator!`.
pub struct Operators(pub Vec<Operator>);

impl Parse for Operators {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let defs = parse_definitions(input, OperatorBody::parse)?;
        Ok(Operators(defs.into_iter().map(|(header, body)| Operator { header, body }).collect()))
    }
}

/// The input of `method!`.
pub struct Methods(pub Vec<Method>);

fn parse_decompositions(input: ParseStream) -> syn::Result<Vec<Decomposition>> {
    Ok(Punctuated::<Decomposition, Token![,]>::parse_terminated(input)?.into_iter().collect())
}

impl Parse for Methods {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let defs = parse_definitions(input, parse_decompositions)?;
        Ok(Methods(defs.into_iter().map(|(header, body)| Method { header, body }).collect()))
    }
}

/// `Name: concept` or `Name` in `domain!`'s `types`.
pub struct TypeDef {
    pub attrs: Attrs,
    pub name: Ident,
    pub concept: Option<Ident>,
}

impl Parse for TypeDef {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = Attrs::parse(input)?;
        let name: Ident = input.parse()?;
        let concept = if input.peek(Token![:]) {
            input.parse::<Token![:]>()?;
            Some(input.call(Ident::parse_any)?)
        } else {
            None
        };
        Ok(TypeDef { attrs, name, concept })
    }
}

/// `name(Type, Type)` in `domain!`'s `predicates`.
pub struct PredicateDef {
    pub attrs: Attrs,
    pub name: Ident,
    pub params: Vec<Type>,
}

impl Parse for PredicateDef {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = Attrs::parse(input)?;
        let name: Ident = input.parse()?;
        let content;
        parenthesized!(content in input);
        let params = Punctuated::<Type, Token![,]>::parse_terminated(&content)?;
        Ok(PredicateDef { attrs, name, params: params.into_iter().collect() })
    }
}

/// The input of `domain!`.
pub struct DomainDef {
    pub attrs: Attrs,
    pub name: LitStr,
    pub types: Vec<TypeDef>,
    pub predicates: Vec<PredicateDef>,
    pub tasks: Vec<syn::Path>,
}

fn parse_braced<T: Parse>(input: ParseStream) -> syn::Result<Vec<T>> {
    if !input.peek(token::Brace) {
        return Err(input.error("expected a block in braces: `{ ... }`"));
    }
    let content;
    braced!(content in input);
    Ok(Punctuated::<T, Token![,]>::parse_terminated(&content)?.into_iter().collect())
}

impl Parse for DomainDef {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = Attrs::parse(input)?;
        if let Some(n) = &attrs.name {
            return Err(syn::Error::new(n.span(), "give the domain's name with `name: \"...\"`"));
        }
        let mut name = None;
        let mut types = Vec::new();
        let mut predicates = Vec::new();
        let mut tasks = Vec::new();
        let start = input.span();
        parse_entries(input, "domain", &["name", "types", "predicates", "tasks"], |key, input| {
            match key.to_string().as_str() {
                "name" => name = Some(input.parse::<LitStr>()?),
                "types" => types = parse_braced(input)?,
                "predicates" => predicates = parse_braced(input)?,
                _ => tasks = parse_list(input, |i| i.call(syn::Path::parse_mod_style))?,
            }
            Ok(())
        })?;
        let name =
            name.ok_or_else(|| syn::Error::new(start, "the domain needs a name: `name: \"delivery\",`"))?;
        Ok(DomainDef { attrs, name, types, predicates, tasks })
    }
}

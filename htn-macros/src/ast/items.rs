//! The items of the language: `operator!` and `method!` definitions (header and body),
//! and `domain!`'s types and predicates.

use proc_macro2::{TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::discouraged::Speculative;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Attribute, Ident, LitStr, Token, Type, Visibility, braced, parenthesized, token};

use super::constraints::{Quantity, Written, parse_quantity};
use super::effects::EffectBlock;
use super::lists::{Syntax, parse_braced, parse_entries, parse_list, parse_separated};
use super::preconditions::{Call, Change, Literal, TaskItem};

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

/// The body of an operator.
#[derive(Default)]
pub struct OperatorBody {
    pub agent: Option<Ident>,
    pub pre: Vec<Literal>,
    pub attitude: Vec<Written>,
    pub behaviour: Vec<Written>,
    pub del: Vec<Call>,
    pub add: Vec<Call>,
    /// Numeric effects: `decrease energy(r) by 8`.
    pub change: Vec<Change>,
    pub cost: Option<syn::Expr>,
    /// The operator's own duration: a number of seconds, or an expression over fluents.
    pub duration: Option<syn::Expr>,
    /// The predicates and functions its steps read and change at their start only.
    pub at_start: Vec<syn::Path>,
    /// Whether its steps may overlap their robot's other steps.
    pub overlaps: Option<syn::LitBool>,
    /// Conditional and universal effects, in order.
    pub blocks: Vec<EffectBlock>,
}

impl OperatorBody {
    fn parse(tokens: TokenStream, syntax: &mut Syntax) -> Self {
        let mut body = OperatorBody::default();
        let keys = [
            "agent",
            "pre",
            "attitude",
            "behaviour",
            "del",
            "add",
            "change",
            "cost",
            "duration",
            "at_start",
            "overlaps",
            "when",
            "forall",
        ];
        parse_entries(tokens, syntax, "operator", &keys, |key, input, syntax| {
            match key.to_string().as_str() {
                "agent" => body.agent = Some(input.parse()?),
                "pre" => body.pre = parse_list(input, syntax, |i, _| i.parse())?,
                "attitude" => body.attitude = parse_list(input, syntax, |i, _| i.parse())?,
                "behaviour" => body.behaviour = parse_list(input, syntax, |i, _| i.parse())?,
                "del" => body.del = parse_list(input, syntax, |i, _| i.parse())?,
                "add" => body.add = parse_list(input, syntax, |i, _| i.parse())?,
                "change" => body.change = parse_list(input, syntax, |i, _| i.parse())?,
                "duration" => body.duration = Some(input.parse()?),
                "at_start" => body.at_start = parse_list(input, syntax, |i, _| i.parse())?,
                "overlaps" => body.overlaps = Some(input.parse()?),
                "when" | "forall" => body.blocks.push(EffectBlock::parse(key, input, syntax)?),
                _ => body.cost = Some(input.parse()?),
            }
            Ok(())
        });
        body
    }
}

/// The predicates of literals `pre`, for the fallback (see [`Syntax::lost_names`]).
fn literal_names(pre: &[Literal]) -> impl Iterator<Item = &syn::Path> {
    let mut out = Vec::new();
    for l in pre {
        l.names(&mut out);
    }
    out.into_iter()
}

/// The tasks of a network, nested ones included.
fn task_names<'a>(items: &'a [TaskItem], out: &mut Vec<&'a syn::Path>) {
    for item in items {
        match item {
            TaskItem::Task(call) => out.push(&call.path),
            TaskItem::Ordered(inner) | TaskItem::Unordered(inner) => task_names(inner, out),
        }
    }
}

impl OperatorBody {
    /// The predicates the body names.
    pub fn names(&self) -> Vec<&syn::Path> {
        let mut out: Vec<&syn::Path> =
            literal_names(&self.pre).chain(self.del.iter().chain(&self.add).map(|c| &c.path)).collect();
        for b in &self.blocks {
            b.names(&mut out);
        }
        out
    }
}

/// One operator definition.
pub struct Operator {
    pub header: Header,
    /// The body as far as it parsed: with syntax errors, the header's items are still
    /// emitted (and the whole body, if no entry was lost).
    pub body: OperatorBody,
    pub syntax: Syntax,
}

/// One labelled decomposition of a method.
pub struct Decomposition {
    /// `#[name = "..."]`: the name plans use (the HDDL method's), if not the label.
    pub name: Option<LitStr>,
    pub label: Ident,
    pub pre: Vec<Literal>,
    pub order_by: Option<Quantity>,
    pub tasks: Vec<TaskItem>,
}

impl Decomposition {
    fn parse(input: ParseStream, syntax: &mut Syntax) -> syn::Result<Self> {
        let attrs = Attrs::parse(input)?;
        if let Some(doc) = attrs.docs.first() {
            return Err(syn::Error::new_spanned(
                doc,
                "doc comments go on the method, not on a decomposition",
            ));
        }
        let label = input.call(Ident::parse_any)?;
        input.parse::<Token![:]>()?;
        if !input.peek(token::Brace) {
            return Err(input.error(format!(
                "expected the decomposition's block: `{label}: {{ pre: [..], tasks: [..] }}`"
            )));
        }
        let content;
        braced!(content in input);
        let mut d =
            Decomposition { name: attrs.name, label, pre: Vec::new(), order_by: None, tasks: Vec::new() };
        let keys = ["pre", "order_by", "tasks"];
        parse_entries(content.parse()?, syntax, "decomposition", &keys, |key, input, syntax| {
            match key.to_string().as_str() {
                "pre" => d.pre = parse_list(input, syntax, |i, _| i.parse())?,
                "order_by" => d.order_by = Some(parse_quantity(input)?),
                _ => d.tasks = parse_list(input, syntax, TaskItem::parse)?,
            }
            Ok(())
        });
        Ok(d)
    }
}

impl Decomposition {
    /// The predicates and tasks the decomposition names.
    pub fn names(&self) -> Vec<&syn::Path> {
        let mut out: Vec<&syn::Path> = literal_names(&self.pre).collect();
        task_names(&self.tasks, &mut out);
        out
    }
}

/// One method definition.
pub struct Method {
    pub header: Header,
    /// The decompositions as far as they parsed (see [`Operator::body`]).
    pub body: Vec<Decomposition>,
    pub syntax: Syntax,
}

/// Parses `header { body }` definitions until the input ends. A syntax error in a body
/// is recorded with its definition; a header without a body, or tokens that are no
/// definition, are recorded in `syntax` and skipped up to the next definition; so the
/// other definitions still compile.
fn parse_definitions<B: Default>(
    input: ParseStream,
    syntax: &mut Syntax,
    body: fn(TokenStream, &mut Syntax) -> B,
) -> syn::Result<Vec<(Header, B, Syntax)>> {
    let mut out = Vec::new();
    // Bounded: every round parses a definition or skips at least one token.
    while !input.is_empty() {
        // On a fork, so that a broken header leaves no half-parsed group behind.
        let fork = input.fork();
        let header = match fork.parse::<Header>() {
            Ok(header) => {
                input.advance_to(&fork);
                header
            }
            Err(e) => {
                if input.peek(Token![,]) || input.peek(Token![;]) {
                    syntax
                        .lost(input.error("definitions follow each other with nothing between: remove this"));
                } else {
                    syntax.lost(e);
                }
                let first: TokenTree = input.parse()?;
                skip_to_definition(input, syntax, TokenStream::from(first))?;
                continue;
            }
        };
        let mut own = Syntax::default();
        if !input.peek(token::Brace) {
            own.lost(input.error(format!("expected the body of `{}`: `{{ ... }}`", header.name)));
            skip_to_definition(input, &mut own, TokenStream::new())?;
            out.push((header, B::default(), own));
            continue;
        }
        let content;
        braced!(content in input);
        let parsed = body(content.parse()?, &mut own);
        out.push((header, parsed, own));
    }
    Ok(out)
}

/// Skips tokens (after `skipped`) up to the next `header { .. }` or the end.
fn skip_to_definition(input: ParseStream, syntax: &mut Syntax, mut skipped: TokenStream) -> syn::Result<()> {
    while !input.is_empty() {
        let fork = input.fork();
        if fork.parse::<Header>().is_ok() && fork.peek(token::Brace) {
            break;
        }
        let tt: TokenTree = input.parse()?;
        skipped.extend([tt]);
    }
    syntax.skipped(skipped);
    Ok(())
}

/// The input of `operator!`: its definitions, and the errors outside any of them.
pub struct Operators(pub Vec<Operator>, pub Syntax);

impl Parse for Operators {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut syntax = Syntax::default();
        let defs = parse_definitions(input, &mut syntax, OperatorBody::parse)?;
        let defs = defs.into_iter().map(|(header, body, syntax)| Operator { header, body, syntax }).collect();
        Ok(Operators(defs, syntax))
    }
}

/// The input of `method!`: its definitions, and the errors outside any of them.
pub struct Methods(pub Vec<Method>, pub Syntax);

fn parse_decompositions(tokens: TokenStream, syntax: &mut Syntax) -> Vec<Decomposition> {
    parse_separated(tokens, syntax, Decomposition::parse)
}

impl Parse for Methods {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut syntax = Syntax::default();
        let defs = parse_definitions(input, &mut syntax, parse_decompositions)?;
        let defs = defs.into_iter().map(|(header, body, syntax)| Method { header, body, syntax }).collect();
        Ok(Methods(defs, syntax))
    }
}

/// `Name`, `Name: concept`, `Name: Parent` or `Name: Parent + concept` in `domain!`'s
/// `types`.
pub struct TypeDef {
    pub attrs: Attrs,
    pub name: Ident,
    /// The concept and the parent type, in any order, told apart by the expansion.
    pub supers: Vec<Ident>,
}

impl Parse for TypeDef {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = Attrs::parse(input)?;
        let name: Ident = input.parse()?;
        let mut supers = Vec::new();
        if input.peek(Token![:]) {
            input.parse::<Token![:]>()?;
            supers.push(input.call(Ident::parse_any)?);
            // Bounded: each round reads a `+` and a name.
            while input.peek(Token![+]) {
                input.parse::<Token![+]>()?;
                supers.push(input.call(Ident::parse_any)?);
            }
        }
        Ok(TypeDef { attrs, name, supers })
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

/// `NAME: Type` in `domain!`'s `constants`.
pub struct ConstantDef {
    pub attrs: Attrs,
    pub name: Ident,
    pub ty: Type,
}

impl Parse for ConstantDef {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = Attrs::parse(input)?;
        let name: Ident = input.parse()?;
        input.parse::<Token![:]>()?;
        let ty: Type = input.parse()?;
        Ok(ConstantDef { attrs, name, ty })
    }
}

/// The input of `domain!`: what parsed, and the syntax errors.
pub struct DomainDef {
    pub attrs: Attrs,
    pub name: LitStr,
    pub types: Vec<TypeDef>,
    pub predicates: Vec<PredicateDef>,
    /// Numeric fluents: `energy(Rover)`.
    pub functions: Vec<PredicateDef>,
    /// Named objects of every problem: `BASE: Place`.
    pub constants: Vec<ConstantDef>,
    pub tasks: Vec<syn::Path>,
    pub syntax: Syntax,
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
        let mut functions = Vec::new();
        let mut constants = Vec::new();
        let mut tasks = Vec::new();
        let start = input.span();
        let mut syntax = Syntax::default();
        let keys = ["name", "types", "predicates", "functions", "constants", "tasks"];
        parse_entries(input.parse()?, &mut syntax, "domain", &keys, |key, input, syntax| {
            match key.to_string().as_str() {
                "name" => name = Some(input.parse::<LitStr>()?),
                "types" => types = parse_braced(input, syntax, |i, _| i.parse())?,
                "predicates" => predicates = parse_braced(input, syntax, |i, _| i.parse())?,
                "functions" => functions = parse_braced(input, syntax, |i, _| i.parse())?,
                "constants" => constants = parse_braced(input, syntax, |i, _| i.parse())?,
                _ => tasks = parse_list(input, syntax, |i, _| i.call(syn::Path::parse_mod_style))?,
            }
            Ok(())
        });
        let name = match name {
            Some(name) => name,
            None if syntax.errors.any() => LitStr::new("", start),
            None => return Err(syn::Error::new(start, "the domain needs a name: `name: \"delivery\",`")),
        };
        Ok(DomainDef { attrs, name, types, predicates, functions, constants, tasks, syntax })
    }
}

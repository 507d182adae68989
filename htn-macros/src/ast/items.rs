//! The items of the language: `operator!` and `method!` definitions (header and body),
//! and `domain!`'s types and predicates.

use proc_macro2::TokenStream;
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Attribute, Ident, LitStr, Token, Type, Visibility, braced, parenthesized, token};

use super::constraints::{Constraint, Quantity, parse_quantity};
use super::lists::{parse_braced, parse_entries, parse_list};
use super::preconditions::{Call, Literal, TaskItem};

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

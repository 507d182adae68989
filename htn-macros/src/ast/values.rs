//! Numbers with units, and `{ expr }` values.

use proc_macro2::{Span, TokenStream};
use syn::parse::{Parse, ParseStream};
use syn::{Ident, Token, braced, token};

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

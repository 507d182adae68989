//! `domain!`: object types, predicates, the schema and the domain's task list.

use proc_macro2::TokenStream;
use quote::{format_ident, quote, quote_spanned};
use syn::Ident;

use super::items::{tuple_fields, typed_item, value_impls};
use super::runtime;
use crate::ast::{Attrs, DomainDef, PredicateDef};
use htn_lang::MAX_ARITY;

use crate::ctxt::Errors;

/// `Rover` -> `rover`, `SideSensor` -> `side_sensor`.
pub fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 && !out.ends_with('_') {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

pub fn name_of(attrs: &Attrs, ident: &Ident, default: impl FnOnce(&str) -> String) -> String {
    attrs.name.as_ref().map_or_else(|| default(ident.to_string().trim_start_matches("r#")), |n| n.value())
}

/// `domain! { ... }`.
pub fn domain(input: TokenStream) -> TokenStream {
    let mut def = match syn::parse2::<DomainDef>(input) {
        Ok(def) => def,
        Err(e) => return e.to_compile_error(),
    };
    // Whatever parsed is emitted, so that the code using it compiles.
    let mut errors = std::mem::take(&mut def.syntax.errors);
    let rt = runtime();

    let (type_items, type_decls) = super::types::types(&def.types, &rt, &mut errors);

    let mut seen_preds: Vec<String> = Vec::new();
    let mut seen_idents: Vec<&Ident> = Vec::new();
    let (pred_items, pred_decls) =
        typed_items(&def.predicates, Kind::Predicate, &rt, &mut errors, &mut seen_preds, &mut seen_idents);
    let (fun_items, fun_decls) =
        typed_items(&def.functions, Kind::Function, &rt, &mut errors, &mut seen_preds, &mut seen_idents);

    let (const_items, const_decls) = constants(&def.constants, &rt, &mut errors);

    // On error, every item is still emitted, so that the code using them compiles and
    // the macro's errors are the only ones.
    let errors = errors.finish().err().map(|e| e.to_compile_error());

    let domain_name = def.name.value();
    let tasks = &def.tasks;
    let docs = &def.attrs.docs;
    let schema_doc = format!(" The schema of the `{domain_name}` domain: its object types and predicates.");
    let functions_doc =
        format!(" The numeric fluents of the `{domain_name}` domain (`functions:`), by `FunId`.");
    let domain_doc = format!(" The `{domain_name}` domain: its schema and its tasks.");
    quote! {
        #errors
        #(#type_items)*
        #(#pred_items)*
        #(#fun_items)*
        #(#const_items)*

        #[doc = #functions_doc]
        pub static FUNCTIONS: &[#rt::FunctionDecl] = &[#(#fun_decls),*];

        #(#docs)*
        #[doc = #schema_doc]
        pub static SCHEMA: #rt::Schema = #rt::Schema {
            name: #domain_name,
            types: &[#(#type_decls),*],
            predicates: &[#(#pred_decls),*],
            constants: &[#(#const_decls),*],
        };

        #(#docs)*
        #[doc = #domain_doc]
        pub static DOMAIN: #rt::Domain = #rt::Domain {
            schema: &SCHEMA,
            tasks: &[#(<#tasks as #rt::TypedTask>::DEF),*],
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_names_are_snake_case() {
        assert_eq!(snake_case("Rover"), "rover");
        assert_eq!(snake_case("SideSensor"), "side_sensor");
        assert_eq!(snake_case("already_snake"), "already_snake");
    }

    #[test]
    fn unknown_concepts_are_reported() {
        let out = domain(quote! {
            name: "d",
            types: { Rover: robt },
            predicates: {},
            tasks: [],
        })
        .to_string();
        assert!(out.contains("unknown concept `robt` (did you mean `robot`?)"), "{out}");
        assert!(out.contains("pub struct Rover"), "the type is still emitted: {out}");
    }
}

/// Predicates and numeric fluents: the same typed tuple structs over their parameter
/// types, told apart by their id, their trait and their declaration in the schema.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Predicate,
    Function,
}

/// The items and schema declarations of `defs` (predicates or fluents), in order; names
/// already in `seen` (either kind) are reported once and their repeats skipped.
fn typed_items<'a>(
    defs: &'a [PredicateDef],
    kind: Kind,
    rt: &TokenStream,
    errors: &mut Errors,
    seen_names: &mut Vec<String>,
    seen_idents: &mut Vec<&'a Ident>,
) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let (what, id_type, decl_type, trait_name) = match kind {
        Kind::Predicate => ("predicate", quote!(PredId), quote!(PredicateDecl), quote!(Atom)),
        Kind::Function => ("function", quote!(FunId), quote!(FunctionDecl), quote!(Fluent)),
    };
    let named = match kind {
        Kind::Predicate => quote!(Predicate),
        Kind::Function => quote!(Function),
    };
    let mut items = Vec::new();
    let mut decls = Vec::new();
    for p in defs {
        let id = u16::try_from(decls.len()).unwrap_or(u16::MAX);
        let name = &p.name;
        let problem_name = name_of(&p.attrs, name, str::to_owned);
        if seen_names.contains(&problem_name) {
            let message = match kind {
                Kind::Predicate => format!("predicate `{problem_name}` is declared twice"),
                Kind::Function => {
                    format!("`{problem_name}` is declared twice (among predicates and functions)")
                }
            };
            errors.error(name.span(), message);
            if seen_idents.contains(&name) {
                continue;
            }
        }
        seen_names.push(problem_name.clone());
        seen_idents.push(name);
        let n = p.params.len();
        // Still emitted (facts keep their first arguments), so its uses compile.
        let supported = n <= MAX_ARITY;
        if !supported {
            errors.error(
                name.span(),
                format!("{what} `{name}` has {n} arguments; at most {MAX_ARITY} are supported"),
            );
        }
        let types = &p.params;
        let fields = tuple_fields("self", n);
        let params_fn = format_ident!("params{}", n);
        let signature =
            types.iter().map(|t| quote!(#t).to_string().replace(' ', "")).collect::<Vec<_>>().join(", ");
        let (title, id_doc, arity) = match kind {
            Kind::Predicate => (
                format!(" Predicate `{problem_name}({signature})`: a typed atom."),
                "The predicate's id in the schema.",
                quote!(const ARITY: usize = #n;),
            ),
            Kind::Function => (
                format!(" Numeric fluent `{problem_name}({signature})`: a typed number of the state."),
                "The fluent's id in the domain's `FUNCTIONS`.",
                quote!(),
            ),
        };
        let docs = &p.attrs.docs;
        let value_impls = value_impls(name, &name.to_string(), n);
        let trait_impl = quote_spanned! {name.span()=>
            impl __htn::#trait_name for #name {
                const ID: __htn::#id_type = __htn::#id_type(#id);
                const NAME: &'static str = #problem_name;
                #arity

                #[inline(always)]
                fn fact(&self) -> __htn::Fact {
                    __htn::Fact::new(&[#(__htn::dsl::sym(#fields)),*])
                }
            }
        };
        let struct_item = quote_spanned!(name.span()=> pub struct #name(#(pub #types),*););
        items.push(typed_item(
            docs,
            &title,
            struct_item,
            rt,
            value_impls,
            quote! {
                impl #name {
                    #[doc = #id_doc]
                    pub const ID: __htn::#id_type = __htn::#id_type(#id);
                    /// Its name for an operator's `at_start:` timing.
                    pub const NAMED: __htn::Named = __htn::Named::#named(Self::ID);
                }

                #trait_impl
            },
        ));
        let params = if supported { quote!(&#rt::dsl::#params_fn(&#name)) } else { quote!(&[]) };
        decls.push(quote! {
            #rt::#decl_type { name: #problem_name, params: #params }
        });
    }
    (items, decls)
}

/// The domain's constants: `pub const BASE: Place`, the object `Sym(i)` of every problem
/// (`ProblemBuilder::new` declares them first, in this order), and their declarations.
fn constants(
    defs: &[crate::ast::ConstantDef],
    rt: &TokenStream,
    errors: &mut Errors,
) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let mut items = Vec::new();
    let mut decls = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for c in defs {
        let name = &c.name;
        let problem_name = name_of(&c.attrs, name, str::to_lowercase);
        if !name.to_string().starts_with(|ch: char| ch.is_uppercase()) {
            // Preconditions tell constants from variables by their capital.
            errors.error(
                name.span(),
                format!("a constant's name starts with a capital (`{}`), as Rust constants do: that is how preconditions tell it from a variable", name.to_string().to_uppercase()),
            );
        }
        if seen.contains(&problem_name) {
            errors.error(name.span(), format!("constant `{problem_name}` is declared twice"));
            continue;
        }
        seen.push(problem_name.clone());
        let i = u32::try_from(decls.len()).unwrap_or(u32::MAX);
        let ty = &c.ty;
        let docs = &c.attrs.docs;
        let title = format!(" Constant `{problem_name}`: an object of every problem of the domain.");
        let doc_sep = if docs.is_empty() { quote!() } else { quote!(#[doc = ""]) };
        items.push(quote_spanned! {name.span()=>
            #(#docs)*
            #doc_sep
            #[doc = #title]
            pub const #name: #ty = <#ty>::__htn_constant(#rt::Sym(#i));
        });
        decls.push(quote! {
            #rt::ConstantDecl { name: #problem_name, ty: #rt::dsl::object_type::<#ty>() }
        });
    }
    (items, decls)
}

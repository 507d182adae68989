//! `domain!`'s object types: a newtype per type, its `Object` impl, the concept traits
//! of its concept (its own or its nearest ancestor's), and, for a subtype (`Rover:
//! Vehicle`), `IsA` and `From` for each ancestor, so that a `Rover` stands where a
//! `Vehicle` is declared (rustc checks it) and a problem converts with `.into()`.

use proc_macro2::TokenStream;
use quote::{format_ident, quote, quote_spanned};
use syn::Ident;

use super::domain::{name_of, snake_case};
use crate::ast::TypeDef;
use crate::ctxt::Errors;
use htn_lang::did_you_mean::closest;
use htn_lang::vocabulary::Concept;

/// One declared type, as the schema numbers it.
struct Declared<'a> {
    def: &'a TypeDef,
    problem_name: String,
    parent: Option<usize>,
    concept: Option<Concept>,
    /// The token that gave the concept (its own, or the type's name), for the trait impls.
    concept_span: proc_macro2::Span,
}

/// The items and the schema's `TypeDecl`s of `defs`, in order (repeats skipped).
pub fn types(
    defs: &[TypeDef],
    rt: &TokenStream,
    errors: &mut Errors,
) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let declared = declare(defs, errors);
    let mut items = Vec::new();
    let mut decls = Vec::new();
    for (id, t) in declared.iter().enumerate() {
        let name = &t.def.name;
        let problem_name = &t.problem_name;
        let id = u16::try_from(id).unwrap_or(u16::MAX);
        let concept = effective_concept(&declared, id as usize);
        let concept_tokens = match concept {
            Some(c) => {
                let v = format_ident!("{c:?}");
                quote!(::core::option::Option::Some(__htn::Concept::#v))
            }
            None => quote!(::core::option::Option::None),
        };
        let impl_span = concept_span(&declared, id as usize);
        let concept_impls = match concept {
            Some(Concept::Robot) => quote_spanned! {impl_span=>
                impl __htn::HasPosition for #name {}
                impl __htn::HasHeading for #name {}
                impl __htn::HasSpeed for #name {}
                impl __htn::HasMaxSpeed for #name {}
                impl __htn::Robot for #name {}
            },
            Some(_) => quote_spanned!(impl_span=> impl __htn::HasPosition for #name {}),
            None => quote!(),
        };
        let ancestors: Vec<&Ident> =
            ancestors_of(&declared, id as usize).map(|a| &declared[a].def.name).collect();
        let subtype_impls = ancestors.iter().map(|a| {
            quote! {
                impl __htn::IsA<#a> for #name {}
                impl ::core::convert::From<#name> for #a {
                    #[inline(always)]
                    fn from(x: #name) -> #a {
                        #a(x.0)
                    }
                }
            }
        });
        let docs = &t.def.attrs.docs;
        let concept_doc = concept.map_or_else(String::new, |c| format!(" (concept: {})", c.name()));
        let parent_doc =
            t.parent.map_or_else(String::new, |p| format!(", a kind of `{}`", declared[p].def.name));
        let title =
            format!(" Object type `{problem_name}`{concept_doc}{parent_doc}: a typed object of a problem.");
        let doc_sep = if docs.is_empty() { quote!() } else { quote!(#[doc = ""]) };
        // Spanned at the name, so that rustc's "defined here" notes point at it.
        let struct_item = quote_spanned! {name.span()=>
            #[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
            pub struct #name(#rt::Sym);
        };
        items.push(quote! {
            #(#docs)*
            #doc_sep
            #[doc = #title]
            #struct_item

            const _: () = {
                use #rt as __htn;

                impl #name {
                    /// The type's id in the schema.
                    pub const TYPE: __htn::ObjectType = __htn::ObjectType(#id);

                    /// The object's symbol.
                    pub const fn sym(self) -> __htn::Sym {
                        self.0
                    }

                    /// A domain constant, by its symbol (`domain!`'s `constants`).
                    #[doc(hidden)]
                    pub const fn __htn_constant(sym: __htn::Sym) -> Self {
                        Self(sym)
                    }
                }

                impl __htn::Object for #name {
                    const TYPE: __htn::ObjectType = __htn::ObjectType(#id);
                    const NAME: &'static str = #problem_name;
                    const CONCEPT: ::core::option::Option<__htn::Concept> = #concept_tokens;

                    #[inline(always)]
                    fn from_sym(sym: __htn::Sym) -> Self {
                        Self(sym)
                    }

                    #[inline(always)]
                    fn sym(self) -> __htn::Sym {
                        self.0
                    }
                }

                #concept_impls
                #(#subtype_impls)*
            };
        });
        let parent = match t.parent {
            Some(p) => {
                let p = p as u16;
                quote!(::core::option::Option::Some(#rt::ObjectType(#p)))
            }
            None => quote!(::core::option::Option::None),
        };
        decls.push(quote! {
            #rt::TypeDecl { name: #problem_name, parent: #parent, concept: {
                use #rt as __htn;
                #concept_tokens
            } }
        });
    }
    (items, decls)
}

/// The types kept (a repeat is reported and skipped), each with its parent and concept.
fn declare<'a>(defs: &'a [TypeDef], errors: &mut Errors) -> Vec<Declared<'a>> {
    let mut out: Vec<Declared<'a>> = Vec::new();
    for t in defs {
        let name = &t.name;
        let problem_name = name_of(&t.attrs, name, snake_case);
        if out.iter().any(|d| d.def.name == *name) {
            // The first declaration stands: a second struct would only repeat the error.
            errors.error(name.span(), format!("type `{name}` is declared twice"));
            continue;
        } else if let Some(other) = out.iter().find(|d| d.problem_name == problem_name) {
            errors.error(
                name.span(),
                format!("types `{}` and `{name}` are both called `{problem_name}` in problems; rename one with `#[name = \"...\"]`", other.def.name),
            );
        }
        out.push(Declared { def: t, problem_name, parent: None, concept: None, concept_span: name.span() });
    }
    let names: Vec<String> = out.iter().map(|d| d.def.name.to_string()).collect();
    for i in 0..out.len() {
        let t = out[i].def;
        for s in &t.supers {
            let text = s.to_string();
            if let Some(p) = names.iter().position(|n| *n == text) {
                if out[i].parent.is_some() {
                    errors.error(s.span(), format!("`{}` has one parent type; `{s}` is a second", t.name));
                } else if p == i || ancestors_of(&out, p).any(|a| a == i) {
                    errors.error(
                        s.span(),
                        format!(
                            "`{}: {s}` makes a cycle of subtypes: a type cannot be its own ancestor",
                            t.name
                        ),
                    );
                } else {
                    out[i].parent = Some(p);
                }
            } else if let Some(c) = Concept::named(&text) {
                if out[i].concept.is_some() {
                    errors.error(s.span(), format!("`{}` has one concept; `{s}` is a second", t.name));
                } else {
                    out[i].concept = Some(c);
                    out[i].concept_span = s.span();
                }
            } else if text.starts_with(|c: char| c.is_lowercase()) {
                let hint = closest(&text, Concept::ALL.map(Concept::name))
                    .map(|h| format!(" (did you mean `{h}`?)"))
                    .unwrap_or_default();
                errors.error(
                    s.span(),
                    format!("unknown concept `{s}`{hint}; the concepts are `robot`, `place` and `zone` (or none: `{}`)", t.name),
                );
                // Emitted as the concept meant (else a robot, which has every property),
                // so the type's uses raise no second error.
                let meant = closest(&text, Concept::ALL.map(Concept::name));
                out[i].concept = Some(meant.and_then(Concept::named).unwrap_or(Concept::Robot));
                out[i].concept_span = s.span();
            } else {
                let hint = closest(&text, names.iter().map(String::as_str))
                    .map(|h| format!(" (did you mean `{h}`?)"))
                    .unwrap_or_default();
                errors.error(
                    s.span(),
                    format!(
                        "unknown parent type `{s}`{hint}: a parent is a type of this `domain!`'s `types`"
                    ),
                );
            }
        }
    }
    out
}

/// The ancestors of type `i`, nearest first (the parent chain is acyclic: `declare`
/// refuses a cycle; bounded by the number of types anyway).
fn ancestors_of<'a>(types: &'a [Declared<'a>], i: usize) -> impl Iterator<Item = usize> + 'a {
    std::iter::successors(types[i].parent, |&p| types[p].parent).take(types.len())
}

/// The concept of type `i`: its own, or its nearest ancestor's.
fn effective_concept(types: &[Declared], i: usize) -> Option<Concept> {
    std::iter::once(i).chain(ancestors_of(types, i)).find_map(|t| types[t].concept)
}

/// Where the concept of type `i` was written.
fn concept_span(types: &[Declared], i: usize) -> proc_macro2::Span {
    std::iter::once(i)
        .chain(ancestors_of(types, i))
        .find(|&t| types[t].concept.is_some())
        .map_or(types[i].def.name.span(), |t| types[t].concept_span)
}

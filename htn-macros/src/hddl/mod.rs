//! `hddl_domain!("domain.hddl")`: an HDDL domain, read and checked at build time
//! (`htn_lang::pddl::hddl`), lowered to the input of `domain!`, `operator!` and `method!`
//! and expanded by them, so that HDDL domains and Rust ones share one code generator.
//!
//! The lowering:
//! - every object is of one Rust type, `Object`; HDDL's types (and subtypes) become
//!   unary predicates `type:T` (true of every object of `T` or of a subtype, set when a
//!   problem is read), so that a method enumerates the objects of a type or checks that
//!   a variable bound through a wider predicate argument has its declared type;
//! - a constant `c` is the variable bound by the predicate `const:c`;
//! - an abstract task is a `method!` whose decompositions are its HDDL methods (named as
//!   in HDDL, for the plan); the method's task arguments are renamed to the task's
//!   parameters, repeated ones and constants becoming preconditions;
//! - preconditions are reordered for the binding semantics of the DSL (variables bound
//!   left to right): positive atoms as written, each negated atom or equality as soon as
//!   its variables are bound, parameters that nothing binds enumerated by type;
//! - a partial order is read as series-parallel nesting (`htn_lang::hddl::order_tree`).
//!
//! Every HDDL mistake is a compile error at the macro's string naming `file:line:column`.

mod conditions;
mod names;
mod tasks;

use std::collections::HashMap;
use std::path::PathBuf;

use htn_lang::hddl::{CONST_PREDICATE, HddlDomain, TYPE_PREDICATE};
use htn_lang::pddl::{Domain, OBJECT, TypedName};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::{Ident, LitStr};

use crate::expand;
use names::{ident, mangle};

/// `hddl_domain!("path")`.
pub fn hddl_domain(input: TokenStream, here: Option<PathBuf>) -> TokenStream {
    let lit: LitStr = match syn::parse2(input) {
        Ok(l) => l,
        Err(e) => {
            return syn::Error::new(
                e.span(),
                "expected the domain file's path: `hddl_domain!(\"domain.hddl\")`",
            )
            .to_compile_error();
        }
    };
    match compile(&lit, here) {
        Ok(ts) => ts,
        Err(e) => e.to_compile_error(),
    }
}

/// The file `lit` names: relative to the crate's manifest, else to the invoking file.
fn locate(lit: &LitStr, here: Option<PathBuf>) -> syn::Result<PathBuf> {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default()).join(lit.value());
    if manifest.is_file() {
        return Ok(manifest);
    }
    if let Some(beside) = here.map(|d| d.join(lit.value())).filter(|p| p.is_file()) {
        return Ok(beside);
    }
    Err(syn::Error::new(
        lit.span(),
        format!(
            "cannot find the HDDL domain `{}`: the path is relative to the crate's manifest (CARGO_MANIFEST_DIR) or to the file invoking the macro",
            lit.value()
        ),
    ))
}

fn compile(lit: &LitStr, here: Option<PathBuf>) -> syn::Result<TokenStream> {
    let path = locate(lit, here)?;
    let shown = lit.value();
    let text = std::fs::read(&path)
        .map_err(|e| syn::Error::new(lit.span(), format!("cannot read `{}`: {e}", path.display())))?;
    let at = |e: htn_lang::pddl::PddlError| syn::Error::new(lit.span(), e.with_file(&shown).to_string());
    let src = htn_lang::sexpr::decode(&text).map_err(at)?;
    let domain = htn_lang::hddl::parse_domain(src).map_err(at)?;
    domain.check().map_err(at)?;
    let lowered = Lowering::new(&domain, src).map_err(at)?;
    let path_text = path.to_string_lossy().into_owned();
    Ok(lowered.expand(&path_text))
}

/// The identifiers of the domain's items.
struct Lowering<'a> {
    d: &'a HddlDomain,
    /// The domain's text, for the names as spelled.
    src: &'a str,
    preds: HashMap<String, Ident>,
    tasks: HashMap<String, Ident>,
}

/// A lowered precondition literal, as DSL tokens, and the variables it binds.
struct Pre {
    out: Vec<TokenStream>,
    /// Variable (HDDL name) -> its identifier and the narrowest type known of its value.
    known: HashMap<String, (Ident, String)>,
}

impl<'a> Lowering<'a> {
    fn new(d: &'a HddlDomain, src: &'a str) -> Result<Self, htn_lang::pddl::PddlError> {
        let mut preds = HashMap::new();
        for p in &d.pddl.predicates {
            preds.insert(p.name.clone(), ident(&mangle(&p.name)));
        }
        let mut tasks = HashMap::new();
        let names = d.tasks.iter().map(|t| &t.name).chain(d.pddl.actions.iter().map(|a| &a.name));
        for n in names {
            let mut s = mangle(n);
            if preds.contains_key(n) || preds.values().any(|i: &Ident| *i == s) {
                s.push_str("_task");
            }
            tasks.insert(n.clone(), ident(&s));
        }
        for t in &d.tasks {
            if !d.methods.iter().any(|m| m.task.predicate == t.name) {
                return Err(htn_lang::pddl::PddlError::new(
                    t.span,
                    htn_lang::pddl::PddlErrorKind::Htn {
                        message: format!(
                            "task `{}` has no method: add a `(:method ...)` that refines it",
                            t.name
                        ),
                    },
                ));
            }
        }
        Ok(Lowering { d, src, preds, tasks })
    }

    fn pddl(&self) -> &Domain {
        &self.d.pddl
    }

    fn type_pred(&self, ty: &str) -> Ident {
        format_ident!("__type_{}", mangle(ty))
    }

    fn const_pred(&self, c: &str) -> Ident {
        format_ident!("__const_{}", mangle(c))
    }

    fn const_type(&self, c: &str) -> String {
        self.pddl().constants.iter().find(|k| k.name == c).map_or(OBJECT.into(), |k| k.ty.clone())
    }

    fn expand(&self, path: &str) -> TokenStream {
        let obj = ident("Object");
        let mut pred_defs = Vec::new();
        for p in &self.pddl().predicates {
            let id = &self.preds[&p.name];
            let name = &p.name;
            let params = p.params.iter().map(|_| &obj);
            pred_defs.push(quote!(#[name = #name] #id(#(#params),*)));
        }
        for t in std::iter::once(OBJECT).chain(self.pddl().types.iter().map(|t| t.name.as_str())) {
            if t == OBJECT && self.pddl().types.iter().any(|x| x.name == OBJECT) {
                continue;
            }
            let (id, name) = (self.type_pred(t), format!("{TYPE_PREDICATE}{t}"));
            pred_defs.push(quote!(#[name = #name] #id(#obj)));
        }
        for c in &self.pddl().constants {
            let (id, name) = (self.const_pred(&c.name), format!("{CONST_PREDICATE}{}", c.name));
            pred_defs.push(quote!(#[name = #name] #id(#obj)));
        }
        let task_ids: Vec<&Ident> = self
            .d
            .tasks
            .iter()
            .map(|t| &self.tasks[&t.name])
            .chain(self.pddl().actions.iter().map(|a| &self.tasks[&a.name]))
            .collect();
        let dname = &self.pddl().name;
        let domain = expand::domain(quote! {
            name: #dname,
            types: { #obj },
            predicates: { #(#pred_defs),* },
            tasks: [#(#task_ids),*],
        });
        let ops: TokenStream =
            self.pddl().actions.iter().zip(&self.d.extras).map(|(a, x)| self.operator(a, x)).collect();
        let operators = expand::operators(ops);
        let ms: TokenStream = self.d.tasks.iter().map(|t| self.method(t)).collect();
        let methods = expand::methods(ms);
        let doc = format!(
            " The HDDL domain `{dname}` as compiled from its file: read problems into it with `htn::pddl::hddl::load_problem`."
        );
        let signatures = self.signatures();
        quote! {
            #domain
            #operators
            #methods
            #[doc = #doc]
            pub static HDDL: ::htn::__private::pddl::hddl::Compiled = ::htn::__private::pddl::hddl::Compiled {
                source: ::core::include_str!(#path),
                signatures: &#signatures,
                domain: &DOMAIN,
            };
        }
    }

    /// The domain's names and types as `htn_lang::hddl::Signatures`, in the order
    /// of the file (the problem reader's lookups take the first of a name, as the
    /// careful reader's do).
    fn signatures(&self) -> TokenStream {
        let d = self.pddl();
        let name = &d.name;
        let types = d.types.iter().map(|t| {
            let (n, p) = (&t.name, &t.parent);
            quote!((#n, #p))
        });
        let constants = d.constants.iter().map(|c| {
            let (n, t) = (&c.name, &c.ty);
            quote!((#n, #t))
        });
        let signature = |n: &String, params: &[TypedName]| {
            let tys = params.iter().map(|p| &p.ty);
            quote!((#n, &[#(#tys),*]))
        };
        let predicates = d.predicates.iter().map(|p| signature(&p.name, &p.params));
        let tasks = self
            .d
            .tasks
            .iter()
            .map(|t| signature(&t.name, &t.params))
            .chain(d.actions.iter().map(|a| signature(&a.name, &a.params)));
        quote! {
            ::htn::__private::pddl::hddl::Signatures {
                name: #name,
                types: &[#(#types),*],
                constants: &[#(#constants),*],
                predicates: &[#(#predicates),*],
                tasks: &[#(#tasks),*],
            }
        }
    }
}

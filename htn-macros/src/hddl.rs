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

use std::collections::{HashMap, HashSet};
use std::path::PathBuf;

use htn_lang::hddl::{
    CONST_PREDICATE, Condition, HddlDomain, MethodDecl, Order, Subtask, TYPE_PREDICATE, order_tree,
};
use htn_lang::pddl::{Domain, Name, OBJECT, TypedName};
use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};
use syn::{Ident, LitStr};

use crate::expand;

/// Rust keywords (strict and reserved): names that need a suffix to be identifiers.
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for", "if",
    "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "static",
    "struct", "super", "trait", "true", "type", "unsafe", "use", "where", "while", "async", "await", "dyn",
    "abstract", "become", "box", "do", "final", "macro", "override", "priv", "typeof", "unsized", "virtual",
    "yield", "try", "gen", "union",
];

/// An identifier for an HDDL name: `-` and other signs become `_`, a keyword gets `_`.
fn mangle(name: &str) -> String {
    let mut s: String = name
        .trim_start_matches('?')
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    if KEYWORDS.contains(&s.as_str()) || s == "_" {
        s.push('_');
    }
    s
}

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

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
    let lowered = Lowering::new(&domain).map_err(at)?;
    let path_text = path.to_string_lossy().into_owned();
    Ok(lowered.expand(&path_text))
}

/// The identifiers of the domain's items.
struct Lowering<'a> {
    d: &'a HddlDomain,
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
    fn new(d: &'a HddlDomain) -> Result<Self, htn_lang::pddl::PddlError> {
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
        Ok(Lowering { d, preds, tasks })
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
        let ops: TokenStream = self.pddl().actions.iter().map(|a| self.operator(a)).collect();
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

    /// The identifier of an argument, binding a constant's variable first if needed.
    fn arg(&self, pre: &mut Pre, a: &Name) -> Ident {
        if a.is_variable() {
            return pre
                .known
                .get(&a.name)
                .map_or_else(|| ident(&format!("v_{}", mangle(&a.name))), |k| k.0.clone());
        }
        let key = format!("'{}", a.name);
        if let Some((id, _)) = pre.known.get(&key) {
            return id.clone();
        }
        let id = format_ident!("__k_{}", mangle(&a.name));
        let p = self.const_pred(&a.name);
        pre.out.push(quote!(#p(#id)));
        pre.known.insert(key, (id.clone(), self.const_type(&a.name)));
        id
    }

    fn is_bound(&self, pre: &Pre, a: &Name) -> bool {
        !a.is_variable() || pre.known.contains_key(&a.name)
    }

    /// Lowers a precondition: positive atoms in order, the others as soon as their
    /// variables are bound; then `needed` variables (of `vars`) still unbound are
    /// enumerated by type; every variable is checked against its declared type unless a
    /// binding implies it, and against `required` types (subtask parameters).
    fn conditions(
        &self,
        vars: &[TypedName],
        mut pre: Pre,
        conds: &[Condition],
        needed: &[(&Name, &str)],
    ) -> Vec<TokenStream> {
        let declared = |v: &str| vars.iter().find(|p| p.name == v).map_or(OBJECT, |p| p.ty.as_str());
        let mut pending: Vec<&Condition> = Vec::new();
        let mut checked: Vec<String> = Vec::new();
        let narrow = |pre: &mut Pre, checked: &mut Vec<String>, lw: &Self| {
            // A bound variable whose known type is wider than its declared one: check it.
            let mut keys: Vec<String> = pre.known.keys().filter(|k| !k.starts_with('\'')).cloned().collect();
            keys.sort();
            for v in keys {
                let (id, known) = pre.known[&v].clone();
                let want = declared(&v);
                if !lw.pddl().is_subtype(&known, want) && !checked.contains(&v) {
                    let p = lw.type_pred(want);
                    pre.out.push(quote!(#p(#id)));
                    pre.known.insert(v.clone(), (id, want.to_string()));
                    checked.push(v);
                }
            }
        };
        let flush = |pre: &mut Pre, pending: &mut Vec<&Condition>, lw: &Self| {
            let mut i = 0;
            while i < pending.len() {
                let ready = match pending[i] {
                    Condition::Atom(l) => l.atom.args.iter().all(|a| lw.is_bound(pre, a)),
                    Condition::Equal { a, b, .. } => lw.is_bound(pre, a) && lw.is_bound(pre, b),
                };
                if ready {
                    let c = pending.remove(i);
                    let t = lw.lower_bound(pre, c);
                    pre.out.push(t);
                } else {
                    i += 1;
                }
            }
        };
        narrow(&mut pre, &mut checked, self);
        for c in conds {
            match c {
                Condition::Atom(l) if l.positive => {
                    let decl = self.pddl().predicate(&l.atom.predicate);
                    let args: Vec<Ident> = l.atom.args.iter().map(|a| self.arg(&mut pre, a)).collect();
                    let p = &self.preds[&l.atom.predicate];
                    pre.out.push(quote!(#p(#(#args),*)));
                    for (i, a) in l.atom.args.iter().enumerate() {
                        if !a.is_variable() {
                            continue;
                        }
                        let ty = decl.and_then(|d| d.params.get(i)).map_or(OBJECT, |p| p.ty.as_str());
                        match pre.known.get_mut(&a.name) {
                            Some((_, known)) => {
                                if self.pddl().is_subtype(ty, known) {
                                    *known = ty.to_string();
                                }
                            }
                            None => {
                                pre.known.insert(a.name.clone(), (args[i].clone(), ty.to_string()));
                            }
                        }
                    }
                    narrow(&mut pre, &mut checked, self);
                    flush(&mut pre, &mut pending, self);
                }
                _ => {
                    pending.push(c);
                    flush(&mut pre, &mut pending, self);
                }
            }
        }
        // Variables nothing bound: enumerated over the objects of their type.
        let mut free: Vec<&str> = Vec::new();
        for c in &pending {
            match c {
                Condition::Atom(l) => {
                    free.extend(l.atom.args.iter().filter(|a| a.is_variable()).map(|a| a.name.as_str()))
                }
                Condition::Equal { a, b, .. } => {
                    free.extend([a, b].into_iter().filter(|a| a.is_variable()).map(|a| a.name.as_str()))
                }
            }
        }
        free.extend(needed.iter().filter(|(a, _)| a.is_variable()).map(|(a, _)| a.name.as_str()));
        for v in free {
            if pre.known.contains_key(v) {
                continue;
            }
            let ty = declared(v);
            let id = ident(&format!("v_{}", mangle(v)));
            let p = self.type_pred(ty);
            pre.out.push(quote!(#p(#id)));
            pre.known.insert(v.to_string(), (id, ty.to_string()));
            flush(&mut pre, &mut pending, self);
        }
        // Subtask and effect arguments of a wider type than their parameter.
        for (a, want) in needed {
            let id = self.arg(&mut pre, a);
            let key = if a.is_variable() { a.name.clone() } else { format!("'{}", a.name) };
            let known = pre.known.get(&key).map_or(OBJECT.to_string(), |k| k.1.clone());
            if !self.pddl().is_subtype(&known, want) {
                let p = self.type_pred(want);
                pre.out.push(quote!(#p(#id)));
                pre.known.insert(key, (id, want.to_string()));
            }
        }
        flush(&mut pre, &mut pending, self);
        pre.out
    }

    /// A negated atom or an equality whose variables are bound.
    fn lower_bound(&self, pre: &mut Pre, c: &Condition) -> TokenStream {
        match c {
            Condition::Atom(l) => {
                let args: Vec<Ident> = l.atom.args.iter().map(|a| self.arg(pre, a)).collect();
                let p = &self.preds[&l.atom.predicate];
                if l.positive { quote!(#p(#(#args),*)) } else { quote!(!#p(#(#args),*)) }
            }
            Condition::Equal { positive, a, b, .. } => {
                let (a, b) = (self.arg(pre, a), self.arg(pre, b));
                if *positive { quote!(#a == #b) } else { quote!(#a != #b) }
            }
        }
    }

    fn operator(&self, a: &htn_lang::pddl::Action) -> TokenStream {
        let id = &self.tasks[&a.name];
        let name = &a.name;
        let mut pre = Pre { out: Vec::new(), known: HashMap::new() };
        let params: Vec<Ident> = a.params.iter().map(|p| ident(&format!("v_{}", mangle(&p.name)))).collect();
        for (p, i) in a.params.iter().zip(&params) {
            pre.known.insert(p.name.clone(), (i.clone(), p.ty.clone()));
        }
        let conds: Vec<Condition> = a.precondition.iter().cloned().map(Condition::Atom).collect();
        let effect_args: Vec<&Name> = a.add.iter().chain(&a.del).flat_map(|e| &e.args).collect();
        let needed: Vec<(&Name, &str)> = effect_args.iter().map(|n| (*n, OBJECT)).collect();
        let mut lowered = self.conditions(&a.params, pre, &conds, &needed);
        // Effects name constants through the variables the precondition bound.
        let mut pre = Pre { out: Vec::new(), known: HashMap::new() };
        for (p, i) in a.params.iter().zip(&params) {
            pre.known.insert(p.name.clone(), (i.clone(), p.ty.clone()));
        }
        for c in effect_args.iter().filter(|n| !n.is_variable()) {
            self.arg(&mut pre, c);
        }
        let effect = |e: &htn_lang::pddl::Atom| {
            let p = &self.preds[&e.predicate];
            let args: Vec<Ident> = e
                .args
                .iter()
                .map(|n| {
                    pre.known
                        .get(&n.name)
                        .or_else(|| pre.known.get(&format!("'{}", n.name)))
                        .map_or_else(|| ident("_"), |k| k.0.clone())
                })
                .collect();
            quote!(#p(#(#args),*))
        };
        let add: Vec<TokenStream> = a.add.iter().map(effect).collect();
        let del: Vec<TokenStream> = a.del.iter().map(effect).collect();
        dedup(&mut lowered);
        quote! {
            #[name = #name]
            pub #id(#(#params: Object),*) {
                pre: [#(#lowered),*],
                del: [#(#del),*],
                add: [#(#add),*],
            }
        }
    }

    fn method(&self, t: &htn_lang::hddl::TaskDecl) -> TokenStream {
        let id = &self.tasks[&t.name];
        let name = &t.name;
        let params: Vec<Ident> = (0..t.params.len()).map(|i| format_ident!("__a{}", i)).collect();
        let decompositions: Vec<TokenStream> = self
            .d
            .methods
            .iter()
            .filter(|m| m.task.predicate == t.name)
            .map(|m| self.decomposition(t, &params, m))
            .collect();
        quote! {
            #[name = #name]
            pub #id(#(#params: Object),*) {
                #(#decompositions),*
            }
        }
    }

    fn decomposition(&self, t: &htn_lang::hddl::TaskDecl, params: &[Ident], m: &MethodDecl) -> TokenStream {
        let mut pre = Pre { out: Vec::new(), known: HashMap::new() };
        let mut extra = Vec::new();
        for (i, a) in m.task.args.iter().enumerate() {
            let p = &params[i];
            let ty = t.params.get(i).map_or(OBJECT.to_string(), |p| p.ty.clone());
            if !a.is_variable() {
                let c = self.const_pred(&a.name);
                extra.push(quote!(#c(#p)));
            } else if let Some((first, _)) = pre.known.get(&a.name) {
                extra.push(quote!(#p == #first));
            } else {
                pre.known.insert(a.name.clone(), (p.clone(), ty));
            }
        }
        pre.out.extend(extra);
        let needed: Vec<(&Name, &str)> = m
            .network
            .subtasks
            .iter()
            .flat_map(|s| {
                let types = self.d.signature(&s.task.predicate).map(|(t, _)| t).unwrap_or_default();
                s.task.args.iter().zip(types.into_iter().chain(std::iter::repeat(OBJECT)))
            })
            .collect();
        let mut conds = m.precondition.clone();
        conds.extend(self.lifted(m));
        let mut lowered = self.conditions(&m.params, pre, &conds, &needed);
        dedup(&mut lowered);
        // The identifiers of the subtasks' arguments, as the precondition bound them.
        let mut bound = Pre { out: Vec::new(), known: HashMap::new() };
        for (i, a) in m.task.args.iter().enumerate() {
            if a.is_variable() && !bound.known.contains_key(&a.name) {
                bound.known.insert(a.name.clone(), (params[i].clone(), String::new()));
            }
        }
        for (a, _) in &needed {
            if !a.is_variable() {
                self.arg(&mut bound, a);
            }
        }
        let tasks: Vec<TokenStream> =
            m.network.subtasks.iter().map(|s| self.subtask(&mut bound, s)).collect();
        let order = order_tree(tasks.len(), &m.network.ordering).unwrap_or(Order::Ordered(Vec::new()));
        let items = match order {
            Order::Ordered(c) => c.iter().map(|o| nest(o, &tasks)).collect(),
            other => vec![nest(&other, &tasks)],
        };
        let label = ident(&mangle(&m.name));
        let name = &m.name;
        quote! {
            #[name = #name]
            #label: { pre: [#(#lowered),*], tasks: [#(#items),*] }
        }
    }

    /// Preconditions of the method's subtasks it may check when it is decomposed, in the
    /// method's own variables. Of a primitive subtask, and of the first action of a
    /// compound subtask that has one method only (it runs right after that one is
    /// decomposed): those no action that may run before it changes, within the method,
    /// so they hold then iff they hold when the action runs: over static predicates (no
    /// action changes them), every one of the first subtask, and those the subtasks
    /// before it cannot change (no action they may run has an effect on the predicate
    /// with arguments of overlapping types: `drive` moves vehicles, never a package).
    /// In a partial order a task from outside could run between, so this prunes
    /// interleavings there, never admits a wrong plan. They bind variables early instead
    /// of enumerating them.
    fn lifted(&self, m: &MethodDecl) -> Vec<Condition> {
        let n = m.network.subtasks.len();
        let order = order_tree(n, &m.network.ordering);
        let first = order.as_ref().and_then(first_task);
        let after = htn_lang::hddl::ordering_closure(n, &m.network.ordering);
        let mut out = Vec::new();
        for (i, s) in m.network.subtasks.iter().enumerate() {
            let Some((action, map)) = self.first_action(s) else { continue };
            // The actions that may run before subtask i within the method.
            let mut before = HashSet::new();
            for (j, o) in m.network.subtasks.iter().enumerate() {
                if j != i && !after[i][j] {
                    self.reachable(&o.task.predicate, &mut before, 0);
                }
            }
            for l in &action.precondition {
                let args: Option<Vec<Name>> = l
                    .atom
                    .args
                    .iter()
                    .map(|a| {
                        if a.is_variable() {
                            map.get(a.name.as_str()).map(|n| (*n).clone())
                        } else {
                            Some(a.clone())
                        }
                    })
                    .collect();
                let Some(args) = args else { continue };
                let types: Vec<String> = args.iter().map(|a| self.type_of(m, a)).collect();
                if first != Some(i) && self.may_change(&before, &l.atom.predicate, &types) {
                    continue;
                }
                let mut l = l.clone();
                l.atom.args = args;
                out.push(Condition::Atom(l));
            }
        }
        out
    }

    /// The action subtask `s` runs first, whatever its decomposition: itself, or the
    /// first subtask of its only method (one level), with its parameters mapped to `s`'s
    /// arguments (a parameter of that method's own is not mapped).
    fn first_action(
        &self,
        s: &'a Subtask,
    ) -> Option<(&'a htn_lang::pddl::Action, HashMap<&'a str, &'a Name>)> {
        if let Some(action) = self.d.pddl.action(&s.task.predicate) {
            if action.params.len() != s.task.args.len() {
                return None;
            }
            return Some((action, action.params.iter().map(|p| p.name.as_str()).zip(&s.task.args).collect()));
        }
        let mut methods = self.d.methods.iter().filter(|k| k.task.predicate == s.task.predicate);
        let (Some(only), None) = (methods.next(), methods.next()) else { return None };
        let o = order_tree(only.network.subtasks.len(), &only.network.ordering)?;
        let inner = only.network.subtasks.get(first_task(&o)?)?;
        let action = self.d.pddl.action(&inner.task.predicate)?;
        if action.params.len() != inner.task.args.len() || only.task.args.len() != s.task.args.len() {
            return None;
        }
        // The method's task variables -> `s`'s arguments.
        let outer: HashMap<&str, &Name> = only
            .task
            .args
            .iter()
            .filter(|a| a.is_variable())
            .map(|a| a.name.as_str())
            .zip(&s.task.args)
            .collect();
        let map = action
            .params
            .iter()
            .zip(&inner.task.args)
            .filter_map(|(p, a)| {
                let to = if a.is_variable() { *outer.get(a.name.as_str())? } else { a };
                Some((p.name.as_str(), to))
            })
            .collect();
        Some((action, map))
    }

    /// The actions task `task` may run (itself if primitive), into `out`.
    fn reachable(&self, task: &'a str, out: &mut HashSet<&'a str>, depth: usize) {
        if self.d.pddl.action(task).is_some() {
            out.insert(task);
            return;
        }
        if depth > 64 || !out.insert(task) {
            return; // compound tasks are marked too, so that recursion ends
        }
        for m in self.d.methods.iter().filter(|m| m.task.predicate == task) {
            for s in &m.network.subtasks {
                self.reachable(&s.task.predicate, out, depth + 1);
            }
        }
    }

    /// Whether an action of `actions` has an effect on `predicate` whose arguments'
    /// types overlap `types` pairwise.
    fn may_change(&self, actions: &HashSet<&str>, predicate: &str, types: &[String]) -> bool {
        self.d.pddl.actions.iter().filter(|a| actions.contains(a.name.as_str())).any(|a| {
            a.add.iter().chain(&a.del).filter(|e| e.predicate == predicate).any(|e| {
                e.args.iter().zip(types).all(|(x, t)| {
                    let ty = if x.is_variable() {
                        a.params
                            .iter()
                            .find(|p| p.name == x.name)
                            .map_or(OBJECT.to_string(), |p| p.ty.clone())
                    } else {
                        self.const_type(&x.name)
                    };
                    self.is_a(&ty, t) || self.is_a(t, &ty)
                })
            })
        })
    }

    /// The declared type of `a` in method `m` (a variable's, or a constant's).
    fn type_of(&self, m: &MethodDecl, a: &Name) -> String {
        if a.is_variable() {
            m.params.iter().find(|p| p.name == a.name).map_or(OBJECT.to_string(), |p| p.ty.clone())
        } else {
            self.const_type(&a.name)
        }
    }

    /// Whether type `a` is `b` or one of its subtypes.
    fn is_a(&self, a: &str, b: &str) -> bool {
        let mut t = a;
        // The hierarchy is acyclic (checked on reading); the bound only guards a loop.
        for _ in 0..64 {
            if t == b || b == OBJECT {
                return true;
            }
            match self.pddl().types.iter().find(|d| d.name == t) {
                Some(d) if d.parent != t => t = &d.parent,
                _ => return false,
            }
        }
        false
    }

    fn subtask(&self, bound: &mut Pre, s: &Subtask) -> TokenStream {
        let id = &self.tasks[&s.task.predicate];
        let args: Vec<Ident> = s.task.args.iter().map(|a| self.arg(bound, a)).collect();
        quote!(#id(#(#args),*))
    }
}

/// The subtask that precedes every other one, if there is one.
fn first_task(o: &Order) -> Option<usize> {
    match o {
        Order::Task(i) => Some(*i),
        Order::Ordered(c) => c.first().and_then(first_task),
        Order::Unordered(_) => None,
    }
}

/// Removes repeated literals (lifted ones the method already states), keeping the first.
fn dedup(lits: &mut Vec<TokenStream>) {
    let mut seen = std::collections::HashSet::new();
    lits.retain(|l| seen.insert(l.to_string()));
}

fn nest(o: &Order, tasks: &[TokenStream]) -> TokenStream {
    match o {
        Order::Task(i) => tasks[*i].clone(),
        Order::Ordered(c) => {
            let inner = c.iter().map(|o| nest(o, tasks));
            quote!(ordered[#(#inner),*])
        }
        Order::Unordered(c) => {
            let inner = c.iter().map(|o| nest(o, tasks));
            quote!(unordered[#(#inner),*])
        }
    }
}

//! Preconditions lowered for the binding semantics of the DSL: variables bound left to
//! right, each negated atom or equality as soon as its variables are bound.

use htn_lang::hddl::{Condition, Formula, MethodDecl, Subtask};
use htn_lang::pddl::{Name, OBJECT, TypedName};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::Ident;

use super::names::{ident, mangle};
use super::{Lowering, Pre};

impl<'a> Lowering<'a> {
    /// The identifier of an argument, binding a constant's variable first if needed.
    pub(super) fn arg(&self, pre: &mut Pre, a: &Name) -> Ident {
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
    pub(super) fn conditions(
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
                    pre.out.push(lw.type_check(want, &id));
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
                    Condition::Formula { formula, .. } => {
                        formula.free_variables().iter().all(|a| lw.is_bound(pre, a))
                    }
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
                Condition::Formula { formula, .. } => {
                    free.extend(formula.free_variables().into_iter().map(|a| a.name.as_str()))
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
            if htn_lang::pddl::either_members(ty).is_some() {
                // A union has no predicate of its own: every object, then the test.
                let p = self.type_pred(OBJECT);
                pre.out.push(quote!(#p(#id)));
                pre.out.push(self.type_check(ty, &id));
            } else {
                let p = self.type_pred(ty);
                pre.out.push(quote!(#p(#id)));
            }
            pre.known.insert(v.to_string(), (id, ty.to_string()));
            flush(&mut pre, &mut pending, self);
        }
        // Subtask and effect arguments of a wider type than their parameter.
        for (a, want) in needed {
            let id = self.arg(&mut pre, a);
            let key = if a.is_variable() { a.name.clone() } else { format!("'{}", a.name) };
            let known = pre.known.get(&key).map_or(OBJECT.to_string(), |k| k.1.clone());
            if !self.pddl().is_subtype(&known, want) {
                pre.out.push(self.type_check(want, &id));
                pre.known.insert(key, (id, want.to_string()));
            }
        }
        flush(&mut pre, &mut pending, self);
        pre.out
    }

    /// A negated atom or an equality whose variables are bound.
    pub(super) fn lower_bound(&self, pre: &mut Pre, c: &Condition) -> TokenStream {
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
            Condition::Formula { formula, .. } => self.formula(pre, formula),
        }
    }

    /// A compound condition as the DSL's: `or(..)`, `imply(..)`, `!and(..)`; a
    /// quantifier ranges over every `Object` and tests the type (`forall(x: Object,
    /// imply(type:t(x), ..))`), since every HDDL object is of the one Rust type.
    fn formula(&self, pre: &mut Pre, f: &Formula) -> TokenStream {
        let obj = ident("Object");
        match f {
            Formula::Leaf(c) => self.lower_bound(pre, c),
            // Empty: true and false, written with a variable of their own.
            Formula::And(fs) if fs.is_empty() => quote!(forall(__v: #obj, __v == __v)),
            Formula::Or(fs) if fs.is_empty() => quote!(exists(__v: #obj, __v != __v)),
            Formula::And(fs) => {
                let parts: Vec<TokenStream> = fs.iter().map(|f| self.formula(pre, f)).collect();
                quote!(and(#(#parts),*))
            }
            Formula::Or(fs) => {
                let parts: Vec<TokenStream> = fs.iter().map(|f| self.formula(pre, f)).collect();
                quote!(or(#(#parts),*))
            }
            Formula::Not(f) => {
                let inner = self.formula(pre, f);
                quote!(!and(#inner))
            }
            Formula::Imply(a, b) => {
                let (a, b) = (self.formula(pre, a), self.formula(pre, b));
                quote!(imply(#a, #b))
            }
            Formula::Forall(vars, body) | Formula::Exists(vars, body) => {
                // The quantifier's variables hide the method's of the same name.
                let hidden: Vec<(String, (Ident, String))> =
                    vars.iter().filter_map(|v| pre.known.remove_entry(&v.name)).collect();
                let mut code = self.formula(pre, body);
                pre.known.extend(hidden);
                let forall = matches!(f, Formula::Forall(..));
                for v in vars.iter().rev() {
                    let id = ident(&format!("v_{}", mangle(&v.name)));
                    let typed = v.ty != OBJECT;
                    let ty = self.type_check(&v.ty, &id);
                    code = match (forall, typed) {
                        (true, true) => quote!(forall(#id: #obj, imply(#ty, #code))),
                        (false, true) => quote!(exists(#id: #obj, #ty, #code)),
                        (true, false) => quote!(forall(#id: #obj, #code)),
                        (false, false) => quote!(exists(#id: #obj, #code)),
                    };
                }
                code
            }
        }
    }

    /// The test that `id` is of type `ty`: its `type:` predicate, or for a union
    /// `(either a b)` an `or` of its members'.
    pub(super) fn type_check(&self, ty: &str, id: &Ident) -> TokenStream {
        match htn_lang::pddl::either_members(ty) {
            Some(members) => {
                let tests = members.map(|m| {
                    let p = self.type_pred(m);
                    quote!(#p(#id))
                });
                quote!(or(#(#tests),*))
            }
            None => {
                let p = self.type_pred(ty);
                quote!(#p(#id))
            }
        }
    }

    /// The declared type of `a` in method `m` (a variable's, or a constant's).
    pub(super) fn type_of(&self, m: &MethodDecl, a: &Name) -> String {
        if a.is_variable() {
            m.params.iter().find(|p| p.name == a.name).map_or(OBJECT.to_string(), |p| p.ty.clone())
        } else {
            self.const_type(&a.name)
        }
    }

    /// Whether type `a` is `b` or one of its subtypes.
    pub(super) fn is_a(&self, a: &str, b: &str) -> bool {
        self.pddl().is_subtype(a, b)
    }

    pub(super) fn subtask(&self, bound: &mut Pre, s: &Subtask) -> TokenStream {
        let id = &self.tasks[&s.task.predicate];
        let args: Vec<Ident> = s.task.args.iter().map(|a| self.arg(bound, a)).collect();
        quote!(#id(#(#args),*))
    }
}

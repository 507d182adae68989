//! Actions lowered to `operator!`, abstract tasks to `method!` whose decompositions are
//! their HDDL methods, and the preconditions of subtasks a method may check early.

use std::collections::{HashMap, HashSet};

use htn_lang::hddl::{ActionExtra, Condition, Effect, MethodDecl, Order, Subtask, TaskDecl, order_tree};
use htn_lang::pddl::{Action, Name, OBJECT};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::Ident;

use super::names::{ident, mangle, spelled};
use super::{Lowering, Pre};

impl<'a> Lowering<'a> {
    pub(super) fn operator(&self, a: &Action, extra: &ActionExtra) -> TokenStream {
        let id = &self.tasks[&a.name];
        let name = spelled(self.src, a.span, &a.name);
        let params: Vec<Ident> = a.params.iter().map(|p| ident(&format!("v_{}", mangle(&p.name)))).collect();
        let start = || {
            let mut pre = Pre { out: Vec::new(), known: HashMap::new() };
            for (p, i) in a.params.iter().zip(&params) {
                pre.known.insert(p.name.clone(), (i.clone(), p.ty.clone()));
            }
            pre
        };
        let mut conds: Vec<Condition> = a.precondition.iter().cloned().map(Condition::Atom).collect();
        conds.extend(extra.conditions.iter().cloned());
        // Every constant the effects name is bound by the precondition (through its
        // `const:` predicate), so that the effects, conditional ones too, name it by a
        // variable.
        let mut constants: Vec<&Name> = a.add.iter().chain(&a.del).flat_map(|e| &e.args).collect();
        effect_constants(&extra.effects, &mut constants);
        constants.retain(|n| !n.is_variable());
        let needed: Vec<(&Name, &str)> = constants.iter().map(|n| (*n, OBJECT)).collect();
        let mut lowered = self.conditions(&a.params, start(), &conds, &needed);
        let mut pre = start();
        for c in &constants {
            self.arg(&mut pre, c);
        }
        pre.out.clear();
        let add: Vec<TokenStream> = a.add.iter().map(|e| self.effect_atom(&pre, e)).collect();
        let del: Vec<TokenStream> = a.del.iter().map(|e| self.effect_atom(&pre, e)).collect();
        let blocks: Vec<TokenStream> = extra.effects.iter().map(|e| self.effect_block(&mut pre, e)).collect();
        dedup(&mut lowered);
        quote! {
            #[name = #name]
            pub #id(#(#params: Object),*) {
                pre: [#(#lowered),*],
                del: [#(#del),*],
                add: [#(#add),*],
                #(#blocks,)*
            }
        }
    }

    /// An effect's atom over the variables `pre` knows (constants included).
    fn effect_atom(&self, pre: &Pre, e: &htn_lang::pddl::Atom) -> TokenStream {
        let p = &self.preds[&e.predicate];
        let args: Vec<Ident> = e
            .args
            .iter()
            .map(|n| {
                let key = if n.is_variable() { n.name.clone() } else { format!("'{}", n.name) };
                pre.known.get(&key).map_or_else(|| ident("_"), |k| k.0.clone())
            })
            .collect();
        quote!(#p(#(#args),*))
    }

    /// A `when` or `forall` effect as the DSL's block: `when(cond) { .. }`, and
    /// `forall(x: Object) { when(type:t(x)) { .. } }` (every HDDL object is an `Object`).
    /// Plain atoms inside a block become its `add` and `del`.
    fn effect_block(&self, pre: &mut Pre, e: &Effect) -> TokenStream {
        let body = |lw: &Self, pre: &mut Pre, effects: &[Effect]| {
            let (mut add, mut del, mut blocks) = (Vec::new(), Vec::new(), Vec::new());
            for e in effects {
                match e {
                    Effect::Add(a) => add.push(lw.effect_atom(pre, a)),
                    Effect::Del(a) => del.push(lw.effect_atom(pre, a)),
                    block => blocks.push(lw.effect_block(pre, block)),
                }
            }
            quote!({ del: [#(#del),*], add: [#(#add),*], #(#blocks,)* })
        };
        match e {
            Effect::Add(_) | Effect::Del(_) => body(self, pre, std::slice::from_ref(e)),
            Effect::When { condition, effects, .. } => {
                let cond: Vec<TokenStream> = condition.iter().map(|c| self.lower_bound(pre, c)).collect();
                let inner = body(self, pre, effects);
                quote!(when(#(#cond),*) #inner)
            }
            Effect::Forall { vars, effects, .. } => {
                let ids: Vec<Ident> = vars.iter().map(|v| ident(&format!("v_{}", mangle(&v.name)))).collect();
                // The block's variables hide the action's of the same name.
                let hidden: Vec<(String, (Ident, String))> =
                    vars.iter().filter_map(|v| pre.known.remove_entry(&v.name)).collect();
                for (v, id) in vars.iter().zip(&ids) {
                    pre.known.insert(v.name.clone(), (id.clone(), v.ty.clone()));
                }
                let mut code = body(self, pre, effects);
                for v in vars {
                    pre.known.remove(&v.name);
                }
                pre.known.extend(hidden);
                let tests: Vec<TokenStream> = vars
                    .iter()
                    .zip(&ids)
                    .filter(|(v, _)| v.ty != OBJECT)
                    .map(|(v, id)| self.type_check(&v.ty, id))
                    .collect();
                if !tests.is_empty() {
                    code = quote!({ when(#(#tests),*) #code });
                }
                for id in ids.iter().rev() {
                    code = quote!(forall(#id: Object) #code);
                    if id != &ids[0] {
                        code = quote!({ #code });
                    }
                }
                code
            }
        }
    }

    pub(super) fn method(&self, t: &TaskDecl) -> TokenStream {
        let id = &self.tasks[&t.name];
        let name = spelled(self.src, t.span, &t.name);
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

    fn decomposition(&self, t: &TaskDecl, params: &[Ident], m: &MethodDecl) -> TokenStream {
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
        let name = spelled(self.src, m.span, &m.name);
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
    fn first_action(&self, s: &'a Subtask) -> Option<(&'a Action, HashMap<&'a str, &'a Name>)> {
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
        let extras = self.d.extras.iter();
        self.d.pddl.actions.iter().zip(extras).filter(|(a, _)| actions.contains(a.name.as_str())).any(
            |(a, x)| {
                // An atom of an effect block over a `forall`'s variable is typed `object`
                // below (not a parameter): it may change anything of the predicate.
                let blocks = x.atoms().into_iter().map(|(_, e)| e);
                a.add.iter().chain(&a.del).chain(blocks).filter(|e| e.predicate == predicate).any(|e| {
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
            },
        )
    }
}

/// The constants the effect blocks name, their conditions included, into `out`.
fn effect_constants<'e>(effects: &'e [Effect], out: &mut Vec<&'e Name>) {
    for e in effects {
        match e {
            Effect::Add(a) | Effect::Del(a) => out.extend(&a.args),
            Effect::When { condition, effects, .. } => {
                for c in condition {
                    condition_names(c, out);
                }
                effect_constants(effects, out);
            }
            Effect::Forall { effects, .. } => effect_constants(effects, out),
        }
    }
}

/// The names (variables and constants) of a condition, into `out`.
fn condition_names<'e>(c: &'e Condition, out: &mut Vec<&'e Name>) {
    match c {
        Condition::Atom(l) => out.extend(&l.atom.args),
        Condition::Equal { a, b, .. } => out.extend([a, b]),
        Condition::Formula { formula, .. } => formula_names(formula, out),
    }
}

fn formula_names<'e>(f: &'e htn_lang::hddl::Formula, out: &mut Vec<&'e Name>) {
    use htn_lang::hddl::Formula;
    match f {
        Formula::Leaf(c) => condition_names(c, out),
        Formula::And(fs) | Formula::Or(fs) => fs.iter().for_each(|f| formula_names(f, out)),
        Formula::Not(f) | Formula::Forall(_, f) | Formula::Exists(_, f) => formula_names(f, out),
        Formula::Imply(a, b) => {
            formula_names(a, out);
            formula_names(b, out);
        }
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

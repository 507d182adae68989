//! The quick way of reading an HDDL problem into a compiled domain: one pass over the
//! bytes, each name interned as it is scanned (so that a name seen again is a number at
//! once, and every later lookup an index), the domain's signatures from the tables
//! `hddl_domain!` emits (its text is not parsed again). It reads the plain problems of
//! the IPC (ASCII, sections written once, conjunctions of atoms) and declines anything
//! else, and anything wrong, by returning `None`: [`load_problem`](super::load_problem)
//! then reads the problem the careful way, which says what is wrong and where. What it
//! accepts, the careful reader accepts too, into the same problem (the same objects,
//! facts and tasks in the same order).

use rustc_hash::FxHashMap;

use htn_lang::pddl::OBJECT;

use super::load::to_network;
use super::{CONST_PREDICATE, Compiled, Loaded, Order, Signatures, TYPE_PREDICATE, order_tree};
use crate::problem::ProblemBuilder;
use crate::schema::PredId;
use crate::symbol::Sym;
use crate::task::TaskDef;
use bytes::{CLASS, NAME};
use read::read;

mod bytes;
mod keywords;
mod lex;
mod names;
mod read;

/// Whether type `ty` is `ancestor` or below it, as the careful reader decides.
fn is_subtype(sig: &Signatures, ty: &str, ancestor: &str) -> bool {
    htn_lang::pddl::is_subtype(sig.types.iter().copied(), ty, ancestor)
}

/// Whether `ty` is a type of the domain, as the careful reader decides.
fn type_known(sig: &Signatures, ty: &str) -> bool {
    htn_lang::pddl::has_type(sig.types.iter().copied(), ty)
}

/// Not looked up yet, in a table by name number.
const UNSEEN: u32 = u32::MAX;
/// Looked up, and not there.
const UNKNOWN: u32 = u32::MAX - 1;

/// A predicate or task looked up by its name's number, once: its entry in `found`.
struct Lookups<T> {
    by_name: Vec<u32>,
    found: Vec<(T, Params)>,
}

/// The types of the parameters of a predicate or task (no more than [`Syms`] holds).
struct Params {
    len: usize,
    types: [u16; 16],
}

impl Params {
    /// The types of `params`, if they are few enough.
    fn of(types: &mut Types<'_>, params: &[&'static str]) -> Option<Self> {
        let mut out = Self { len: params.len(), types: [0; 16] };
        for (slot, t) in out.types.get_mut(..params.len())?.iter_mut().zip(params) {
            *slot = types.id(t);
        }
        Some(out)
    }

    #[inline(always)]
    fn get(&self) -> &[u16] {
        &self.types[..self.len.min(16)]
    }
}

impl<T> Lookups<T> {
    fn new(names: usize) -> Self {
        Self { by_name: vec![UNSEEN; names], found: Vec::with_capacity(32) }
    }

    /// The entry of name `id` and its parameters' types, looked up by `find` the first
    /// time.
    #[inline(always)]
    fn get(&mut self, id: u32, find: impl FnOnce() -> Option<(T, Params)>) -> Option<(&T, &[u16])> {
        let slot = *self.by_name.get(id as usize)?;
        if slot == UNSEEN {
            return self.first(id, find);
        }
        self.found.get(slot as usize).map(|(t, p)| (t, p.get()))
    }

    #[cold]
    #[inline(never)]
    fn first(&mut self, id: u32, find: impl FnOnce() -> Option<(T, Params)>) -> Option<(&T, &[u16])> {
        let slot = match find() {
            Some(f) => {
                self.found.push(f);
                (self.found.len() - 1) as u32
            }
            None => UNKNOWN,
        };
        self.by_name[id as usize] = slot;
        self.found.get(slot as usize).map(|(t, p)| (t, p.get()))
    }
}

/// Reads `src` into `compiled` as [`load_problem`](super::load_problem) does, or
/// `None` (see the module's documentation).
pub(super) fn load(compiled: &Compiled, src: &str) -> Option<Loaded> {
    let (raw, mut names) = read(src)?;
    let sig = compiled.signatures;
    // The domain the problem names is not checked, as the careful reader does not (the
    // IPC's partial-order Transport problems name `domain_htn`).
    raw.domain?;
    // The domain's constants, numbered like the problem's names (a constant of other
    // bytes than a name's, which the problem could only name in a way declined, is left
    // to the careful reader).
    let mut constants = Vec::with_capacity(sig.constants.len());
    for (c, _) in sig.constants {
        constants.push(c.bytes().all(|c| CLASS[c as usize] == NAME).then(|| names.intern(c))?);
    }
    let names = &names;
    let mut types = Types::new(sig);
    // Every name the problem may use: constants, then objects, each once.
    let mut declared = vec![false; names.len()];
    for &c in &constants {
        declared[c as usize] = true;
    }
    for &(o, ty) in &raw.objects {
        if std::mem::replace(&mut declared[o as usize], true) || !type_known(sig, names.name(ty)) {
            return None;
        }
    }
    let schema = compiled.domain.schema;
    let mut b = ProblemBuilder::new(schema).ok()?;
    // The problem's facts, and about two type facts per object.
    b.reserve_facts(raw.init.heads.len() + 2 * (sig.constants.len() + raw.objects.len()));
    b.reserve_objects(sig.constants.len() + raw.objects.len());
    let constants = constants.iter().zip(sig.constants).map(|(&n, (_, ty))| (n, *ty));
    let objects = raw.objects.iter().map(|&(n, ty)| (n, names.name(ty)));
    // Each name's symbol; each symbol's type; the type facts of each type, walked up
    // the hierarchy once.
    let mut fits = Fits { objects: vec![(Sym::NONE, u16::MAX); names.len()] };
    let mut chains: Vec<Option<Vec<PredId>>> = Vec::new();
    let mut name_buf = String::new();
    // Every object is of the schema's type `object` (`hddl_domain!` makes HDDL's types
    // predicates); objects of a type are declared together.
    let object = schema.type_named(OBJECT)?;
    let mut last: Option<(&str, u16)> = None;
    for (i, (id, ty)) in constants.chain(objects).enumerate() {
        let name = names.name(id);
        let sym = b.object(name, object).ok()?;
        let t = match last {
            Some((l, t)) if std::ptr::eq(l, ty) => t,
            _ => types.id(ty),
        };
        last = Some((ty, t));
        fits.objects[id as usize] = (sym, t);
        let fresh;
        let chain: &[PredId] = if t == u16::MAX {
            // Shared by the types beyond `u16`'s numbers: each one's own.
            fresh = type_chain(compiled, ty, &mut name_buf);
            &fresh
        } else {
            if chains.len() <= t as usize {
                chains.resize(t as usize + 1, None);
            }
            chains[t as usize].get_or_insert_with(|| type_chain(compiled, ty, &mut name_buf))
        };
        for &p in chain {
            b.fact(p, &[sym]).ok()?;
        }
        if i < sig.constants.len() {
            name_buf.clear();
            name_buf.push_str(CONST_PREDICATE);
            name_buf.push_str(name);
            if let Some(p) = schema.predicate_named(&name_buf) {
                b.fact(p, &[sym]).ok()?;
            }
        }
    }
    let mut preds: Lookups<PredId> = Lookups::new(names.len());
    let mut syms = Syms::default();
    for (name, args) in raw.init.iter() {
        let (p, params) = preds.get(name, || predicate(compiled, &mut types, names.name(name)))?;
        b.fact(*p, fits.check(&mut types, params, args, &mut syms)?).ok()?;
    }
    for ((name, args), &positive) in raw.goal.iter().zip(&raw.positive) {
        let (p, params) = preds.get(name, || predicate(compiled, &mut types, names.name(name)))?;
        b.goal(*p, fits.check(&mut types, params, args, &mut syms)?, positive).ok()?;
    }
    let mut defs: Lookups<&'static TaskDef> = Lookups::new(names.len());
    let mut tasks = Vec::with_capacity(raw.ids.len());
    for (name, args) in raw.tasks.iter() {
        let (def, params) = defs.get(name, || {
            let name = names.name(name);
            // Tasks before actions, as `HddlDomain::signature` looks them up.
            let (_, params) = sig.tasks.iter().find(|t| t.0 == name)?;
            Some((compiled.domain.task(name)?, Params::of(&mut types, params)?))
        })?;
        tasks.push(b.make_task(def, fits.check(&mut types, params, args, &mut syms)?).ok()?);
    }
    b.network(to_network(&order_of(tasks.len(), raw.ordered, &raw.pairs)?, &tasks)).ok()?;
    Some(Loaded { problem: b.build() })
}

/// The predicate called `name` and its parameters' types: its first declaration, as in
/// the careful reader.
fn predicate(compiled: &Compiled, types: &mut Types<'_>, name: &str) -> Option<(PredId, Params)> {
    let (_, params) = compiled.signatures.predicates.iter().find(|p| p.0 == name)?;
    let p = compiled.domain.schema.predicate_named(name)?;
    Some((p, Params::of(types, params)?))
}

/// The type predicates of an object of type `ty`: its own, its parent's, and so on up.
fn type_chain(compiled: &Compiled, mut ty: &str, name_buf: &mut String) -> Vec<PredId> {
    let (sig, schema) = (compiled.signatures, compiled.domain.schema);
    let mut out = Vec::new();
    for _ in 0..=sig.types.len() {
        name_buf.clear();
        name_buf.push_str(TYPE_PREDICATE);
        name_buf.push_str(ty);
        if let Some(p) = schema.predicate_named(name_buf) {
            out.push(p);
        }
        match sig.types.iter().find(|t| t.0 == ty) {
            Some(t) if ty != OBJECT => ty = t.1,
            _ => break,
        }
    }
    out
}

/// The order of `n` subtasks, [`order_tree`]'s: worked out at once for a list given in
/// order or a set with no order (what `order_tree` makes of them, without its closure of
/// `n` by `n`).
fn order_of(n: usize, ordered: bool, pairs: &[(usize, usize)]) -> Option<Order> {
    if pairs.is_empty() {
        return Some(match n {
            1 => Order::Task(0),
            _ if ordered || n == 0 => Order::Ordered((0..n).map(Order::Task).collect()),
            _ => Order::Unordered((0..n).map(Order::Task).collect()),
        });
    }
    // As the careful reader lists them: the chain of ordered subtasks first.
    let mut all: Vec<(usize, usize)> =
        if ordered { (1..n).map(|i| (i - 1, i)).collect() } else { Vec::new() };
    all.extend_from_slice(pairs);
    order_tree(n, &all)
}

/// Room for the arguments of an atom or a task.
struct Syms([Sym; 16]);

impl Default for Syms {
    fn default() -> Self {
        Self([Sym::NONE; 16])
    }
}

/// Checks a list of arguments, by the table of the objects.
struct Fits {
    /// Each name's symbol and type (`u16::MAX`, no type's, for a name that is no object).
    objects: Vec<(Sym, u16)>,
}

impl Fits {
    /// The symbols of `args`, if each is an object of its parameter's type.
    #[inline(always)]
    fn check<'s>(
        &self,
        types: &mut Types<'_>,
        params: &[u16],
        args: &[u32],
        syms: &'s mut Syms,
    ) -> Option<&'s [Sym]> {
        // No more than a schema's predicates and tasks have (more are refused).
        if params.len() != args.len() || args.len() > syms.0.len() {
            return None;
        }
        for ((&want, &a), slot) in params.iter().zip(args).zip(&mut syms.0) {
            let (sym, found) = *self.objects.get(a as usize)?;
            if found != want || found == u16::MAX {
                types.sub(found, want).then_some(())?;
            }
            *slot = sym;
        }
        Some(&syms.0[..args.len()])
    }
}

/// The type names seen, numbered, and which is below which, worked out when first asked.
struct Types<'a> {
    sig: &'a Signatures,
    ids: FxHashMap<&'a str, u16>,
    names: Vec<&'a str>,
    below: FxHashMap<(u16, u16), bool>,
}

impl<'a> Types<'a> {
    fn new(sig: &'a Signatures) -> Self {
        Self { sig, ids: FxHashMap::default(), names: Vec::new(), below: FxHashMap::default() }
    }

    fn id(&mut self, name: &'a str) -> u16 {
        if let Some(&i) = self.ids.get(name) {
            return i;
        }
        // More types than `u16` numbers: they share the last, and each question about
        // one of them is answered by its own walk below.
        let i = u16::try_from(self.names.len()).unwrap_or(u16::MAX);
        self.names.push(name);
        self.ids.insert(name, i);
        i
    }

    #[inline]
    fn sub(&mut self, ty: u16, ancestor: u16) -> bool {
        if ty == u16::MAX || ancestor == u16::MAX {
            return false;
        }
        if ty == ancestor {
            return true;
        }
        let (sig, names) = (self.sig, &self.names);
        *self
            .below
            .entry((ty, ancestor))
            .or_insert_with(|| is_subtype(sig, names[ty as usize], names[ancestor as usize]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn an_order_given_whole_is_order_trees() {
        for n in 0..7 {
            let chain: Vec<(usize, usize)> = (1..n).map(|i| (i - 1, i)).collect();
            assert_eq!(order_of(n, true, &[]), order_tree(n, &chain), "{n} ordered");
            assert_eq!(order_of(n, false, &[]), order_tree(n, &[]), "{n} unordered");
            if n >= 2 {
                let pairs = [(n - 1, 0)];
                assert_eq!(order_of(n, false, &pairs), order_tree(n, &pairs), "{n}");
                assert_eq!(order_of(n, true, &pairs), None, "{n}: a cycle");
            }
        }
    }
}

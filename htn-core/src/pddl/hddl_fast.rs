//! The quick way of reading an HDDL problem into a compiled domain: one pass over the
//! bytes, names borrowed from the text, the domain's signatures from the tables
//! `hddl_domain!` emits (its text is not parsed again). It reads the plain problems of
//! the IPC (ASCII, sections written once, conjunctions of atoms) and declines anything
//! else, and anything wrong, by returning `None`: [`load_problem`](super::hddl::load_problem)
//! then reads the problem the careful way, which says what is wrong and where. What it
//! accepts, the careful reader accepts too, into the same problem (the same objects,
//! facts and tasks in the same order).

use std::borrow::Cow;

use rustc_hash::FxHashMap;

use super::ast::OBJECT;
use super::hddl::{
    CONST_PREDICATE, Compiled, HDDL_REQUIREMENTS, Loaded, Signatures, TYPE_PREDICATE, order_tree, to_network,
};
use crate::problem::ProblemBuilder;
use crate::schema::PredId;
use crate::symbol::Sym;

/// Whether the careful reader refuses `head` or reads it as a formula, never as an atom.
fn not_atom(head: &str) -> bool {
    // A `match`: compiled to a test of the length, then of the bytes.
    matches!(
        head,
        "and"
            | "not"
            | "or"
            | "imply"
            | "exists"
            | "forall"
            | "when"
            | "="
            | "<"
            | ">"
            | "<="
            | ">="
            | "increase"
            | "decrease"
            | "either"
    )
}

#[derive(PartialEq)]
enum Tok<'a> {
    Open,
    Close,
    Name(&'a str),
    End,
}

struct Lex<'a> {
    s: &'a str,
    i: usize,
}

fn space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)
}

impl<'a> Lex<'a> {
    fn next(&mut self) -> Tok<'a> {
        let b = self.s.as_bytes();
        while let Some(&c) = b.get(self.i) {
            match c {
                b'(' => {
                    self.i += 1;
                    return Tok::Open;
                }
                b')' => {
                    self.i += 1;
                    return Tok::Close;
                }
                b';' => {
                    while b.get(self.i).is_some_and(|&c| c != b'\n') {
                        self.i += 1;
                    }
                }
                c if space(c) => self.i += 1,
                _ => {
                    let start = self.i;
                    while b.get(self.i).is_some_and(|&c| !space(c) && !matches!(c, b'(' | b')' | b';')) {
                        self.i += 1;
                    }
                    return Tok::Name(&self.s[start..self.i]);
                }
            }
        }
        Tok::End
    }

    /// A plain name: not a variable, keyword or `-`.
    fn name(&mut self) -> Option<&'a str> {
        match self.next() {
            Tok::Name(n) if plain(n) => Some(n),
            _ => None,
        }
    }

    fn close(&mut self) -> Option<()> {
        (self.next() == Tok::Close).then_some(())
    }

    fn open(&mut self) -> Option<()> {
        (self.next() == Tok::Open).then_some(())
    }

    /// The rest of an atom after its `(`: `pred args... )`, arguments appended to `args`.
    fn atom(&mut self, args: &mut Vec<&'a str>) -> Option<&'a str> {
        let head = self.name()?;
        if not_atom(head) {
            return None;
        }
        loop {
            match self.next() {
                Tok::Close => return Some(head),
                Tok::Name(n) if plain(n) => args.push(n),
                _ => return None,
            }
        }
    }
}

fn plain(n: &str) -> bool {
    // Bytes, not chars: the text is ASCII.
    !matches!(n.as_bytes(), [b'?' | b':', ..] | [b'-'])
}

/// Atoms read: (predicate or task, where its arguments start in the shared list).
struct Atoms<'a> {
    heads: Vec<(&'a str, usize)>,
    args: Vec<&'a str>,
}

impl<'a> Atoms<'a> {
    fn new() -> Self {
        Self { heads: Vec::new(), args: Vec::new() }
    }

    fn push(&mut self, lex: &mut Lex<'a>) -> Option<()> {
        let start = self.args.len();
        let head = lex.atom(&mut self.args)?;
        self.heads.push((head, start));
        Some(())
    }

    fn iter(&self) -> impl Iterator<Item = (&str, &[&'a str])> {
        self.heads.iter().enumerate().map(|(i, (h, start))| {
            let end = self.heads.get(i + 1).map_or(self.args.len(), |n| n.1);
            (*h, &self.args[*start..end])
        })
    }
}

/// A problem as read, names unresolved.
struct Raw<'a> {
    domain: Option<&'a str>,
    objects: Vec<(&'a str, &'a str)>,
    init: Atoms<'a>,
    goal: Atoms<'a>,
    positive: Vec<bool>,
    tasks: Atoms<'a>,
    ids: Vec<Option<&'a str>>,
    ordering: Vec<(usize, usize)>,
}

fn read(src: &str) -> Option<Raw<'_>> {
    if !src.is_ascii() || src.contains('"') {
        return None;
    }
    let mut lex = Lex { s: src, i: 0 };
    lex.open()?;
    (lex.next() == Tok::Name("define")).then_some(())?;
    lex.open()?;
    (lex.next() == Tok::Name("problem")).then_some(())?;
    lex.name()?;
    lex.close()?;
    // About what the IPC's problems hold per byte of text: grown at most once or twice.
    let mut init = Atoms::new();
    init.heads.reserve(src.len() / 48);
    init.args.reserve(src.len() / 16);
    let mut raw = Raw {
        domain: None,
        objects: Vec::new(),
        init,
        goal: Atoms::new(),
        positive: Vec::new(),
        tasks: Atoms::new(),
        ids: Vec::new(),
        ordering: Vec::new(),
    };
    let mut seen: Vec<&'_ str> = Vec::new();
    loop {
        match lex.next() {
            Tok::Close => break,
            Tok::Open => {}
            _ => return None,
        }
        let Tok::Name(key) = lex.next() else { return None };
        if seen.contains(&key) {
            return None;
        }
        match key {
            ":domain" => {
                raw.domain = Some(lex.name()?);
                lex.close()?;
            }
            ":requirements" => loop {
                match lex.next() {
                    Tok::Close => break,
                    Tok::Name(n) if HDDL_REQUIREMENTS.contains(&n) => {}
                    _ => return None,
                }
            },
            ":objects" => objects(&mut lex, &mut raw.objects)?,
            ":init" => loop {
                match lex.next() {
                    Tok::Close => break,
                    Tok::Open => raw.init.push(&mut lex)?,
                    _ => return None,
                }
            },
            ":goal" => {
                goal(&mut lex, &mut raw)?;
                lex.close()?;
            }
            ":htn" => htn(&mut lex, &mut raw)?,
            _ => return None,
        }
        seen.push(key);
    }
    (lex.next() == Tok::End && raw.domain.is_some()).then_some(raw)
}

fn objects<'a>(lex: &mut Lex<'a>, out: &mut Vec<(&'a str, &'a str)>) -> Option<()> {
    let mut pending = 0;
    loop {
        match lex.next() {
            Tok::Close => break,
            Tok::Name("-") => {
                if pending == 0 {
                    return None;
                }
                let ty = lex.name()?;
                let at = out.len() - pending;
                for o in &mut out[at..] {
                    o.1 = ty;
                }
                pending = 0;
            }
            Tok::Name(n) if plain(n) => {
                out.push((n, OBJECT));
                pending += 1;
            }
            _ => return None,
        }
    }
    Some(())
}

/// `(:goal` after its keyword: `(and literal ...)`, one literal or `()`.
fn goal<'a>(lex: &mut Lex<'a>, raw: &mut Raw<'a>) -> Option<()> {
    lex.open()?;
    let literal = |lex: &mut Lex<'a>, raw: &mut Raw<'a>, first: Tok<'a>| -> Option<()> {
        let positive = first != Tok::Name("not");
        if positive {
            let Tok::Name(head) = first else { return None };
            if not_atom(head) || !plain(head) {
                return None;
            }
            let start = raw.goal.args.len();
            loop {
                match lex.next() {
                    Tok::Close => break,
                    Tok::Name(n) if plain(n) => raw.goal.args.push(n),
                    _ => return None,
                }
            }
            raw.goal.heads.push((head, start));
        } else {
            lex.open()?;
            raw.goal.push(lex)?;
            lex.close()?;
        }
        raw.positive.push(positive);
        Some(())
    };
    conjunction(lex, |lex, first| {
        if first == Tok::Close || first == Tok::Name("and") {
            return None;
        }
        literal(lex, raw, first)
    })
}

/// After a formula's `(`: `)`, `and` with its parenthesised items, or one item. `item`
/// reads an item on from its first token (its `(` read) through its `)`.
fn conjunction<'a>(
    lex: &mut Lex<'a>,
    mut item: impl FnMut(&mut Lex<'a>, Tok<'a>) -> Option<()>,
) -> Option<()> {
    match lex.next() {
        Tok::Close => Some(()),
        Tok::Name("and") => loop {
            match lex.next() {
                Tok::Close => return Some(()),
                Tok::Open => {
                    let first = lex.next();
                    item(lex, first)?;
                }
                _ => return None,
            }
        },
        first => item(lex, first),
    }
}

/// `(:htn` after its keyword: `:parameters ()`, the subtasks, their `:ordering`.
fn htn<'a>(lex: &mut Lex<'a>, raw: &mut Raw<'a>) -> Option<()> {
    let mut ordered = None;
    let mut pairs: Vec<(&'a str, &'a str)> = Vec::new();
    let mut keys: Vec<&'a str> = Vec::new();
    loop {
        let key = match lex.next() {
            Tok::Close => break,
            Tok::Name(k) => k,
            _ => return None,
        };
        // A key given twice: the careful reader says what it makes of it.
        if keys.contains(&key) {
            return None;
        }
        match key {
            ":parameters" => {
                lex.open()?;
                lex.close()?;
            }
            ":ordered-subtasks" | ":ordered-tasks" | ":subtasks" | ":tasks" => {
                if ordered.is_some() {
                    return None;
                }
                ordered = Some(key.starts_with(":ordered"));
                subtasks(lex, raw)?;
            }
            ":ordering" => ordering(lex, &mut pairs)?,
            _ => return None,
        }
        keys.push(key);
    }
    let n = raw.ids.len();
    if ordered == Some(true) {
        raw.ordering.extend((1..n).map(|i| (i - 1, i)));
    }
    let index = |id: &str| raw.ids.iter().position(|i| *i == Some(id));
    for (a, b) in &pairs {
        let (a, b) = (index(a)?, index(b)?);
        raw.ordering.push((a, b));
    }
    for (i, id) in raw.ids.iter().enumerate() {
        if let Some(id) = id
            && raw.ids[..i].contains(&Some(id))
        {
            return None;
        }
    }
    Some(())
}

/// One subtask after its `(`: `id (task args))` or `task args)`.
fn subtask<'a>(lex: &mut Lex<'a>, raw: &mut Raw<'a>) -> Option<()> {
    let first = lex.name()?;
    if not_atom(first) {
        return None;
    }
    let start = raw.tasks.args.len();
    match lex.next() {
        Tok::Open => {
            let head = lex.atom(&mut raw.tasks.args)?;
            lex.close()?;
            raw.tasks.heads.push((head, start));
            raw.ids.push(Some(first));
        }
        tok => {
            let mut tok = tok;
            loop {
                match tok {
                    Tok::Close => break,
                    Tok::Name(n) if plain(n) => raw.tasks.args.push(n),
                    _ => return None,
                }
                tok = lex.next();
            }
            raw.tasks.heads.push((first, start));
            raw.ids.push(None);
        }
    }
    Some(())
}

fn subtasks<'a>(lex: &mut Lex<'a>, raw: &mut Raw<'a>) -> Option<()> {
    lex.open()?;
    match lex.next() {
        Tok::Close => Some(()),
        Tok::Name("and") => loop {
            match lex.next() {
                Tok::Close => return Some(()),
                Tok::Open => subtask(lex, raw)?,
                _ => return None,
            }
        },
        // One subtask, not in an `(and`: give the name back by reading it again.
        _ => None,
    }
}

fn ordering<'a>(lex: &mut Lex<'a>, out: &mut Vec<(&'a str, &'a str)>) -> Option<()> {
    lex.open()?;
    let pair = |lex: &mut Lex<'a>, out: &mut Vec<(&'a str, &'a str)>, op: Tok<'a>| -> Option<()> {
        let Tok::Name(op) = op else { return None };
        let (a, b) = (lex.name()?, lex.name()?);
        lex.close()?;
        match op {
            "<" => out.push((a, b)),
            ">" => out.push((b, a)),
            _ => return None,
        }
        Some(())
    };
    conjunction(lex, |lex, op| pair(lex, out, op))
}

/// Whether type `ty` is `ancestor` or below it (a walk bounded like the careful one).
fn is_subtype(sig: &Signatures, ty: &str, ancestor: &str) -> bool {
    if ancestor == OBJECT {
        return true;
    }
    let mut cur = ty;
    for _ in 0..=sig.types.len() {
        if cur == ancestor {
            return true;
        }
        match sig.types.iter().find(|t| t.0 == cur) {
            Some(t) => cur = t.1,
            None => return false,
        }
    }
    false
}

fn type_known(sig: &Signatures, ty: &str) -> bool {
    ty == OBJECT || sig.types.iter().any(|t| t.0 == ty || t.1 == ty)
}

/// Reads `src` into `compiled` as [`load_problem`](super::hddl::load_problem) does, or
/// `None` (see the module's documentation).
pub(super) fn load(compiled: &Compiled, src: &str) -> Option<Loaded> {
    // PDDL is case-insensitive: lowercased at once, so that every name is a slice.
    let text = if src.bytes().any(|c| c.is_ascii_uppercase()) {
        Cow::Owned(src.to_ascii_lowercase())
    } else {
        Cow::Borrowed(src)
    };
    let raw = read(&text)?;
    let sig = compiled.signatures;
    if raw.domain != Some(sig.name) {
        return None;
    }
    let mut types = Types::new(sig);
    // Every name the problem may use: constants, then objects, each once.
    let mut declared: FxHashMap<&str, ()> = FxHashMap::default();
    declared.reserve(sig.constants.len() + raw.objects.len());
    for (c, _) in sig.constants {
        declared.insert(c, ());
    }
    for (o, ty) in &raw.objects {
        if declared.insert(o, ()).is_some() || !type_known(sig, ty) {
            return None;
        }
    }
    let schema = compiled.domain.schema;
    // The first declaration counts, as in the careful reader.
    let mut preds: FxHashMap<&str, (PredId, Vec<u16>)> = FxHashMap::default();
    for &(name, params) in sig.predicates.iter().rev() {
        match schema.predicate_named(name) {
            Some(p) => preds.insert(name, (p, params.iter().map(|t| types.id(t)).collect())),
            None => preds.remove(name),
        };
    }
    let mut b = ProblemBuilder::new(schema).ok()?;
    // The problem's facts, and about two type facts per object.
    b.reserve_facts(raw.init.heads.len() + 2 * (sig.constants.len() + raw.objects.len()));
    let constants = sig.constants.iter().map(|(n, ty)| (*n, *ty));
    let objects = raw.objects.iter().map(|(n, ty)| (*n, *ty));
    // The type facts of each type, walked up the hierarchy once; each object's type.
    let mut chains: FxHashMap<&str, Vec<PredId>> = FxHashMap::default();
    let mut name_buf = String::new();
    let mut of_sym: Vec<u16> = Vec::with_capacity(sig.constants.len() + raw.objects.len());
    for (i, (name, ty)) in constants.chain(objects).enumerate() {
        let sym = b.object_named(name, OBJECT).ok()?;
        if of_sym.len() <= sym.index() {
            of_sym.resize(sym.index() + 1, u16::MAX);
        }
        of_sym[sym.index()] = types.id(ty);
        let chain = chains.entry(ty).or_insert_with(|| {
            let mut out = Vec::new();
            let mut ty = ty;
            for _ in 0..=sig.types.len() {
                name_buf.clear();
                name_buf.push_str(TYPE_PREDICATE);
                name_buf.push_str(ty);
                if let Some(p) = schema.predicate_named(&name_buf) {
                    out.push(p);
                }
                match sig.types.iter().find(|t| t.0 == ty) {
                    Some(t) if ty != OBJECT => ty = t.1,
                    _ => break,
                }
            }
            out
        });
        for &p in chain.iter() {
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
    let mut syms = Vec::new();
    let fits =
        |b: &ProblemBuilder, types: &mut Types<'_>, params: &[u16], args: &[&str], syms: &mut Vec<Sym>| {
            fits(b, types, &of_sym, params, args, syms)
        };
    for (name, args) in raw.init.iter() {
        let (p, params) = preds.get(name)?;
        fits(&b, &mut types, params, args, &mut syms)?;
        b.fact(*p, &syms).ok()?;
    }
    for ((name, args), &positive) in raw.goal.iter().zip(&raw.positive) {
        let (p, params) = preds.get(name)?;
        fits(&b, &mut types, params, args, &mut syms)?;
        b.goal(*p, &syms, positive).ok()?;
    }
    let mut tasks = Vec::with_capacity(raw.ids.len());
    for (name, args) in raw.tasks.iter() {
        // Tasks before actions, as `HddlDomain::signature` looks them up.
        let (_, params) = sig.tasks.iter().find(|t| t.0 == name)?;
        let params: Vec<u16> = params.iter().map(|t| types.id(t)).collect();
        fits(&b, &mut types, &params, args, &mut syms)?;
        let def = compiled.domain.task(name)?;
        tasks.push(b.make_task(def, &syms).ok()?);
    }
    let order = order_tree(tasks.len(), &raw.ordering)?;
    b.network(to_network(&order, &tasks)).ok()?;
    Some(Loaded { problem: b.build() })
}

/// The symbols of `args` into `syms`, if each is an object of its parameter's type.
fn fits(
    b: &ProblemBuilder,
    types: &mut Types<'_>,
    of_sym: &[u16],
    params: &[u16],
    args: &[&str],
    syms: &mut Vec<Sym>,
) -> Option<()> {
    if params.len() != args.len() {
        return None;
    }
    syms.clear();
    for (&want, a) in params.iter().zip(args) {
        let sym = b.sym(a).ok()?;
        let found = *of_sym.get(sym.index())?;
        types.sub(found, want).then_some(())?;
        syms.push(sym);
    }
    Some(())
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

//! A problem's sections read into numbers: objects, `:init`, `:goal`, `:htn`.

use super::super::HDDL_REQUIREMENTS;

use super::keywords::{
    AFTER, AND, BEFORE, CONSTRAINTS, DEFINE, DOMAIN, GOAL, HTN, INIT, MINUS, NOT, OBJECT_TYPE, OBJECTS,
    ORDERED_SUBTASKS, ORDERED_TASKS, ORDERING, PARAMETERS, PROBLEM, REQUIREMENTS, SUBTASKS, TASKS, not_atom,
};
use super::lex::{Atoms, Lex, Tok};
use super::names::Names;

/// A problem as read, names as numbers.
pub(super) struct Raw {
    pub(super) domain: Option<u32>,
    pub(super) objects: Vec<(u32, u32)>,
    pub(super) init: Atoms,
    pub(super) goal: Atoms,
    pub(super) positive: Vec<bool>,
    pub(super) tasks: Atoms,
    pub(super) ids: Vec<Option<u32>>,
    /// The subtasks were `:ordered-subtasks` (or `-tasks`).
    pub(super) ordered: bool,
    /// The pairs of `:ordering`, as subtask positions.
    pub(super) pairs: Vec<(usize, usize)>,
}

pub(super) fn read(src: &str) -> Option<(Raw, Names)> {
    // Offsets into the names' table are 32 bits (the text's names and the domain's
    // constants).
    if src.len() > u32::MAX as usize / 2 {
        return None;
    }
    let mut lex = Lex::new(src);
    lex.open()?;
    (lex.next() == Tok::Name(DEFINE)).then_some(())?;
    lex.open()?;
    (lex.next() == Tok::Name(PROBLEM)).then_some(())?;
    lex.name()?;
    lex.close()?;
    // About what the IPC's problems hold per byte of text: grown at most once or twice.
    let mut init = Atoms::new();
    init.heads.reserve(src.len() / 32);
    init.args.reserve(src.len() / 10);
    let mut raw = Raw {
        domain: None,
        objects: Vec::new(),
        init,
        goal: Atoms::new(),
        positive: Vec::new(),
        tasks: Atoms::new(),
        ids: Vec::new(),
        ordered: false,
        pairs: Vec::new(),
    };
    let mut seen: Vec<u32> = Vec::new();
    loop {
        match lex.next() {
            Tok::Close => break,
            Tok::Open => {}
            _ => return None,
        }
        let key = lex.next().any_name()?;
        if seen.contains(&key) {
            return None;
        }
        match key {
            DOMAIN => {
                raw.domain = Some(lex.name()?);
                lex.close()?;
            }
            REQUIREMENTS => loop {
                match lex.next() {
                    Tok::Close => break,
                    tok if tok.any_name().is_some_and(|n| HDDL_REQUIREMENTS.contains(&lex.names.name(n))) => {
                    }
                    _ => return None,
                }
            },
            OBJECTS => objects(&mut lex, &mut raw.objects)?,
            INIT => lex.atoms(&mut raw.init)?,
            GOAL => {
                goal(&mut lex, &mut raw)?;
                lex.close()?;
            }
            HTN => htn(&mut lex, &mut raw)?,
            _ => return None,
        }
        seen.push(key);
    }
    (lex.next() == Tok::End && raw.domain.is_some()).then_some((raw, lex.names))
}

pub(super) fn objects(lex: &mut Lex<'_>, out: &mut Vec<(u32, u32)>) -> Option<()> {
    let mut pending = 0;
    loop {
        match lex.next() {
            Tok::Close => break,
            Tok::Key(MINUS) => {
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
            Tok::Name(n) => {
                out.push((n, OBJECT_TYPE));
                pending += 1;
            }
            _ => return None,
        }
    }
    Some(())
}

/// `(:goal` after its keyword: `(and literal ...)`, one literal or `()`.
pub(super) fn goal(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    lex.open()?;
    let literal = |lex: &mut Lex<'_>, raw: &mut Raw, first: Tok| -> Option<()> {
        let positive = first != Tok::Name(NOT);
        if positive {
            let Tok::Name(head) = first else { return None };
            if not_atom(head) {
                return None;
            }
            let start = raw.goal.args.len() as u32;
            loop {
                match lex.next() {
                    Tok::Close => break,
                    Tok::Name(n) => raw.goal.args.push(n),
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
        if first == Tok::Close || first == Tok::Name(AND) {
            return None;
        }
        literal(lex, raw, first)
    })
}

/// After a formula's `(`: `)`, `and` with its parenthesised items, or one item. `item`
/// reads an item on from its first token (its `(` read) through its `)`.
pub(super) fn conjunction<'a>(
    lex: &mut Lex<'a>,
    mut item: impl FnMut(&mut Lex<'a>, Tok) -> Option<()>,
) -> Option<()> {
    match lex.next() {
        Tok::Close => Some(()),
        Tok::Name(AND) => loop {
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
pub(super) fn htn(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    let mut ordered = None;
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    let mut keys: Vec<u32> = Vec::new();
    loop {
        let key = match lex.next() {
            Tok::Close => break,
            tok => tok.any_name()?,
        };
        // A key given twice: the careful reader says what it makes of it.
        if keys.contains(&key) {
            return None;
        }
        match key {
            PARAMETERS => {
                lex.open()?;
                lex.close()?;
            }
            ORDERED_SUBTASKS | ORDERED_TASKS | SUBTASKS | TASKS => {
                if ordered.is_some() {
                    return None;
                }
                ordered = Some(key == ORDERED_SUBTASKS || key == ORDERED_TASKS);
                subtasks(lex, raw)?;
            }
            ORDERING => ordering(lex, &mut pairs)?,
            // None at all, `()` or `(and)`, as in 20 of the IPC's problems; the careful
            // reader refuses any constraint.
            CONSTRAINTS => {
                lex.open()?;
                match lex.next() {
                    Tok::Close => {}
                    Tok::Name(AND) => lex.close()?,
                    _ => return None,
                }
            }
            _ => return None,
        }
        keys.push(key);
    }
    raw.ordered = ordered == Some(true);
    // Each id's subtask, by the id's number; an id given twice is declined.
    let mut at = vec![usize::MAX; lex.names.len()];
    for (i, id) in raw.ids.iter().enumerate() {
        if let Some(id) = *id {
            let slot = &mut at[id as usize];
            if *slot != usize::MAX {
                return None;
            }
            *slot = i;
        }
    }
    let index = |id: u32| at.get(id as usize).copied().filter(|&i| i != usize::MAX);
    for &(a, b) in &pairs {
        let (a, b) = (index(a)?, index(b)?);
        raw.pairs.push((a, b));
    }
    Some(())
}

/// One subtask after its `(`: `id (task args))` or `task args)`.
pub(super) fn subtask(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    let first = lex.name()?;
    if not_atom(first) {
        return None;
    }
    let start = raw.tasks.args.len() as u32;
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
                    Tok::Name(n) => raw.tasks.args.push(n),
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

pub(super) fn subtasks(lex: &mut Lex<'_>, raw: &mut Raw) -> Option<()> {
    lex.open()?;
    match lex.next() {
        Tok::Close => Some(()),
        Tok::Name(AND) => loop {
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

pub(super) fn ordering(lex: &mut Lex<'_>, out: &mut Vec<(u32, u32)>) -> Option<()> {
    lex.open()?;
    let pair = |lex: &mut Lex<'_>, out: &mut Vec<(u32, u32)>, op: Tok| -> Option<()> {
        let Tok::Name(op) = op else { return None };
        let (a, b) = (lex.name()?, lex.name()?);
        lex.close()?;
        match op {
            BEFORE => out.push((a, b)),
            AFTER => out.push((b, a)),
            _ => return None,
        }
        Some(())
    };
    conjunction(lex, |lex, op| pair(lex, out, op))
}

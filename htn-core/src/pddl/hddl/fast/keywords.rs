//! The names the quick reader looks for, numbered before the text's.

use htn_lang::pddl::OBJECT;
use htn_lang::pddl::UNSUPPORTED_FORMULAS;

/// The names the reader looks for, interned before the text so that each one's number
/// is its position here. First the heads that the careful reader refuses as an atom
/// ([`UNSUPPORTED_FORMULAS`], the same list) or reads as a formula (see [`not_atom`]).
pub(super) const KEYWORDS: [&str; UNSUPPORTED_FORMULAS.len() + FORMULAS.len() + WORDS.len()] =
    concat_words([UNSUPPORTED_FORMULAS, &FORMULAS, &WORDS]);

/// The heads the careful reader reads as formulas, which are no atoms either.
pub(super) const FORMULAS: [&str; 3] = ["and", "not", "either"];

/// The other names the reader looks for: sections, keys, the root type.
pub(super) const WORDS: [&str; 17] = [
    "define",
    "problem",
    ":domain",
    ":requirements",
    ":objects",
    ":init",
    ":goal",
    ":htn",
    "-",
    ":parameters",
    ":ordered-subtasks",
    ":ordered-tasks",
    ":subtasks",
    ":tasks",
    ":ordering",
    ":constraints",
    OBJECT,
];

/// `parts`, one after the other (`N` names in all: a compile error otherwise).
pub(super) const fn concat_words<const N: usize>(parts: [&[&'static str]; 3]) -> [&'static str; N] {
    let mut out = [""; N];
    let (mut n, mut p) = (0, 0);
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            out[n] = parts[p][i];
            n += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(n == N, "the keyword count");
    out
}

/// The heads below this number are [`not_atom`].
pub(super) const NOT_ATOMS: u32 = kw("define");

/// The number of keyword `name` (a compile error if it is none).
pub(super) const fn kw(name: &str) -> u32 {
    let mut i = 0;
    while i < KEYWORDS.len() {
        let k = KEYWORDS[i].as_bytes();
        let n = name.as_bytes();
        if k.len() == n.len() {
            let mut j = 0;
            while j < k.len() && k[j] == n[j] {
                j += 1;
            }
            if j == k.len() {
                return i as u32;
            }
        }
        i += 1;
    }
    panic!("not a keyword")
}

pub(super) const AND: u32 = kw("and");
pub(super) const NOT: u32 = kw("not");
pub(super) const BEFORE: u32 = kw("<");
pub(super) const AFTER: u32 = kw(">");
pub(super) const DEFINE: u32 = kw("define");
pub(super) const PROBLEM: u32 = kw("problem");
pub(super) const DOMAIN: u32 = kw(":domain");
pub(super) const REQUIREMENTS: u32 = kw(":requirements");
pub(super) const OBJECTS: u32 = kw(":objects");
pub(super) const INIT: u32 = kw(":init");
pub(super) const GOAL: u32 = kw(":goal");
pub(super) const HTN: u32 = kw(":htn");
pub(super) const MINUS: u32 = kw("-");
pub(super) const PARAMETERS: u32 = kw(":parameters");
pub(super) const ORDERED_SUBTASKS: u32 = kw(":ordered-subtasks");
pub(super) const ORDERED_TASKS: u32 = kw(":ordered-tasks");
pub(super) const SUBTASKS: u32 = kw(":subtasks");
pub(super) const TASKS: u32 = kw(":tasks");
pub(super) const ORDERING: u32 = kw(":ordering");
pub(super) const CONSTRAINTS: u32 = kw(":constraints");
pub(super) const OBJECT_TYPE: u32 = kw(OBJECT);

/// Whether the careful reader refuses head `name` or reads it as a formula, never as an atom.
pub(super) fn not_atom(name: u32) -> bool {
    name < NOT_ATOMS
}

//! Writing a plan in the IPC 2020 HTN format.

use crate::plan::{Plan, TreeChild};
use crate::symbol::Sym;

/// The plan in the IPC 2020 HTN format that `pandaPIparser -V` verifies: `==>`, one
/// `id action args` line per step (ids are step indices), `root ids`, one
/// `id task args -> method child-ids` line per decomposition, `<==`. Needs the plan's
/// decomposition tree ([`PlanOutput::record_tree`](crate::PlanOutput::record_tree)).
pub fn write_plan<P>(plan: &Plan<P>, objects: &crate::Objects) -> String {
    write_named(plan, &|s| objects.name(s))
}

/// [`write_plan`] with every object named as `sources` (the domain's text, for its
/// constants, and the problem's) first spell it: the readers lowercase names, and
/// validators compare object names case-sensitively (`Block1` in the problem is
/// `Block1` in the plan). A name the sources do not spell otherwise is written as read.
pub fn write_plan_as_written<P>(plan: &Plan<P>, objects: &crate::Objects, sources: &[&str]) -> String {
    let spelled = spellings(objects, sources);
    write_named(plan, &|s| spelled.get(s.index()).and_then(|n| n.as_deref()).unwrap_or(objects.name(s)))
}

/// The first spelling with a capital of each object's name in `sources`, by object.
/// Only the words around capitals are looked at (most files have few or none): blocks
/// of [`BLOCK`] bytes without one are passed over by a test the compiler vectorises, so
/// that a file in lowercase costs a fraction of an instruction per byte.
fn spellings(objects: &crate::Objects, sources: &[&str]) -> Vec<Option<String>> {
    let mut out: Vec<Option<String>> = vec![None; objects.len()];
    let is_end = |c: &u8| c.is_ascii_whitespace() || matches!(c, b'(' | b')' | b';');
    // No early exit: a reduction over the whole block, which vectorises.
    let has_capital = |s: &[u8]| s.iter().fold(false, |any, c| any | c.is_ascii_uppercase());
    for src in sources {
        let b = src.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let block = &b[i..(i + BLOCK).min(b.len())];
            let Some(k) = has_capital(block).then(|| block.iter().position(u8::is_ascii_uppercase)).flatten()
            else {
                i += block.len();
                continue;
            };
            let at = i + k;
            let start = b[..at].iter().rposition(is_end).map_or(0, |p| p + 1);
            let end = b[at..].iter().position(is_end).map_or(b.len(), |p| at + p);
            i = end;
            let line = b[..start].iter().rposition(|&c| c == b'\n').map_or(0, |p| p + 1);
            if b[line..start].contains(&b';') {
                // A comment: on to the next line.
                i = b[end..].iter().position(|&c| c == b'\n').map_or(b.len(), |p| end + p);
                continue;
            }
            // Both ends are ASCII delimiters (or the text's ends): char boundaries.
            let word = &src[start..end];
            if let Some(sym) = objects.get(&word.to_ascii_lowercase())
                && let Some(slot @ None) = out.get_mut(sym.index())
            {
                *slot = Some(word.to_owned());
            }
        }
    }
    out
}

/// The bytes [`spellings`] tests at once for a capital.
const BLOCK: usize = 256;

fn write_named<'o, P>(plan: &Plan<P>, name: &dyn Fn(Sym) -> &'o str) -> String {
    // About a line of 40 bytes per step and per decomposition.
    let mut out = String::with_capacity(64 + 80 * plan.steps.len());
    let mut digits = itoa::Buffer::new();
    out.push_str("==>\n");
    for (i, s) in plan.steps.iter().enumerate() {
        out.push_str(digits.format(i));
        out.push(' ');
        out.push_str(s.name);
        push_args(&mut out, &s.args, name);
        out.push('\n');
    }
    let mut numbering = Numbering {
        next: plan.steps.len(),
        text: String::with_capacity(80 * plan.steps.len()),
        lines: Vec::new(),
        ids: Vec::new(),
        digits,
    };
    let roots: Vec<usize> = plan.tree.iter().map(|c| numbering.number(c, name)).collect();
    out.push_str("root");
    for r in roots {
        out.push(' ');
        out.push_str(numbering.digits.format(r));
    }
    out.push('\n');
    for range in numbering.lines {
        out.push_str(&numbering.text[range]);
    }
    out.push_str("<==\n");
    out
}

fn push_args<'o>(out: &mut String, args: &[Sym], name: &dyn Fn(Sym) -> &'o str) {
    for a in args {
        out.push(' ');
        out.push_str(name(*a));
    }
}

/// The decomposition lines of a plan being written: their text, one buffer, and where
/// each line is in it, by id (a line is written after its children, listed before them).
struct Numbering {
    next: usize,
    text: String,
    lines: Vec<std::ops::Range<usize>>,
    /// Children's ids, a stack shared by the nodes being numbered.
    ids: Vec<usize>,
    /// Writes ids (a plan has thousands; `write!` would cost several times as much).
    digits: itoa::Buffer,
}

impl Numbering {
    /// The id of `c`; compound nodes get the next free id and their line (children
    /// numbered after it, so that ids follow the tree). Recursion is as deep as the
    /// decomposition.
    fn number<'o>(&mut self, c: &TreeChild, name: &dyn Fn(Sym) -> &'o str) -> usize {
        match c {
            TreeChild::Step(i) => *i,
            TreeChild::Node(n) => {
                let id = self.next;
                self.next += 1;
                let slot = self.lines.len();
                self.lines.push(0..0);
                let base = self.ids.len();
                for c in &n.children {
                    let child = self.number(c, name);
                    self.ids.push(child);
                }
                let start = self.text.len();
                self.text.push_str(self.digits.format(id));
                self.text.push(' ');
                self.text.push_str(n.task.def.name);
                push_args(&mut self.text, &n.task.args, name);
                self.text.push_str(" -> ");
                self.text.push_str(n.decomposition);
                for c in self.ids.drain(base..) {
                    self.text.push(' ');
                    self.text.push_str(self.digits.format(c));
                }
                self.text.push('\n');
                self.lines[slot] = start..self.text.len();
                id
            }
        }
    }
}

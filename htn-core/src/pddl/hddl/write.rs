//! Writing a plan in the IPC 2020 HTN format.

use crate::plan::{Plan, TreeChild};
use crate::symbol::Sym;

/// The plan in the IPC 2020 HTN format that `pandaPIparser -V` verifies: `==>`, one
/// `id action args` line per step (ids are step indices), `root ids`, one
/// `id task args -> method child-ids` line per decomposition, `<==`. Needs the plan's
/// decomposition tree ([`PlanOutput::record_tree`](crate::PlanOutput::record_tree)).
pub fn write_plan<P>(plan: &Plan<P>, objects: &crate::Objects) -> String {
    // About a line of 40 bytes per step and per decomposition.
    let mut out = String::with_capacity(64 + 80 * plan.steps.len());
    let mut digits = itoa::Buffer::new();
    out.push_str("==>\n");
    for (i, s) in plan.steps.iter().enumerate() {
        out.push_str(digits.format(i));
        out.push(' ');
        out.push_str(s.name);
        push_args(&mut out, &s.args, objects);
        out.push('\n');
    }
    let mut numbering = Numbering {
        next: plan.steps.len(),
        text: String::with_capacity(80 * plan.steps.len()),
        lines: Vec::new(),
        ids: Vec::new(),
        digits,
    };
    let roots: Vec<usize> = plan.tree.iter().map(|c| numbering.number(c, objects)).collect();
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

fn push_args(out: &mut String, args: &[Sym], objects: &crate::Objects) {
    for a in args {
        out.push(' ');
        out.push_str(objects.name(*a));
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
    fn number(&mut self, c: &TreeChild, objects: &crate::Objects) -> usize {
        match c {
            TreeChild::Step(i) => *i,
            TreeChild::Node(n) => {
                let id = self.next;
                self.next += 1;
                let slot = self.lines.len();
                self.lines.push(0..0);
                let base = self.ids.len();
                for c in &n.children {
                    let child = self.number(c, objects);
                    self.ids.push(child);
                }
                let start = self.text.len();
                self.text.push_str(self.digits.format(id));
                self.text.push(' ');
                self.text.push_str(n.task.def.name);
                push_args(&mut self.text, &n.task.args, objects);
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

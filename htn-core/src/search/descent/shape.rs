//! The first task of a decomposition as a function of its binding, learned once per
//! decomposition from its subtask function.

use std::cell::RefCell;
use std::rc::Rc;

use rustc_hash::FxHashMap;

use super::memo::{Compound, INLINE, Key};
use crate::network::{Network, NetworkBuilder};
use crate::symbol::Sym;
use crate::task::{DecompositionDef, MethodDef, Task, TaskDef};

/// What goes first in a network.
pub(super) enum Lead<'a> {
    /// Nothing (an empty network).
    Nothing,
    /// This task, alone.
    Task(&'a Task),
    /// Several unordered tasks may: nothing is estimated.
    Several,
}

pub(super) fn lead(network: &Network) -> Lead<'_> {
    match network {
        Network::Task(t) => Lead::Task(t),
        Network::Ordered(children) => {
            children.iter().map(lead).find(|l| !matches!(l, Lead::Nothing)).unwrap_or(Lead::Nothing)
        }
        Network::Unordered(children) => {
            let mut leads = children.iter().map(lead).filter(|l| !matches!(l, Lead::Nothing));
            match (leads.next(), leads.next()) {
                (Some(only), None) => only,
                (None, _) => Lead::Nothing,
                (Some(_), Some(_)) => Lead::Several,
            }
        }
    }
}

/// The first task of a decomposition as a function of its binding, learned once per
/// decomposition from its subtask function, so that ordering the alternatives does not
/// build (and drop) each one's whole network.
pub(super) enum Shape {
    /// No single first task (an empty network, or several unordered tasks).
    Nothing,
    /// This task; each argument is a binding slot or a fixed symbol.
    Task(&'static TaskDef, Vec<Slot>),
    /// Not a plain function of the binding: the network is built each time.
    Opaque,
}

/// Where an argument of a learned first task comes from.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Slot {
    /// The binding's value at this index.
    Binding(usize),
    /// This symbol, whatever the binding.
    Fixed(Sym),
}

thread_local! {
    /// The learned shapes of each method's decompositions, by the address of the
    /// (static) method.
    static LEADS: RefCell<Leads> = RefCell::new(Leads::default());
}

/// The shapes of the decompositions of `m`, learned on first sight.
pub(super) fn shapes(m: &MethodDef) -> Rc<[Shape]> {
    let key = std::ptr::from_ref(m) as usize;
    LEADS.with_borrow_mut(|leads| {
        if let Some((last, shapes)) = &leads.last
            && *last == key
        {
            return shapes.clone();
        }
        let shapes =
            leads.by_method.entry(key).or_insert_with(|| m.decompositions.iter().map(learn).collect());
        leads.last = Some((key, shapes.clone()));
        shapes.clone()
    })
}

/// The learned shapes, by the address of their (static) method; the last asked for
/// first (a method is often asked for again at once).
#[derive(Default)]
struct Leads {
    last: Option<(usize, Rc<[Shape]>)>,
    by_method: FxHashMap<usize, Rc<[Shape]>>,
}

/// Two sets of stand-in symbols, far above any real object's index (never `Sym::NONE`).
const PROBES: [u32; 2] = [u32::MAX - (1 << 20), u32::MAX - (2 << 20)];

/// The shape of `d`'s first task. The subtask functions `method!` generates replay the
/// binding and copy its values into the subtasks' arguments, so calling one on stand-in
/// symbols shows which slot each argument comes from; it is called on two sets of
/// stand-ins, and a shape they disagree on (a hand-written function that looks at the
/// values) is left [`Shape::Opaque`].
fn learn(d: &DecompositionDef) -> Shape {
    let shape = |base: u32| -> Option<Shape> {
        // Far fewer variables than stand-ins (1 << 20 apart); beyond that, opaque.
        let count = u32::try_from(d.variables).ok().filter(|&n| n < 1 << 20)?;
        let row: Vec<Sym> = (0..count).map(|i| Sym(base + i)).collect();
        let mut builder = NetworkBuilder::new();
        (d.subtasks)(&row, &mut builder);
        Some(match lead(&builder.take()) {
            Lead::Nothing | Lead::Several => Shape::Nothing,
            Lead::Task(t) => {
                let slots = t
                    .args
                    .iter()
                    .map(|s| match s.0.checked_sub(base) {
                        Some(i) if (i as usize) < d.variables => Slot::Binding(i as usize),
                        _ => Slot::Fixed(*s),
                    })
                    .collect();
                Shape::Task(t.def, slots)
            }
        })
    };
    match (shape(PROBES[0]), shape(PROBES[1])) {
        (Some(Shape::Nothing), Some(Shape::Nothing)) => Shape::Nothing,
        (Some(Shape::Task(a, x)), Some(Shape::Task(b, y))) if std::ptr::eq(a, b) && x == y => {
            Shape::Task(a, x)
        }
        _ => Shape::Opaque,
    }
}

/// The first task of shape `def(slots)` under `binding`.
#[inline]
pub(super) fn instantiate(def: &'static TaskDef, slots: &[Slot], binding: &[Sym]) -> Compound {
    let arg = |s: &Slot| match *s {
        Slot::Binding(i) => binding.get(i).copied().unwrap_or(Sym::NONE),
        Slot::Fixed(sym) => sym,
    };
    if slots.len() <= INLINE {
        let mut key = Key { def, len: slots.len(), args: [Sym::NONE; INLINE] };
        for (a, s) in key.args.iter_mut().zip(slots) {
            *a = arg(s);
        }
        return Compound::Inline(key);
    }
    Compound::Long(Task { def, args: slots.iter().map(arg).collect() })
}

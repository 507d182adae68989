//! The memo of descents: each compound task met as a first task in one state, by a
//! plain-value key, shared by the nodes of that state.

use std::cell::RefCell;
use std::collections::hash_map::Entry;
use std::hash::{Hash, Hasher};

use rustc_hash::FxHashMap;

use super::NEVER;
use crate::symbol::Sym;
use crate::task::{Args, Task, TaskDef};

/// The descent of each compound task seen in one state, shared by the nodes of that
/// state (a decomposition's child inherits it; a step's child starts afresh).
#[derive(Default)]
pub(super) struct Descents {
    /// By task: its index in `value`.
    pub(super) known: FxHashMap<Key, u32>,
    /// The same, for tasks of more arguments than a [`Key`] holds (boxed: few memos
    /// have any, and a deep search keeps hundreds of memos).
    long: Option<Box<FxHashMap<(usize, Args), u32>>>,
    /// Each task's descent, in the order seen.
    pub(super) value: Vec<u32>,
}

/// The tasks a memo first has room for.
const FIRST: usize = 14;

/// The arguments a [`Key`] holds.
pub(super) const INLINE: usize = 6;

/// A task as the memo knows it: its definition and its arguments, inline (a plain
/// value: hashed and compared without following a pointer).
#[derive(Clone, Copy)]
pub(super) struct Key {
    pub(super) def: &'static TaskDef,
    pub(super) len: usize,
    /// The arguments, then [`Sym::NONE`].
    pub(super) args: [Sym; INLINE],
}

impl Key {
    pub(super) fn new(def: &'static TaskDef, args: &[Sym]) -> Option<Self> {
        let mut key = Key { def, len: args.len(), args: [Sym::NONE; INLINE] };
        key.args.get_mut(..args.len())?.copy_from_slice(args);
        Some(key)
    }

    pub(super) fn args(&self) -> &[Sym] {
        &self.args[..self.len.min(INLINE)]
    }
}

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.def, other.def) && self.len == other.len && self.args == other.args
    }
}

impl Eq for Key {}

impl Hash for Key {
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_usize(std::ptr::from_ref(self.def) as usize ^ (self.len << 56));
        for pair in self.args.chunks_exact(2) {
            state.write_u64(u64::from(pair[0].0) | (u64::from(pair[1].0) << 32));
        }
    }
}

/// A compound task met as a first task.
pub(super) enum Compound {
    /// One of at most [`INLINE`] arguments (nearly all).
    Inline(Key),
    /// One of more.
    Long(Task),
}

impl Compound {
    pub(super) fn of(task: Task) -> Self {
        match Key::new(task.def, &task.args) {
            Some(key) => Compound::Inline(key),
            None => Compound::Long(task),
        }
    }

    pub(super) fn task(&self) -> Task {
        match self {
            Compound::Inline(key) => Task::new(key.def, key.args()),
            Compound::Long(task) => task.clone(),
        }
    }
}

/// Where a task stands in the memo.
pub(super) enum Seen {
    /// At this index of `value` (settled if below the exploration's start).
    At(usize),
    /// Just added, at this index.
    New(usize),
    /// Not there, and not added (no room).
    Absent,
}

impl Descents {
    /// Where `task` stands; added (with descent [`NEVER`]) if new and `room`.
    pub(super) fn see(&mut self, task: &Compound, room: bool) -> Seen {
        let next = self.value.len();
        if next == 0 {
            // Room at once for a few explorations, rather than growing through the
            // smallest tables.
            self.known.reserve(FIRST);
            self.value.reserve(FIRST);
        }
        let found = match task {
            Compound::Inline(key) => match self.known.entry(*key) {
                Entry::Occupied(e) => Some(*e.get()),
                Entry::Vacant(e) => {
                    if room {
                        e.insert(next as u32);
                    }
                    None
                }
            },
            Compound::Long(task) => {
                let long = self.long.get_or_insert_with(Box::default);
                match long.entry((std::ptr::from_ref(task.def) as usize, Args::from_slice(&task.args))) {
                    Entry::Occupied(e) => Some(*e.get()),
                    Entry::Vacant(e) => {
                        if room {
                            e.insert(next as u32);
                        }
                        None
                    }
                }
            }
        };
        match found {
            Some(i) => Seen::At(i as usize),
            None if room => {
                self.value.push(NEVER);
                Seen::New(next)
            }
            None => Seen::Absent,
        }
    }
}

/// A node's memo, by its index in [`Memos`]: shared along a chain of decompositions.
pub(in crate::search) type MemoId = u32;

/// The memos of the nodes on the search's stack, in the order made.
///
/// A node's memo is made when it first loads a compound task, by the node on top of the
/// stack, and shared by the decompositions above it; so the memos of the nodes above a
/// node come after its own, and popping the node that made one forgets it with those
/// after it ([`Memos::release`]). An empty memo allocates nothing.
#[derive(Default)]
pub(in crate::search) struct Memos(pub(super) Vec<RefCell<Descents>>);

impl Memos {
    /// A new, empty memo.
    pub(in crate::search) fn open(&mut self) -> MemoId {
        self.0.push(RefCell::default());
        (self.0.len() - 1) as u32
    }

    /// Forgets memo `memo` and those made after it.
    pub(in crate::search) fn release(&mut self, memo: MemoId) {
        self.0.truncate(memo as usize);
    }
}

//! Plans in time: per-fact and per-robot timelines (SHOP2's multi-timeline
//! preprocessing, at the grain of facts).
//!
//! The search orders steps totally; the timelines say when each may run. Every fact and
//! fluent has two clocks: when it was last *changed* (the end of the last step that
//! added, deleted or assigned it) and until when it is *read* (the latest end of the
//! steps whose precondition relies on it). Every robot has one clock: it does one thing
//! at a time. A step starts at the latest of
//!
//! - its robot's clock,
//! - the change clocks of what it reads and of what it changes (a fact is not relied on,
//!   nor changed, before the step that made it so is done),
//! - the read clocks of what it changes (a fact is not changed under a step that relies
//!   on it),
//!
//! and ends its duration later (its motions' plus the operator's own). It then advances
//! the clocks of its robot, of what it changes and of what it reads. So steps of
//! different robots that touch different facts overlap; a shared thing (a lander's
//! channel that a communication takes and gives back, a charging station) serialises the
//! steps that change it, and nothing else waits. Conditions are taken to hold over the
//! whole step and effects to happen at its end, which is safe for effects at its start as
//! well.
//!
//! Reads are recorded by replaying a binding's precondition (`OperatorDef::reads`); an
//! operator without that record (hand-written) is taken to read everything.

use rustc_hash::FxHashMap;

use crate::plan::Step;
use crate::schema::{FunId, PredId};
use crate::search::apply::effects_of;
use crate::state::{Fact, State};
use crate::symbol::Sym;
use crate::task::{Effects, TaskBody};

/// What a step reads or changes on the timelines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// One ground fact (present or absent).
    Fact(PredId, Fact),
    /// Every fact of a predicate (a test for absence with `_`, `!at(r, _)`).
    Any(PredId),
    /// One ground fluent.
    Value(FunId, Fact),
}

/// The two clocks of a key; `NEG_INFINITY`: no step yet.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clock {
    changed: f64,
    read: f64,
}

const UNSET: Clock = Clock { changed: f64::NEG_INFINITY, read: f64::NEG_INFINITY };

/// What to restore on backtracking.
#[derive(Clone, Copy, Debug)]
enum Undo {
    Key(Key, Clock),
    Robot(Sym, f64),
    Globals { changed: f64, read_all: f64, makespan: f64 },
}

/// A point of the timelines to come back to with [`Timeline::undo_to`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TimelineCheckpoint(usize);

/// One step as the timelines see it.
#[derive(Clone, Copy, Debug)]
pub struct Placement<'a> {
    /// The robot that acts, if any.
    pub robot: Option<Sym>,
    /// What the step's precondition reads; `None`: everything.
    pub reads: Option<&'a [Key]>,
    /// What it changes.
    pub changes: &'a [Key],
    /// How long it lasts, seconds.
    pub duration: f64,
}

/// The timelines of a partial plan, with an undo trail for the search.
#[derive(Clone, Debug, Default)]
pub struct Timeline {
    keys: FxHashMap<Key, Clock>,
    robots: FxHashMap<Sym, f64>,
    /// The end of the latest change of anything (for steps that read everything).
    changed: f64,
    /// The end of the latest step that read everything (changes wait for it).
    read_all: f64,
    makespan: f64,
    /// The least gap between a step and one it waits for (0: may start when it ends).
    separation: f64,
    trail: Vec<Undo>,
}

impl Timeline {
    /// Empty timelines; a step that waits for another starts `separation` seconds after
    /// it ends (0 for plans in continuous time, e.g. 0.01 for a validator's epsilon).
    pub fn new(separation: f64) -> Self {
        Self {
            changed: f64::NEG_INFINITY,
            read_all: f64::NEG_INFINITY,
            separation: separation.max(0.0),
            ..Self::default()
        }
    }

    /// The latest end of a step placed so far (0 with none).
    pub fn makespan(&self) -> f64 {
        self.makespan
    }

    /// When `robot` is next free (0 if it has not acted; 0 for an object that is not a
    /// robot).
    pub fn robot_free(&self, robot: Sym) -> f64 {
        self.robots.get(&robot).copied().unwrap_or(0.0).max(0.0)
    }

    /// The current point of the trail.
    pub fn checkpoint(&self) -> TimelineCheckpoint {
        TimelineCheckpoint(self.trail.len())
    }

    /// Restores the timelines as they were at `checkpoint`.
    pub fn undo_to(&mut self, checkpoint: TimelineCheckpoint) {
        while self.trail.len() > checkpoint.0 {
            match self.trail.pop() {
                Some(Undo::Key(key, clock)) => {
                    if clock == UNSET {
                        self.keys.remove(&key);
                    } else {
                        self.keys.insert(key, clock);
                    }
                }
                Some(Undo::Robot(robot, t)) => {
                    if t == f64::NEG_INFINITY {
                        self.robots.remove(&robot);
                    } else {
                        self.robots.insert(robot, t);
                    }
                }
                Some(Undo::Globals { changed, read_all, makespan }) => {
                    self.changed = changed;
                    self.read_all = read_all;
                    self.makespan = makespan;
                }
                None => break,
            }
        }
    }

    fn clock(&self, key: &Key) -> Clock {
        self.keys.get(key).copied().unwrap_or(UNSET)
    }

    /// When step `p` may start: see the module's rules.
    pub fn earliest(&self, p: &Placement<'_>) -> f64 {
        let mut after = f64::NEG_INFINITY;
        if let Some(robot) = p.robot {
            after = after.max(self.robots.get(&robot).copied().unwrap_or(f64::NEG_INFINITY));
        }
        match p.reads {
            Some(reads) => {
                for key in reads {
                    // For `Any`, its change clock is the latest change of any fact of it.
                    after = after.max(self.clock(key).changed);
                }
            }
            None => after = after.max(self.changed),
        }
        for key in p.changes {
            let own = self.clock(key);
            after = after.max(own.changed).max(own.read);
            if let Key::Fact(pred, _) = key {
                // Not under a step that tests the predicate for absence with `_`.
                after = after.max(self.clock(&Key::Any(*pred)).read);
            }
        }
        if !p.changes.is_empty() {
            after = after.max(self.read_all);
        }
        if after == f64::NEG_INFINITY { 0.0 } else { (after + self.separation).max(0.0) }
    }

    fn set(&mut self, key: Key, clock: Clock) {
        let old = self.keys.insert(key, clock).unwrap_or(UNSET);
        self.trail.push(Undo::Key(key, old));
    }

    /// Places step `p` at its earliest start and advances the clocks; returns its
    /// `(start, end)`.
    pub fn place(&mut self, p: &Placement<'_>) -> (f64, f64) {
        self.place_after(p, 0.0)
    }

    /// Places step `p` at its earliest start, but not before `not_before` (a wait that
    /// the timelines do not see, e.g. for another robot to pass), and advances the clocks;
    /// returns its `(start, end)`.
    pub fn place_after(&mut self, p: &Placement<'_>, not_before: f64) -> (f64, f64) {
        let start = self.earliest(p).max(not_before);
        let end = start + p.duration.max(0.0);
        self.trail.push(Undo::Globals {
            changed: self.changed,
            read_all: self.read_all,
            makespan: self.makespan,
        });
        if let Some(robot) = p.robot {
            let old = self.robots.insert(robot, end).unwrap_or(f64::NEG_INFINITY);
            self.trail.push(Undo::Robot(robot, old));
        }
        match p.reads {
            Some(reads) => {
                for key in reads {
                    let mut clock = self.clock(key);
                    clock.read = clock.read.max(end);
                    self.set(*key, clock);
                }
            }
            None => self.read_all = self.read_all.max(end),
        }
        for key in p.changes {
            let mut clock = self.clock(key);
            clock.changed = clock.changed.max(end);
            self.set(*key, clock);
            if let Key::Fact(pred, _) = key {
                // A reader of every fact of the predicate waits for this change too.
                let family = Key::Any(*pred);
                let mut clock = self.clock(&family);
                clock.changed = clock.changed.max(end);
                self.set(family, clock);
            }
        }
        if !p.changes.is_empty() {
            self.changed = self.changed.max(end);
        }
        self.makespan = self.makespan.max(end);
        (start, end)
    }
}

/// The keys a step's effects change: its facts added or deleted, its fluents assigned.
pub fn changes_of(effects: &Effects, out: &mut Vec<Key>) {
    out.extend(effects.changed_facts().map(|&(pred, fact)| Key::Fact(pred, fact)));
    out.extend(effects.assignments().iter().map(|&(fun, fact, _)| Key::Value(fun, fact)));
}

/// Reusable buffers to place steps: the reads and changes of the step at hand.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    pub(crate) reads: Vec<Key>,
    pub(crate) changes: Vec<Key>,
}

impl Scratch {
    /// Places `step` (with `effects`, the effects it had, already computed) on `timeline`
    /// and writes its start and end into it.
    pub(crate) fn place<Path>(&mut self, timeline: &mut Timeline, step: &mut Step<Path>, effects: &Effects) {
        self.place_after(timeline, step, effects, 0.0);
    }

    /// [`Scratch::place`], the step starting no earlier than `not_before`.
    fn place_after<Path>(
        &mut self,
        timeline: &mut Timeline,
        step: &mut Step<Path>,
        effects: &Effects,
        not_before: f64,
    ) {
        let TaskBody::Operator(op) = &step.def.body else { return };
        self.reads.clear();
        self.changes.clear();
        let reads = op.reads.map(|reads| {
            reads(&step.binding, &crate::dsl::Reads::new(&step.binding, &mut self.reads));
            self.reads.as_slice()
        });
        changes_of(effects, &mut self.changes);
        let robot = op.agent.and_then(|i| step.binding.get(i).copied());
        let duration = step.duration() + step.action_duration;
        let placement = Placement { robot, reads, changes: &self.changes, duration };
        let (start, end) = timeline.place_after(&placement, not_before);
        step.start = start;
        step.end = end;
    }
}

/// Places every step of `steps`, in order, on fresh timelines (see the module's rules),
/// filling in each step's own duration, start and end; returns the makespan. `state` is
/// the state the plan starts from: the steps' effects are replayed on it (for the fluents
/// their durations read) and undone before returning.
pub fn schedule<Path>(steps: &mut [Step<Path>], state: &mut State, separation: f64) -> f64 {
    schedule_after(steps, state, separation, &[])
}

/// [`schedule`], step `i` starting no earlier than `not_before[i]` (missing entries: 0):
/// waits the timelines do not see (a robot letting another pass), which then delay what
/// depends on the step, as any later end would.
pub fn schedule_after<Path>(
    steps: &mut [Step<Path>],
    state: &mut State,
    separation: f64,
    not_before: &[f64],
) -> f64 {
    let mut timeline = Timeline::new(separation);
    let mut scratch = Scratch::default();
    let mut effects = Effects::default();
    let start = state.checkpoint();
    for (i, step) in steps.iter_mut().enumerate() {
        let TaskBody::Operator(op) = &step.def.body else { continue };
        step.action_duration = op.duration.map_or(0.0, |d| d(&step.binding, state));
        effects_of(op, &step.binding, state, &mut effects);
        let release = not_before.get(i).copied().unwrap_or(0.0);
        scratch.place_after(&mut timeline, step, &effects, release);
        effects.apply(state);
    }
    state.undo_to(start);
    timeline.makespan()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(i: u32) -> Key {
        Key::Fact(PredId(0), Fact::new(&[Sym(i)]))
    }

    fn step<'a>(robot: u32, reads: &'a [Key], changes: &'a [Key], duration: f64) -> Placement<'a> {
        Placement { robot: Some(Sym(robot)), reads: Some(reads), changes, duration }
    }

    #[test]
    fn robots_touching_different_facts_overlap_and_one_robot_does_one_thing_at_a_time() {
        let mut t = Timeline::new(0.0);
        assert_eq!(t.place(&step(1, &[], &[fact(1)], 5.0)), (0.0, 5.0));
        assert_eq!(t.place(&step(2, &[], &[fact(2)], 3.0)), (0.0, 3.0), "another robot, another fact");
        assert_eq!(t.place(&step(1, &[], &[fact(3)], 1.0)), (5.0, 6.0), "the same robot waits for itself");
        assert_eq!(t.makespan(), 6.0);
    }

    #[test]
    fn a_reader_waits_for_the_change_and_a_change_waits_for_the_readers() {
        let mut t = Timeline::new(0.5);
        assert_eq!(t.place(&step(1, &[], &[fact(1)], 4.0)), (0.0, 4.0));
        assert_eq!(t.place(&step(2, &[fact(1)], &[], 2.0)), (4.5, 6.5), "reads what robot 1 made true");
        assert_eq!(t.place(&step(3, &[fact(1)], &[], 1.0)), (4.5, 5.5), "two readers overlap");
        assert_eq!(t.place(&step(4, &[], &[fact(1)], 1.0)), (7.0, 8.0), "not changed under its readers");
        let cp = t.checkpoint();
        t.place(&step(5, &[], &[fact(1)], 10.0));
        t.undo_to(cp);
        assert_eq!(t.makespan(), 8.0, "undo restores the makespan");
        assert_eq!(t.earliest(&step(5, &[], &[fact(1)], 1.0)), 8.5, "and the clocks");
    }

    #[test]
    fn absence_with_any_and_unknown_reads_are_conservative() {
        let mut t = Timeline::new(0.0);
        t.place(&step(1, &[], &[fact(7)], 3.0));
        let any = [Key::Any(PredId(0))];
        assert_eq!(t.place(&step(2, &any, &[], 1.0)), (3.0, 4.0), "waits for any fact of the predicate");
        assert_eq!(t.place(&step(3, &[], &[fact(8)], 1.0)), (4.0, 5.0), "not changed under the test");
        let blind = Placement { robot: None, reads: None, changes: &[], duration: 1.0 };
        assert_eq!(t.place(&blind), (5.0, 6.0), "reads everything: after every change");
    }
}

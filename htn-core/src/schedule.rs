//! Plans in time: per-fact and per-robot timelines (SHOP2's multi-timeline
//! preprocessing, at the grain of facts).
//!
//! The search orders steps totally; the timelines say when each may run. Every fact and
//! fluent has three clocks: when it was last *changed* (the end of the last step that
//! added, deleted or assigned it; its start, if at its start), until when it is *read*
//! (the latest end of the steps whose precondition relies on it, or start) and until
//! when it is *used* (the latest end of the steps that take it and give it back: a fact
//! true before a step that deletes and adds it, a lander's channel). Every robot has one clock: it does one thing at a time,
//! unless its operator's [`Timing`] lets its steps overlap (`overlaps`), and then only
//! the facts serialise them. A step starts at the latest of
//!
//! - its robot's clock (unless it overlaps),
//! - the change and use clocks of what it reads (a fact is not relied on before the step
//!   that made it so is done, nor while it is taken),
//! - the change, read and use clocks of what it changes (a fact is not changed under a
//!   step that relies on it or uses it),
//! - the change and read clocks of what it uses,
//!
//! and then at the first time from there at which everything it uses is free for its
//! whole duration: the uses of a key are intervals, and a step may fill a gap *before*
//! uses placed earlier in the plan. It ends its duration later (its motions' plus the
//! operator's own) and advances the clocks of its robot and of what it reads, changes
//! and uses to its end: by default a step reads and changes what it touches over its
//! whole duration (PDDL 2.1's `over all`, or an effect anywhere in the step), which is
//! safe whatever the action's real timing. What its [`Timing`] names `at_start` (a
//! rover's energy, spent as it starts) it reads and changes at its start only: those
//! clocks advance to its start, so a step waiting only for such a key may start while
//! it runs. So steps of different robots that touch different facts overlap, and so do
//! one robot's overlapping steps where their facts allow; a shared thing serialises the
//! steps that use it, in whichever order fits, and nothing else waits.
//!
//! Why the plan stays valid though a use may run before steps placed earlier: only uses
//! of the same key are reordered in time, and nothing else. The changes of a key are
//! ordered among themselves and with its reads and uses exactly as in the plan (each
//! waits for the ends of those before it), and the robot clocks keep each robot's steps
//! in plan order (and, for steps that overlap, what they read and change does); so at
//! any step's start every fact it reads has the value the plan's sequence gives it. A
//! key read or changed at a step's start is read or changed at an instant instead of
//! over an interval, and the same order holds between the instants and intervals of
//! that key. Two uses of a key commute: each finds the fact true (no use
//! overlaps another, and every change of the key is before both or after both) and
//! leaves it true. Unless named `at_start`, conditions are taken to hold over the whole
//! step and effects to happen anywhere in it; an `at_start` name must be honest (every
//! condition on it and every effect on it at the step's start, PDDL's `at start`), as a
//! validator then checks them.
//!
//! Reads are recorded by replaying a binding's precondition (`OperatorDef::reads`); an
//! operator without that record (hand-written) is taken to read everything.

use rustc_hash::FxHashMap;
use smallvec::SmallVec;

use crate::plan::Step;
use crate::state::State;
use crate::symbol::Sym;
use crate::task::{Effects, TaskBody};

pub use crate::timing::{Key, Named, Timing};

/// The clocks of a key; `NEG_INFINITY`: no step yet.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clock {
    /// The end of the last step that changed it.
    changed: f64,
    /// The latest end of the steps that read it.
    read: f64,
    /// The latest end of the steps that used it (took it and gave it back).
    used: f64,
}

const UNSET: Clock = Clock { changed: f64::NEG_INFINITY, read: f64::NEG_INFINITY, used: f64::NEG_INFINITY };

/// What to restore on backtracking.
#[derive(Clone, Copy, Debug)]
enum Undo {
    /// A key's clock (by its place in `Timeline::clocks`) before a change.
    Key(u32, Clock),
    Robot(Sym, f64),
    Globals {
        changed: f64,
        read_all: f64,
        makespan: f64,
    },
    /// A use was inserted at this index of the key's intervals.
    Use(Key, usize),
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
    /// What it uses: facts true before it that it deletes and adds back (a lander's
    /// channel), free again when it is done. A key here is neither a read nor a change
    /// of the step, even if listed there too.
    pub uses: &'a [Key],
    /// How long it lasts, seconds.
    pub duration: f64,
    /// Which of its reads and changes happen at its start only (the clocks of those
    /// advance to its start, not its end).
    pub at_start: &'a [Key],
    /// Whether it does not wait for its robot's clock.
    pub overlaps: bool,
}

/// The timelines of a partial plan, with an undo trail for the search.
#[derive(Clone, Debug, Default)]
pub struct Timeline {
    /// Each key's place in `clocks`, given when the key is first touched and kept (a key
    /// back to no step has an unset clock), so that undoing a change is an array write.
    ids: FxHashMap<Key, u32>,
    clocks: Vec<Clock>,
    /// The places of [`Key::Any`] keys in `clocks`, by predicate (`u32::MAX`: none yet):
    /// every change of a fact moves its predicate's too, so these skip the hash map.
    any: Vec<u32>,
    robots: FxHashMap<Sym, f64>,
    /// Per used key, the `(start, end)` of its uses, sorted and disjoint.
    uses: FxHashMap<Key, Vec<(f64, f64)>>,
    /// The end of the latest change or use of anything (for steps that read everything).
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
                Some(Undo::Key(id, clock)) => self.clocks[id as usize] = clock,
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
                // Undone last in, first out: the later insertions are gone, so the
                // interval is back at the index it was inserted at.
                Some(Undo::Use(key, at)) => {
                    if let Some(list) = self.uses.get_mut(&key) {
                        if at < list.len() {
                            list.remove(at);
                        }
                        if list.is_empty() {
                            self.uses.remove(&key);
                        }
                    }
                }
                None => break,
            }
        }
    }

    fn clock(&self, key: &Key) -> Clock {
        let id = match key {
            Key::Any(pred) => self.any.get(pred.index()).copied(),
            _ => self.ids.get(key).copied(),
        };
        id.and_then(|id| self.clocks.get(id as usize)).copied().unwrap_or(UNSET)
    }

    /// When step `p` may start: see the module's rules.
    pub fn earliest(&self, p: &Placement<'_>) -> f64 {
        self.earliest_after(p, 0.0)
    }

    /// The clocks' bound on `p`'s start (before looking for a free gap of what it uses).
    fn bound(&self, p: &Placement<'_>) -> f64 {
        let mut after = f64::NEG_INFINITY;
        if let Some(robot) = p.robot.filter(|_| !p.overlaps) {
            after = after.max(self.robots.get(&robot).copied().unwrap_or(f64::NEG_INFINITY));
        }
        match p.reads {
            Some(reads) => {
                for key in reads.iter().filter(|k| !p.uses.contains(k)) {
                    // For `Any`, its clocks are the latest of any fact of it. A reader
                    // waits for the uses too: the fact is false while it is used.
                    let own = self.clock(key);
                    after = after.max(own.changed).max(own.used);
                }
            }
            None => after = after.max(self.changed),
        }
        for key in p.changes.iter().filter(|k| !p.uses.contains(k)) {
            let own = self.clock(key);
            after = after.max(own.changed).max(own.read).max(own.used);
            if let Key::Fact(pred, _) = key {
                // Not under a step that tests the predicate for absence with `_`.
                after = after.max(self.clock(&Key::Any(*pred)).read);
            }
        }
        for key in p.uses {
            // After the last change and the last (other) read, in plan order; not after
            // the other uses: those are intervals to fit between.
            let own = self.clock(key);
            after = after.max(own.changed).max(own.read);
            if let Key::Fact(pred, _) = key {
                after = after.max(self.clock(&Key::Any(*pred)).read);
            }
        }
        if !p.changes.is_empty() || !p.uses.is_empty() {
            after = after.max(self.read_all);
        }
        if after == f64::NEG_INFINITY { 0.0 } else { (after + self.separation).max(0.0) }
    }

    /// [`Timeline::earliest`], not before `not_before`: the clocks' bound, then the
    /// first time from it at which every key `p` uses is free for its whole duration
    /// (`separation` clear of the uses around it), which may be a gap before uses
    /// placed earlier in the plan.
    fn earliest_after(&self, p: &Placement<'_>, not_before: f64) -> f64 {
        let mut t = self.bound(p).max(not_before);
        if p.uses.is_empty() {
            return t;
        }
        let duration = p.duration.max(0.0);
        let sep = self.separation;
        let lists: SmallVec<[&[(f64, f64)]; 4]> =
            p.uses.iter().filter_map(|k| self.uses.get(k)).map(Vec::as_slice).collect();
        // Each conflict moves `t` past one interval's end for good: at most one round
        // per interval, plus the round that finds none.
        let rounds = lists.iter().map(|l| l.len()).sum::<usize>() + 1;
        for _ in 0..rounds {
            let mut moved = false;
            for list in &lists {
                // The first use that does not end (with the gap) before `t`.
                let i = list.partition_point(|&(_, end)| end + sep <= t);
                if let Some(&(start, end)) = list.get(i)
                    && start < t + duration + sep
                {
                    t = end + sep;
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
        t
    }

    /// Moves the clock `which` of `key` to `t` if later (recording what to undo).
    fn raise(&mut self, key: Key, t: f64, which: fn(&mut Clock) -> &mut f64) {
        let next = self.clocks.len() as u32;
        let id = match key {
            Key::Any(pred) => {
                let i = pred.index();
                if self.any.len() <= i {
                    self.any.resize(i + 1, u32::MAX);
                }
                if self.any[i] == u32::MAX {
                    self.any[i] = next;
                }
                self.any[i]
            }
            _ => *self.ids.entry(key).or_insert(next),
        };
        if id == next {
            self.clocks.push(UNSET);
        }
        let clock = &mut self.clocks[id as usize];
        let old = *clock;
        let slot = which(clock);
        if *slot < t {
            *slot = t;
            self.trail.push(Undo::Key(id, old));
        }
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
        let start = self.earliest_after(p, not_before);
        let end = start + p.duration.max(0.0);
        self.trail.push(Undo::Globals {
            changed: self.changed,
            read_all: self.read_all,
            makespan: self.makespan,
        });
        if let Some(robot) = p.robot {
            // An overlapping step may end before the robot's latest: the clock keeps that.
            let old = self.robots.get(&robot).copied().unwrap_or(f64::NEG_INFINITY);
            self.robots.insert(robot, old.max(end));
            self.trail.push(Undo::Robot(robot, old));
        }
        // A key touched at the start only is read or changed at that instant.
        let until = |key: &Key| if p.at_start.contains(key) { start } else { end };
        match p.reads {
            Some(reads) => {
                for key in reads.iter().filter(|k| !p.uses.contains(k)) {
                    self.raise(*key, until(key), |clock| &mut clock.read);
                }
            }
            None => self.read_all = self.read_all.max(end),
        }
        for key in p.changes.iter().filter(|k| !p.uses.contains(k)) {
            self.advance(*key, until(key), |clock| &mut clock.changed);
        }
        for key in p.uses {
            self.advance(*key, end, |clock| &mut clock.used);
            let list = self.uses.entry(*key).or_default();
            let at = list.partition_point(|&(s, _)| s < start);
            list.insert(at, (start, end));
            self.trail.push(Undo::Use(*key, at));
        }
        if !p.changes.is_empty() || !p.uses.is_empty() {
            self.changed = self.changed.max(end);
        }
        self.makespan = self.makespan.max(end);
        (start, end)
    }

    /// Moves the clock `which` of `key` (and of its predicate's `Any`: a reader of every
    /// fact of the predicate waits for this one too) to `end` if later.
    fn advance(&mut self, key: Key, end: f64, which: fn(&mut Clock) -> &mut f64) {
        let family = match key {
            Key::Fact(pred, _) => Some(Key::Any(pred)),
            _ => None,
        };
        for key in std::iter::once(key).chain(family) {
            self.raise(key, end, which);
        }
    }
}

/// The keys a step's effects change: its facts added or deleted, its fluents assigned.
pub fn changes_of(effects: &Effects, out: &mut Vec<Key>) {
    out.extend(effects.changed_facts().map(|&(pred, fact)| Key::Fact(pred, fact)));
    out.extend(effects.assignments().iter().map(|&(fun, fact, _)| Key::Value(fun, fact)));
}

/// The facts a step with `effects` uses, from `state`, the state before it: those it
/// deletes and adds back and that held before (so they hold after too).
fn uses_of(effects: &Effects, state: &State, out: &mut Vec<Key>) {
    for &(pred, fact) in &effects.delete {
        if effects.add.contains(&(pred, fact)) && state.holds_fact(pred, &fact) {
            out.push(Key::Fact(pred, fact));
        }
    }
}

/// Reusable buffers to place steps: the reads, changes and uses of the step at hand.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    pub(crate) reads: Vec<Key>,
    pub(crate) changes: Vec<Key>,
    pub(crate) uses: Vec<Key>,
    pub(crate) at_start: Vec<Key>,
}

impl Scratch {
    /// Places `step` (with `effects`, the effects it has in `state`, the state before
    /// it) on `timeline` and writes its start and end into it.
    pub(crate) fn place<Path>(
        &mut self,
        timeline: &mut Timeline,
        step: &mut Step<Path>,
        effects: &Effects,
        state: &State,
    ) {
        self.place_after(timeline, step, effects, state, 0.0);
    }

    /// Places `step` as [`Scratch::place_after`] does, its duration and effects taken
    /// in `state`, and applies its effects to `state`.
    fn place_applied<Path>(
        &mut self,
        timeline: &mut Timeline,
        step: &mut Step<Path>,
        effects: &mut Effects,
        state: &mut State,
        not_before: f64,
    ) {
        let TaskBody::Operator(op) = &step.def.body else { return };
        step.action_duration = op.duration.map_or(0.0, |d| d(&step.binding, state));
        op.effects_of(&step.binding, state, effects);
        self.place_after(timeline, step, effects, state, not_before);
        effects.apply(state);
    }

    /// [`Scratch::place`], the step starting no earlier than `not_before`.
    fn place_after<Path>(
        &mut self,
        timeline: &mut Timeline,
        step: &mut Step<Path>,
        effects: &Effects,
        state: &State,
        not_before: f64,
    ) {
        let TaskBody::Operator(op) = &step.def.body else { return };
        self.reads.clear();
        self.changes.clear();
        self.uses.clear();
        self.at_start.clear();
        if let Some(reads) = op.reads {
            reads(&step.binding, &crate::dsl::Reads::new(&step.binding, &mut self.reads));
        }
        changes_of(effects, &mut self.changes);
        uses_of(effects, state, &mut self.uses);
        let robot = op.agent.and_then(|i| step.binding.get(i).copied());
        let duration = step.duration() + step.action_duration;
        let timing = &op.timing;
        if !timing.at_start.is_empty() {
            let named = |k: &&Key| timing.at_start.iter().any(|n| n.names(k));
            self.at_start.extend(self.reads.iter().chain(&self.changes).filter(named));
        }
        let placement = Placement {
            robot,
            reads: op.reads.map(|_| self.reads.as_slice()),
            changes: &self.changes,
            uses: &self.uses,
            duration,
            at_start: &self.at_start,
            overlaps: timing.overlaps,
        };
        let (start, end) = timeline.place_after(&placement, not_before);
        step.start = start;
        step.end = end;
    }
}

/// Whether every step of `steps` takes no time and no separation keeps them apart: then
/// all start and end at 0, which the timelines would only say after replaying every
/// effect (most of the work of a symbolic plan's search, as HDDL's).
pub(crate) fn instantaneous<Path>(steps: &[Step<Path>], separation: f64) -> bool {
    separation == 0.0
        && steps.iter().all(|step| match &step.def.body {
            TaskBody::Operator(op) => op.duration.is_none() && step.duration() == 0.0,
            _ => true,
        })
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
    if not_before.iter().all(|&t| t == 0.0) && instantaneous(steps, separation) {
        for step in steps.iter_mut().filter(|s| matches!(s.def.body, TaskBody::Operator(_))) {
            (step.action_duration, step.start, step.end) = (0.0, 0.0, 0.0);
        }
        return 0.0;
    }
    let mut timeline = Timeline::new(separation);
    let mut scratch = Scratch::default();
    let mut effects = Effects::default();
    let start = state.checkpoint();
    for (i, step) in steps.iter_mut().enumerate() {
        let release = not_before.get(i).copied().unwrap_or(0.0);
        scratch.place_applied(&mut timeline, step, &mut effects, state, release);
    }
    state.undo_to(start);
    timeline.makespan()
}

/// For each step `i` of `steps` (scheduled, with `not_before` as [`schedule_after`]),
/// the later steps that wait for it: those that starting `i` `delay` seconds later
/// (the others released as before) moves by more than half of that, through a fact it
/// makes true, a thing both use, its robot or a step between them. Each probe goes on
/// from the timelines of the steps before `i`, placed once, and is undone after, so
/// the whole costs half of the `n` schedules it stands for, and no copy of the state.
pub fn dependents<Path: Clone>(
    steps: &[Step<Path>],
    state: &mut State,
    separation: f64,
    not_before: &[f64],
    delay: f64,
) -> Vec<Vec<usize>> {
    let n = steps.len();
    let release = |k: usize| not_before.get(k).copied().unwrap_or(0.0);
    let mut probe = steps.to_vec();
    let mut timeline = Timeline::new(separation);
    let (mut scratch, mut effects) = (Scratch::default(), Effects::default());
    let start = state.checkpoint();
    let mut out = vec![Vec::new(); n];
    for i in 0..n {
        let (timelines_before, state_before) = (timeline.checkpoint(), state.checkpoint());
        for k in i..n {
            let at = if k == i { steps[i].start + delay } else { release(k) };
            scratch.place_applied(&mut timeline, &mut probe[k], &mut effects, state, at);
        }
        out[i] = (i + 1..n).filter(|&j| probe[j].start > steps[j].start + delay / 2.0).collect();
        timeline.undo_to(timelines_before);
        state.undo_to(state_before);
        scratch.place_applied(&mut timeline, &mut probe[i], &mut effects, state, release(i));
    }
    state.undo_to(start);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::{FunId, PredId};
    use crate::state::Fact;

    fn fact(i: u32) -> Key {
        Key::Fact(PredId(0), Fact::new(&[Sym(i)]))
    }

    fn step<'a>(robot: u32, reads: &'a [Key], changes: &'a [Key], duration: f64) -> Placement<'a> {
        Placement {
            robot: Some(Sym(robot)),
            reads: Some(reads),
            changes,
            uses: &[],
            duration,
            at_start: &[],
            overlaps: false,
        }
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
    fn a_robot_is_free_when_its_last_step_ends_and_undo_gives_it_back_its_clock() {
        let mut t = Timeline::new(0.0);
        assert_eq!((t.robot_free(Sym(1)), t.robot_free(Sym(2))), (0.0, 0.0), "no step yet");
        t.place(&step(1, &[], &[fact(1)], 5.0));
        assert_eq!((t.robot_free(Sym(1)), t.robot_free(Sym(2))), (5.0, 0.0));
        let cp = t.checkpoint();
        t.place(&step(1, &[], &[fact(2)], 1.0));
        t.place(&step(2, &[], &[fact(3)], 2.0));
        assert_eq!((t.robot_free(Sym(1)), t.robot_free(Sym(2))), (6.0, 2.0));
        t.undo_to(cp);
        // Robot 1 is back at the end of its first step, robot 2 at no step at all.
        assert_eq!((t.robot_free(Sym(1)), t.robot_free(Sym(2))), (5.0, 0.0));
        assert_eq!(t.earliest(&step(1, &[], &[fact(4)], 1.0)), 5.0);
        assert_eq!(t.earliest(&step(2, &[], &[fact(4)], 1.0)), 0.0);
    }

    #[test]
    fn a_change_waits_for_a_step_that_read_everything_and_a_reader_of_nothing_does_not() {
        let mut t = Timeline::new(0.0);
        let blind = Placement { reads: None, ..step(1, &[], &[], 4.0) };
        assert_eq!(t.place(&blind), (0.0, 4.0));
        // Another robot's change may not happen under a step that relied on everything.
        assert_eq!(t.earliest(&step(2, &[], &[fact(1)], 1.0)), 4.0);
        // Nor may a use (it takes the fact and gives it back).
        assert_eq!(t.earliest(&using(3, &[], &[], &[fact(2)], 1.0)), 4.0);
        // A step that changes nothing and reads nothing goes at once.
        assert_eq!(t.earliest(&step(4, &[], &[], 1.0)), 0.0);
    }

    #[test]
    fn absence_with_any_and_unknown_reads_are_conservative() {
        let mut t = Timeline::new(0.0);
        t.place(&step(1, &[], &[fact(7)], 3.0));
        let any = [Key::Any(PredId(0))];
        assert_eq!(t.place(&step(2, &any, &[], 1.0)), (3.0, 4.0), "waits for any fact of the predicate");
        assert_eq!(t.place(&step(3, &[], &[fact(8)], 1.0)), (4.0, 5.0), "not changed under the test");
        let blind = Placement { reads: None, robot: None, ..step(0, &[], &[], 1.0) };
        assert_eq!(t.place(&blind), (5.0, 6.0), "reads everything: after every change");
    }

    fn using<'a>(
        robot: u32,
        reads: &'a [Key],
        changes: &'a [Key],
        uses: &'a [Key],
        duration: f64,
    ) -> Placement<'a> {
        Placement { uses, ..step(robot, reads, changes, duration) }
    }

    #[test]
    fn a_use_fills_an_earlier_gap_of_a_shared_thing() {
        let mut t = Timeline::new(0.5);
        let channel = [fact(9)];
        // Robot 1's data is ready late (it reads a fact made at 20): it sends at 20.5.
        t.place(&step(1, &[], &[fact(1)], 20.0));
        assert_eq!(t.place(&using(1, &[fact(1)], &[fact(2)], &channel, 10.0)), (20.5, 30.5));
        // Robot 2 is next in the plan but ready at once: the channel is free before 20.
        assert_eq!(t.place(&using(2, &[], &[fact(3)], &channel, 10.0)), (0.0, 10.0), "the gap before");
        // A third use no longer fits before 20.5 (10 + 0.5 + 10 + 0.5 > 20.5): after it.
        assert_eq!(t.place(&using(3, &[], &[fact(4)], &channel, 10.0)), (31.0, 41.0), "no gap left");
        // A step that reads the channel waits for every use (it is false during each).
        assert_eq!(t.place(&step(4, &channel, &[], 1.0)), (41.5, 42.5));
        let cp = t.checkpoint();
        t.place(&using(5, &[], &[], &channel, 100.0));
        t.undo_to(cp);
        assert_eq!(t.earliest(&using(5, &[], &[], &[fact(9)], 1.0)), 43.0, "undo restores the uses");
    }

    #[test]
    fn a_use_fits_a_gap_exactly_as_long_as_it_and_keeps_the_separation_from_the_uses_around() {
        let channel = [fact(9)];
        let mut t = Timeline::new(0.5);
        t.place(&step(1, &[], &[fact(1)], 20.0));
        assert_eq!(t.place(&using(1, &[fact(1)], &[], &channel, 10.0)), (20.5, 30.5));
        // 20 s and the 0.5 s separation fill [0, 20.5) exactly.
        assert_eq!(t.place(&using(2, &[], &[], &channel, 20.0)), (0.0, 20.0));
        // Not before 30.2: within 0.5 s of the end of the use at 30.5, so after 31.
        assert_eq!(t.place_after(&using(3, &[], &[], &channel, 1.0), 30.2), (31.0, 32.0));

        let mut t = Timeline::new(0.0);
        t.place(&step(1, &[], &[fact(1)], 3.5));
        assert_eq!(t.place(&using(1, &[fact(1)], &[], &channel, 1.5)), (3.5, 5.0));
        // From 1, 3 s would run into the use at 3.5: after it.
        assert_eq!(t.place_after(&using(2, &[], &[], &channel, 3.0), 1.0), (5.0, 8.0));
    }

    #[test]
    fn the_uses_of_a_key_stay_in_time_order_whatever_the_order_they_are_placed_in() {
        let channel = [fact(9)];
        let mut t = Timeline::new(0.0);
        t.place(&step(1, &[], &[fact(1)], 10.0));
        assert_eq!(t.place(&using(1, &[fact(1)], &[], &channel, 10.0)), (10.0, 20.0));
        assert_eq!(t.place(&using(2, &[], &[], &channel, 5.0)), (0.0, 5.0), "the gap before");
        assert_eq!(t.place(&using(3, &[], &[], &channel, 3.0)), (5.0, 8.0), "after it, still before");
        // Free on [8, 10) only: past the uses at 0 and 5, in that order.
        assert_eq!(t.place(&using(4, &[], &[], &channel, 1.0)), (8.0, 9.0));
    }

    #[test]
    fn a_step_that_reads_everything_waits_for_changes_only() {
        let mut t = Timeline::new(0.0);
        assert_eq!(t.place(&step(1, &[fact(1)], &[], 5.0)), (0.0, 5.0), "a reader, no change");
        let blind = Placement { reads: None, ..step(2, &[], &[], 1.0) };
        assert_eq!(t.earliest(&blind), 0.0);
        t.place(&step(3, &[], &[fact(2)], 2.0));
        assert_eq!(t.earliest(&blind), 2.0, "after the change");
    }

    #[test]
    fn a_use_that_changes_what_a_later_placed_step_reads_does_not_go_back() {
        let mut t = Timeline::new(0.0);
        let channel = [fact(9)];
        t.place(&step(1, &[], &[fact(1)], 10.0));
        assert_eq!(t.place(&using(1, &[fact(1)], &[], &channel, 5.0)), (10.0, 15.0));
        // Robot 2 reads fact 2 until 8, as the plan has it before the next use changes it.
        assert_eq!(t.place(&step(2, &[fact(2)], &[], 8.0)), (0.0, 8.0));
        // The channel is free on [0, 10), long enough, but this use deletes fact 2:
        // before 8 it would break robot 2's reading, so it starts at 8 and, overlapping the
        // use at 10, goes after it.
        let deletes = [fact(2)];
        let breaking = using(3, &[], &deletes, &channel, 5.0);
        assert_eq!(t.place(&breaking), (15.0, 20.0));
        // A reader of what it changed, later in the plan, waits for it.
        assert_eq!(t.place(&step(4, &[fact(2)], &[], 1.0)), (20.0, 21.0));
    }

    #[test]
    fn overlapping_steps_of_one_robot_wait_only_for_their_facts_and_at_start_keys() {
        let energy = [Key::Value(FunId(0), Fact::new(&[Sym(1)]))];
        let here = [fact(1)];
        let leaving = [fact(1), energy[0]];
        // Spends energy at its start, reads where it is over its whole duration.
        let at_place =
            |duration| Placement { overlaps: true, at_start: &energy, ..step(1, &here, &energy, duration) };
        let mut t = Timeline::new(0.5);
        assert_eq!(t.place(&at_place(10.0)), (0.0, 10.0));
        assert_eq!(t.place(&at_place(5.0)), (0.5, 5.5), "waits for the energy spent at 0 only");
        let leave = Placement { overlaps: true, at_start: &energy, ..step(1, &[], &leaving, 5.0) };
        assert_eq!(t.earliest(&leave), 10.5, "leaving waits for every step that reads the place");
        assert_eq!(
            t.place(&step(1, &[], &[fact(3)], 1.0)),
            (10.5, 11.5),
            "not overlapping: after the latest end"
        );
        let mut w = Timeline::new(0.5);
        let whole = |duration| Placement { at_start: &[], ..at_place(duration) };
        w.place(&whole(10.0));
        assert_eq!(w.place(&whole(5.0)), (10.5, 15.5), "energy taken over the whole step: no overlap");
    }
}

//! Tasks and their compiled definitions: operators (primitive) and methods (compound).
//!
//! A task carries a `&'static` [`TaskDef`]: the code the domain language generated for
//! it. The search calls that code directly, with no lookup by name and no trait object;
//! precondition matching is ordinary Rust over the [`State`]'s indexes.

use std::fmt;

use smallvec::SmallVec;

use crate::network::NetworkBuilder;
use crate::request::Constraints;
use crate::schema::{FunId, ObjectType, PredId};
use crate::state::{Fact, State};
use crate::symbol::{Objects, Sym};
use crate::timing::Timing;
use crate::vocabulary::Quantity;

pub use crate::symbol::Args;

/// A task: its definition and its (ground) arguments.
pub struct Task {
    /// What the task is.
    pub def: &'static TaskDef,
    /// Its arguments, one per parameter of the definition.
    pub args: Args,
}

impl Task {
    /// The task `def(args)`; arity and types are checked where tasks enter a problem
    /// ([`ProblemBuilder::task`](crate::problem::ProblemBuilder::task)) and by the
    /// compiler in generated code.
    pub fn new(def: &'static TaskDef, args: &[Sym]) -> Self {
        Self { def, args: Args::from_slice(args) }
    }

    /// The task with object names, for messages: `(deliver r1 p2)`.
    pub fn display<'a>(&'a self, objects: &'a Objects) -> impl fmt::Display + 'a {
        DisplayTask { name: self.def.name, args: &self.args, objects }
    }
}

impl Clone for Task {
    // By hand: the derived clone copies the arguments one by one (`SmallVec`'s clone
    // extends from an iterator); the search clones a task per candidate.
    #[inline]
    fn clone(&self) -> Self {
        Self { def: self.def, args: Args::from_slice(&self.args) }
    }
}

impl fmt::Debug for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{:?}", self.def.name, self.args.iter().map(|s| s.0).collect::<Vec<_>>())
    }
}

impl PartialEq for Task {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.def, other.def) && self.args == other.args
    }
}

pub(crate) struct DisplayTask<'a> {
    pub(crate) name: &'a str,
    pub(crate) args: &'a [Sym],
    pub(crate) objects: &'a Objects,
}

impl fmt::Display for DisplayTask<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.name)?;
        for &a in self.args {
            write!(f, " {}", self.objects.name(a))?;
        }
        f.write_str(")")
    }
}

/// The variable assignments that satisfy a precondition, stored flat.
///
/// Each binding lists the task's parameters first, then the variables its precondition
/// binds, in order of appearance; `stride` is their number.
#[derive(Clone, Debug, Default)]
pub struct Bindings {
    /// Where this set's rows start in `syms`: the search keeps the bindings of every
    /// node on its stack in one buffer, each node's rows after those of the node below
    /// it, and fills the top node's in place (0 elsewhere).
    start: usize,
    stride: usize,
    count: usize,
    syms: Vec<Sym>,
}

impl Bindings {
    /// An empty set of bindings of `stride` variables.
    pub fn new(stride: usize) -> Self {
        Self { start: 0, stride, count: 0, syms: Vec::new() }
    }

    /// Empties the set and sets its stride, keeping the allocation.
    pub fn reset(&mut self, stride: usize) {
        self.stride = stride;
        self.count = 0;
        self.syms.truncate(self.start);
    }

    /// Adds a binding; it is padded with [`Sym::NONE`] or cut to the stride.
    #[inline]
    pub fn push(&mut self, binding: &[Sym]) {
        debug_assert_eq!(binding.len(), self.stride, "binding of the wrong width");
        let n = binding.len().min(self.stride);
        self.syms.extend_from_slice(&binding[..n]);
        self.syms.extend(std::iter::repeat_n(Sym::NONE, self.stride - n));
        self.count += 1;
    }

    /// Number of bindings.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there is no binding.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Binding `i`.
    pub fn get(&self, i: usize) -> &[Sym] {
        &self.syms[self.start + i * self.stride..self.start + (i + 1) * self.stride]
    }

    /// The variables per binding.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// An empty set with room for `syms` values (of all sets).
    pub(crate) fn with_capacity(syms: usize) -> Self {
        Self { syms: Vec::with_capacity(syms), ..Self::default() }
    }

    /// Forgets every row from `start` on and starts an empty set of `stride` variables
    /// there (the rows before it, earlier sets', are kept: see [`Bindings::row`]).
    pub(crate) fn restart_at(&mut self, start: usize, stride: usize) {
        self.start = start.min(self.syms.len());
        self.reset(stride);
    }

    /// Where the current set's rows start.
    pub(crate) fn start(&self) -> usize {
        self.start
    }

    /// Where the current set's rows end (where a set after it would start).
    pub(crate) fn end(&self) -> usize {
        self.syms.len()
    }

    /// Row `i` of the earlier set whose rows start at `start`, of `stride` variables.
    pub(crate) fn row(&self, start: usize, stride: usize, i: usize) -> &[Sym] {
        &self.syms[start + i * stride..start + (i + 1) * stride]
    }

    /// Appends the rows of `other`, of the same stride.
    pub(crate) fn extend_from(&mut self, other: &Bindings) {
        debug_assert_eq!(self.stride, other.stride, "bindings of another width");
        self.syms.extend_from_slice(&other.syms[other.start..]);
        self.count += other.count;
    }
}

/// The effects of a ground operator: deletions are applied before additions (PDDL).
#[derive(Clone, Debug, Default)]
pub struct Effects {
    pub(crate) delete: SmallVec<[(PredId, Fact); 4]>,
    pub(crate) add: SmallVec<[(PredId, Fact); 4]>,
    /// Numeric effects, resolved against the state before the step: `fluent := value`.
    pub(crate) assign: SmallVec<[(FunId, Fact, f64); 2]>,
}

impl Effects {
    /// Makes `pred(args)` true.
    #[inline]
    pub fn add(&mut self, pred: PredId, args: &[Sym]) {
        self.add.push((pred, Fact::new(args)));
    }

    /// Makes `pred(args)` false.
    #[inline]
    pub fn delete(&mut self, pred: PredId, args: &[Sym]) {
        self.delete.push((pred, Fact::new(args)));
    }

    /// Sets fluent `fun(args)` to `value` (an `increase`/`decrease` is resolved against
    /// the state before the step, so every numeric effect is an assignment here).
    #[inline]
    pub fn assign(&mut self, fun: FunId, args: &[Sym], value: f64) {
        self.assign.push((fun, Fact::new(args), value));
    }

    /// The facts deleted, then the facts added.
    pub fn changed_facts(&self) -> impl Iterator<Item = &(PredId, Fact)> + '_ {
        self.delete.iter().chain(&self.add)
    }

    /// The numeric assignments.
    pub fn assignments(&self) -> &[(FunId, Fact, f64)] {
        &self.assign
    }

    /// Applies the effects to `state` (deletions first, numeric assignments last).
    pub fn apply(&self, state: &mut State) {
        for (pred, fact) in &self.delete {
            state.remove(*pred, &fact.0[..state.arity(*pred)]);
        }
        for (pred, fact) in &self.add {
            state.add(*pred, &fact.0[..state.arity(*pred)]);
        }
        for (fun, fact, value) in &self.assign {
            state.set_value(*fun, &fact.0, *value);
        }
    }

    pub(crate) fn clear(&mut self) {
        self.delete.clear();
        self.add.clear();
        self.assign.clear();
    }
}

/// Enumerates the bindings of a precondition: `(task arguments, state, output)`.
pub type BindingsFn = fn(&[Sym], &State, &mut Bindings);
/// Writes the constraints of a binding.
pub type ConstraintsFn = fn(&[Sym], &mut Constraints);
/// Records what a binding's precondition reads (for the timelines: see
/// [`schedule`](mod@crate::schedule)).
pub type ReadsFn = fn(&[Sym], &crate::dsl::Reads<'_>);
/// A value of a binding computed in a state: an operator's duration.
pub type ValueFn = fn(&[Sym], &State) -> f64;
/// The effects of a binding that read the state before the step (numeric, conditional,
/// universal), resolved against it.
pub type NumericFn = fn(&[Sym], &State, &mut Effects);
/// Explains a precondition that has no binding: `(task arguments, state)` to the number
/// of leading literals some partial binding satisfies together, i.e. the index of the
/// first literal at which every partial binding fails (the literal count if all match).
/// Called only when the search records a dead end, never while it matches.
pub type DiagnoseFn = fn(&[Sym], &State) -> usize;

/// How far a precondition got: the literal that blocked it and the last one that held.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Diagnosis {
    /// The literal no partial binding satisfied, as the domain author wrote it.
    pub literal: Option<&'static str>,
    /// The literal before it, which still held.
    pub after: Option<&'static str>,
}

impl Diagnosis {
    /// Runs `diagnose` and names its literals (nothing if either is missing or every
    /// literal matched).
    pub fn of(
        literals: &'static [&'static str],
        diagnose: Option<DiagnoseFn>,
        args: &[Sym],
        state: &State,
    ) -> Self {
        let Some(diagnose) = diagnose else { return Self::default() };
        let depth = diagnose(args, state);
        match literals.get(depth) {
            Some(&literal) => {
                Self { literal: Some(literal), after: depth.checked_sub(1).map(|i| literals[i]) }
            }
            None => Self::default(),
        }
    }
}

/// The compiled code of an operator.
#[derive(Debug)]
pub struct OperatorDef {
    /// Variables per binding: the parameters, then the precondition's own variables.
    pub variables: usize,
    /// Unifies the symbolic preconditions: every binding that satisfies them.
    pub bindings: BindingsFn,
    /// The type of each variable (parameters first), where known: the path planner's
    /// domain check reads the concepts of the variables its constraints name.
    pub variable_types: &'static [ObjectType],
    /// Which variable is the robot that moves, if the operator has geometry.
    pub agent: Option<usize>,
    /// The attitude preconditions of a binding (the pose the action starts in): one
    /// [`Constraint`](crate::Constraint) per constraint written, in order.
    pub attitude: Option<ConstraintsFn>,
    /// The behaviour preconditions of a binding (what holds while it runs), likewise.
    pub behaviour: Option<ConstraintsFn>,
    /// The source text of each attitude constraint, in order (`"r.speed <= 0.5 m/s"`),
    /// for messages; may be empty (hand-written operators).
    pub attitude_text: &'static [&'static str],
    /// The source text of each behaviour constraint, in order.
    pub behaviour_text: &'static [&'static str],
    /// The add and delete effects of a binding.
    pub effects: fn(&[Sym], &mut Effects),
    /// The cost of a binding, not counting motion.
    pub cost: fn(&[Sym]) -> f64,
    /// The source text of each symbolic precondition literal, in order
    /// (`"has_camera(r, c)"`, `"!visited(r, mid)"`, `"from != to"`), for explanations.
    pub literals: &'static [&'static str],
    /// Which literal blocks the precondition (see [`DiagnoseFn`]), if known.
    pub diagnose: Option<DiagnoseFn>,
    /// What a binding's precondition reads: the facts and fluents a step waits for on
    /// the timelines. `None` (hand-written operators): the step is taken to read
    /// everything, so it waits for every earlier change.
    pub reads: Option<ReadsFn>,
    /// The operator's own duration under a binding, in the state it starts in (seconds,
    /// beyond its motions'); `None`: zero.
    pub duration: Option<ValueFn>,
    /// The effects of a binding that read the state before the step, if any: numeric
    /// (`decrease energy(r) by 8`), conditional (`when(..) { .. }`) and universal
    /// (`forall(x: T) { .. }`).
    pub numeric: Option<NumericFn>,
    /// When its steps read and change what they touch, and whether they may overlap
    /// their robot's other steps, for the timelines ([`Timing::WHOLE`]: over the whole
    /// step, one at a time).
    pub timing: Timing,
}

impl OperatorDef {
    /// The effects of a step under `binding` in `state`, into `effects` (cleared first):
    /// the symbolic ones, then those that read `state` (numeric, conditional and
    /// universal effects), resolved against it.
    pub fn effects_of(&self, binding: &[Sym], state: &State, effects: &mut Effects) {
        effects.clear();
        (self.effects)(binding, effects);
        if let Some(numeric) = self.numeric {
            numeric(binding, state, effects);
        }
    }
}

/// One decomposition of a method: a precondition and a task network.
#[derive(Debug)]
pub struct DecompositionDef {
    /// The decomposition's label, for messages and explanations.
    pub label: &'static str,
    /// Variables per binding: the method's parameters, then the precondition's own.
    pub variables: usize,
    /// Every binding satisfying the precondition.
    pub bindings: BindingsFn,
    /// The subtasks of a binding.
    pub subtasks: fn(&[Sym], &mut NetworkBuilder),
    /// A binding-order hint: bindings are tried by increasing value of this quantity,
    /// measured by the path planner (e.g. the distance to an objective: nearest first).
    pub order_by: Option<fn(&[Sym]) -> Quantity>,
    /// The source text of each precondition literal, in order, for explanations.
    pub literals: &'static [&'static str],
    /// Which literal blocks the precondition (see [`DiagnoseFn`]), if known.
    pub diagnose: Option<DiagnoseFn>,
}

/// The compiled code of a method: its decompositions, tried in order.
#[derive(Debug)]
pub struct MethodDef {
    /// The alternatives.
    pub decompositions: &'static [DecompositionDef],
}

/// What a task definition does.
#[derive(Debug)]
pub enum TaskBody {
    /// A primitive task.
    Operator(OperatorDef),
    /// A compound task.
    Method(MethodDef),
}

/// A task definition: header and compiled body.
#[derive(Debug)]
pub struct TaskDef {
    /// The task's name (`"!sample_soil"`, `"get_soil_data"`).
    pub name: &'static str,
    /// The type of each parameter.
    pub params: &'static [ObjectType],
    /// Operator or method.
    pub body: TaskBody,
}

impl TaskDef {
    /// Whether this is a primitive task.
    pub const fn is_primitive(&self) -> bool {
        matches!(self.body, TaskBody::Operator(_))
    }

    /// The definition of an [`Operator`] type, for a `static`.
    pub const fn operator<O: Operator>() -> TaskDef {
        TaskDef {
            name: O::NAME,
            params: O::PARAMS,
            body: TaskBody::Operator(OperatorDef {
                variables: O::VARIABLES,
                bindings: O::bindings,
                variable_types: O::VARIABLE_TYPES,
                agent: O::AGENT,
                attitude: O::ATTITUDE,
                behaviour: O::BEHAVIOUR,
                attitude_text: O::ATTITUDE_TEXT,
                behaviour_text: O::BEHAVIOUR_TEXT,
                effects: O::effects,
                cost: O::cost,
                literals: O::LITERALS,
                diagnose: O::DIAGNOSE,
                reads: O::READS,
                duration: O::DURATION,
                numeric: O::NUMERIC,
                timing: O::TIMING,
            }),
        }
    }

    /// The definition of a [`Method`] type, for a `static`.
    pub const fn method<M: Method>() -> TaskDef {
        TaskDef {
            name: M::NAME,
            params: M::PARAMS,
            body: TaskBody::Method(MethodDef { decompositions: M::DECOMPOSITIONS }),
        }
    }
}

/// A primitive task, written by hand (the domain language writes [`TaskDef`]s directly).
pub trait Operator {
    /// The operator's name.
    const NAME: &'static str;
    /// The type of each parameter.
    const PARAMS: &'static [ObjectType];
    /// Variables per binding (parameters first).
    const VARIABLES: usize;
    /// The type of each variable, parameters first (may be left empty: the parameters'
    /// types are then taken from [`Operator::PARAMS`]).
    const VARIABLE_TYPES: &'static [ObjectType] = &[];
    /// Which variable is the moving robot, if the operator has geometry.
    const AGENT: Option<usize> = None;
    /// Attitude preconditions, if any.
    const ATTITUDE: Option<ConstraintsFn> = None;
    /// Behaviour preconditions, if any.
    const BEHAVIOUR: Option<ConstraintsFn> = None;
    /// The source text of each attitude constraint, for messages.
    const ATTITUDE_TEXT: &'static [&'static str] = &[];
    /// The source text of each behaviour constraint, for messages.
    const BEHAVIOUR_TEXT: &'static [&'static str] = &[];
    /// The source text of each precondition literal, for explanations.
    const LITERALS: &'static [&'static str] = &[];
    /// Which literal blocks the precondition (see [`DiagnoseFn`]), if known.
    const DIAGNOSE: Option<DiagnoseFn> = None;
    /// What a binding reads (see [`OperatorDef::reads`]); `None`: everything.
    const READS: Option<ReadsFn> = None;
    /// The operator's own duration (see [`OperatorDef::duration`]); `None`: zero.
    const DURATION: Option<ValueFn> = None;
    /// The numeric effects (see [`OperatorDef::numeric`]), if any.
    const NUMERIC: Option<NumericFn> = None;
    /// When steps read and change what they touch (see [`OperatorDef::timing`]).
    const TIMING: Timing = Timing::WHOLE;

    /// Pushes every binding of the symbolic preconditions.
    fn bindings(args: &[Sym], state: &State, out: &mut Bindings);

    /// The effects of a binding.
    fn effects(binding: &[Sym], effects: &mut Effects);

    /// The cost of a binding, not counting motion.
    fn cost(_binding: &[Sym]) -> f64 {
        1.0
    }
}

/// A compound task, written by hand.
pub trait Method {
    /// The method's name.
    const NAME: &'static str;
    /// The type of each parameter.
    const PARAMS: &'static [ObjectType];
    /// The decompositions, tried in order.
    const DECOMPOSITIONS: &'static [DecompositionDef];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bindings_are_flat_rows() {
        let mut b = Bindings::new(2);
        b.push(&[Sym(1), Sym(2)]);
        b.push(&[Sym(3), Sym(4)]);
        assert_eq!(b.len(), 2);
        assert_eq!(b.get(1), &[Sym(3), Sym(4)]);
        let mut zero = Bindings::new(0);
        assert!(zero.is_empty());
        zero.push(&[]);
        assert_eq!(zero.len(), 1, "a task without variables has one (empty) binding");
    }
}

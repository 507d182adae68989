//! Domains and problems: what the planner is given.

use crate::error::ProblemError;
use crate::network::Network;
use crate::schema::{ObjectType, PredId, Schema};
use crate::state::{Fact, MAX_ARITY, State};
use crate::symbol::{Objects, Sym};
use crate::task::{Args, Task, TaskDef};

/// A compiled domain: its vocabulary and its tasks.
///
/// The domain language writes one as a `static`; the tasks' code lives in their
/// [`TaskDef`]s, so the domain is only needed to check and load problems.
#[derive(Debug)]
pub struct Domain {
    /// Types and predicates.
    pub schema: &'static Schema,
    /// Every operator and method, for lookups by name (problem files, messages).
    pub tasks: &'static [&'static TaskDef],
}

impl Domain {
    /// The task called `name`; else the one called so but for ASCII case (an HDDL
    /// domain's tasks keep their spelling, `Drive`, which its problems' reader, as
    /// PDDL's, reads case-insensitively: `drive`).
    pub fn task(&self, name: &str) -> Option<&'static TaskDef> {
        let tasks = || self.tasks.iter().copied();
        tasks().find(|t| t.name == name).or_else(|| tasks().find(|t| t.name.eq_ignore_ascii_case(name)))
    }
}

/// A planning problem: objects, initial state and the task network to accomplish.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The domain's vocabulary.
    pub schema: &'static Schema,
    /// The objects.
    pub objects: Objects,
    /// The initial state.
    pub state: State,
    /// The tasks to accomplish.
    pub tasks: Network,
    /// What must hold when the tasks are done (HDDL's `:goal`; empty: nothing). The
    /// search treats a decomposition that ends elsewhere as a dead end and backtracks.
    pub goal: Vec<GoalLiteral>,
}

/// One literal of a problem's goal: `pred(args)` must hold at the plan's end, or must
/// not when `positive` is false.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GoalLiteral {
    /// The predicate.
    pub pred: PredId,
    /// Its arguments.
    pub args: Args,
    /// Whether the fact must hold (`true`) or must not (`false`).
    pub positive: bool,
}

impl Problem {
    /// Whether every literal of the goal holds in `state`.
    pub fn goal_holds(&self, state: &State) -> bool {
        goal_holds(&self.goal, state)
    }
}

/// Whether every literal of `goal` holds in `state`.
pub(crate) fn goal_holds(goal: &[GoalLiteral], state: &State) -> bool {
    goal.iter().all(|g| state.holds(g.pred, &g.args) == g.positive)
}

/// Builds a [`Problem`], checking every name, arity and type as it goes.
#[derive(Debug)]
pub struct ProblemBuilder {
    schema: &'static Schema,
    objects: Objects,
    state: State,
    /// The initial facts, checked, put into `state` at once by [`ProblemBuilder::build`]
    /// (sorted first: inserted one by one in a problem file's order, each would shift
    /// its index buckets).
    facts: Vec<(PredId, Fact)>,
    /// How many of `facts` each predicate has.
    per_predicate: Vec<u32>,
    tasks: Vec<Network>,
    unordered: bool,
    goal: Vec<GoalLiteral>,
}

fn names<'a>(it: impl Iterator<Item = &'a str>) -> String {
    it.collect::<Vec<_>>().join(", ")
}

impl ProblemBuilder {
    /// A problem over `schema`, whose objects are its constants so far.
    pub fn new(schema: &'static Schema) -> Result<Self, ProblemError> {
        if let Some(p) = schema.predicates.iter().find(|p| p.arity() > MAX_ARITY) {
            return Err(ProblemError::ArityTooLarge { name: p.name.to_owned(), arity: p.arity() });
        }
        let state = State::new(schema).ok_or(ProblemError::TooManyObjects)?;
        // The domain's constants first: constant `i` is `Sym(i)`, as generated code says.
        let mut objects = Objects::new();
        for c in schema.constants {
            objects.add(c.name, c.ty)?;
        }
        Ok(Self {
            schema,
            objects,
            state,
            facts: Vec::new(),
            per_predicate: vec![0; schema.predicates.len()],
            tasks: Vec::new(),
            unordered: false,
            goal: Vec::new(),
        })
    }

    /// Makes room for `additional` more objects (a reader that knows how many there are
    /// saves the tables' growing).
    pub fn reserve_objects(&mut self, additional: usize) {
        self.objects.reserve(additional);
    }

    /// Declares an object of type `ty`.
    pub fn object(&mut self, name: &str, ty: ObjectType) -> Result<Sym, ProblemError> {
        self.objects.add(name, ty)
    }

    /// Declares an object of the type called `ty`.
    pub fn object_named(&mut self, name: &str, ty: &str) -> Result<Sym, ProblemError> {
        let t = self.schema.type_named(ty).ok_or_else(|| ProblemError::UnknownType {
            name: ty.to_owned(),
            known: names(self.schema.types.iter().map(|t| t.name)),
        })?;
        self.object(name, t)
    }

    /// The object called `name`.
    pub fn sym(&self, name: &str) -> Result<Sym, ProblemError> {
        self.objects.get(name).ok_or_else(|| ProblemError::UnknownObject { name: name.to_owned() })
    }

    fn check_args(&self, name: &str, params: &[ObjectType], args: &[Sym]) -> Result<(), ProblemError> {
        if params.len() != args.len() {
            return Err(ProblemError::Arity {
                name: name.to_owned(),
                expected: params.len(),
                found: args.len(),
            });
        }
        for (i, (&expected, &arg)) in params.iter().zip(args).enumerate() {
            let found = self
                .objects
                .type_of(arg)
                .ok_or_else(|| ProblemError::UnknownObject { name: format!("#{}", arg.0) })?;
            if !self.schema.is_subtype(found, expected) {
                return Err(ProblemError::WrongType {
                    name: name.to_owned(),
                    position: i + 1,
                    expected: self.schema.type_name(expected).to_owned(),
                    object: self.objects.name(arg).to_owned(),
                    found: self.schema.type_name(found).to_owned(),
                });
            }
        }
        Ok(())
    }

    /// Checks that `pred(args)` is a fact of the schema: a known predicate, its arity and
    /// argument types.
    #[inline(always)]
    fn check_atom(&self, pred: PredId, args: &[Sym]) -> Result<(), ProblemError> {
        // Each argument of its parameter's type exactly: the common case, checked at once
        // (a subtype, and every mistake, below).
        if let Some(decl) = self.schema.predicates.get(pred.index())
            && decl.params.len() == args.len()
            && decl.params.iter().zip(args).all(|(&want, &a)| self.objects.type_of(a) == Some(want))
        {
            return Ok(());
        }
        self.check_atom_slowly(pred, args)
    }

    #[cold]
    fn check_atom_slowly(&self, pred: PredId, args: &[Sym]) -> Result<(), ProblemError> {
        let decl =
            self.schema.predicates.get(pred.index()).ok_or_else(|| ProblemError::UnknownPredicate {
                name: format!("#{}", pred.0),
                known: names(self.schema.predicates.iter().map(|p| p.name)),
            })?;
        self.check_args(decl.name, decl.params, args)
    }

    /// Adds the initial fact `pred(args)`.
    #[inline(always)]
    pub fn fact(&mut self, pred: PredId, args: &[Sym]) -> Result<(), ProblemError> {
        self.check_atom(pred, args)?;
        self.facts.push((pred, Fact::new(args)));
        // `check_atom` found the predicate.
        if let Some(n) = self.per_predicate.get_mut(pred.index()) {
            *n += 1;
        }
        Ok(())
    }

    /// Makes room for `additional` more initial facts (a reader that knows how many
    /// there are saves the list's growing).
    pub fn reserve_facts(&mut self, additional: usize) {
        self.facts.reserve(additional);
    }

    /// Adds the initial fact `name(args...)`, by names.
    pub fn fact_named(&mut self, name: &str, args: &[&str]) -> Result<(), ProblemError> {
        let pred = self.schema.predicate_named(name).ok_or_else(|| ProblemError::UnknownPredicate {
            name: name.to_owned(),
            known: names(self.schema.predicates.iter().map(|p| p.name)),
        })?;
        let syms = args.iter().map(|a| self.sym(a)).collect::<Result<Vec<_>, _>>()?;
        self.fact(pred, &syms)
    }

    /// Adds `pred(args)` to the goal: it must hold at the plan's end (must not, when
    /// `positive` is false). Checked as an initial fact is.
    pub fn goal(&mut self, pred: PredId, args: &[Sym], positive: bool) -> Result<(), ProblemError> {
        self.check_atom(pred, args)?;
        self.goal.push(GoalLiteral { pred, args: Args::from_slice(args), positive });
        Ok(())
    }

    /// Checks `def(args)` and makes it a task.
    pub fn make_task(&self, def: &'static TaskDef, args: &[Sym]) -> Result<Task, ProblemError> {
        self.check_args(def.name, def.params, args)?;
        Ok(Task::new(def, args))
    }

    /// Appends the task `def(args)` to the problem's task network.
    pub fn task(&mut self, def: &'static TaskDef, args: &[Sym]) -> Result<(), ProblemError> {
        let task = self.make_task(def, args)?;
        self.tasks.push(Network::Task(task));
        Ok(())
    }

    /// Appends the task called `name` of `domain`, by names.
    pub fn task_named(&mut self, domain: &Domain, name: &str, args: &[&str]) -> Result<(), ProblemError> {
        let def = domain.task(name).ok_or_else(|| ProblemError::UnknownTask {
            name: name.to_owned(),
            known: names(domain.tasks.iter().map(|t| t.name)),
        })?;
        let syms = args.iter().map(|a| self.sym(a)).collect::<Result<Vec<_>, _>>()?;
        self.task(def, &syms)
    }

    /// Appends a whole network (its tasks are checked).
    pub fn network(&mut self, network: Network) -> Result<(), ProblemError> {
        for t in network.tasks() {
            self.check_args(t.def.name, t.def.params, &t.args)?;
        }
        self.tasks.push(network);
        Ok(())
    }

    /// Makes the top-level tasks unordered (they are ordered by default).
    pub fn unordered(&mut self, unordered: bool) -> &mut Self {
        self.unordered = unordered;
        self
    }

    /// The objects declared so far.
    pub fn objects(&self) -> &Objects {
        &self.objects
    }

    /// Sets the initial value of fluent `fun` at `args` (the domain's `FUNCTIONS` give
    /// names and arities; problems read from PDDL check them).
    pub fn value(&mut self, fun: crate::schema::FunId, args: &[Sym], value: f64) {
        self.state.set_value(fun, args, value);
    }

    /// The problem.
    pub fn build(mut self) -> Problem {
        self.state.add_all_committed(
            std::mem::take(&mut self.facts),
            &self.per_predicate,
            self.objects.len(),
        );
        self.state.set_universe(self.schema, &self.objects);
        let tasks =
            if self.unordered { Network::Unordered(self.tasks) } else { Network::Ordered(self.tasks) };
        Problem { schema: self.schema, objects: self.objects, state: self.state, tasks, goal: self.goal }
    }
}

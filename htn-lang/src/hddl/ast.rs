//! The syntax tree of an HDDL domain and problem: tasks, methods, task networks.

use crate::pddl::{Atom, Domain, Literal, Name, Problem, Span, TypedName};

/// Requirement flags an HDDL domain or problem may list.
pub const HDDL_REQUIREMENTS: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":hierarchy",
    ":method-preconditions",
    ":equality",
    ":universal-preconditions",
    ":existential-preconditions",
    ":quantified-preconditions",
    ":disjunctive-preconditions",
    ":conditional-effects",
];

/// The prefix of the schema's type predicates: `type:rover` holds of every rover (and
/// of every object of a subtype), so that a method can enumerate the objects of a type.
pub const TYPE_PREDICATE: &str = "type:";
/// The prefix of the schema's constant predicates: `const:c` holds of constant `c` only.
pub const CONST_PREDICATE: &str = "const:";

/// An abstract task: `(:task get_soil_data :parameters (?w - waypoint))`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskDecl {
    /// The task's name.
    pub name: String,
    /// Its typed parameters.
    pub params: Vec<TypedName>,
    /// Where the `(:task` is.
    pub span: Span,
}

/// A method precondition: a possibly negated atom, or a possibly negated equality.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Condition {
    /// `(p ?x)` or `(not (p ?x))`.
    Atom(Literal),
    /// `(= ?a ?b)` (`positive`) or `(not (= ?a ?b))`.
    Equal {
        /// `false` for `(not (= ..))`.
        positive: bool,
        /// The left argument.
        a: Name,
        /// The right argument.
        b: Name,
        /// Where the literal starts.
        span: Span,
    },
    /// A compound condition: `(or ..)`, `(imply a b)`, `(forall (?x - t) ..)`,
    /// `(exists (?x - t) ..)`, or a negated `and` or compound.
    Formula {
        /// What it says.
        formula: Formula,
        /// Where it starts.
        span: Span,
    },
}

/// A compound condition of a method precondition, over literals and equalities.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Formula {
    /// A literal or an equality (never a [`Condition::Formula`]).
    Leaf(Box<Condition>),
    /// `(and ..)`.
    And(Vec<Formula>),
    /// `(or ..)`.
    Or(Vec<Formula>),
    /// `(not f)` of a compound `f`.
    Not(Box<Formula>),
    /// `(imply a b)`.
    Imply(Box<Formula>, Box<Formula>),
    /// `(forall (?x - t ..) f)`.
    Forall(Vec<TypedName>, Box<Formula>),
    /// `(exists (?x - t ..) f)`.
    Exists(Vec<TypedName>, Box<Formula>),
}

impl Formula {
    /// The variables the formula uses that none of its quantifiers binds, in order of
    /// appearance (repeats included).
    pub fn free_variables(&self) -> Vec<&Name> {
        let mut out = Vec::new();
        self.free_into(&mut Vec::new(), &mut out);
        out
    }

    fn free_into<'a>(&'a self, bound: &mut Vec<&'a str>, out: &mut Vec<&'a Name>) {
        match self {
            Formula::Leaf(c) => {
                let names: Vec<&Name> = match &**c {
                    Condition::Atom(l) => l.atom.args.iter().collect(),
                    Condition::Equal { a, b, .. } => vec![a, b],
                    Condition::Formula { formula, .. } => return formula.free_into(bound, out),
                };
                out.extend(
                    names.into_iter().filter(|n| n.is_variable() && !bound.contains(&n.name.as_str())),
                );
            }
            Formula::And(fs) | Formula::Or(fs) => fs.iter().for_each(|f| f.free_into(bound, out)),
            Formula::Not(f) => f.free_into(bound, out),
            Formula::Imply(a, b) => {
                a.free_into(bound, out);
                b.free_into(bound, out);
            }
            Formula::Forall(vars, f) | Formula::Exists(vars, f) => {
                let n = bound.len();
                bound.extend(vars.iter().map(|v| v.name.as_str()));
                f.free_into(bound, out);
                bound.truncate(n);
            }
        }
    }
}

/// An effect of an action: an atom made true or false, or a block of them that applies
/// under a condition or for every object of a type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Effect {
    /// `(p ?x)`: made true.
    Add(Atom),
    /// `(not (p ?x))`: made false.
    Del(Atom),
    /// `(when condition effect)`: the condition read in the state before the step.
    When {
        /// The condition (a conjunction, compound conditions included).
        condition: Vec<Condition>,
        /// What applies when it holds.
        effects: Vec<Effect>,
        /// Where the `(when` is.
        span: Span,
    },
    /// `(forall (?x - t ..) effect)`: the body for every object of the types.
    Forall {
        /// The quantified variables.
        vars: Vec<TypedName>,
        /// The body.
        effects: Vec<Effect>,
        /// Where the `(forall` is.
        span: Span,
    },
}

/// What an action has beyond a STRIPS schema, kept beside it (`HddlDomain::extras`, at
/// the action's index in `pddl.actions`): the STRIPS part holds the precondition's
/// literals and the plain additions and deletions, so that what reads only those
/// (the PDDL checks, the problem readers) reads them as before.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ActionExtra {
    /// Equalities and compound conditions of the precondition.
    pub conditions: Vec<Condition>,
    /// `when` and `forall` effects.
    pub effects: Vec<Effect>,
}

impl ActionExtra {
    /// The atoms of the effect blocks, at any depth, each with whether it is added.
    pub fn atoms(&self) -> Vec<(bool, &Atom)> {
        let mut out = Vec::new();
        let mut todo: Vec<&Effect> = self.effects.iter().collect();
        while let Some(e) = todo.pop() {
            match e {
                Effect::Add(a) => out.push((true, a)),
                Effect::Del(a) => out.push((false, a)),
                Effect::When { effects, .. } | Effect::Forall { effects, .. } => todo.extend(effects),
            }
        }
        out
    }
}

/// One subtask of a network: `(t1 (navigate ?x ?from ?to))` or `(navigate ?x ?from ?to)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Subtask {
    /// Its id, if it has one (orderings name it).
    pub id: Option<Name>,
    /// The task (abstract or primitive) and its arguments (variables or constants).
    pub task: Atom,
}

/// A task network: subtasks and `(< a b)` orderings between them (indices).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct TaskNetwork {
    /// The subtasks, as written.
    pub subtasks: Vec<Subtask>,
    /// `before < after` pairs, by index into `subtasks`.
    pub ordering: Vec<(usize, usize)>,
}

/// A method: `(:method m :parameters (..) :task (t ..) :precondition .. :subtasks ..)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MethodDecl {
    /// The method's name.
    pub name: String,
    /// Its typed parameters (every variable it uses).
    pub params: Vec<TypedName>,
    /// The abstract task it refines, with its arguments.
    pub task: Atom,
    /// Its precondition: a conjunction.
    pub precondition: Vec<Condition>,
    /// Its subtasks and their order.
    pub network: TaskNetwork,
    /// Where the `(:method` is.
    pub span: Span,
}

/// An HDDL domain: the PDDL part (types, constants, predicates, actions), tasks, methods.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HddlDomain {
    /// Types, constants, predicates and actions.
    pub pddl: Domain,
    /// The abstract tasks.
    pub tasks: Vec<TaskDecl>,
    /// The methods.
    pub methods: Vec<MethodDecl>,
    /// What each action of `pddl.actions` has beyond STRIPS, at the same index.
    pub extras: Vec<ActionExtra>,
}

/// An HDDL problem: objects, initial state, goal (the PDDL part) and the initial network.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HddlProblem {
    /// Objects, `:init` and `:goal` (possibly empty).
    pub pddl: Problem,
    /// The initial task network of `(:htn ...)`.
    pub network: TaskNetwork,
}

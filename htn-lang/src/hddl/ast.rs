//! The syntax tree of an HDDL domain and problem: tasks, methods, task networks.

use crate::pddl::{Atom, Domain, Literal, Name, Problem, Span, TypedName};

/// Requirement flags an HDDL domain or problem may list.
pub const HDDL_REQUIREMENTS: &[&str] =
    &[":strips", ":typing", ":negative-preconditions", ":hierarchy", ":method-preconditions", ":equality"];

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
}

/// An HDDL problem: objects, initial state, goal (the PDDL part) and the initial network.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HddlProblem {
    /// Objects, `:init` and `:goal` (possibly empty).
    pub pddl: Problem,
    /// The initial task network of `(:htn ...)`.
    pub network: TaskNetwork,
}

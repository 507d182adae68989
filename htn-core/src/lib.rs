//! `htn-core`: a SHOP2-style HTN planner whose operators carry geometric preconditions
//! answered by a path planner.
//!
//! Operators state *attitude* preconditions (the pose an action starts in: "10 to 20 m
//! from the zone, the zone at 90 degrees, full speed") and *behaviour* preconditions
//! (what holds while it runs: "10 s at constant heading and speed"). There is no
//! `navigate` operator: the search sends these as typed requests to a [`PathPlanner`],
//! whose answer moves the robot. The search is generic over the path planner, so every
//! request is a statically dispatched call.
//!
//! Domains are normally written with the `htn` crate's macros; here is one by hand, to
//! show what they compile to: a robot that must visit a place.
//!
//! ```
//! use htn_core::prelude::*;
//!
//! const ROBOT: ObjectType = ObjectType(0);
//! const PLACE: ObjectType = ObjectType(1);
//! const VISITED: PredId = PredId(0);
//!
//! static SCHEMA: Schema = Schema {
//!     constants: &[],
//!     name: "visits",
//!     types: &[
//!         TypeDecl { name: "robot", parent: None, concept: Some(Concept::Robot) },
//!         TypeDecl { name: "place", parent: None, concept: Some(Concept::Place) },
//!     ],
//!     predicates: &[PredicateDecl { name: "visited", params: &[PLACE] }],
//! };
//!
//! // (!visit ?r ?p): not yet visited; attitude: reach the place; effect: visited.
//! struct Visit;
//! impl Operator for Visit {
//!     const NAME: &'static str = "!visit";
//!     const PARAMS: &'static [ObjectType] = &[ROBOT, PLACE];
//!     const VARIABLES: usize = 2;
//!     const AGENT: Option<usize> = Some(0);
//!     const ATTITUDE: Option<ConstraintsFn> = Some(|b, out| out.push(Constraint::reach(b[0], b[1])));
//!     fn bindings(args: &[Sym], state: &State, out: &mut Bindings) {
//!         if !state.holds(VISITED, &[args[1]]) {
//!             out.push(args);
//!         }
//!     }
//!     fn effects(b: &[Sym], fx: &mut Effects) {
//!         fx.add(VISITED, &[b[1]]);
//!     }
//! }
//! static VISIT: TaskDef = TaskDef::operator::<Visit>();
//!
//! let mut problem = ProblemBuilder::new(&SCHEMA)?;
//! let r = problem.object("r1", ROBOT)?;
//! let a = problem.object("a", PLACE)?;
//! let b = problem.object("b", PLACE)?;
//! problem.task(&VISIT, &[r, a])?;
//! problem.task(&VISIT, &[r, b])?;
//! let problem = problem.build();
//!
//! // No geometry here: `NoGeometry` says yes to every request.
//! let solution = Planner::new(NoGeometry).plan(&problem, ()).expect("a plan");
//! assert_eq!(solution.to_string(), "(!visit r1 a)\n(!visit r1 b)\n"); // object names, not symbols
//! assert_eq!(solution.stats.attitude_requests, 2);
//! # Ok::<(), htn_core::ProblemError>(())
//! ```
//!
//! The parts: [`symbol`] (interned objects), [`schema`] (types, predicates), [`state`]
//! (indexed facts with an undo trail), [`task`] and [`network`] (operators, methods,
//! ordered and unordered task lists), [`vocabulary`] and [`request`] (what is said to the
//! path planner), [`path_planner`] (the trait), [`search`] (the planner), [`plan`].

#![warn(missing_docs)]

pub mod contract;
#[doc(hidden)]
pub mod dsl;
pub mod error;
mod group;
pub mod interface;
pub mod network;
pub mod object;
pub mod optimise;
pub mod path_planner;
pub mod pddl;
pub mod plan;
pub mod problem;
pub mod replay;
pub mod request;
pub mod schedule;
pub mod schema;
pub mod search;
pub mod state;
pub mod symbol;
pub mod task;
mod timing;
pub mod vocabulary;
mod watch;

pub use contract::{ConstraintRefusal, ContractError, OperatorForm, Section, UnsupportedConstraint};
pub use error::ProblemError;
/// The most arguments a predicate may have (the language's limit, `htn_lang::MAX_ARITY`).
pub use htn_lang::MAX_ARITY;
pub use interface::{Counts, Logged, Message, MessageLog, Reply};
pub use network::{Network, NetworkBuilder};
pub use object::{
    Atom, Fluent, HasHeading, HasMaxSpeed, HasPosition, HasSpeed, IsA, Object, Robot, TypedTask,
};
pub use path_planner::{Answer, Impossible, ImpossibleKind, Motion, NoGeometry, PathPlanner, Satisfied};
pub use plan::{Plan, Stats, Step, TreeChild, TreeNode};
pub use problem::{Domain, GoalLiteral, Problem, ProblemBuilder};
pub use request::{
    ActionRef, AttitudeRequest, BehaviourRequest, Constraints, InformationRequest, RequestKind, SystemRequest,
};
pub use schedule::{Key, Named, Timeline, Timing, dependents, schedule, schedule_after};
pub use schema::{ConstantDecl, FunId, FunctionDecl, ObjectType, PredId, PredicateDecl, Schema, TypeDecl};
pub use search::{
    ANYTIME_RESTART_NODES, Allocation, Blocker, ConfigError, Coupling, DeadEnd, DescentOrder, Failure,
    FailureKind, Improvement, LowerBound, MethodSemantics, Objective, PlanOutput, Planner, Pruning, Restarts,
    SearchConfig, SearchLimits, SearchOrder, Solution, UnsupportedRequest,
};
pub use state::{Fact, State};
pub use symbol::{Objects, Sym};
pub use task::{
    Args, Bindings, BindingsFn, ConstraintsFn, DecompositionDef, DiagnoseFn, Diagnosis, Effects, Method,
    MethodDef, NumericFn, Operator, OperatorDef, ReadsFn, Task, TaskBody, TaskDef, ValueFn,
};
pub use vocabulary::{Concept, Constraint, Interval, Property, PropertyRef, Quantity, Rule};

/// Everything a domain module needs, in one import.
pub mod prelude {
    pub use crate::object::{Atom, Object, TypedTask};
    pub use crate::{
        Bindings, BindingsFn, Concept, Constraint, Constraints, ConstraintsFn, DecompositionDef, DiagnoseFn,
        Domain, Effects, Interval, Method, MethodDef, Network, NetworkBuilder, NoGeometry, ObjectType,
        Operator, OperatorDef, PathPlanner, Planner, PredId, PredicateDecl, ProblemBuilder, Property,
        PropertyRef, Quantity, Schema, SearchConfig, State, Sym, Task, TaskBody, TaskDef, TypeDecl,
    };
}

/// Items the domain language's generated code refers to. Not a stable API.
#[doc(hidden)]
pub mod __private {
    pub use crate::*;
    pub use smallvec;
}

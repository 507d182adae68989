//! A reader for HDDL (the HTN extension of PDDL of the IPC 2020 HTN track): domains with
//! `(:task ...)` and `(:method ...)`, problems with an initial task network `(:htn ...)`.
//!
//! The PDDL parts (types with parents, constants, predicates, actions, objects, `:init`,
//! `:goal`) are read by the PDDL reader's own functions; this module adds tasks, methods
//! (parameters, the task they refine, preconditions with negation and equality, subtasks
//! with `:ordered-subtasks` or `:subtasks` and `:ordering`) and the problem's network.
//! `htn::hddl_domain!` compiles a domain with it at build time; `htn_core::pddl::hddl`
//! reads a problem at run time into the compiled domain and writes plans.
//!
//! Actions' preconditions may be compound and their effects conditional or universal
//! ([`ActionExtra`]); a method's `:constraints` (in)equalities are preconditions. Every
//! error carries its line and column; what is outside the supported language (numeric
//! effects, other `:constraints`) is refused at its position.

mod ast;
mod check;
mod order;
mod parse;

pub use ast::{
    ActionExtra, CONST_PREDICATE, Condition, Effect, Formula, HDDL_REQUIREMENTS, HddlDomain, HddlProblem,
    MethodDecl, Subtask, TYPE_PREDICATE, TaskDecl, TaskNetwork,
};
pub use check::types_meet;
pub use order::{Order, order_tree, ordering_closure};
pub use parse::{parse_domain, parse_problem};

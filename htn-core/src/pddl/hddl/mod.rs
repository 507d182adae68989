//! A reader for HDDL (the HTN extension of PDDL of the IPC 2020 HTN track): domains with
//! `(:task ...)` and `(:method ...)`, problems with an initial task network `(:htn ...)`.
//!
//! The PDDL parts (types with parents, constants, predicates, actions, objects, `:init`,
//! `:goal`) are read by the PDDL reader's own functions; this module adds tasks, methods
//! (parameters, the task they refine, preconditions with negation and equality, subtasks
//! with `:ordered-subtasks` or `:subtasks` and `:ordering`) and the problem's network.
//! `htn::hddl_domain!` compiles a domain with it at build time; [`load_problem`] reads a
//! problem at run time into the compiled domain, and [`write_plan`] writes the IPC plan
//! format that `pandaPIparser -V` verifies.
//!
//! Every error carries its line and column; what is outside the supported subset is
//! refused at its position.

//!
//! The syntax (trees, readers, checks, [`order_tree`]) is `htn_lang::hddl`'s, re-exported
//! here; this module loads problems (the quick reader first, then the careful one) and
//! writes plans.

mod fast;
mod load;
mod write;

pub use htn_lang::hddl::{
    ActionExtra, CONST_PREDICATE, Condition, Effect, HDDL_REQUIREMENTS, HddlDomain, HddlProblem, MethodDecl,
    Order, Subtask, TYPE_PREDICATE, TaskDecl, TaskNetwork, order_tree, ordering_closure, parse_domain,
    parse_problem, types_meet,
};
pub use load::{Compiled, Loaded, Signatures, load_problem, load_problem_carefully, load_problem_quickly};
pub use write::{write_plan, write_plan_as_written};

//! IPC-2002 Rovers: the vocabulary, the STRIPS domain in its hybrid and task-only
//! variants, the temporal domain, problem loading and generation, plan writing, bounds
//! and reachability, and the seed's survey comparison.

pub mod bound;
pub mod domain_check;
pub mod generate;
pub mod hand;
pub mod hybrid;
pub mod ipc;
pub mod load;
pub mod reach;
pub mod survey;
pub mod task_only;
pub mod temporal;
pub mod temporal_domain;
pub mod vocabulary;

//! IPC-2002 Rovers: the vocabulary, the STRIPS domain in its hybrid and task-only
//! variants, the temporal domain, problem loading and generation, plan writing, bounds
//! and reachability, the seed's survey comparison, and the figures of the rover tables.

#[macro_use]
mod methods;

pub mod bound;
pub mod domain_check;
pub mod generate;
pub mod hand;
pub mod hybrid;
pub mod ipc;
pub mod load;
pub mod reach;
pub mod survey;
pub mod table;
pub mod task_only;
pub mod temporal;
pub mod temporal_domain;
pub mod vocabulary;

use htn::TaskDef;

/// The task among a domain's `[soil, rock, image]` goal tasks that achieves a Rovers goal
/// predicate, if it is one: what each domain's `goal_task` answers with its own tasks.
pub fn goal_task_among(
    predicate: &str,
    [soil, rock, image]: [&'static TaskDef; 3],
) -> Option<&'static TaskDef> {
    match predicate {
        "communicated_soil_data" => Some(soil),
        "communicated_rock_data" => Some(rock),
        "communicated_image_data" => Some(image),
        _ => None,
    }
}

//! The main job: IPC-2002 Rovers and the seed's task-only vs hybrid comparison.
//!
//! Placeholder until the rover issue lands: it says so and exits successfully.

fn main() {
    println!(
        "The rover example is not built yet: it lands with the rover issue (IPC-2002 Rovers, task-only vs hybrid)."
    );
    println!("Meanwhile `cargo test --workspace` runs the planner's tests.");
}

//! Plans in the IPC plan format: one `(action arg ...)` per line, navigation expanded.

use htn::Objects;
use htn::Plan;
use htn::Sym;
use htn::pddl;

/// The plan as IPC text: each motion becomes `(navigate rover from to)` steps before its
/// action; operators the PDDL domain does not have (bookkeeping) are left out.
pub fn format<Path: Hops>(plan: &Plan<Path>, objects: &Objects, domain: &pddl::Domain) -> (String, usize) {
    let mut out = String::new();
    let mut count = 0;
    for step in &plan.steps {
        for motion in step.approach.iter().chain(&step.behaviour) {
            for hop in motion.path.waypoints().windows(2) {
                out += &format!(
                    "(navigate {} {} {})\n",
                    objects.name(step.args[0]),
                    objects.name(hop[0]),
                    objects.name(hop[1])
                );
                count += 1;
            }
        }
        if domain.action(step.name).is_some() {
            out += &format!("{}\n", step.display(objects));
            count += 1;
        }
    }
    (out, count)
}

/// The waypoints a motion goes through (none for plans without geometry).
pub trait Hops {
    /// The waypoints, start and end included.
    fn waypoints(&self) -> &[Sym];
}

impl Hops for Vec<Sym> {
    fn waypoints(&self) -> &[Sym] {
        self
    }
}

impl Hops for () {
    fn waypoints(&self) -> &[Sym] {
        &[]
    }
}

// A numeric effect, which the compiled language does not have: an error at it, naming it.
htn::hddl_domain!("hddl/numeric_effect.hddl");

fn main() {}

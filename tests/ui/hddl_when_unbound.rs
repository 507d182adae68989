// A `when` effect over a variable that is neither a parameter nor a `forall`'s: an
// error at the variable, naming the action.
htn::hddl_domain!("hddl/when_unbound.hddl");

fn main() {}

// `:constraints` holds (in)equalities of the method's variables; an atom there is
// refused at it (a precondition belongs in `:precondition`).
htn::hddl_domain!("hddl/constraints.hddl");

fn main() {}

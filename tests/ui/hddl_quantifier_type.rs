// A quantifier over a type the domain does not declare: an error at the type.
htn::hddl_domain!("hddl/quantifier_type.hddl");

fn main() {}
